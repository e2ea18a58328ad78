#!/bin/sh
# fragility.csv end to end, on model=test with test_scatter = 0.4: over the motions
# (here 40 seeds of one record) max_qp = 4 pga_g exp(0.4 z), so P(max_qp >= L | pga)
# is the lognormal of median L / 4 g and dispersion 0.4. The fit on 8 stripes of 40
# motions finds the median of Q/P 0.20 (12.26 gal) within its band and the dispersion
# of the 40 drawn motions; the bootstrap band is seeded (the same bytes twice), and
# --at-probability moves the IM at the probability as theta exp(beta Phi^-1(p)).
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs
cat >jobs/f.campaign <<'EOF'
name = f
model = test
records = sine:5:1
seeds = 1:1:40
pga_g = 0.03:0.01:0.10
solver.test_scatter = 0.4
EOF
rq plan jobs/f.campaign >/dev/null && rq run f -j 2 --quiet >/dev/null 2>&1
check "plan and run 320 jobs" [ "$(ls results/f/jobs | wc -l)" -eq 320 ]
rq reduce f --qp-limits 0.2 --unloading-limits 0.3 >out 2>err
check "reduce: exit 0" [ $? -eq 0 ]
check "fragility.csv written" [ -s results/f/fragility.csv ]
row() { tr -d '\r' <results/f/fragility.csv | awk -F, -v ix="$1" -v l="$2" -v im="$3" \
    '$5 == ix && $6 == l && $7 == im'; }
qp=$(row max_qp 0.2 pga_gal)
diag "max_qp 0.2 in PGA: $qp"
check "Q/P 0.20 in PGA: fitted over 40 motions, 8 stripes, 320 trials" \
    sh -c "echo '$qp' | awk -F, '\$8 == \"fitted\" && \$9 == 40 && \$11 == 8 && \$12 == 320 { f = 1 } END { exit !f }'"
# truth: theta = 0.2 / 4 g = 0.05 g = 49.03 gal
check "theta within 3 standard errors of 0.05 g = 49.03 gal" \
    sh -c "echo '$qp' | awk -F, '{ d = log(\$13 / 49.03325); if (d < 0) d = -d; exit !(d < 3 * \$15) }'"
check "the bootstrap band holds theta and beta" \
    sh -c "echo '$qp' | awk -F, '{ exit !(\$17 < \$13 && \$13 < \$18 && \$19 < \$14 && \$14 < \$20) }'"
check "beta between 0.25 and 0.55 (0.4 drawn over 40 motions)" \
    sh -c "echo '$qp' | awk -F, '{ exit !(\$14 > 0.25 && \$14 < 0.55) }'"
check "the IM at 5 % is theta exp(beta Phi^-1(0.05)), below the minimum over motions' band" \
    sh -c "echo '$qp' | awk -F, '{ x = \$13 * exp(-1.6448536 * \$14); d = x - \$22; if (d < 0) d = -d; exit !(d < 1e-4 * x && \$21 == 0.05) }'"
check "band method: bootstrap 1000 (every resample fitted)" sh -c "echo '$qp' | grep -q ',bootstrap 1000,'"
cp results/f/fragility.csv first.csv
rq reduce f --qp-limits 0.2 --unloading-limits 0.3 >/dev/null 2>&1
check "seeded: the same fragility.csv twice" cmp -s first.csv results/f/fragility.csv
rq reduce f --qp-limits 0.2 --unloading-limits 0.3 --at-probability 0.5 --bootstrap 0 >/dev/null 2>&1
check "--at-probability 0.5: the IM is the median; --bootstrap 0: no band" \
    sh -c "tr -d '\r' <results/f/fragility.csv | awk -F, '\$5 == \"max_qp\" && \$7 == \"pga_gal\" { d = \$22 - \$13; if (d < 0) d = -d; if (d > 1e-6 * \$13 || \$17 != \"\" || \$25 != \"\") bad = 1; n++ } END { exit bad || !n }'"
