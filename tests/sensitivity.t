#!/bin/sh
# Sensitivity campaigns (variation.h, sensitivity.h): vary.NAME = LOW, HIGH derives a
# parameter file per value from each params file (the base with that one line changed),
# plan puts them on the params axis, reduce writes sensitivity.csv (the threshold at the
# low, base and high value) and the tornado. crh-2d under the five-cycle 1 Hz sine, 0.02
# ... 0.12 g: ten times the secondary lateral damping (Table 2's C_sx is 1.22 kN s/m,
# the air springs' own damping only) holds the car body off its bump stop, so the
# threshold rises (the issue's Tianjin 0.061 -> 0.095 g); vary.bump_stop = rubber, none
# has the base's own value as its low side (no new jobs). lhs: one sample per stratum.
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs tmp
export TMPDIR="$RQ_TMP/tmp"
ln -s "$RQ_TOP/models" models
cat >jobs/s.campaign <<'EOF2'
name = s
model = 2d
params = models/crh-2d.params
records = sine:5:1
pga_g = 0.02:0.02:0.12
vary.secondary_lateral_damping_ns_per_m = x0.5, x10
vary.bump_stop = rubber, none
EOF2
rq plan jobs/s.campaign >plan.out 2>&1
check "plan: exit 0, 4 parameter files x 6 levels = 24 jobs" grep -q '^plan s: 24 jobs' plan.out
dfile=jobs/s/params/crh-2d.secondary_lateral_damping_ns_per_m=12200.params
check "the derived file of x10: 12200 N s/m" [ -f "$dfile" ]
check "  it is the base with the one line changed and a first comment line" \
    [ "$(diff models/crh-2d.params "$dfile" | grep -c '^[<>]')" -eq 3 ]
check "  its first line says where it comes from" grep -q '^# derived from models/crh-2d.params by campaign s' "$dfile"
check "the base's own value (bump_stop = rubber) makes no file" \
    [ ! -e jobs/s/params/crh-2d.bump_stop=rubber.params ]
tr -d '\r' <jobs/s/variations.csv >var.csv
check "variations.csv: 4 rows, the rubber side is the base file" \
    sh -c "[ \$(wc -l <var.csv) -eq 5 ] && grep -q '^models/crh-2d.params,models/crh-2d.params,oat,0,bump_stop,rubber,rubber,low' var.csv"
rq plan jobs/s.campaign >again.out 2>&1
check "plan again: the same 24 jobs, none new" grep -q '^plan s: 24 jobs: 0 new' again.out
rq run s -j 2 --quiet >/dev/null 2>&1
check "run: 24 results" [ "$(ls results/s/jobs | wc -l)" -eq 24 ]
rq reduce s >reduce.out 2>&1
check "reduce: exit 0, sensitivity.csv written" sh -c "grep -q 'sensitivity.csv: ' reduce.out && [ -f results/s/sensitivity.csv ]"
tr -d '\r' <results/s/sensitivity.csv >sens.csv
tr -d '\r' <results/s/thresholds.csv >thr.csv
row=$(awk -F, '$4 == "governing" && $5 == "max_qp" && $6 == 0.2 && $7 == "secondary_lateral_damping_ns_per_m"' sens.csv)
diag "secondary lateral damping: $row"
lo=$(echo "$row" | cut -d, -f11) base=$(echo "$row" | cut -d, -f13) hi=$(echo "$row" | cut -d, -f15)
note "crh-2d, 1 Hz sine, Q/P 0.20: secondary lateral damping x0.5 / base / x10: $lo / $base / $hi gal"
check "x10 damping raises the threshold, by more than a level (20 gal)" \
    awk -v b="$base" -v h="$hi" 'BEGIN { exit !(b != "" && h != "" && h - b > 19.6) }'
gov() { awk -F, -v p="$1" '$1 == "governing" && $3 == p && $5 == "max_qp" && $6 == 0.2 { print $8 }' thr.csv; }
check "the base column is the base's governing threshold in thresholds.csv" [ "$(gov models/crh-2d.params)" = "$base" ]
check "the high column is the x10 file's governing threshold" [ "$(gov "$dfile")" = "$hi" ]
check "swing = |high - low|" awk -v l="$lo" -v h="$hi" -v s="$(echo "$row" | cut -d, -f17)" \
    'BEGIN { d = h - l; if (d < 0) d = -d; exit !(s - d < 1e-6 && d - s < 1e-6) }'
