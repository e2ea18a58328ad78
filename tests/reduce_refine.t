#!/bin/sh
# reduce --refine through the real queue and spooler, on model=test (max_qp = 4 pga_g,
# max_unloading = 3 pga_g: Q/P 0.20 and dP/P 0.15 are both reached at 0.05 g exactly).
# Levels 0.015, 0.035, ... 0.095 g bracket the crossing by 19.6 gal; splitting each
# bracket in 4 takes 4 rounds to 0.077 gal, 3 extra jobs per record and round. Running
# it again adds no job; planning the campaign again keeps the extra jobs (they refine
# its curves: plan --prune called them stale and moved them away), and a campaign
# without one of the records moves that record's grid and extra jobs to stale/. A curve that is not monotonic (test_bump: max_qp = 0.22 on 0.039 ...
# 0.045 g, 4 pga_g elsewhere) crosses 0.20 first at 0.039 g: bisection would take the
# midpoint 0.045 g (0.18, below) and converge on 0.05 g, past the lower crossing; the
# threshold must be 0.039 g = 38.25 gal.
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs tmp
export TMPDIR="$RQ_TMP/tmp"
cat >jobs/r.campaign <<'EOF'
name = r
model = test
records = sine:5:1, sine:5:2
pga_g = 0.015:0.02:0.095
states = C
EOF
rq plan jobs/r.campaign >/dev/null && rq run r -j 2 --quiet >/dev/null 2>&1
check "plan and run the campaign" [ "$(ls results/r/jobs | wc -l)" -eq 10 ]
lim="--qp-limits 0.2 --unloading-limits 0.15"
widths() { tr -d '\r' <results/r/thresholds.csv | awk -F, '$1 == "record" && ($5 == "max_qp" || $5 == "max_unloading") { printf "%.4f\n", $13 - $12 }' | sort -u | tr '\n' ' '; }
rq reduce r $lim >/dev/null 2>&1
check "without --refine: brackets of 19.6 gal" [ "$(widths)" = "19.6133 " ]
rq reduce r $lim --refine -j 2 --quiet >refine.out 2>refine.err
check "--refine: exit 0" [ $? -eq 0 ]
check "--refine: 24 extra jobs (2 records x 4 rounds x 3)" grep -q '^refine r: 24 extra jobs' refine.out
check "--refine: every bracket within 0.1 gal" \
    awk -v w="$(widths)" 'BEGIN { n = split(w, a, " "); for (i = 1; i <= n; i++) if (a[i] > 0.1) exit 1; exit n == 0 }'
check "--refine: the crossing stays at 0.05 g = 49.03325 gal" \
    sh -c "tr -d '\r' <results/r/thresholds.csv | awk -F, '\$1 == \"record\" && (\$5 == \"max_qp\" || \$5 == \"max_unloading\") { if (\$8 - 49.03325 > 1e-6 || 49.03325 - \$8 > 1e-6) bad = 1; n++ } END { exit bad || n != 4 }'"
check "--refine: the extra jobs are done in the queue" [ "$(ls jobs/r/queue/done | wc -l)" -eq 34 ]
check "--refine: the extra jobs keep the record and model" \
    [ "$(grep -l 'refinement job' jobs/r/queue/done/*.job | xargs grep -l '^model = test' | wc -l)" -eq 24 ]
check "--refine: peaks.csv has every job" [ "$(($(wc -l <results/r/peaks.csv) - 1))" -eq 34 ]
rq reduce r $lim --refine --quiet >again.out 2>&1
check "--refine again: no new job" grep -q '^refine r: 0 extra jobs' again.out

rq plan jobs/r.campaign >plan.out 2>&1
check "plan again: the extra jobs stay (none stale)" \
    sh -c "[ \$(ls jobs/r/queue/stale | wc -l) -eq 0 ] && ! grep -q '^stale' plan.out && [ \$(ls jobs/r/queue/done | wc -l) -eq 34 ]"
rq reduce r $lim >/dev/null 2>&1
check "... and reduce keeps their levels: every bracket within 0.1 gal" \
    awk -v w="$(widths)" 'BEGIN { n = split(w, a, " "); for (i = 1; i <= n; i++) if (a[i] > 0.1) exit 1; exit n == 0 }'
sed 's/^records = .*/records = sine:5:1/' jobs/r.campaign >r1 && mv r1 jobs/r.campaign
rq plan jobs/r.campaign >plan.out 2>&1
check "sine:5:2 left the campaign: its 5 grid and 12 extra jobs move to stale/" \
    sh -c "[ \$(ls jobs/r/queue/stale | wc -l) -eq 17 ] && grep -l 'sine:5:2' jobs/r/queue/stale/*.job | wc -l | grep -qx 17"
rq reduce r $lim >stale.out 2>&1
check "reduce leaves their 17 results out, sine:5:1 refined as before" \
    sh -c "grep -q '^17 results of stale jobs' stale.out && ! grep -q 'sine:5:2' results/r/peaks.csv"
sed 's/^records = .*/records = sine:5:1, sine:5:2/' jobs/r.campaign >r1 && mv r1 jobs/r.campaign
rq plan --dry-run jobs/r.campaign >dry.out 2>&1
check "back to both records: --dry-run says the 5 grid jobs are done, back from stale/" \
    [ "$(grep -c 'done (back from stale/)' dry.out)" -eq 5 ]
rq plan jobs/r.campaign >plan.out 2>&1
check "... plan revives them and the 12 refinement jobs of sine:5:2 (they stayed in stale/)" \
    sh -c "[ \$(ls jobs/r/queue/stale | wc -l) -eq 0 ] && grep -q '^12 refinement jobs .* back from stale/' plan.out && grep -q '10 already queued (10 done), some back from stale/' plan.out"
rq reduce r $lim --refine -j 2 --quiet >again2.out 2>&1
check "... so --refine again adds nothing (it stopped at them in stale/)" grep -q '^refine r: 0 extra jobs' again2.out

mkdir bump && cd bump && mkdir jobs
cat >jobs/b.campaign <<'EOF'
name = b
model = test
records = sine:5:1
pga_g = 0.015:0.02:0.095
states = C
solver.test_bump_lo_g = 0.039
solver.test_bump_hi_g = 0.045
solver.test_bump_qp = 0.22
EOF
rq plan jobs/b.campaign >/dev/null && rq run b -j 2 --quiet >/dev/null 2>&1
rq reduce b --qp-limits 0.2 --unloading-limits 0.15 --refine -j 2 --quiet >/dev/null 2>&1
check "not monotonic: --refine exit 0" [ $? -eq 0 ]
qp=$(tr -d '\r' <results/b/thresholds.csv | awk -F, '$1 == "record" && $5 == "max_qp" { print $8, $13 - $12 }')
diag "max_qp 0.2: threshold and bracket (gal): $qp"
check "not monotonic: the lowest crossing, 0.039 g = 38.25 gal, within its 0.1 gal bracket" \
    sh -c "echo '$qp' | awk '{ d = \$1 - 38.245935; if (d < 0) d = -d; exit !(d < 0.1 && \$2 <= 0.1) }'"
cd ..

mkdir -p elsewhere/x/jobs
cp results/r/jobs/*.csv elsewhere/x/jobs/
rq reduce elsewhere/x --refine >/dev/null 2>err
check "--refine without a queue: exit 2" [ $? -eq 2 ]
done_testing
