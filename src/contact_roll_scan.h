/* contact_roll_scan.h — the scan of the rolled gap G (contact_roll.h) over the samples of
 * one ds cell: its valleys (the samples' local minima and the lowest sample) and the
 * highest sample between two of them, with bounds that skip the samples that hold none.
 *
 * Why: the lookup ranks the valleys by G at every sample of the cell (517 on S1002 /
 * 60E1), and evaluating and scanning them all took 60 % of a 2D job's CPU, though away
 * from the tread's few valleys G rises steadily toward the flange and the field side.
 *
 * What: the pairs of samples (k, k + 1) fall in blocks of CONTACT_ROLL_BLOCK. G_k is the
 * Hermite sum along ds  w0 (g + p A)_0 + w1 h (g_s + p A_s)_0 + w2 (...)_1 + w3 h (...)_1
 * of the cell's two nodes (p = dphi), so over a pair (G_k+1 - G_k) / (x_k+1 - x_k) lies
 * within the ranges of the nodes' difference quotients of g and A, combined with the
 * weights (w0 + w2 = 1, |w1| + |w3| <= 1/4) and p. For each cell and block the build
 * turns those ranges over the block's pairs and both nodes into two bounds linear in
 * |p| (contact_roll_scan.c, block_bounds); a lookup evaluates them, two products a
 * block. Computed in doubles G errs by at most 6u (u = 2^-53) times the sum of its
 * terms' magnitudes: where the bound keeps the difference of every pair of a block
 * beyond twice that, with one sign, the computed samples rise (or fall) strictly
 * through the block, and none of its samples but the first can be a valley, the lowest
 * sample or the first highest between two others (each needs the difference to change
 * sign there or at an end). G is evaluated at the ends of the row, at every sample of
 * an undecided block, and at the first sample of a decided block that follows an
 * undecided one or turns the trend, by the one expression of the full scan; so the
 * valleys, their order and the ridge's start are the full scan's bit for bit
 * (tests/test_contact_roll.c compares the two over a dense (ds, dphi) grid). A block
 * with a sample where the wheel is not over the rail (NAN) is never decided. On S1002 /
 * 60E1 about 30 of the 517 samples are evaluated. */
#ifndef RQ_CONTACT_ROLL_SCAN_H
#define RQ_CONTACT_ROLL_SCAN_H

#include "contact_roll.h"

/* Pairs of samples per block (chosen: 16, 1.6 mm of the gauge face, 8 mm of the crown). */
#define CONTACT_ROLL_BLOCK 16
#define CONTACT_ROLL_MAX_BLOCKS ((CONTACT_ROLL_MAX_SAMPLES + CONTACT_ROLL_BLOCK - 1) / CONTACT_ROLL_BLOCK)
/* Most valleys a scan keeps (the lowest). */
#define CONTACT_ROLL_MAX_VALLEYS 8

/* One lookup's scan of cell i (between nodes i and i + 1) at fraction fu and roll p:
 * its two nodes' samples, the Hermite weights, G at the evaluated samples. */
struct contact_roll_scan {
    const struct contact_roll *r;
    const struct contact_roll_sample *n0, *n1;
    double shift0, shift1;                        /* the nodes' (contact_roll_shift) */
    double w0, w1h, w2, w3h, p;
    size_t nb;                                    /* blocks */
    signed char trend[CONTACT_ROLL_MAX_BLOCKS];   /* +1 rises, -1 falls, 0 evaluated */
    size_t end[CONTACT_ROLL_MAX_BLOCKS];          /* block b's evaluated samples: b * BLOCK to end */
    size_t evaluated;                             /* samples whose G was evaluated */
    double G[CONTACT_ROLL_MAX_SAMPLES];           /* at the evaluated samples */
};

/* The blocks' storage of every cell of r (r->block, r->sec_block); errors return
 * RQ_ERR_RUN. contact_roll_release frees them. */
int contact_roll_scan_build(struct contact_roll *r);
/* The blocks' bounds of cell c (between nodes c and c + 1, both filled: contact_roll_cell). */
void contact_roll_scan_build_cell(struct contact_roll *r, size_t c);
/* Starts the scan of cell i with the Hermite weights b (profile_hermite_basis at the
 * fraction along ds) and the roll p: classifies the blocks and evaluates G where needed
 * (every sample with r->full_scan). */
void contact_roll_scan_start(struct contact_roll_scan *s, const struct contact_roll *r, size_t i,
                             const double b[4], double p);
/* G at sample j, the one expression of the scan. */
double contact_roll_scan_gap(const struct contact_roll_scan *s, size_t j);
/* The valleys of the samples: every interior local minimum (G_k < G_k-1, G_k <= G_k+1,
 * both neighbours over the wheel) and the lowest sample (first of equals, which may lie
 * at an edge), at most CONTACT_ROLL_MAX_VALLEYS of the lowest, in *j: sorted by G (first
 * of equals first), the lowest sample last if it is not a local minimum among them;
 * returns how many. */
size_t contact_roll_scan_valleys(const struct contact_roll_scan *s, size_t *j);
/* The first highest sample strictly between lo and hi (over the wheel), or nx if none. */
size_t contact_roll_scan_ridge(const struct contact_roll_scan *s, size_t lo, size_t hi);

/* The basin's walk (contact_roll.c, basin_best) at sample j going dir (+1 up, -1 down):
 * if j begins a block, going that way, over which the computed G rises strictly at every
 * pair, the block's far end (its other end sample), with the least sec_rail of the
 * block's samples in *sec_min; else j. */
size_t contact_roll_scan_rises(const struct contact_roll_scan *s, size_t j, int dir, double *sec_min);

#endif
