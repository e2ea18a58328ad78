/* model3d_test.h — what the 3D vehicle model's test drivers share: the model loaded from
 * models/crh-3d.params, its right-hand side for the integrator, and the vehicle's
 * integrator system (its pattern, tolerances model3d_scales(atol) and scales) on the
 * rigid or lumped track. */
#ifndef RQ_TEST_MODEL3D_H
#define RQ_TEST_MODEL3D_H

#include "integrator.h"
#include "kvfile.h"
#include "model3d.h"

#include <string.h>

static inline int model3d_test_load(struct model3d *m, struct kvfile *kv, const struct model3d_options *opt)
{
    memset(kv, 0, sizeof *kv);
    return kvfile_read(kv, "models/crh-3d.params") < 0 ? -1 : model3d_init(m, kv, opt);
}

static inline int model3d_test_rhs(double t, const double *y, double *ydot, void *user)
{
    model3d_eval(user, t, y, ydot, NULL);
    return 0;
}

/* The system of m at displacement tolerance atol (one per test driver at a time: the
 * pattern and tolerances are held here). */
static inline struct integrator_system model3d_test_system(struct model3d *m, double atol)
{
    static int col_ptr[MODEL3D_NY + 1], row_idx[MODEL3D_NY * MODEL3D_NY];
    static double atol_v[MODEL3D_NY], typical[MODEL3D_NY];
    int nnz;
    model3d_pattern(col_ptr, row_idx, &nnz, NULL);
    model3d_scales(atol, atol_v, typical);
    return (struct integrator_system){.n = MODEL3D_NY, .n_q = MODEL3D_NQ, .rhs = model3d_test_rhs,
                                      .col_ptr = col_ptr, .row_idx = row_idx, .nnz = nnz,
                                      .atol = atol_v, .typical = typical, .user = m};
}

#endif
