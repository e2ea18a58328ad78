/* ladder.c — the adaptive PGA ladder: parsing the rule, walking each curve's levels,
 * queueing the next ones (ladder.h). */
#include "ladder.h"
#include "campaign.h"
#include "csv.h"
#include "error.h"
#include "job.h"
#include "peaks.h"
#include "queue.h"
#include "textfile.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define GAL_PER_G (100.0 * RQ_G_M_S2)

static const struct peaks_column *number_column(const char *name)
{
    for (int c = 0; c < peaks_column_count; c++)
        if (!strcmp(peaks_columns[c].name, name) && peaks_columns[c].kind == PEAKS_NUMBER)
            return &peaks_columns[c];
    return NULL;
}

static int parse_double(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    return end != s && *end == '\0' && errno != ERANGE && isfinite(*v);
}

int ladder_parse(struct ladder_rule *r, const char *value, const char *file, long line)
{
    char index[64], cap_key[16], lim_text[64], cap_text[64];
    int n1 = 0, n2 = 0;
    if (sscanf(value, " %63[a-z0-9_] >= %63[^, ] ,%n", index, lim_text, &n1) != 2 || n1 == 0 ||
        sscanf(value + n1, " %15[a-z_] <= %63s %n", cap_key, cap_text, &n2) != 2 ||
        value[n1 + n2] != '\0')
        return error_input(file, line, "extend: '%s' is not 'INDEX >= LIMIT, pga_g <= CAP' "
                           "(or pga_gal <= CAP)", value);
    const char *near = number_column(index) ? NULL : peaks_closest_number_column(index);
    if (near)
        return error_input(file, line, "extend: '%s' is not a number column of the peaks row "
                           "(did you mean '%s'?)", index, near);
    if (!number_column(index))
        return error_input(file, line, "extend: '%s' is not a number column of the peaks row "
                           "(max_qp, max_qp_005, max_unloading, max_lift_mm, ...)", index);
    double lim, cap;
    if (!parse_double(lim_text, &lim) || !(lim > 0))
        return error_input(file, line, "extend: limit '%s' is not a number > 0", lim_text);
    if (!parse_double(cap_text, &cap) || !(cap > 0))
        return error_input(file, line, "extend: cap '%s' is not a number > 0", cap_text);
    if (!strcmp(cap_key, "pga_gal"))
        cap /= GAL_PER_G;
    else if (strcmp(cap_key, "pga_g") != 0)
        return error_input(file, line, "extend: the cap is pga_g <= CAP or pga_gal <= CAP, "
                           "not %s", cap_key);
    if (cap > 5.0)
        return error_input(file, line, "extend: cap %g g is above 5 g", cap);
    r->on = 1;
    snprintf(r->index, sizeof r->index, "%s", index);
    r->limit = lim;
    r->cap_g = cap;
    r->line = line;
    if (!(r->ratio > 1))
        r->ratio = LADDER_DEFAULT_RATIO;
    return RQ_OK;
}

int ladder_parse_ratio(struct ladder_rule *r, const char *value, const char *file, long line)
{
    double v;
    if (!parse_double(value, &v) || !(v > 1.001 && v <= 4))
        return error_input(file, line, "extend_ratio: '%s' is not a number in (1.001, 4]", value);
    r->ratio = v;
    return RQ_OK;
}

/* ---- one curve ----------------------------------------------------------------------- */

enum outcome { OUT_NONE, OUT_BELOW, OUT_REACHED, OUT_DERAILED, OUT_FAILED };

struct walk {
    const struct campaign *c;
    const struct queue *q;
    const struct ladder_rule *rule;
    const struct peaks_column *col;
    size_t axis;            /* the PGA axis */
    size_t stride;          /* of the PGA axis in the job number */
    int gal;                /* the PGA axis is pga_gal */
};

/* What the result of job id says (value of the rule's index into *v). */
static int result_of(const struct walk *w, const char *id, enum outcome *o, double *v)
{
    char path[QUEUE_PATH_MAX];
    struct stat st;
    *o = OUT_NONE;
    *v = NAN;
    if (!w->q)
        return RQ_OK;
    queue_result_path(w->q, id, path);
    if (stat(path, &st) != 0 || st.st_size == 0) {
        *o = queue_where(w->q, id) == QUEUE_FAILED ? OUT_FAILED : OUT_NONE;
        return RQ_OK;
    }
    struct csv_table t;
    struct peaks p;
    int rc = csv_read(&t, path);
    if (rc < 0)
        return rc;
    if (t.rows != 1) {
        csv_release(&t);
        return error_input(path, 1, "a result file holds one peaks row");
    }
    peaks_init(&p);
    rc = peaks_from_csv_row(&p, &t, 0);
    csv_release(&t);
    if (rc < 0)
        return rc;
    *v = *(const double *)((const char *)&p + w->col->offset);
    if (!strcmp(p.status, "derailed"))
        *o = OUT_DERAILED;
    else
        *o = *v >= w->rule->limit ? OUT_REACHED : OUT_BELOW;
    return RQ_OK;
}

