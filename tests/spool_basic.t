#!/bin/sh
# spool_basic.t — plan, run and status on model=test jobs: the grid, job IDs that
# solve agrees with, results byte-identical to a direct solve, idempotent re-plan,
# stale jobs, --dry-run reasons, output missing, status counts and status.json.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1

mk_campaign b "records = sine:5:2, sine:5:1" "pga_g = 0.01:0.01:0.03"
rq plan jobs/b.campaign >plan.out 2>&1
check "plan exits 0" [ $? -eq 0 ]
check "plan: 6 jobs in pending/" [ "$(qn b pending)" -eq 6 ]
check "plan says 6 new" grep -q "6 jobs: 6 new" plan.out
sum1=$(cat jobs/b/queue/pending/* | cksum)
rq plan jobs/b.campaign >plan2.out 2>&1
check "re-plan exits 0" [ $? -eq 0 ]
check "re-plan adds nothing" grep -q "6 jobs: 0 new, 6 already queued" plan2.out
check "re-plan leaves the job files alone" [ "$(cat jobs/b/queue/pending/* | cksum)" = "$sum1" ]

id=$(ls jobs/b/queue/pending | head -n 1 | sed 's/\.job$//')
rq solve --reproducible "jobs/b/queue/pending/$id.job" >direct.csv 2>solve.err
check "solve runs a planned job" [ $? -eq 0 ]
got=$(sed -n '2s/,.*//p' direct.csv)
check "the file name is the ID solve computes ($got)" [ "$got" = "$id" ]

rq run b -j 2 >run.out 2>run.err
check "run -j 2 exits 0" [ $? -eq 0 ]
check "6 jobs in done/" [ "$(qn b done)" -eq 6 ]
check "nothing pending, running or failed" \
    [ "$(qn b pending)$(qn b running)$(qn b failed)" = "000" ]
check "6 result files" [ "$(rn b)" -eq 6 ]
check "the result is byte-identical to a direct solve" cmp -s direct.csv "results/b/jobs/$id.csv"
check "the result has no timing (cpu_s empty)" grep -q ',ok,,,,' "results/b/jobs/$id.csv"
check "journal: 6 starts, 6 done" [ "$(jcount b start)$(jcount b done)" = "66" ]
check "no temporaries left" no_tmp
check "plain progress line when not a terminal" \
    grep -q "done 6 / failed 0 / running 0 / pending 0  100%" run.err
check "the summary counts the run" grep -q "run b: 6 done, 0 failed" run.err

rq status b >status.out 2>&1
check "status exits 0" [ $? -eq 0 ]
check "status: done 6" grep -Eq '^  done +6$' status.out
check "status: pending 0" grep -Eq '^  pending +0$' status.out
check "status: all jobs done" grep -q "all 6 jobs done" status.out
check "status.json: finished" grep -q '"state": "finished"' jobs/b/status.json
check "status.json: done 6 of 6" sh -c 'grep -q "\"done\": 6," jobs/b/status.json &&
    grep -q "\"total\": 6," jobs/b/status.json'

rq run b >run2.out 2>&1
check "a second run exits 0" [ $? -eq 0 ]
check "... and starts nothing" [ "$(jcount b start)" -eq 6 ]

# Edit the campaign: 0.01 leaves the grid, 0.04 joins it.
cp "results/b/jobs/$id.csv" keep.csv
mk_campaign b "records = sine:5:2, sine:5:1" "pga_g = 0.02, 0.03, 0.04"
before=$(find jobs results | sort | cksum)
rq plan --dry-run jobs/b.campaign >dry.out 2>&1
check "--dry-run exits 0" [ $? -eq 0 ]
check "--dry-run writes nothing" [ "$(find jobs results | sort | cksum)" = "$before" ]
check "--dry-run: 4 done" [ "$(grep -c '  done  ' dry.out)" -eq 4 ]
check "--dry-run: 2 will run (new)" [ "$(grep -c 'will run (new)' dry.out)" -eq 2 ]
check "--dry-run: 2 stale, that would move" [ "$(grep -c '^stale .*would move to stale/' dry.out)" -eq 2 ]
mk_campaign pq "records = sine:5:2" "pga_g = 0.02, 0.03"
rq plan jobs/pq.campaign >/dev/null 2>&1
rq plan --dry-run jobs/pq.campaign >dry2.out 2>&1
check "--dry-run after a plan, before a run: 2 will run (pending), not (new)" \
    sh -c "[ \$(grep -c 'will run (pending)' dry2.out) -eq 2 ] && ! grep -q 'will run (new)' dry2.out"
rq plan jobs/b.campaign >plan3.out 2>&1
check "edited plan: 2 new" grep -q "6 jobs: 2 new, 4 already queued (4 done)" plan3.out
check "edited plan: reports 2 stale jobs, moved to stale/" [ "$(grep -c '^stale .*moved to stale/.*no longer in' plan3.out)" -eq 2 ]
check "... each named by its record and level (sine:5:2 or sine:5:1 at 0.01 g)" \
    [ "$(grep -c '^stale j[0-9a-f]* sine:5:[12] test C 0.01 g (done, moved to stale/)' plan3.out)" -eq 2 ]
check "... so done/ holds the 4 kept" [ "$(qn b done)" -eq 4 ]
rq status b >status2.out 2>&1
check "status with jobs left: an ETA from the median job" \
    grep -Eq '^ETA [0-9]+:[0-9]{2} at [0-9]+ workers \(median job [0-9.e-]+ s\), once a runner is started$' status2.out
check "status: pending 2" grep -Eq '^  pending +2$' status2.out
rq plan --prune jobs/b.campaign >plan4.out 2>&1
check "--prune (the default now) changes nothing more" [ "$(qn b stale)$(qn b done)" = "24" ]
rq run b -j 2 >/dev/null 2>&1
check "the new jobs run" [ "$(qn b done)$(qn b pending)" = "60" ]

# A lost result is noticed and remade, identical.
stale_id=$(ls jobs/b/queue/stale | head -n 1 | sed 's/\.job$//')
some=$(ls jobs/b/queue/done | head -n 1 | sed 's/\.job$//')
cp "results/b/jobs/$some.csv" keep2.csv
rm "results/b/jobs/$some.csv"
rq plan --dry-run jobs/b.campaign >dry2.out 2>&1
check "--dry-run: output missing" grep -q "^$some  will run (output missing)" dry2.out
rq run b >/dev/null 2>&1
check "run remakes the lost result" cmp -s keep2.csv "results/b/jobs/$some.csv"
check "journal says why it was requeued" grep -q "requeue id=$some reason=\"output missing\"" jobs/b/journal
check "a stale job is not run" [ ! -f "jobs/b/queue/done/$stale_id.job" ]

# Grid axes: pga in gal, speeds, states, seeds, a multi-valued solver option.
mk_campaign g "records = sine:5:2" "pga_gal = 10:10:30" "speeds_kmh = 0, 100" "states = A, C" \
    "seeds = 1:1:2" "solver.test_sleep_s = 0, 0.001" "duration_s = 4"
rq plan --dry-run jobs/g.campaign >g.out 2>&1
check "grid: 3 x 2 x 2 x 2 x 2 = 48 jobs" [ "$(grep -c 'will run' g.out)" -eq 48 ]
check "grid: keys in the job" grep -q "pga_gal=20 speed_kmh=100 state=A seed=2 test_sleep_s=0.001 duration_s=4" g.out
check "grid: 48 distinct IDs" [ "$(cut -c1-16 g.out | sort -u | wc -l)" -eq 48 ]

# run DIR form and results root from the environment
mk_campaign d "records = sine:5:2" "pga_g = 0.05"
rq plan jobs/d.campaign >/dev/null 2>&1
RAILQUAKE_RESULTS=$RQ_TMP/elsewhere rq run ./jobs/d -j 1 >/dev/null 2>&1
check "run DIR works, results under \$RAILQUAKE_RESULTS" [ "$(ls elsewhere/d/jobs | wc -l)" -eq 1 ]

# CPU time per job: the journal's cpu_s is the job's user + system CPU, not its wall time
mk_campaign u "records = sine:5:2" "pga_g = 0.01" "solver.test_mode = sleep" \
    "solver.test_sleep_s = 0.3" "solver.test_spin_s = 0, 0.2"
rq plan jobs/u.campaign >/dev/null 2>&1
rq run u -j 1 >/dev/null 2>&1
cpus=$(sed -n 's/.* end id=.* runtime_s=\([0-9.]*\) cpu_s=\([0-9.]*\) .*/\1 \2/p' jobs/u/journal)
check "journal: both end lines carry cpu_s" [ "$(echo "$cpus" | wc -l)" -eq 2 ]
check "a job sleeping 0.3 s: runtime_s >= 0.3, cpu_s < 0.1" \
    sh -c "echo '$cpus' | awk '\$1 >= 0.3 && \$2 < 0.1 { n++ } END { exit n != 1 }'"
check "a job that burns 0.2 s of CPU: 0.2 <= cpu_s < runtime_s" \
    sh -c "echo '$cpus' | awk '\$2 >= 0.2 && \$2 < \$1 { n++ } END { exit n != 1 }'"
rq status u >ustatus.out 2>&1
# the journal's own figures (their size depends on the build: a sanitized job's start
# costs 0.05 s of CPU): the median of two is their mean
want=$(echo "$cpus" | awk '{ s += $2 } END { printf "CPU per job: median %.3g s, %.4g s in all over 2 jobs", s / 2, s }')
sum_ok=$(echo "$cpus" | awk '{ s += $2 } END { print (s >= 0.2 && s < 0.5) }')
check "status: the CPU per job from the journal (median, sum over 2 jobs: '$want')" \
    sh -c "grep -qx '$want' ustatus.out && [ '$sum_ok' = 1 ]"

# The updating line on a terminal (script(1) gives the run a pty).
if command -v script >/dev/null 2>&1; then
    mk_campaign t "records = sine:5:2" "pga_g = 0.01:0.01:0.04"
    rq plan jobs/t.campaign >/dev/null 2>&1
    script -qec "$RQ_BIN run t -j 2" tty.out >/dev/null 2>&1
    check "on a terminal: the line is redrawn in place (CR, erase to end of line)" \
        sh -c "tr '\r' '\n' <tty.out | grep -q 'done 4 / failed 0 / running 0 / pending 0  100%.*ETA.*jobs/min'"
    check "on a terminal: no per-job lines" sh -c "! grep -q 'railquake: done ' tty.out"
else
    ok "# SKIP script(1) not installed: terminal progress line not checked"
fi
done_testing
