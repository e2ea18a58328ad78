/* model3d_static.c — static equilibrium of the 3D model under gravity (model2d_static.c's
 * method on the 3D layout).
 *
 * The car rolls centred on the smooth track at the model's speed: with every velocity
 * zero the creep forces reduce to the steady spin creep of the coned contacts (Kalker's
 * f23 sin(angle) / r, toward each flange; nothing at rest), so the run starts in its
 * steady rolling state. By the left-right mirror symmetry the lateral, roll
 * and yaw DOF are exactly zero, and the wheelsets' pitch angle (their free spin about
 * the axle, no stiffness) is set to zero, its RATE being the unknown that balances the
 * longitudinal creep: those DOF are held out of the unknowns, which are the heights of the seven bodies, the pitch of the car
 * body and of the bogies and, on the lumped and FE tracks, the rails' lateral and vertical
 * displacements and roll (the rails are pushed apart and rolled outward by Q = N
 * sin(angle) at their heads; the FE track condensed at the wheels, model3d_fe.h);
 * every residual is checked afterwards.
 * Solver: newton.h (KINSOL, Newton with line search, forward-difference Jacobian
 * solved by KLU), shared with model2d_static.c. Starting point: the whole vehicle sunk
 * by the closed-form rail and Hertz deflections (the preloads carry the weights), so
 * Newton starts in contact. */
#include "model3d_static.h"
#include "error.h"
#include "job.h"

#include "newton.h"

#include <math.h>
#include <string.h>

#define MAX_UNKNOWNS 64

struct static_data {
    const struct model3d *m;
    int n, free_dof[MAX_UNKNOWNS];      /* unknowns: state indices */
    int res_dof[MAX_UNKNOWNS];          /* their residuals: force indices */
    double y[MODEL3D_NY];
};

/* model3d_forces, and on the FE track the track condensed at the rail sections (their
 * 24 x 24 static stiffness, model3d_fe.h): f_rail -= K_c u_rail. */
static void static_forces(const struct model3d *m, const double *y, double *f,
                          struct model3d_wheel *wheels)
{
    enum { R = MODEL3D_NQ - MODEL3D_VEHICLE_DOF };
    model3d_forces(m, 0.0, y, 0.0, 0.0, f, NULL, wheels);
    if (m->track != MODEL3D_TRACK_FE)
        return;
    for (int i = 0; i < R; i++)
        for (int j = 0; j < R; j++)
            f[MODEL3D_VEHICLE_DOF + i] -= m->fe_condensed[R * i + j] * y[MODEL3D_VEHICLE_DOF + j];
}

static int residual(const double *x, double *r, void *user)
{
    struct static_data *d = user;
    double f[MODEL3D_NQ];
    for (int i = 0; i < d->n; i++)
        d->y[d->free_dof[i]] = x[i];
    static_forces(d->m, d->y, f, NULL);
    for (int i = 0; i < d->n; i++)
        r[i] = f[d->res_dof[i]] / d->m->vehicle_weight_n;
    return 0;
}

/* The starting point: the preloads carry the weights at q = 0 (model3d.h), so the whole
 * vehicle only sinks by the rails' static deflection and the Hertz approach. */
static void initial_guess(const struct model3d *m, double *y)
{
    double delta = m->hertz_G * pow(m->vehicle_weight_n / MODEL3D_WHEELS, 2.0 / 3.0);
    memset(y, 0, sizeof(double) * MODEL3D_NY);
    double z_r = 0;
    if (m->track != MODEL3D_TRACK_RIGID) {
        int rz = MODEL3D_RAIL_DOF(0, 1), r = MODEL3D_NQ - MODEL3D_VEHICLE_DOF;
        double k_v = 0;     /* the rail section's vertical support */
        for (int i = 0; i < m->n_springs; i++)
            if (m->springs[i].a == MODEL3D_RAIL_BODY(0))
                k_v += m->springs[i].k[2];
        if (m->track == MODEL3D_TRACK_FE)   /* its condensed diagonal: a stiffer guess */
            k_v = m->fe_condensed[(r + 1) * (rz - MODEL3D_VEHICLE_DOF)];
        z_r = -(m->vehicle_weight_n / MODEL3D_WHEELS + m->weight[rz]) / k_v;
        for (int w = 0; w < MODEL3D_WHEELS; w++)
            y[MODEL3D_RAIL_DOF(w, 1)] = z_r;
    }
    for (int b = 0; b < MODEL3D_BODIES; b++)
        y[MODEL3D_DOF_PER_BODY * b + MODEL3D_Z] = z_r - delta;
}

static int solve(struct static_data *d, long *iters)
{
    double x[MAX_UNKNOWNS];
    for (int i = 0; i < d->n; i++)
        x[i] = d->y[d->free_dof[i]];
    int rc = newton_solve(d->n, residual, d, x, "3D static equilibrium", iters);
    if (rc == RQ_OK)
        for (int i = 0; i < d->n; i++)
            d->y[d->free_dof[i]] = x[i];
    return rc;
}

/* A wheelset's spin angle (its pitch) is no unknown without creep (nothing holds it, and
 * the axisymmetric wheel's contact does not depend on it): a residual torque about the
 * axle there only spins the wheelset, so it is not an equilibrium's residual. On the FE
 * track it is 4.3e-8 of the weight (the slab on mortar), which failed every run with
 * creep = off. */
