#!/bin/sh
# reduce_report.t — the report an engineer presents: the bracket beside an
# interpolated threshold, a governing substitute said in the headline, synthetic
# motions never set beside real-world thresholds, the paper's 50 gal and the
# thresholds in use as vertical lines, a curve per speed, a dash per parameter set,
# and no empty section without what to run to fill it.
. tests/lib.sh
. tests/reduce_data.sh
cd "$RQ_TMP" || exit 1
mkdir tmp
export TMPDIR="$RQ_TMP/tmp" RAILQUAKE_RECORDS="$RQ_TOP/records"
have_gnuplot=0
command -v gnuplot >/dev/null 2>&1 && have_gnuplot=1
levels() { # NAME RECORD SLOPE [SPEED]: State C, 2d, 0.01 ... 0.10 g, max_qp = SLOPE * gal
    rq_dir=results/$1/jobs rq_queue=jobs/$1/queue/done
    mkdir -p "$rq_dir" "$rq_queue"
    for k in 1 2 3 4 5 6 7 8 9 10; do
        set -- "$1" "$2" "$3" "${4:-0}" $(rq_level $k)
        rq_put 2d C "$2" "$5" "$6" "$4" "$(awk "BEGIN { print $3 * $6 }")" 0.1 1 1
    done
}

# A substitute governs (Kobe KJMA stands in for the paper's slot): the headline says so.
levels sub records/kobe-1995-kjma-kjm000.rec 0.004
rq reduce sub >/dev/null 2>&1
check "reduce sub: exit 0" [ $? -eq 0 ]
tr -d '\n' <results/sub/report.html >sub.html
check "the headline names the governing record a substitute" \
    sh -c "grep -o 'class=\"verdict\">.*</p>' sub.html | head -c 2000 | grep -q 'The governing record is a substitute for'"
check "the headline gives the bracket: interpolated between the levels 49.0 and 58.8 gal" \
    grep -q "interpolated between the levels 49.0 and 58.8 gal" sub.html
check "the per-record table gives the bracket beside the threshold" \
    grep -q '50.0 <small class="bracket">(49.0&ndash;58.8)</small>' sub.html
check "real records: the thresholds in use are in the table" grep -q "Shinkansen (Japan)" sub.html
check "an empty superposition says what to run (make paper3d)" \
    grep -q "The superposition table is empty: .*make paper3d" sub.html
check "... and, for an installed program (no make targets), the campaign file it runs" \
    grep -q "make paper3d</code> (in railquake's source tree; its campaign <code>jobs/paper3d.campaign</code> is installed in <code>share/railquake/jobs/</code>)" sub.html
if [ "$have_gnuplot" = 1 ]; then
    check "the Q/P figure: the paper's 50 gal and the thresholds in use as vertical lines" \
        sh -c "grep -q 'the paper 50 gal' results/sub/fig_qp_vs_pga.svg && grep -q 'Shinkansen 40 gal' results/sub/fig_qp_vs_pga.svg && grep -q 'France 65 gal' results/sub/fig_qp_vs_pga.svg"
fi

# Synthetic motions only (the demo): never set beside real-world thresholds.
levels syn sine:5:2 0.004
levels syn stochastic:records/medium-soil.site:1 0.003
rq reduce syn >/dev/null 2>&1
check "reduce syn: exit 0" [ $? -eq 0 ]
check "synthetic motions: no threshold in use in the table" \
    sh -c "! grep -q 'Shinkansen' results/syn/report.html"
check "  and the report says why, and what to run" \
    sh -c "grep -q 'Every motion of this campaign is synthetic' results/syn/report.html && grep -q 'make paper' results/syn/report.html"
if [ "$have_gnuplot" = 1 ]; then
    check "  nor in the figure" sh -c "! grep -q 'Shinkansen\|the paper 50 gal' results/syn/fig_qp_vs_pga.svg"
fi

