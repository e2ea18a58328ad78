#!/bin/sh
# reduce_archived.t — a results directory reduced without its queue (from outside the
# project, or an archived copy): the result files name their params, seed and solver
# options themselves, so jobs that differ only there (two irregularity seeds) stay two
# jobs; result files without those columns (version 0.4 and before) that cannot be told
# apart are refused naming the cause, never called one job planned twice.
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs tmp
export TMPDIR="$RQ_TMP/tmp"
cat >jobs/ar.campaign <<'EOF2'
name = ar
model = 3d
records = sine:5:2
pga_g = 0.01
states = A, B, C
speeds_kmh.A = 100
speeds_kmh.B = 100
speeds_kmh.C = 0
seeds = 1, 2
duration_s = 0.2
solver.track = lumped
solver.irregularity_peak_mm = 3
EOF2
rq plan jobs/ar.campaign >/dev/null 2>&1 && rq run ar --quiet >/dev/null 2>&1
check "5 results (A and B at two seeds, C on the smooth track)" [ "$(ls results/ar/jobs | wc -l)" -eq 5 ]
f=$(grep -l ',A,' results/ar/jobs/*.csv | head -n 1)
check "a result file names its params, seed and options after the record" \
    sh -c "head -n 1 '$f' | grep -q '^job_id,model,state,record,params,seed,options,pga_g,'"
check "... with the job file's seed and options" \
    sh -c "tail -n 1 '$f' | grep -Eq '^j[0-9a-f]{15},3d,A,sine:5:2,,[12],irregularity_peak_mm=3 track=lumped,'"
check "the C job (the smooth track) has no irregularity key: its set is track=lumped alone" \
    sh -c "! grep -l '^state = C' jobs/ar/queue/done/*.job | xargs grep -q irregularity && tr -d '\r' <results/ar/jobs/\$(grep -l '^state = C' jobs/ar/queue/done/*.job | sed 's|.*/||; s|\.job|.csv|') | tail -n 1 | grep -q ',,,track=lumped,'"
mkdir -p arch elsewhere
cp -R results/ar arch/ar
(cd elsewhere && "$RQ_BIN" reduce ../arch/ar >../arch.out 2>../arch.err)
check "the archived copy, reduced from another directory: exit 0" [ $? -eq 0 ]
check "... superposition pairs each seed's A with its own B: 2 rows of seeds 1 and 2" \
    [ "$(tr -d '\r' <arch/ar/superposition.csv | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { print $h["seed"] }' | sort | tr '\n' ' ')" = "1 2 " ]
check "... the report's superposition table names each row's seed" \
    sh -c "grep -q '<th>speed (km/h)</th><th>seed</th>' arch/ar/report.html && grep -q '<td>100</td><td>1</td>' arch/ar/report.html && grep -q '<td>100</td><td>2</td>' arch/ar/report.html"
rq reduce ar >/dev/null 2>&1
check "... the same peaks.csv as the project's own reduce" cmp -s arch/ar/peaks.csv results/ar/peaks.csv
# the same results as version 0.4 wrote them: no identity columns
mkdir -p old/ar/jobs
for g in results/ar/jobs/*.csv; do
    tr -d '\r' <"$g" | awk -F, -v OFS=, '{ $5 = $6 = $7 = "\001"; print }' | sed 's/\x01,//g' >"old/ar/jobs/$(basename "$g")"
done
check "(the 0.4 copies have no params column)" sh -c "! grep -q ',params,' old/ar/jobs/*.csv"
(cd elsewhere && "$RQ_BIN" reduce ../old/ar >../old.out 2>../old.err)
check "0.4 result files without their queue: exit 2, the two seeds cannot be told apart" \
    sh -c "[ $? -eq 2 ] && grep -q 'cannot be told apart: their job files are not in the campaign.s queue' old.err"
check "... never called the same job planned twice" sh -c "! grep -q 'are the same job' old.err"
done_testing