rq reduce f --at-probability 1.5 >/dev/null 2>err
check "--at-probability 1.5: exit 2" [ $? -eq 2 ]
check "... naming the option" grep -q -- '--at-probability' err
check "0, 10% and a word get the same message as 1.5" sh -c "for v in 0 10% x; do '$RQ_BIN' reduce f --at-probability \$v 2>&1 | grep -q \"needs a probability in (0, 1)\" || exit 1; done"
rq reduce f --bootstrap 2.5 >/dev/null 2>&1
check "--bootstrap 2.5: exit 2" [ $? -eq 2 ]
rq reduce f --bootstrap 5 >/dev/null 2>err
check "--bootstrap 5: exit 2, too few resamples for a band" sh -c "[ $? -eq 2 ] && grep -q 'too few resamples' err"
rq reduce f -j 2 >/dev/null 2>err
check "-j without --refine (it would do nothing): exit 2, naming it" \
    sh -c "[ $? -eq 2 ] && grep -q -- '--jobs is an option of --refine' err"
rq reduce f --refine-tol 5 >/dev/null 2>err
check "... and --refine-tol" sh -c "[ $? -eq 2 ] && grep -q -- '--refine-tol is an option of --refine' err"
rq reduce f --unloading-limits 0.5,2 >/dev/null 2>err
check "--unloading-limits 2: exit 2, dP/P cannot exceed 1 (the wheel off the rail)" \
    sh -c "[ $? -eq 2 ] && grep -q 'is above 1, the complete unloading' err"
# threshold bases (threshold.h): every basis in thresholds.csv, --basis for the headline
tr -d '\r' <results/f/thresholds.csv >thr.csv
check "thresholds.csv names every basis" \
    sh -c "for b in max_qp max_unloading max_qp_005 max_qp_2m max_hp max_lift_mm; do awk -F, -v b=\$b '\$5 == b { f = 1 } END { exit !f }' thr.csv || exit 1; done"
check "the headline is max_qp by default" \
    sh -c "awk -F, '\$18 == \"yes\" { print \$5 }' thr.csv | grep -qx max_qp"
rq reduce f --basis max_qp_005 >out 2>&1
tr -d '\r' <results/f/thresholds.csv >thr.csv
check "--basis max_qp_005: the warning threshold is the 0.05 s rule's" \
    sh -c "[ \"\$(awk -F, '\$18 == \"yes\" { print \$5 }' thr.csv)\" = max_qp_005 ]"
check "... not earlier than the raw Q/P's (3.5 pga_g against 4 pga_g)" \
    sh -c "awk -F, '\$1 == \"governing\" && \$6 == 0.2 && \$5 == \"max_qp\" { a = \$8 } \$1 == \"governing\" && \$6 == 0.2 && \$5 == \"max_qp_005\" { b = \$8 } END { exit !(b >= a && a > 0) }' thr.csv"
check "... and the summary says so" grep -q 'warning threshold (State C, max_qp_005 0.20' out
rq reduce f --basis max_unloading >/dev/null 2>err
check "--basis max_unloading: exit 2 (the headline is a Q/P-type basis)" [ $? -eq 2 ]
rq reduce f --basis qp >/dev/null 2>err
check "--basis qp: exit 2" [ $? -eq 2 ]
check "... listing only the bases --basis takes (not max_unloading, which it refuses)" \
    sh -c "grep -q \"expected max_qp, max_qp_005, max_qp_2m or max_hp\" err && ! grep -q 'max_unloading,' err"

# the report: "Threshold bases" and "How sure is this threshold"
rq reduce f >/dev/null 2>&1
check "report.html: the bases section, every basis named" \
    sh -c "grep -q 'id=\"bases\"' results/f/report.html && grep -q '(max_hp)' results/f/report.html && grep -q '(max_lift_mm)' results/f/report.html"
