/* indices.c — derailment indices from samples (see indices.h for the definitions).
 * The duration rule keeps a monotone deque of the window's samples (values increasing
 * from head to tail), so each sample costs O(1) amortised and the minimum over the
 * last window_s is the head. */
#include "indices.h"
#include "error.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int indices_init(struct indices *ix, double p_static_n, const double ds_static_m[INDICES_WHEELS],
                 double sample_dt_s, double window_s)
{
    memset(ix, 0, sizeof *ix);
    ix->p_static_n = p_static_n;
    ix->window_s = window_s;
    ix->sample_dt_s = sample_dt_s;
    ix->capacity = (long)ceil(window_s / sample_dt_s) + 3;
    ix->max_hp = -INFINITY;
    ix->t_max_hp = NAN;
    for (int w = 0; w < INDICES_WHEELS; w++) {
        struct indices_wheel *iw = &ix->w[w];
        ix->ds_static_m[w] = ds_static_m[w];
        iw->max_qp = iw->max_qp_window = iw->max_q = iw->max_p = -INFINITY;
        iw->min_p = INFINITY;
        iw->max_unloading = iw->max_lift = iw->max_rel_lat = -INFINITY;
        iw->t_max_qp = iw->t_max_qp_window = iw->t_max_q = iw->t_max_p = iw->t_min_p = NAN;
        iw->t_max_unloading = iw->t_max_lift = iw->t_max_rel_lat = NAN;
        iw->dq_t = malloc(sizeof(double) * (size_t)ix->capacity);
        iw->dq_v = malloc(sizeof(double) * (size_t)ix->capacity);
        if (!iw->dq_t || !iw->dq_v) {
            indices_release(ix);
            return error_run("out of memory");
        }
    }
    return RQ_OK;
}

static void peak(double v, double t, double *max, double *t_max)
{
    if (v > *max) {
        *max = v;
        *t_max = t;
    }
}

/* Sliding minimum of Q/P over the unlifted run's last window_s. */
static void window_add(struct indices *ix, struct indices_wheel *iw, double t, double qp)
{
    long cap = ix->capacity;
    double eps = 1e-9 * ix->sample_dt_s;
    if (!iw->run_open) {
        iw->run_open = 1;
        iw->run_t0 = t;
        iw->head = iw->tail = 0;
    }
    while (iw->tail > iw->head && iw->dq_v[(iw->tail - 1) % cap] >= qp)
        iw->tail--;
    iw->dq_t[iw->tail % cap] = t;
    iw->dq_v[iw->tail % cap] = qp;
    iw->tail++;
    while (iw->dq_t[iw->head % cap] < t - ix->window_s - eps)
        iw->head++;
    if (t - iw->run_t0 >= ix->window_s - eps)
        peak(iw->dq_v[iw->head % cap], t - ix->window_s, &iw->max_qp_window, &iw->t_max_qp_window);
}

void indices_add(struct indices *ix, double t, const struct indices_sample s[INDICES_WHEELS])
{
    double pbar = ix->p_static_n;
    peak(fabs(s[0].q_n - s[1].q_n) / pbar, t, &ix->max_hp, &ix->t_max_hp);
    for (int w = 0; w < INDICES_WHEELS; w++) {
        struct indices_wheel *iw = &ix->w[w];
        const struct indices_sample *x = &s[w];
        int lifted = x->lifted || !(x->p_n > INDICES_P_MIN_FRACTION * pbar);
        iw->samples++;
        peak(x->q_n, t, &iw->max_q, &iw->t_max_q);
        peak(x->p_n, t, &iw->max_p, &iw->t_max_p);
        if (x->p_n < iw->min_p) {
            iw->min_p = x->p_n;
            iw->t_min_p = t;
        }
        peak((pbar - (x->lifted ? 0.0 : x->p_n)) / pbar, t, &iw->max_unloading, &iw->t_max_unloading);
        peak(fabs(x->ds_m - ix->ds_static_m[w]), t, &iw->max_rel_lat, &iw->t_max_rel_lat);
        peak(x->lifted ? x->lift_m : 0.0, t, &iw->max_lift, &iw->t_max_lift);
        if (lifted) {
            iw->lifted_samples++;
            iw->run_open = 0;
            continue;
        }
        double qp = x->q_n / x->p_n;
        peak(qp, t, &iw->max_qp, &iw->t_max_qp);
        window_add(ix, iw, t, qp);
    }
}

static double finite_or_nan(double v)
{
    return isfinite(v) ? v : NAN;
}

void indices_fill_peaks(const struct indices *ix, struct peaks *out)
{
    double best_qp = -INFINITY, best_win = -INFINITY, best_un = -INFINITY, best_lift = -INFINITY;
    double best_rel = -INFINITY, best_q = -INFINITY, best_p = -INFINITY, min_p = INFINITY;
    int any_lift = 0;
    for (int w = 0; w < INDICES_WHEELS; w++) {
        const struct indices_wheel *iw = &ix->w[w];
        if (iw->max_qp > best_qp) {
            best_qp = iw->max_qp;
            out->t_max_qp_s = iw->t_max_qp;
            out->qp_wheel = w;
        }
        if (iw->max_qp_window > best_win) {
            best_win = iw->max_qp_window;
            out->t_max_qp_005_s = iw->t_max_qp_window;
        }
        if (iw->max_unloading > best_un) {
            best_un = iw->max_unloading;
            out->t_max_unloading_s = iw->t_max_unloading;
        }
        if (iw->max_lift > best_lift) {
            best_lift = iw->max_lift;
            /* no time of a lift that never happened (an empty cell, not t = 0) */
            out->t_max_lift_s = iw->max_lift > 0 ? iw->t_max_lift : NAN;
        }
        if (iw->max_rel_lat > best_rel) {
            best_rel = iw->max_rel_lat;
            out->t_max_rel_lat_s = iw->t_max_rel_lat;
        }
        if (iw->max_q > best_q) {
            best_q = iw->max_q;
            out->t_max_q_s = iw->t_max_q;
        }
        if (iw->max_p > best_p) {
            best_p = iw->max_p;
            out->t_max_p_s = iw->t_max_p;
        }
        if (iw->min_p < min_p) {
            min_p = iw->min_p;
            out->t_min_p_s = iw->t_min_p;
        }
        any_lift |= iw->lifted_samples > 0;
    }
    out->max_qp = finite_or_nan(best_qp);
    out->max_qp_005 = finite_or_nan(best_win);
    out->max_unloading = finite_or_nan(best_un);
    out->max_lift_mm = finite_or_nan(best_lift * 1e3);
    out->max_rel_lat_mm = finite_or_nan(best_rel * 1e3);
    out->max_q_kn = finite_or_nan(best_q * 1e-3);
    out->max_p_kn = finite_or_nan(best_p * 1e-3);
    out->min_p_kn = finite_or_nan(min_p * 1e-3);
    out->static_p_kn = ix->p_static_n * 1e-3;
    out->max_hp = finite_or_nan(ix->max_hp);
    out->t_max_hp_s = ix->t_max_hp;
    if (any_lift)
        snprintf(out->status, sizeof out->status, "%s", "lifted");
}

void indices_release(struct indices *ix)
{
    for (int w = 0; w < INDICES_WHEELS; w++) {
        free(ix->w[w].dq_t);
        free(ix->w[w].dq_v);
        ix->w[w].dq_t = ix->w[w].dq_v = NULL;
    }
}
