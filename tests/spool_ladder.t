#!/bin/sh
# The adaptive PGA ladder (ladder.h) on model=test, max_qp = 4 pga_g: Q/P 0.20 is reached
# at 0.05 g. The grid 0.01 ... 0.03 g stops short; 'extend = max_qp >= 0.2, pga_g <= 0.3'
# adds 0.036, 0.0432, 0.05184 g (ratio 1.2, 4 digits), the last one reaching 0.2074.
# Through the queue as a Slurm task runs it ('worker', then 'plan' again; 'submit
# --slurm' chains a ladder step that does so after the arrays), and through
# 'run', which adds each next level itself; a cap below the crossing stops the ladder at
# the cap ("not reached" up to the cap). Planning again adds nothing, and the ladder's
# jobs are campaign jobs, never stale.
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs
cat >jobs/l.campaign <<'EOF'
name = l
model = test
records = sine:5:1, sine:5:2
pga_g = 0.01:0.01:0.03
extend = max_qp >= 0.2, pga_g <= 0.3
EOF
rq plan jobs/l.campaign >plan.out 2>&1
check "plan: the grid's 6 jobs, the ladder waiting for results" \
    grep -q '2 curves: 0 reached, 0 derailed, 0 at the cap, 2 waiting' plan.out
check "plan writes the ladder file" grep -q '^campaign = jobs/l.campaign' jobs/l/ladder
rq submit --slurm l --dry-run --throttle 3 >submit.out 2>&1
check "submit --slurm --dry-run: the ladder step after the array" \
    grep -q '^#SBATCH --job-name=rq-l-ladder$' submit.out
check "... planning the campaign again, then submitting with the same options" \
    sh -c "grep -q \"plan 'jobs/l.campaign'\$\" submit.out && grep -q \"submit --slurm '.*/jobs/l' --throttle 3\$\" submit.out"