/* Job k of the grid with its PGA set to level (NULL: as in the grid); its ID. */
static int job_at(const struct walk *w, size_t k, const char *level, struct kvfile *kv, char *id)
{
    int rc = campaign_job(w->c, k, kv);
    if (rc == RQ_OK && level)
        rc = kvfile_set(kv, w->c->axes[w->axis].key, level, 0);
    if (rc == RQ_OK)
        rc = job_id_of_keys(kv, id);
    if (rc < 0)
        kvfile_release(kv);
    return rc;
}

static int push_job(struct ladder_plan *p, struct ladder_job *j)
{
    if (p->count == p->alloc) {
        size_t n = p->alloc ? 2 * p->alloc : 32;
        struct ladder_job *x = realloc(p->jobs, n * sizeof *x);
        if (!x)
            return error_run("out of memory planning the ladder");
        p->jobs = x;
        p->alloc = n;
    }
    p->jobs[p->count++] = *j;
    return RQ_OK;
}

/* The grid levels of the curve whose top level is job k: reached anywhere? */
static int grid_outcome(const struct walk *w, size_t k, size_t itop, enum outcome *top,
                        double *top_value, int *reached)
{
    const struct campaign_axis *a = &w->c->axes[w->axis];
    *reached = 0;
    for (size_t i = 0; i < a->count; i++) {
        struct kvfile kv;
        char id[17];
        size_t kk = k - itop * w->stride + i * w->stride;
        int rc = job_at(w, kk, NULL, &kv, id);
        if (rc < 0)
            return rc;
        kvfile_release(&kv);
        enum outcome o;
        double v;
        if ((rc = result_of(w, id, &o, &v)) < 0)
            return rc;
        *reached |= o == OUT_REACHED || o == OUT_DERAILED;
        if (i == itop) {
            *top = o;
            *top_value = v;
        }
    }
    return RQ_OK;
}

/* 4 significant digits: levels that read well in a table (0.12, 0.144, 0.1728, ...). */
static double round4(double x)
{
    char text[32];
    snprintf(text, sizeof text, "%.4g", x);
    return strtod(text, NULL);
}

static int walk_curve(const struct walk *w, size_t k, size_t itop, double top_level,
                      struct ladder_plan *p)
{
    enum outcome o;
    double v;
    int reached;
    int rc = grid_outcome(w, k, itop, &o, &v, &reached);
    if (rc < 0)
        return rc;
    double cap = w->rule->cap_g * (w->gal ? GAL_PER_G : 1.0), level = top_level;
    const char *unit = w->gal ? "gal" : "g";
    for (;;) {
        if (reached || o == OUT_REACHED || o == OUT_DERAILED) {
            p->reached += o != OUT_DERAILED;
            p->derailed += o == OUT_DERAILED;
            return RQ_OK;
        }
        if (o != OUT_BELOW) {
            p->failed += o == OUT_FAILED;
            p->waiting += o == OUT_NONE;
            return RQ_OK;
        }
        if (level >= cap * (1 - 1e-9)) {
            p->capped++;
            return RQ_OK;
        }
        double next = fmin(round4(level * w->rule->ratio), cap);
        struct ladder_job j;
        char text[64];
        memset(&j, 0, sizeof j);
        snprintf(text, sizeof text, "%.10g", next);
        snprintf(j.why, sizeof j.why, "ladder: %s %.4g < %g at %.4g %s", w->rule->index, v,
                 w->rule->limit, level, unit);
        if ((rc = job_at(w, k, text, &j.keys, j.id)) < 0)
            return rc;
        j.where = w->q ? queue_where(w->q, j.id) : -1;
        if ((rc = push_job(p, &j)) < 0) {
            kvfile_release(&j.keys);
            return rc;
        }
        if ((rc = result_of(w, j.id, &o, &v)) < 0)
            return rc;
        level = next;
    }
}

/* The curves of one product (a campaign without blocks) into *out. */
static int expand_grid(const struct campaign *c, const struct queue *q, struct ladder_plan *out)
{
    struct walk w = {c, q, &c->extend, number_column(c->extend.index), 0, 1, 0};
    size_t a = c->n_axes;
    for (size_t i = 0; i < c->n_axes; i++)
        if (!strcmp(c->axes[i].key, "pga_g") || !strcmp(c->axes[i].key, "pga_gal"))
            a = i;
    if (a == c->n_axes || !w.col)
        return error_input(c->path, c->extend.line, "extend: no PGA axis or no column %s",
                           c->extend.index);
    w.axis = a;
    w.gal = !strcmp(c->axes[a].key, "pga_gal");
    for (size_t i = a + 1; i < c->n_axes; i++)
        w.stride *= c->axes[i].count;
    size_t itop = 0;
    double top = -INFINITY;
    for (size_t i = 0; i < c->axes[a].count; i++) {
        double v = strtod(c->axes[a].values[i], NULL);
        if (v > top) {
            top = v;
            itop = i;
        }
    }
    int rc = RQ_OK;
    for (size_t k = 0; k < c->n_jobs && rc == RQ_OK; k++) {
        if ((k / w.stride) % c->axes[a].count != itop)
            continue;
        out->curves++;
        rc = walk_curve(&w, k, itop, top, out);
    }
    return rc;
}