check "every basis has its rows (max_qp, max_qp_005, max_hp, max_unloading)" \
    [ "$(awk -F, 'NR > 1 && $4 == "governing" { print $5 }' sens.csv | sort -u | wc -l)" -eq 4 ]
check "the report has the section" grep -q 'id="sensitivity"' results/s/report.html
if command -v gnuplot >/dev/null 2>&1; then
    check "fig_tornado.svg drawn" grep -q '<svg' results/s/fig_tornado.svg
fi

cat >jobs/l.campaign <<'EOF2'
name = l
model = 2d
params = models/crh-2d.params, models/rig-2d.params
records = sine:5:1
pga_g = 0.05
vary.bump_stop_clearance_m = 0.02, 0.04
vary.friction_coefficient = 0.2, 0.4
vary_mode = lhs
vary_samples = 4
vary_seed = 7
EOF2
rq plan --dry-run jobs/l.campaign >dry.out 2>&1
check "plan --dry-run of a vary campaign: exit 0 and nothing written (no jobs/l)" \
    sh -c "[ $? -eq 0 ] && [ ! -e jobs/l ] && [ -z \"\$(ls tmp)\" ]"
rq plan jobs/l.campaign >/dev/null 2>&1
check "... its jobs and IDs those plan then queues (the derived files' bytes held in memory)" \
    sh -c "[ \"\$(awk '/will run \\(new\\)/ { print \$1 }' dry.out | sort)\" = \"\$(ls jobs/l/queue/pending | sed 's/\\.job\$//' | sort)\" ] && [ \$(grep -c 'will run (new)' dry.out) -gt 0 ]"
check "lhs: 4 samples per base file" [ "$(ls jobs/l/params | wc -l)" -eq 8 ]
tr -d '\r' <jobs/l/variations.csv >l.csv
check "lhs: one sample in each quarter of [0.02, 0.04] per base" \
    sh -c "awk -F, '\$5 == \"bump_stop_clearance_m\" { k = int((\$6 - 0.02) / 0.005); n[\$2 \" \" k]++; c++ } END { for (x in n) if (n[x] != 1) exit 1; exit c != 8 }' l.csv"
cp -r jobs/l/params lhs1 && rm -rf jobs/l && rq plan jobs/l.campaign >/dev/null 2>&1
check "lhs: the same seed, the same samples" diff -r lhs1 jobs/l/params

cat >jobs/p.campaign <<'EOF2'
name = p
model = 2d
params = models/crh-2d.params
records = sine:5:1
pga_g = 0.02:0.02:0.12
vary_mode = steps
vary.bump_stop_clearance_m = 0.035, 0.03
vary.secondary_lateral_damping_ns_per_m = 1220, 12200
EOF2
rq plan jobs/p.campaign >/dev/null 2>&1 && rq run p -j 2 --quiet >/dev/null 2>&1
check "steps: 3 parameter files x 6 levels" [ "$(ls results/p/jobs | wc -l)" -eq 18 ]
check "steps: step 2 keeps step 1's change" \
    sh -c "grep -q '^bump_stop_clearance_m = 0.03 ' jobs/p/params/crh-2d.step2.params && grep -q '^secondary_lateral_damping_ns_per_m = 12200 ' jobs/p/params/crh-2d.step2.params"
rq reduce p >/dev/null 2>&1
tr -d '\r' <results/p/steps.csv >steps.csv
tr -d '\r' <results/p/thresholds.csv >pthr.csv
st() { awk -F, -v k="$1" '$4 == "governing" && $5 == "max_qp" && $6 == 0.2 && $7 == k { print $11 }' steps.csv; }
pg() { awk -F, -v p="$1" '$1 == "governing" && $3 == p && $5 == "max_qp" && $6 == 0.2 { print $8 }' pthr.csv; }
note "steps (crh-2d, 1 Hz sine): base $(st 0), stop at 30 mm $(st 1), and x10 lateral damping $(st 2) gal"
check "steps.csv: step 0 is the base, steps 1 and 2 the derived files' governing thresholds" \
    sh -c "[ '$(st 0)' = '$(pg models/crh-2d.params)' ] && [ '$(st 1)' = '$(pg jobs/p/params/crh-2d.step1.params)' ] && [ '$(st 2)' = '$(pg jobs/p/params/crh-2d.step2.params)' ] && [ -n '$(st 2)' ]"
