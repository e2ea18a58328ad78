/* solver_3d_observe.c — the 3D run's observation at a sample (solver_3d_observe.h). */
#include "solver_3d_observe.h"
#include "model3d_fe.h"

#include <math.h>
#include <string.h>

int solver3d_eval(const struct model3d *m, double t, const double *y, double *ydot,
                  struct model3d_wheel *wh)
{
    return m->track == MODEL3D_TRACK_FE ? model3d_fe_eval(m, t, y, ydot, wh)
                                        : model3d_eval(m, t, y, ydot, wh);
}

void solver3d_events(const struct model3d *m, double t, const double *y, double *g)
{
    if (m->track == MODEL3D_TRACK_FE)
        model3d_fe_events(m, t, y, g);
    else
        model3d_events(m, t, y, g);
}

void observation3d_at(const struct model3d *m, double t, const double *y, struct observation3d *o)
{
    double g[MODEL3D_EVENTS];
    solver3d_eval(m, t, y, NULL, o->wheels);
    solver3d_events(m, t, y, g);
    for (int i = 0; i < 2; i++) {
        o->stop_travel_m[i] = g[MODEL3D_WHEELS * MODEL3D_ZONES + i];
        o->stop_force_n[i] = model3d_stop_force(m, i, y);
    }
}

void observation3d_pack(const struct observation3d *o, double *v)
{
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        const struct model3d_wheel *x = &o->wheels[w];
        *v++ = x->ds_m;
        *v++ = x->q_n;
        *v++ = x->p_n;
        *v++ = x->lift_m;
        *v++ = x->dphi_rad;
    }
    for (int i = 0; i < 2; i++) {
        *v++ = o->stop_travel_m[i];
        *v++ = o->stop_force_n[i];
    }
}

void observation3d_knot(const struct model3d *m, struct sample_knots *k, double t, const double *y,
                        struct observation3d *o, int step_end)
{
    double v[OBSERVATION3D_VALUES];
    observation3d_at(m, t, y, o);
    observation3d_pack(o, v);
    sample_knots_push(k, t, v, observation3d_regime(o));
    if (step_end)
        sample_knots_knot_taken(k);
}

int observation3d_knots_init(struct sample_knots *k, double static_wheel_load_n)
{
    double tol[OBSERVATION3D_VALUES];
    for (int c = 0; c < OBSERVATION3D_VALUES; c++)
        tol[c] = INFINITY;
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        double *t = tol + 5 * w;   /* observation3d_pack's order: ds, Q, P, lift, dphi */
        t[0] = t[3] = SAMPLE_KNOTS_LENGTH_TOL_M;
        t[1] = t[2] = SAMPLE_KNOTS_FORCE_TOL * static_wheel_load_n;
    }
    return sample_knots_init(k, OBSERVATION3D_VALUES, tol);
}

#define WHEEL_BITS 5
_Static_assert(3 + WHEEL_BITS * MODEL3D_WHEELS <= 64, "a regime word holds the flags");

uint64_t observation3d_regime(const struct observation3d *o)
{
    uint64_t word = (uint64_t)(o->stop_travel_m[0] > 0) << 1 | (uint64_t)(o->stop_travel_m[1] > 0) << 2;
    int bit = 3;
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        const struct model3d_wheel *x = &o->wheels[w];
        word |= (uint64_t)(x->clamped || x->roll_beyond || x->derailed);
        int flags[WHEEL_BITS] = {x->lifted, x->flange, x->sliding, x->delta_m[0] > 0, x->delta_m[1] > 0};
        for (int i = 0; i < WHEEL_BITS; i++)
            word |= (uint64_t)(flags[i] != 0) << bit++;
    }
    return word;
}

void observation3d_unpack(const double *v, uint64_t word, struct observation3d *o)
{
    memset(o, 0, sizeof *o);
    int bit = 3;
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        struct model3d_wheel *x = &o->wheels[w];
        x->ds_m = *v++;
        x->q_n = *v++;
        x->p_n = *v++;
        x->lift_m = *v++;
        x->dphi_rad = *v++;
        x->lifted = (int)(word >> bit & 1);
        x->flange = (int)(word >> (bit + 1) & 1);
        x->sliding = (int)(word >> (bit + 2) & 1);
        bit += WHEEL_BITS;
    }
    for (int i = 0; i < 2; i++) {
        o->stop_travel_m[i] = *v++;
        o->stop_force_n[i] = *v++;
    }
}
