#!/bin/sh
# The README's main job end to end on the real 2D model: plan jobs/demo.campaign, run it
# on two workers, reduce. reduce writes all its outputs, and thresholds.csv has the
# governing Q/P 0.20 row, the warning threshold, whatever the model's numbers are.
# (About 10 s of CPU: 20 jobs of the 2D model.)
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs tmp
export TMPDIR="$RQ_TMP/tmp"
ln -s "$RQ_TOP/records" records
ln -s "$RQ_TOP/models" models
cp "$RQ_TOP/jobs/demo.campaign" jobs/
rq plan jobs/demo.campaign >/dev/null 2>&1
check "plan the demo campaign" [ "$(ls jobs/demo/queue/pending | wc -l)" -eq 20 ]
rq run demo -j 2 --quiet >run.out 2>&1
diag "$(tail -1 run.out)"
check "most demo jobs ran" [ "$(ls results/demo/jobs | wc -l)" -ge 15 ]
rq reduce demo >reduce.out 2>reduce.err
check "reduce demo: exit 0" [ $? -eq 0 ]
diag "$(grep 'warning threshold' reduce.out)"
for f in peaks.csv thresholds.csv superposition.csv table6.csv report.html fig_qp_vs_pga.svg; do
    check "reduce demo: $f written" [ -s "results/demo/$f" ]
done
tr -d '\r' <results/demo/thresholds.csv >thr.csv
check "thresholds.csv: one governing Q/P 0.20 row flagged as the warning threshold" \
    [ "$(awk -F, '$1 == "governing" && $5 == "max_qp" && $6 == "0.2" && $18 == "yes"' thr.csv | wc -l)" -eq 1 ]
nrec=$(awk -F, '$1 == "record" && ($5 == "max_qp" || $5 == "max_unloading")' thr.csv | wc -l)
rows_ok() { [ "$nrec" -ge 9 ] && [ $((nrec % 9)) -eq 0 ]; }
check "thresholds.csv: 9 record rows (5 Q/P, 4 dP/P limits) per demo motion that ran ($nrec)" \
    rows_ok
check "peaks.csv: the solver's intensity measures are carried (PGV of every row)" \
    [ "$(tr -d '\r' <results/demo/peaks.csv | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "pgv_cm_s") c = i } NR > 1 && $c == ""' | wc -l)" -eq 0 ]
check "report names the warning threshold" grep -q 'Warning threshold</b> (State C' results/demo/report.html
# the governing job against time, run again with solve --history
gov=$(awk -F, '$1 == "governing" && $5 == "max_qp" && $6 == "0.2" { print $4 }' thr.csv)
if command -v gnuplot >/dev/null 2>&1; then
    check "the governing job's time histories: fig_history_1.svg" [ -s results/demo/fig_history_1.svg ]
    check "  in the report" grep -q 'src="fig_history_1.svg"' results/demo/report.html
    check "  of the governing record ($gov)" grep -qF "$gov" results/demo/fig_history_1.svg
    check "  four panels: ground, Q/P, dP/P, lift" \
        sh -c "grep -q 'ground (gal)' results/demo/fig_history_1.svg && grep -q 'max Q/P' results/demo/fig_history_1.svg && grep -q 'max dP/P' results/demo/fig_history_1.svg && grep -q 'lift (mm)' results/demo/fig_history_1.svg"
    check "  and no scratch file left in results/" [ -z "$(find results -name '*.tmp.*' -o -name 'history.*')" ]
fi
check "the demo (synthetic motions) is not set beside the thresholds in use" \
    sh -c "! grep -q 'Shinkansen' results/demo/report.html"
# how sure: on four motions every fitted band is a bootstrap over them, PGV and SI too (the
# asymptotic band counts each motion's levels as independent trials: 1.2-1.9 times
# narrower on make fragility's 21); a band that resamples without a reaching motion
# reach is open (an empty cell), never closed at the estimate
tr -d '\r' <results/demo/fragility.csv >frag.csv
check "fragility.csv: every fitted row's band is a bootstrap over the motions" \
    sh -c "awk -F, 'NR > 1 && \$8 == \"fitted\" { n++; if (\$0 !~ /bootstrap 1000/) bad = 1 } END { exit bad || !n }' frag.csv"
check "... no finite band ends at its estimate where resamples held no reaching motion" \
    sh -c "awk -F, 'NR > 1 && \$8 == \"fitted\" && /none reaching/ && \$7 == \"pga_gal\" && (\$18 != \"\" && \$18 <= \$13) { bad = 1 } END { exit bad }' frag.csv"
check "report: a fitted PGA outside the levels run is called extrapolated" \
    grep -q '(below the lowest level run, [0-9.]* gal: extrapolated)\|(above the highest level run, [0-9.]* gal: extrapolated)' results/demo/report.html
done_testing