check "the report has the steps section" grep -q 'id="steps"' results/p/report.html
check "steps.csv: each threshold's steps together, 0, 1, 2 in turn (they came step by step)" \
    awk -F, 'NR == 1 { next } { key = $1 "," $2 "," $3 "," $4 "," $5 "," $6 }
        key != last { if (key in seen) bad = 1; seen[key] = 1; want = 0 }
        { if ($7 != want) bad = 1; want++; last = key; n++ }
        END { exit bad || n < 6 }' steps.csv

# a high value whose curve never reaches the limit: no swing; the report says so in
# words, not with a table's header alone
cat >jobs/nr.campaign <<'EOF2'
name = nr
model = 2d
params = models/crh-2d.params
records = sine:5:1
pga_g = 0.02, 0.04
vary.secondary_lateral_damping_ns_per_m = x0.5, x10
EOF2
rq plan jobs/nr.campaign >/dev/null 2>&1 && rq run nr -q >/dev/null 2>&1 && rq reduce nr >/dev/null 2>&1
check "no variation with a threshold at both values: the report says no parameter has a swing" \
    grep -q 'Per record, no parameter has a swing' results/nr/report.html
check "... and shows no per-record table of a header alone" \
    sh -c "! grep -q 'the parameter that moves its own Q/P 0.20 threshold most' results/nr/report.html"

bad() {
    printf 'name = b\nmodel = 2d\nparams = models/crh-2d.params\nrecords = sine:5:1\npga_g = 0.05\n%s\n' "$1" >jobs/b.campaign
    rq plan --dry-run jobs/b.campaign >/dev/null 2>b.err
    [ $? -eq 2 ] && grep -q "jobs/b.campaign:6" b.err
}
check "vary.NAME of a key no params file has: exit 2, FILE:LINE" bad 'vary.no_such_key_m = 1, 2'
check "vary.NAME misspelt: exit 2, FILE:LINE" bad 'vary.bump_stop_clearence_m = 0.02, 0.03'
check "... naming the key meant" grep -q "did you mean 'vary.bump_stop_clearance_m'" b.err
check "vary.NAME with one value: exit 2, FILE:LINE" bad 'vary.bump_stop_clearance_m = 0.03'
check "a bad factor: exit 2, FILE:LINE" bad 'vary.bump_stop_clearance_m = x0, x2'
check "vary_samples without lhs: exit 2, FILE:LINE" bad 'vary_samples = 4'
check "an unknown vary_mode: exit 2, FILE:LINE" bad 'vary_mode = sobol'
check "a word for a number (xfoo): exit 2, FILE:LINE" bad 'vary.bump_stop_clearance_m = x0.5, xfoo'
check "... at the vary line, saying why" grep -q 'jobs/b.campaign:6: error: vary.bump_stop_clearance_m = xfoo: neither a number' b.err
# a value the model refuses (a negative mass, a misspelt word) fails in the derived file,
# which plan names with the vary line that made it, and writes nothing of the campaign
printf 'name = neg\nmodel = 2d\nparams = models/crh-2d.params\nrecords = sine:5:1\npga_g = 0.05\nvary.car_body_mass_kg = -1, 2\n' >jobs/neg.campaign
rq plan jobs/neg.campaign >/dev/null 2>neg.err
check "a negative mass: exit 2, the derived file's line and the campaign's vary line" \
    sh -c "[ $? -eq 2 ] && grep -q 'car_body_mass_kg = -1 must be > 0' neg.err && grep -q '^jobs/neg.campaign:6: error: vary.car_body_mass_kg' neg.err"
check "... and nothing of it on disk (no jobs/neg: no derived files, no variations.csv)" [ ! -e jobs/neg ]
done_testing