# State A and B jobs of the campaign that failed: the empty superposition says so (not
# that the campaign has no such runs) and what to do; a campaign whose every job failed
# says that, not "run it first"
levels fa records/elcentro-1940-ns.rec 0.004
mkdir -p jobs/fa/queue/failed
printf 'model = 3d\nstate = A\nrecord = records/elcentro-1940-ns.rec\npga_g = 0.05\nspeed_kmh = 300\nseed = 1\n' >jobs/fa/queue/failed/j00000000000fa01.job
printf 'model = 3d\nstate = B\nspeed_kmh = 300\nseed = 1\n' >jobs/fa/queue/failed/j00000000000fa02.job
rq reduce fa >/dev/null 2>&1
tr -d '\n' <results/fa/report.html >fa.html
check "failed A and B jobs: the empty superposition names them and 'railquake status'" \
    grep -q "The superposition table is empty: no State A (running train under the earthquake) results: the campaign&#39;s 1 State A job failed or is not done (&#39;railquake status&#39; says which). Run them" fa.html
check "... and does not ask for a campaign with states = A, B, C" sh -c "! grep -q 'To fill it, run the same records' fa.html"
mkdir -p jobs/ff/queue/failed results/ff/jobs
cp jobs/fa/queue/failed/*.job jobs/ff/queue/failed/
rq reduce ff >ff.out 2>ff.err
check "every job failed: exit 2, 'no job results: 2 jobs of the campaign failed', not 'run it first'" \
    sh -c "[ $? -eq 2 ] && grep -q \"no job results: 2 jobs of the campaign failed and 0 are not done ('railquake status ff'\" ff.err && ! grep -q 'first' ff.err"

# State C at two speeds and two parameter sets: a curve per speed, a dash per set.
levels sp records/elcentro-1940-ns.rec 0.004 0
levels sp records/elcentro-1940-ns.rec 0.005 300
rq reduce sp >/dev/null 2>&1
check "reduce sp: exit 0" [ $? -eq 0 ]
if [ "$have_gnuplot" = 1 ]; then
    check "a curve per speed (0 and 300 km/h in the key)" \
        sh -c "grep -q 'elcentro-1940-ns, 0 km/h' results/sp/fig_qp_vs_pga.svg && grep -q 'elcentro-1940-ns, 300 km/h' results/sp/fig_qp_vs_pga.svg"
fi
rq_dir=results/two/jobs rq_queue=jobs/two/queue/done
mkdir -p "$rq_dir" "$rq_queue"
for p in crh rig; do
    for k in 1 2 3 4 5; do
        set -- $(rq_level $k)
        rq_put 2d C records/elcentro-1940-ns.rec "$1" "$2" 0 "$(awk "BEGIN { print 0.004 * $2 }")" 0.1 1 1
        printf 'model = 2d\nparams = models/%s.params\n' "$p" >"$rq_queue/$id.job"
    done
done
rq reduce two >/dev/null 2>&1
check "reduce two: exit 0" [ $? -eq 0 ]
check "two sets: the difference to a published threshold per set (neither reaches Q/P 0.20 here), not the first set's alone" \
    sh -c "tr -d '\n' <results/two/report.html | grep -q 'Shinkansen (Japan)</td><td>in use</td><td>40</td><td>0.0408</td><td>— / —</td>'"
if [ "$have_gnuplot" = 1 ]; then
    check "two parameter sets: the second is dashed" grep -q 'stroke-dasharray' results/two/fig_qp_vs_pga.svg
    check "  the same record, the same colour" \
        [ "$(grep -o 'stroke="rgb([0-9, ]*)"' results/two/fig_qp_vs_pga.svg | sort | uniq -c | awk '$1 >= 2' | wc -l)" -ge 1 ]
else
    ok "# SKIP gnuplot not installed: the figures are not checked"
fi
# No motion reaches the limit: the fragility sentence says so (it printed 'nan gal')
levels none records/kobe-1995-kjma-kjm000.rec 0.001
rq reduce none >/dev/null 2>&1
check "reduce none (max Q/P 0.098 at the top level): exit 0" [ $? -eq 0 ]
check "... the report says no motion reaches the limit: no threshold" \
    grep -q 'No fragility could be fitted (1 motion, none reaching max_qp 0.2 at the levels run): no threshold.' results/none/report.html
check "... and prints no NaN anywhere" sh -c "! grep -qi 'nan gal\|>nan<\| nan ' results/none/report.html"
done_testing