/* dof is component c (MODEL3D_Y, ...) of a wheelset */
static int wheelset_dof(int dof, int c)
{
    return dof < MODEL3D_VEHICLE_DOF && dof / MODEL3D_DOF_PER_BODY >= MODEL3D_WHEELSET_0 &&
           dof % MODEL3D_DOF_PER_BODY == c;
}

static int spin_without_creep(const struct model3d *m, int dof)
{
    return !m->creep && wheelset_dof(dof, MODEL3D_PITCH);
}

static void add_unknown(struct static_data *d, int state, int force)
{
    d->free_dof[d->n] = state;
    d->res_dof[d->n] = force;
    d->n++;
}

/* With the wheelsets held at a lateral offset (model3d_static_solve_offset) the mirror
 * symmetry is gone: every body's roll and yaw and the bogies' and car body's lateral
 * place are unknowns as well; the wheelsets' lateral force is the holding force. */
static void add_asymmetric_unknowns(struct static_data *d)
{
    for (int b = 0; b < MODEL3D_BODIES; b++) {
        int base = MODEL3D_DOF_PER_BODY * b;
        if (b < MODEL3D_WHEELSET_0)
            add_unknown(d, base + MODEL3D_Y, base + MODEL3D_Y);
        add_unknown(d, base + MODEL3D_ROLL, base + MODEL3D_ROLL);
        add_unknown(d, base + MODEL3D_YAW, base + MODEL3D_YAW);
    }
}

static int held_lateral(double lateral_m, int dof)
{
    return lateral_m != 0.0 && wheelset_dof(dof, MODEL3D_Y);
}

int model3d_static_solve(struct model3d *m, double *y, struct model3d_static_info *info)
{
    return model3d_static_solve_offset(m, 0.0, y, info);
}

int model3d_static_solve_offset(struct model3d *m, double lateral_m, double *y,
                                struct model3d_static_info *info)
{
    struct static_data d = {.m = m};
    long iters = 0;
    initial_guess(m, d.y);
    if (lateral_m != 0.0) {
        /* from the centred equilibrium, the wheelsets moved over */
        int rc = model3d_static_solve_offset(m, 0.0, d.y, NULL);
        if (rc < 0)
            return rc;
        for (int j = 0; j < MODEL3D_WHEELSETS; j++)
            d.y[MODEL3D_DOF_PER_BODY * (MODEL3D_WHEELSET_0 + j) + MODEL3D_Y] = lateral_m;
        add_asymmetric_unknowns(&d);
    }
    for (int b = 0; b < MODEL3D_BODIES; b++) {
        int z = MODEL3D_DOF_PER_BODY * b + MODEL3D_Z, pitch = z - MODEL3D_Z + MODEL3D_PITCH;
        d.free_dof[d.n] = d.res_dof[d.n] = z;
        d.n++;
        /* a wheelset's pitch is its spin: its rate, not its angle, balances the
         * longitudinal creep (the rolling radius moves with the rails' deflection) */
        if (b >= MODEL3D_WHEELSET_0 && !m->creep)
            continue;           /* no creep: nothing acts on the spin */
        d.free_dof[d.n] = b < MODEL3D_WHEELSET_0 ? pitch : MODEL3D_NQ + pitch;
        d.res_dof[d.n] = pitch;
        d.n++;
    }
    if (m->track != MODEL3D_TRACK_RIGID)    /* the rails: pushed apart, down, rolled */
        for (int w = 0; w < MODEL3D_WHEELS; w++)
            for (int c = 0; c < MODEL3D_RAIL_DOF_PER_WHEEL; c++) {
                d.free_dof[d.n] = d.res_dof[d.n] = MODEL3D_RAIL_DOF(w, c);
                d.n++;
            }
    int rc = solve(&d, &iters);
    if (rc < 0 && lateral_m != 0.0)   /* where the flange takes the wheel, none settles */
        return error_run("3D static equilibrium with every wheelset held %.1f mm off the track "
                         "centre (initial_lateral_m) not found: on the default profiles 6 mm "
                         "settles on the treads, 7 mm does not", 1e3 * lateral_m);
    double f[MODEL3D_NQ], worst = 0;
    struct model3d_wheel wheels[MODEL3D_WHEELS];
    if (rc == RQ_OK)
        static_forces(m, d.y, f, wheels);
    if (rc < 0)
        return rc;
    int worst_dof = 0;
    for (int i = 0; i < MODEL3D_NQ; i++)
        if (!spin_without_creep(m, i) && !held_lateral(lateral_m, i) &&
            fabs(f[i]) / m->vehicle_weight_n > worst) {
            worst = fabs(f[i]) / m->vehicle_weight_n;
            worst_dof = i;
        }
    if (!(worst < 1e-10))
        return error_run("3D static equilibrium: residual %.3g of the weight (DOF %d) after %ld "
                         "iterations", worst, worst_dof, iters);
    double p_sum = 0;
    for (int w = 0; w < MODEL3D_WHEELS; w++) {
        if (wheels[w].lifted)
            return error_run("3D static equilibrium: wheel %d does not touch its rail", w);
        p_sum += wheels[w].p_n;
    }
    memcpy(y, d.y, sizeof d.y);
    m->static_wheel_load_n = p_sum / MODEL3D_WHEELS;
    if (info) {
        info->iterations = iters;
        info->residual_rel = worst;
        memcpy(info->wheels, wheels, sizeof wheels);
    }
    return RQ_OK;
}
