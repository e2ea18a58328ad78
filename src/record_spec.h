/* record_spec.h — the one spelling of a ground motion's spec (a job's record and
 * vertical keys, a campaign's records and solver.vertical lists).
 *
 * A spec enters the job's ID as text, so two spellings of one motion would be two jobs
 * (and two curves in reduce). record_spec_canonical writes each motion one way:
 *   sine:CYCLES:FREQ_HZ[:DT_S]   each number as "%.15g" (sine:5:1.0 -> sine:5:1); a
 *                                decimal of up to 15 digits prints back as written
 *   stochastic:SITE[:SEED]       SITE as a path (below), SEED as a decimal integer,
 *                                always given (the default seed 1 written out)
 *   a file path                  '.' components and repeated '/' dropped; DIR/.. folded
 *                                where DIR is a directory and not a symbolic link (the
 *                                kernel's '..' of a link is its target's parent, so
 *                                folding would name another file); then a path inside
 *                                the current directory (the project's, where plan and
 *                                the runner work: project.h) relative to it, an absolute
 *                                path outside it absolute, a relative one relative.
 * The file's own name is never resolved: a symbolic link to a manifest stays its name,
 * since a manifest's directory is where its data file is looked for. A spec that is not
 * well formed (a sine with a bad number, a stochastic seed that is no integer) is left
 * as written, so that the reader's message quotes it. */
#ifndef RQ_RECORD_SPEC_H
#define RQ_RECORD_SPEC_H

/* The canonical form of spec into *out (malloc'ed, the caller frees). Returns RQ_OK, or
 * RQ_ERR_RUN without memory (*out NULL). */
int record_spec_canonical(const char *spec, char **out);
/* A file's path in that same one spelling (a params file: however it is written, one
 * file is one parameter set and one job ID). */
int record_spec_canonical_path(const char *path, char **out);

#endif