check "report.html: the section 'How sure is this threshold'" grep -q 'id="how-sure"' results/f/report.html
check "... which says what a separated fit is, quasi-complete separation included" \
    grep -q "A fit is <i>separated</i> when .*one level with both: quasi-complete" results/f/report.html
check "... reads the threshold at 5 % with its band beside the minimum over the 40 motions" \
    grep -q 'the PGA at which 5 % of motions reach max_qp 0.2 is <b>[0-9.]* gal</b>.* (95 % band from [0-9.]* gal to [0-9.]* gal, over [0-9]* resamples of the motions); the minimum over the 40 motions is' results/f/report.html
if command -v gnuplot >/dev/null 2>&1; then
    check "fig_fragility.svg drawn and named in the report" \
        sh -c "[ -s results/f/fig_fragility.svg ] && grep -q 'src=\"fig_fragility.svg\"' results/f/report.html"
fi
check "... and each motion's crossing" grep -q 'first crossing of 0.20' results/f/report.html

# One motion of six reaching: the resamples that leave it out (about a third) hold no
# motion reaching at any level, so the median and the IM at 5 % may lie above every level
# run; the band is open there (an empty cell), not closed by the resamples that happened
# to hold it (it was [40.8, 93.1] gal with the estimate at its top, over 658 resamples).
mkdir -p g/jobs
printf 'name = g\nmodel = test\nrecords = sine:5:1\nseeds = 1:1:6\npga_g = 0.01:0.01:0.05\nsolver.test_scatter = 1\n' >g/jobs/g.campaign
(cd g && rq plan jobs/g.campaign >/dev/null && rq run g -j 2 --quiet >/dev/null 2>&1 &&
    rq reduce g --qp-limits 0.5 >/dev/null 2>&1)
one=$(tr -d '\r' <g/results/g/fragility.csv | awk -F, '$5 == "max_qp" && $6 == 0.5 && $7 == "pga_gal"')
diag "one of six reaching Q/P 0.5: $one"
check "one of six motions reaches Q/P 0.5 (seed 4), fitted" \
    sh -c "echo '$one' | awk -F, '\$8 == \"fitted\" && \$9 == 6 && \$10 == 1 { f = 1 } END { exit !f }'"
check "... the band of theta and of the IM at 5 % open above (empty cells), their lower ends below the estimates" \
    sh -c "echo '$one' | awk -F, '{ exit !(\$18 == \"\" && \$24 == \"\" && \$17 > 0 && \$17 < \$13 && \$23 > 0 && \$23 < \$22) }'"
check "... the band column counts every resample: fitted and none reaching" \
    sh -c "echo '$one' | grep -q '\"bootstrap 1000: [0-9]* fitted, [0-9]* none reaching\"'"
none=$(echo "$one" | sed -n 's/.*fitted, \([0-9]*\) none reaching.*/\1/p')
check "... about a third none reaching ((5/6)^6 = 0.335 of 1000: $none)" \
    sh -c "[ -n '$none' ] && [ '$none' -gt 290 ] && [ '$none' -lt 380 ]"
printf 'name = lo\nmodel = test\nrecords = sine:5:1\nseeds = 1:1:5\npga_g = 0.04:0.02:0.12\nsolver.test_scatter = 0.5\n' >g/jobs/lo.campaign
(cd g && rq plan jobs/lo.campaign >/dev/null && rq run lo --quiet >/dev/null 2>&1 && rq reduce lo >/dev/null 2>&1)
check "a motion over the limit at its lowest level: the minimum over the motions is 'at most' it" \
    grep -q 'the minimum over the 5 motions is at most 39.2 gal' g/results/lo/report.html
check "report.html: the fits table names the open end" \
    grep -q 'max_qp 0.5, pga_gal</td><td>1 of 6</td>.*<small>\[[0-9.]* gal, above the levels run\]</small>' g/results/g/report.html
done_testing
