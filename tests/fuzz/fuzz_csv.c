/* fuzz_csv.c — libFuzzer harness of the result-file reader: RFC 4180 CSV (csv.c) and
 * the peaks row on top of it (peaks.c), as the reducer reads results/NAME/jobs/ID.csv;
 * a parsed row is written back out, which must not crash either. */
#include "csv.h"
#include "peaks.h"

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1 << 16)
        return 0;
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    struct csv_table t;
    if (csv_parse(&t, "fuzz", text, size) == 0) {
        FILE *sink = fopen("/dev/null", "w");
        for (size_t row = 0; row < t.rows; row++) {
            struct peaks p;
            if (peaks_from_csv_row(&p, &t, row) == 0 && sink)
                peaks_write_identified_row(sink, &p, &(struct peaks_identity){"", "", ""}, 1, 10, 0);
        }
        if (sink)
            fclose(sink);
        csv_release(&t);
    }
    free(text);
    return 0;
}
