/* campaign.h — campaign files jobs/NAME.campaign: a grid of jobs in "key = value" lines.
 *
 *   name        = demo                 # default: the file's basename without .campaign
 *   records     = sine:5:2, records/elcentro-1940-ns.rec   # list (comma-separated)
 *   pga_g       = 0.01:0.01:0.10       # or pga_gal; a list of numbers and START:STEP:STOP
 *   speeds_kmh  = 0                    # list or ranges (default 0)
 *   states      = C                    # list of A, B, C (default C)
 *   seeds       = 1:1:4                # integers, list or ranges (default: no seed key)
 *   model       = 2d                   # 2d | 3d | test (default 2d)
 *   params      = models/crh-2d.params # parameter file(s), a list: several add a grid
 *                                      # axis (its content enters the job ID)
 *   duration_s  = 20                   # run length (default: the record's length)
 *   solver.KEY  = VALUE[, VALUE...]    # any solver option, passed to every job as
 *                                      # KEY = VALUE; several values add a grid axis
 *   extend      = max_qp >= 0.2, pga_g <= 0.6   # the adaptive PGA ladder (ladder.h)
 *   extend_ratio = 1.2                 # its geometric step
 *   vary.NAME   = LOW, HIGH            # parameter variations (variation.h): each params
 *                                      # file is followed on its axis by derived files
 *   vary_mode   = oat                  # oat | factorial | lhs (vary_samples, vary_seed)
 *   speeds_kmh.A = 100, 200, 300       # an axis for one state only (records, pga_g or
 *                                      # pga_gal, speeds_kmh, seeds; the state in states)
 * The grid is params x records x pga x speeds x states x seeds x each multi-valued option, in
 * that order (the last axis varies fastest). With a state-scoped axis, or on the 3D model,
 * it is one such product per state, in the order of states: a state's own
 * axes replace the common ones of the same key, and on the 3D model a State B job (the
 * irregular track alone) has no record, PGA or vertical motion, and a State C job (the
 * smooth track) no seed unless the campaign sets solver.irregularity: the same run is
 * not planned once per motion or per seed, and a state-scoped axis of such a key is an
 * input error. Values are normalised (numbers with
 * "%.10g", records and solver.vertical as record_spec.h writes them), so "0.050" and
 * "0.05", "./records/x.rec" and "records/x.rec" are the same job. Any other key, a bad number or
 * range, an empty list or a grid of more than CAMPAIGN_MAX_JOBS is an input error
 * naming FILE:LINE. Paths are relative to the campaign's project directory (project.h). */
#ifndef RQ_CAMPAIGN_H
#define RQ_CAMPAIGN_H

#include "kvfile.h"
#include "ladder.h"
#include "variation.h"

#include <stddef.h>

#define CAMPAIGN_MAX_JOBS 1000000
/* Values listed by all axes together: a grid of at most CAMPAIGN_MAX_JOBS jobs lists at
 * most that many plus one per axis and block, so twice is never reached by a valid one. */
#define CAMPAIGN_MAX_VALUES (2 * CAMPAIGN_MAX_JOBS)

/* One axis of the grid: a job key and its values. */
struct campaign_axis {
    char *key;          /* job key: record, pga_g, pga_gal, speed_kmh, state, seed, option */
    char **values;
    size_t count, alloc;    /* alloc: the slots values has (grown by doubling) */
    long line;          /* where the campaign file gives it */
    char *state;        /* NULL: every state's; else the one state it is scoped to */
};

/* One state's product (campaign.h's grid): shallow copies of the axes that apply to it
 * (their values borrowed from the campaign's), the states axis narrowed to that state. */
struct campaign_block {
    struct campaign_axis *axes;
    size_t n_axes, n_jobs, first;   /* jobs first ... first + n_jobs - 1 of the grid */
};

struct campaign {
    char *path;
    char *name;
    char *model;
    char *duration_s;       /* NULL: the record's length */
    long model_line, duration_s_line;   /* their lines in the campaign file */
    struct campaign_axis *axes;
    size_t n_axes;
    size_t n_values;        /* all axes' values together, at most CAMPAIGN_MAX_VALUES */
    size_t n_jobs;          /* the product of the axis lengths, or the blocks' sum */
    struct campaign_block *blocks;  /* one per state; n_blocks 0: the product of axes */
    size_t n_blocks;
    struct ladder_rule extend;  /* extend.on = 0: no ladder */
    struct variation_set vary;  /* count = 0: no variation */
};

int campaign_load(struct campaign *c, const char *path);
/* Job k (0 <= k < n_jobs) of the grid as job keys, in a fixed order. */
int campaign_job(const struct campaign *c, size_t k, struct kvfile *job);
/* The grid of block b alone, as a campaign of one product (its axes borrowed from *c; not
 * to be released): what the PGA ladder walks. */
void campaign_block_view(const struct campaign *c, size_t b, struct campaign *view);
void campaign_release(struct campaign *c);

#endif
