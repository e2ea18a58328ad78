#!/bin/sh
# A campaign planned again after one of its inputs changed (here the params file: a
# heavier car body) gives its jobs new IDs; plan moves the old jobs to stale/ (their
# results stay in results/NAME/jobs) and reduce leaves their results out, so the two are
# never mixed in one curve; a replaced job back in done/ by hand makes reduce refuse the
# two (exit 2, naming both IDs and the way out).
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs tmp models
export TMPDIR="$RQ_TMP/tmp"
cp "$RQ_TOP/models/crh-2d.params" models/crh-2d.params
cp -r "$RQ_TOP/models/profiles" models/profiles
cat >jobs/s.campaign <<'EOF2'
name = s
model = 2d
params = models/crh-2d.params
records = sine:3:1
pga_g = 0.02, 0.04
states = C
EOF2
rq plan jobs/s.campaign >/dev/null && rq run s --quiet >/dev/null 2>&1
check "first plan: 2 results" [ "$(ls results/s/jobs | wc -l)" -eq 2 ]
rq reduce s >/dev/null 2>&1
sed 's/^car_body_mass_kg = 15030/car_body_mass_kg = 15500/' "$RQ_TOP/models/crh-2d.params" >models/crh-2d.params
# edited, not planned again: the results are of the old content, and reduce says so
rq reduce s >edited.out 2>edited.err
check "params edited, not planned again: reduce warns that the 2 results' inputs changed" \
    grep -q "warning: 2 results of s: their inputs or solver changed since they were planned .*'railquake plan s' plans them again" edited.err
rq plan jobs/s.campaign >plan2.out 2>&1
check "planned again: the 2 old jobs move to stale/" \
    sh -c "[ \$(ls jobs/s/queue/stale | wc -l) -eq 2 ] && [ \$(grep -c '^stale .*moved to stale/' plan2.out) -eq 2 ]"
# between the plan and the run the old results are not this campaign's: they are left
# out (the new jobs' levels are missing), never reduced in their place
rq reduce s >between.out 2>between.err
check "planned again, not run: reduce has no result of the campaign (exit 2), the 2 stale left out" \
    sh -c "[ $? -eq 2 ] && grep -q 'no job results of the campaign: the 2 here are of stale jobs' between.err"
check "... and says the report left from the first reduce is not of the campaign as it is now" \
    grep -q "note: results/s/report.html and the tables beside it are of an earlier reduce, not of the campaign as it is now" between.err
rq run s --quiet >/dev/null 2>&1
check "planned again after the params changed: 4 results" [ "$(ls results/s/jobs | wc -l)" -eq 4 ]
rq reduce s >reduce.out 2>reduce.err
check "reduce: exit 0" [ $? -eq 0 ]
check "... with the new results alone (header + 2 rows)" [ "$(wc -l <results/s/peaks.csv)" -eq 3 ]
# the guard behind it: a replaced job put back in done/ by hand (plan moved it to
# stale/) is one job twice; reduce refuses the two (exit 2) rather than mix them
sed 's/^car_body_mass_kg = 15030/car_body_mass_kg = 15800/' "$RQ_TOP/models/crh-2d.params" >models/crh-2d.params
rq plan jobs/s.campaign >/dev/null 2>&1 && rq run s --quiet >/dev/null 2>&1
old=$(ls -t jobs/s/queue/stale | head -n 1)
mv "jobs/s/queue/stale/$old" jobs/s/queue/done/
rq reduce s >reduce.out 2>reduce.err
check "a replaced job back in done/ by hand: reduce refuses the mixture (exit 2)" [ $? -eq 2 ]
check "... naming both jobs and 'railquake plan'" grep -q "results j[0-9a-f]* and j[0-9a-f]* are the same job.*'railquake plan'" reduce.err
rq plan --keep-stale jobs/s.campaign >/dev/null 2>&1
check "plan --keep-stale is no option (the old default mixed the runs)" [ $? -eq 2 ]
rq plan jobs/s.campaign >/dev/null 2>&1
# a key of the grid changed (duration_s 3 -> 2 s): the old jobs are not the campaign's
# any more; reduce read their results beside the new ones, in the same curves, and the
# threshold came from the old run
printf 'name = d\nmodel = test\nrecords = sine:5:1\npga_g = 0.02, 0.04\nduration_s = 3\n' >jobs/d.campaign
rq plan jobs/d.campaign >/dev/null && rq run d --quiet >/dev/null 2>&1
printf 'name = d\nmodel = test\nrecords = sine:5:1\npga_g = 0.02, 0.04\nduration_s = 2\n' >jobs/d.campaign
rq plan jobs/d.campaign >/dev/null 2>&1 && rq run d --quiet >/dev/null 2>&1
rq reduce d >d.out 2>&1
check "duration_s changed: reduce reads the 2 s jobs alone, the 3 s ones left out as stale" \
    sh -c "grep -q '^2 results of stale jobs' d.out && [ \$(tr -d '\r' <results/d/peaks.csv | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if (\$i == \"duration_s\") c = i } NR > 1 && \$c != 2' | wc -l) -eq 0 ] && [ \$(wc -l <results/d/peaks.csv) -eq 3 ]"
# a manifest changed: only its record's jobs are planned anew; until they run their old
# results are left out, the other record's results reduced as they are
awk 'BEGIN { for (k = 0; k <= 300; k++) printf "%.2f %.6f\n", k * 0.01, (k < 200) * 0.3 * sin(6.283185307179586 * k * 0.01) }' >w.dat
printf 'file = w.dat\nunits = g\nduration_s = 2\n' >w.rec
cat >jobs/m.campaign <<'EOF2'
name = m
model = 2d
records = sine:3:1, w.rec
pga_g = 0.02, 0.04
EOF2
rq plan jobs/m.campaign >/dev/null && rq run m --quiet >/dev/null 2>&1
printf 'file = w.dat\nunits = g\nduration_s = 3\n' >w.rec
rq plan jobs/m.campaign >/dev/null 2>&1
rq reduce m >half.out 2>half.err
check "a manifest changed, not run again: reduce exits 0 with the other record's 2 results" \
    sh -c "[ $? -eq 0 ] && [ \$(wc -l <results/m/peaks.csv) -eq 3 ] && ! grep -q 'w.rec' results/m/peaks.csv"
check "... saying that the 2 results of the changed manifest were left out (stale)" \
    grep -q '^2 results of stale jobs' half.out
# a queued job whose params file changed before it ran (not planned again): the run
# refuses it (exit 2, final) instead of writing a result under a name its inputs no
# longer give
cat >jobs/q.campaign <<'EOF2'
name = q
model = 2d
params = models/crh-2d.params
records = sine:3:1
pga_g = 0.02
EOF2
rq plan jobs/q.campaign >/dev/null 2>&1
sed 's/^car_body_mass_kg = 15030/car_body_mass_kg = 16000/' "$RQ_TOP/models/crh-2d.params" >models/crh-2d.params
rq run q --quiet >/dev/null 2>q.err
check "a job whose params changed after plan: the run fails it (exit 1), no result under its name" \
    sh -c "[ $? -eq 1 ] && [ -z \"\$(ls results/q/jobs 2>/dev/null)\" ] && [ \$(ls jobs/q/queue/failed | wc -l) -eq 1 ]"
check "... its log says its inputs changed and to plan again" \
    sh -c "grep -q 'its inputs changed since it was planned.*plan the campaign again' jobs/q/logs/*.log"
done_testing
