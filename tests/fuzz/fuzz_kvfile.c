/* fuzz_kvfile.c — libFuzzer harness of the key = value parser (kvfile.c) and of the
 * campaign grid on top of it (campaign.c): parse, read every key with each getter, load
 * the same bytes as a campaign file and expand its first jobs. */
#include "campaign.h"
#include "kvfile.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char campaign_dir[64], campaign_path[80];

/* the scratch directory goes when the fuzzer exits */
static void remove_scratch(void)
{
    unlink(campaign_path);
    rmdir(campaign_dir);
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc, (void)argv;
    snprintf(campaign_dir, sizeof campaign_dir, "%s", "/tmp/rq-fuzz-kvfile.XXXXXX");
    if (!mkdtemp(campaign_dir))
        abort();
    snprintf(campaign_path, sizeof campaign_path, "%s/f.campaign", campaign_dir);
    atexit(remove_scratch);
    return 0;
}

static void getters(struct kvfile *kv)
{
    for (size_t i = 0; i < kv->count; i++) {
        const char *s;
        double d;
        long l;
        kvfile_get_string(kv, kv->entries[i].key, &s, 1);
        kvfile_get_double(kv, kv->entries[i].key, &d, 1);
        kvfile_get_long(kv, kv->entries[i].key, &l, 1);
    }
    size_t len = 0;
    free(kvfile_format(kv, &len));
    kvfile_check_unused(kv);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 16)
        return 0;
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    struct kvfile kv = {0};
    if (kvfile_parse(&kv, "fuzz", text, size) == 0)
        getters(&kv);
    kvfile_release(&kv);
    free(text);

    FILE *fp = fopen(campaign_path, "wb");
    if (!fp)
        return 0;
    fwrite(data, 1, size, fp);
    fclose(fp);
    struct campaign c;
    if (campaign_load(&c, campaign_path) == 0) {
        /* the first jobs and the last ones (the last state's grid, campaign.h) */
        for (size_t k = 0; k < c.n_jobs && k < 32; k++) {
            struct kvfile job;
            if (campaign_job(&c, k < 16 || c.n_jobs < 32 ? k : c.n_jobs - 32 + k, &job) == 0)
                kvfile_release(&job);
        }
        campaign_release(&c);
    }
    return 0;
}