# run the grid as Slurm tasks do, one worker per job
for f in jobs/l/queue/pending/*.job; do rq worker l "$(basename "$f" .job)" -q >/dev/null 2>&1; done
check "workers ran the 6 grid jobs" [ "$(ls results/l/jobs | wc -l)" -eq 6 ]
rq plan --dry-run jobs/l.campaign >dry.out 2>&1
check "plan --dry-run: would add 0.036 g for each record, with the reason" \
    [ "$(grep -c 'will run (new).*pga_g=0.036 .*(ladder: max_qp 0.12 < 0.2 at 0.03 g)' dry.out)" -eq 2 ]
check "plan --dry-run writes nothing" [ "$(ls jobs/l/queue/pending | wc -l)" -eq 0 ]
rq plan jobs/l.campaign >plan2.out 2>&1
check "plan again: 2 ladder levels added" grep -q '2 levels beyond the grid, 2 added' plan2.out
check "... in pending/, with their reason in the job file" \
    [ "$(grep -l '^# ladder job of campaign l .*at 0.03 g' jobs/l/queue/pending/*.job | wc -l)" -eq 2 ]
rq run l -j 2 --quiet >run.out 2>&1
check "run: exit 0" [ $? -eq 0 ]
check "run adds the next levels itself" grep -q 'ladder: 2 more levels' run.out
check "every curve reached: 2 x (3 + 3) = 12 jobs done" [ "$(ls jobs/l/queue/done | wc -l)" -eq 12 ]
check "the last level is 0.05184 g" [ "$(grep -l '^pga_g = 0.05184$' jobs/l/queue/done/*.job | wc -l)" -eq 2 ]
rq plan jobs/l.campaign >plan3.out 2>&1
check "plan again: nothing new, both curves reached" \
    sh -c "grep -q '0 new' plan3.out && grep -q '2 reached' plan3.out"
check "... and no stale job" sh -c "! grep -q stale plan3.out"
rq reduce l --qp-limits 0.2 >/dev/null 2>&1
check "threshold: Q/P 0.20 reached at 0.05 g = 49.03 gal for both records" \
    sh -c "tr -d '\r' <results/l/thresholds.csv | awk -F, '\$1 == \"record\" && \$5 == \"max_qp\" && \$6 == 0.2 { d = \$8 - 49.03325; if (d < 0) d = -d; if (\$7 != \"reached\" || d > 1e-6) bad = 1; n++ } END { exit bad || n != 2 }'"

# a cap below the crossing: the ladder stops at the cap, and says so
mkdir c && cd c && mkdir jobs
sed 's/pga_g <= 0.3/pga_g <= 0.04/; s/name = l/name = c/' ../jobs/l.campaign >jobs/c.campaign
rq plan jobs/c.campaign >/dev/null 2>&1 && rq run c -j 2 --quiet >/dev/null 2>&1
rq plan jobs/c.campaign >plan.out 2>&1
check "cap 0.04 g: the ladder ends at the cap" grep -q '2 at the cap' plan.out
check "... with 0.036 and 0.04 g run" [ "$(grep -l '^pga_g = 0.04$' jobs/c/queue/done/*.job | wc -l)" -eq 2 ]
rq reduce c --qp-limits 0.2 >/dev/null 2>&1
check "... 'not reached' up to the cap, 39.2 gal" \
    sh -c "tr -d '\r' <results/c/thresholds.csv | awk -F, '\$1 == \"record\" && \$5 == \"max_qp\" && \$6 == 0.2 { if (\$7 != \"not reached\" || \$14 < 39.2 || \$14 > 39.3) bad = 1; n++ } END { exit bad || n != 2 }'"
cd ..

# one product per state (a state's own PGA list): the ladder walks each state's curves
mkdir s && cd s && mkdir jobs
printf 'name = s\nmodel = test\nrecords = sine:5:1\npga_g = 0.01:0.01:0.03\nstates = A, C\npga_g.A = 0.02:0.01:0.04\nspeeds_kmh.A = 100\nextend = max_qp >= 0.2, pga_g <= 0.3\n' >jobs/s.campaign
rq plan jobs/s.campaign >plan.out 2>&1
check "states with their own axes: 6 grid jobs, 2 curves (A at 0.02-0.04 g, C at 0.01-0.03 g)" \
    sh -c "grep -q '2 curves: 0 reached' plan.out && [ \$(ls jobs/s/queue/pending | wc -l) -eq 6 ]"
rq run s -j 2 --quiet >/dev/null 2>&1
check "... each curve laddered from its own top level to 0.05 g or above: A 0.048, 0.0576; C 0.036, 0.0432, 0.05184" \
    sh -c "[ \$(ls jobs/s/queue/done | wc -l) -eq 11 ] && grep -l '^pga_g = 0.0576$' jobs/s/queue/done/*.job | xargs grep -q '^state = A$' && grep -l '^pga_g = 0.05184$' jobs/s/queue/done/*.job | xargs grep -q '^state = C$'"
cd ..

printf 'records = sine:5:1\npga_g = 0.01\nextend = max_qp > 0.2\n' >jobs/bad.campaign
rq plan jobs/bad.campaign >/dev/null 2>err
check "a malformed extend: exit 2" [ $? -eq 2 ]
check "... naming FILE:LINE" grep -q 'jobs/bad.campaign:3:.*extend' err
printf 'records = sine:5:1\npga_g = 0.01\nextend = max_q >= 0.2, pga_g <= 0.3\n' >jobs/bad2.campaign
rq plan jobs/bad2.campaign >/dev/null 2>err
check "extend on a column the peaks row lacks: exit 2" [ $? -eq 2 ]
printf 'records = sine:5:1\npga_g = 0.01\nextend = max_qpp >= 0.2, pga_g <= 0.3\n' >jobs/bad4.campaign
rq plan jobs/bad4.campaign >/dev/null 2>err
check "extend on a misspelt column: exit 2, did you mean 'max_qp'?" \
    sh -c "[ $? -eq 2 ] && grep -q \"jobs/bad4.campaign:3: .*'max_qpp' is not a number column of the peaks row (did you mean 'max_qp'?)\" err"
printf 'records = sine:5:1\npga_g = 0.01\nextend_ratio = 1.5\n' >jobs/bad3.campaign
rq plan jobs/bad3.campaign >/dev/null 2>err
check "extend_ratio without extend: exit 2" [ $? -eq 2 ]
done_testing
