/* variation.h — parameter variations of a campaign: sensitivity studies over the values
 * of the parameter files.
 *
 *   vary.NAME    = LOW, HIGH     # NAME a key of the campaign's params files; LOW and
 *                                # HIGH numbers, xF (F times the base file's value) or
 *                                # words (bump_stop = rubber, none; a profile file)
 *   vary_mode    = oat           # oat (default): one at a time about the base;
 *                                # factorial: every combination of LOW and HIGH (at most
 *                                # VARIATION_MAX_FACTORIAL parameters); lhs: a Latin
 *                                # hypercube of vary_samples points over [LOW, HIGH];
 *                                # steps: cumulative, in the file's order: step k sets
 *                                # the first k parameters to HIGH (LOW is the base's
 *                                # value, for the record)
 *   vary_samples = 10            # lhs only
 *   vary_seed    = 1             # lhs only (rng.h: the same seed, the same samples)
 *
 * Each key appears once per file (kvfile.h), so a variation is a key of its own,
 * vary.NAME, as a solver option is solver.NAME. The variations multiply the params
 * axis of the grid: each base file is followed by its derived files, one per low and
 * high value of every variation whose NAME the base has (oat), per combination
 * (factorial) or per sample (lhs). A derived file is the base file with the NAME lines
 * replaced and a first comment line saying so; it is written under
 * jobs/CAMPAIGN/params/ (also by 'plan --dry-run': it is an input of the job IDs, whose
 * hash holds its content) only when missing or different, so planning again and the
 * ladder's reloading of the campaign find the same files and the same jobs. The table
 * jobs/CAMPAIGN/variations.csv (params, base, mode, sample, name, value, base_value,
 * role) says which derived file holds which values; 'reduce' reads it (sensitivity.h).
 * A variation no base file has, a NAME given twice, an empty or malformed value, a
 * factor on a non-numeric value, or lhs on words is an input error naming FILE:LINE. */
#ifndef RQ_VARIATION_H
#define RQ_VARIATION_H

#include "kvfile.h"

#include <stddef.h>

#define VARIATION_PREFIX "vary."
#define VARIATION_FILE "variations.csv"
#define VARIATION_MAX 64
#define VARIATION_MAX_FACTORIAL 12
#define VARIATION_MAX_SAMPLES 10000

enum variation_mode { VARIATION_OAT, VARIATION_FACTORIAL, VARIATION_LHS, VARIATION_STEPS };

struct variation {
    char *name;         /* the params key */
    char *low, *high;   /* as written: a number, xF or a word */
    long line;
};

struct variation_set {
    struct variation *v;
    size_t count;
    enum variation_mode mode;
    long samples;           /* lhs */
    unsigned long seed;     /* lhs */
    long mode_line, samples_line, seed_line;
};

/* e one of vary.NAME, vary_mode, vary_samples, vary_seed: 0 (parsed), 1 (not a
 * variation key), or an input error naming FILE:LINE. */
int variation_parse(struct variation_set *vs, const struct kv_entry *e, const char *file);
/* Check the keys that go together (vary_samples without lhs, ...): 0 or an input error. */
int variation_check(const struct variation_set *vs, const char *file);
/* The params list with the derived files after each base (writing them, and
 * jobs/CAMPAIGN/variations.csv, when missing or different). *params (count *n,
 * malloc'ed strings) is replaced; file names the campaign for messages. */
int variation_expand(const struct variation_set *vs, const char *campaign, const char *file,
                     char ***params, size_t *n);
void variation_release(struct variation_set *vs);

/* One row of variations.csv. */
struct variation_row {
    char params[512], base[512], name[128], value[512], base_value[512], role[16];
    enum variation_mode mode;
    long sample;            /* lhs, factorial, steps: the sample, combination or step; oat: 0 */
};
/* jobs/CAMPAIGN/variations.csv into *rows (malloc'ed, *n): 0, 1 when there is none,
 * or an input error naming FILE:LINE. */
int variation_read(const char *path, struct variation_row **rows, size_t *n);
const char *variation_mode_name(enum variation_mode m);

#endif
