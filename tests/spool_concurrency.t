#!/bin/sh
# spool_concurrency.t — two runners at once (the second refuses, or waits with --wait,
# and nothing runs twice); a runner and workers (the Slurm task entry) on one queue:
# every job runs exactly once; the worker's contract (already done, running
# elsewhere, unknown job, --index); plan refuses while a runner holds the campaign.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1

# once NAME: every job of NAME started exactly once and is done
once() {
    [ "$(qn "$1" done)" -eq "$2" ] && [ "$(jcount "$1" start)" -eq "$2" ] &&
        [ "$(jcount "$1" done)" -eq "$2" ] &&
        [ "$(grep ' start id=' "jobs/$1/journal" | sed 's/.* id=\(j[0-9a-f]*\).*/\1/' | sort | uniq -d | wc -l)" -eq 0 ]
}
runner_up() { [ -s "jobs/$1/status.json" ]; }

mk_campaign two "records = sine:5:2" "pga_g = 0.01:0.01:0.12" "solver.test_mode = sleep" \
    "solver.test_sleep_s = 0.2"
rq plan jobs/two.campaign >/dev/null 2>&1
"$RQ_BIN" run two -j 2 >a.out 2>&1 &
a=$!
wait_for 10 runner_up two
rq run two -j 2 >b.out 2>b.err
check "a second runner refuses (exit 1)" [ $? -eq 1 ]
check "... saying the campaign is being run" grep -q "campaign two is already being run" b.err
rq plan jobs/two.campaign >p.out 2>p.err
check "plan refuses while a runner holds the campaign" sh -c "[ $? -eq 1 ] && grep -q 'is being run' p.err"
rq status two >st.out 2>&1
check "status while it runs: the runner is active, with its pid" grep -q "^runner: active (pid $a on " st.out
"$RQ_BIN" run two -j 2 --wait >c.out 2>&1 &
c=$!
wait "$a"
check "the first runner finishes (exit 0)" [ $? -eq 0 ]
wait "$c"
check "a runner with --wait waits, then finds nothing to do (exit 0)" [ $? -eq 0 ]
check "every job ran exactly once" once two 12

# A runner and workers on the same queue.
mk_campaign mix "records = sine:5:2, sine:5:1" "pga_g = 0.01:0.01:0.10" "solver.test_mode = sleep" \
    "solver.test_sleep_s = 0.03"
rq plan jobs/mix.campaign >/dev/null 2>&1
ls jobs/mix/queue/pending | sed 's/\.job$//' | sort -r >ids
"$RQ_BIN" run mix -j 1 >r.out 2>&1 &
r=$!
bad=0
while read -r id; do
    rq worker mix "$id" >>w.out 2>>w.err || bad=$((bad + 1))
done <ids
wait "$r"
check "the runner beside workers exits 0" [ $? -eq 0 ]
check "every worker exits 0 (done, already done or running elsewhere)" [ "$bad" -eq 0 ]
check "workers ran some of the jobs" [ "$(grep -c 'worker: job .* done$' w.out)" -ge 1 ]
check "every job ran exactly once" once mix 20
check "20 results" [ "$(rn mix)" -eq 20 ]
check "no temporaries left" no_tmp

# The worker's contract.
id=$(head -n 1 ids)
rq worker mix "$id" >w1.out 2>&1
check "worker on a done job: exit 0, 'already done'" sh -c "[ $? -eq 0 ] && grep -q 'already done' w1.out"
rq worker mix j123456789abcdef >w2.out 2>w2.err
check "worker on an unknown job: exit 2" [ $? -eq 2 ]
rq worker mix NOTANID >w3.out 2>&1
check "worker on a malformed ID: exit 2" [ $? -eq 2 ]
mk_campaign w "records = sine:5:2" "pga_g = 0.01, 0.02, 0.03" "solver.test_mode = sleep" \
    "solver.test_sleep_s = 1"
rq plan jobs/w.campaign >/dev/null 2>&1
mkdir -p jobs/w/slurm
ls jobs/w/queue/pending | sed 's/\.job$//' >jobs/w/slurm/index
first=$(sed -n 1p jobs/w/slurm/index)
"$RQ_BIN" worker w --index 0 >w4.out 2>&1 &
wk=$!
wait_for 10 [ -f "jobs/w/queue/running/$first.job" ]
rq worker "$RQ_TMP/jobs/w" "$first" >w5.out 2>&1
check "worker on a job running elsewhere: exit 0, 'running elsewhere'" \
    sh -c "[ $? -eq 0 ] && grep -q 'running elsewhere' w5.out"
wait "$wk"
check "worker --index 0 ran line 1 of slurm/index (submit's task index)" sh -c "[ $? -eq 0 ] && grep -q \"job $first done\" w4.out"
rq worker w --index 7 >w6.out 2>w6.err
check "worker --index past the list: exit 2 naming FILE:LINE" \
    sh -c "[ $? -eq 2 ] && grep -q 'jobs/w/slurm/index:8: error' w6.err"
second=$(sed -n 2p jobs/w/slurm/index)
printf '%s\n' "$second" >mylist
rq worker w --index 0 --list mylist --timeout 0.2 --grace 0.1 >w7.out 2>w7.err
check "worker with --timeout: the job fails, exit 1" \
    sh -c "[ $? -eq 1 ] && [ -f jobs/w/queue/failed/$second.job ]"
rq worker w "$second" >w8.out 2>&1
check "worker on a failed job runs it again: exit 0" \
    sh -c "[ $? -eq 0 ] && [ -f jobs/w/queue/done/$second.job ]"
check "the worker's result equals a direct solve" sh -c \
    "$RQ_BIN solve --reproducible jobs/w/queue/done/$second.job | cmp -s - results/w/jobs/$second.csv"
done_testing
