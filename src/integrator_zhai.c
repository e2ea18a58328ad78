/* integrator_zhai.c — Zhai's two-step explicit method, the fixed-step reference.
 *
 * W. Zhai, "Two simple fast integration methods for large-scale dynamic problems in
 * engineering", Int. J. Numer. Meth. Eng. 39 (1996) 4199-4214, eq. (1):
 *   q_{n+1} = q_n + v_n dt + (1/2 + psi) a_n dt^2 - psi a_{n-1} dt^2
 *   v_{n+1} = v_n + (1 + phi) a_n dt - phi a_{n-1} dt
 * with psi = phi = 1/2 (second-order accurate, explicit: one force evaluation per
 * step) and psi = phi = 0 on the first step, where a_{-1} does not exist. The
 * first-order states (friction bristles) take the velocity formula, i.e. the
 * two-step Adams-Bashforth rule w_{n+1} = w_n + (3/2 w'_n - 1/2 w'_{n-1}) dt.
 * Conditionally stable: dt must resolve the stiffest mode (the wheel-rail contact
 * and the bristles, a few kHz here); the caller chooses dt. */
#include "integrator.h"
#include "error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ZHAI_PSI 0.5
#define ZHAI_PHI 0.5

int integrator_zhai_run(const struct integrator_system *sys, const struct integrator_options *opt,
                        double *y, struct integrator_stats *st)
{
    int n = sys->n, nq = sys->n_q, rc = RQ_OK;
    double dt = opt->dt_s;
    memset(st, 0, sizeof *st);
    st->states = n;
    if (opt->remap)
        return error_run("Zhai integrator: no remapped (moving-window) systems");
    if (!(dt > 0))
        return error_run("Zhai integrator: dt_s = %g must be > 0", dt);
    long per_sample = lround(opt->sample_dt_s / dt);
    if (per_sample < 1)
        per_sample = 1;
    st->sample_dt_s = (double)per_sample * dt;
    long n_steps = (long)ceil((opt->t_end - opt->t0) / dt - 1e-9);
    if (opt->max_steps > 0 && n_steps > opt->max_steps)
        return error_run("Zhai integrator: %ld steps of %g s exceed the limit of %ld", n_steps, dt,
                         opt->max_steps);
    double *rate = malloc(sizeof(double) * (size_t)n), *prev = calloc((size_t)n, sizeof(double));
    if (!rate || !prev) {
        rc = error_run("out of memory");
        goto done;
    }
    if ((rc = opt->sample(opt->t0, y, opt->sample_user)) != 0)
        goto done;
    for (long s = 0; s < n_steps; s++) {
        double t = opt->t0 + (double)s * dt;
        st->rhs_evals++;
        if ((rc = sys->rhs(t, y, rate, sys->user)) != 0) {
            rc = rc < 0 ? rc : error_run("Zhai integrator: right-hand side failed at t = %g s", t);
            goto done;
        }
        double psi = s ? ZHAI_PSI : 0.0, phi = s ? ZHAI_PHI : 0.0;
        for (int i = 0; i < nq; i++) {
            double a = rate[nq + i], a1 = prev[nq + i], v = y[nq + i];
            y[i] += v * dt + ((0.5 + psi) * a - psi * a1) * dt * dt;
            y[nq + i] = v + ((1.0 + phi) * a - phi * a1) * dt;
        }
        for (int i = 2 * nq; i < n; i++)
            y[i] += ((1.0 + phi) * rate[i] - phi * prev[i]) * dt;
        double *swap = prev;
        prev = rate;
        rate = swap;
        for (int i = 0; i < n; i++)
            if (!isfinite(y[i])) {
                rc = error_run("Zhai integrator: diverged at t = %g s (dt = %g s too large?)",
                               t + dt, dt);
                goto done;
            }
        st->steps++;
        if ((s + 1) % per_sample == 0 && (rc = opt->sample(t + dt, y, opt->sample_user)) != 0)
            goto done;
    }
done:
    free(rate);
    free(prev);
    return rc;
}