/* A campaign's job k in a block's view is the same job (campaign_block_view), so a
 * block's curves are those of its own product; a block without a PGA axis (the 3D
 * model's State B) has none. */
int ladder_expand(const struct campaign *c, const struct queue *q, struct ladder_plan *out)
{
    memset(out, 0, sizeof *out);
    if (!c->extend.on)
        return RQ_OK;
    int rc = RQ_OK;
    if (c->n_blocks == 0)
        rc = expand_grid(c, q, out);
    for (size_t b = 0; b < c->n_blocks && rc == RQ_OK; b++) {
        struct campaign view;
        campaign_block_view(c, b, &view);
        int has_pga = 0;
        for (size_t i = 0; i < view.n_axes; i++)
            has_pga |= !strncmp(view.axes[i].key, "pga_", 4);
        if (has_pga)
            rc = expand_grid(&view, q, out);
    }
    if (rc < 0)
        ladder_plan_release(out);
    return rc;
}

void ladder_plan_release(struct ladder_plan *p)
{
    for (size_t i = 0; i < p->count; i++)
        kvfile_release(&p->jobs[i].keys);
    free(p->jobs);
    memset(p, 0, sizeof *p);
}

/* ---- the queue ----------------------------------------------------------------------- */

int ladder_queue(const struct campaign *c, struct queue *q, const struct ladder_plan *p,
                 size_t *added)
{
    *added = 0;
    for (size_t i = 0; i < p->count; i++) {
        const struct ladder_job *j = &p->jobs[i];
        if (j->where >= 0)
            continue;
        size_t len = 0;
        char header[512];
        char *text = kvfile_format(&j->keys, &len);
        int hn = snprintf(header, sizeof header, "# ladder job of campaign %s (%s): %s\n",
                          c->name, c->path, j->why);
        if (hn < 0 || (size_t)hn >= sizeof header)
            hn = (int)strlen(header);
        char *file = text ? malloc((size_t)hn + len + 1) : NULL;
        if (!file) {
            free(text);
            return error_run("out of memory queueing the ladder");
        }
        memcpy(file, header, (size_t)hn);
        memcpy(file + hn, text, len + 1);
        int rc = queue_add(q, j->id, file, (size_t)hn + len);
        free(file);
        free(text);
        if (rc < 0)
            return rc;
        (*added)++;
    }
    return RQ_OK;
}

int ladder_record(const struct campaign *c, const struct queue *q)
{
    char path[QUEUE_PATH_MAX];
    queue_file(q, LADDER_FILE, path);
    if (!c->extend.on) {
        if (unlink(path) != 0 && errno != ENOENT)
            return error_run("cannot remove %s: %s", path, strerror(errno));
        return RQ_OK;
    }
    char text[QUEUE_PATH_MAX + 64];
    int n = snprintf(text, sizeof text, "# written by 'railquake plan': the campaign whose "
                     "ladder 'run' extends\ncampaign = %s\n", c->path);
    if (n < 0 || (size_t)n >= sizeof text)
        return error_input(c->path, 0, "campaign path too long");
    return textfile_write_atomic(path, text, (size_t)n);
}

int ladder_campaign_of(const struct queue *q, char *path, size_t size)
{
    char file[QUEUE_PATH_MAX];
    struct stat st;
    queue_file(q, LADDER_FILE, file);
    if (stat(file, &st) != 0)
        return 1;
    struct kvfile kv = {0};
    const char *cpath = NULL;
    int rc = kvfile_read(&kv, file);
    if (rc == RQ_OK)
        rc = kvfile_get_string(&kv, "campaign", &cpath, 1);
    if (rc == RQ_OK && (size_t)snprintf(path, size, "%s", cpath) >= size)
        rc = error_input(file, 0, "campaign path too long");
    kvfile_release(&kv);
    return rc;
}

int ladder_advance(struct queue *q, size_t *added)
{
    char cpath[QUEUE_PATH_MAX];
    *added = 0;
    int rc = ladder_campaign_of(q, cpath, sizeof cpath);
    if (rc != RQ_OK)
        return rc > 0 ? RQ_OK : rc;
    struct campaign c;
    struct ladder_plan p;
    memset(&c, 0, sizeof c);
    memset(&p, 0, sizeof p);
    rc = campaign_load(&c, cpath);
    if (rc == RQ_OK)
        rc = ladder_expand(&c, q, &p);
    if (rc == RQ_OK)
        rc = ladder_queue(&c, q, &p, added);
    ladder_plan_release(&p);
    campaign_release(&c);
    return rc;
}
