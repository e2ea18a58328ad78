#!/bin/sh
# spool_signal.t — SIGINT/SIGTERM to the runner: no new job starts, the running ones
# are stopped (SIGTERM to their process groups) and put back to pending, a summary is
# printed, exit 1; a second SIGINT kills jobs that ignore SIGTERM at once (no waiting
# for the grace); nothing is left running and the next run finishes the campaign.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1
# A background job of a script starts with SIGINT ignored, and the runner keeps an
# ignored stop signal ignored (nohup): give it the default disposition.
if ! env --default-signal=INT true 2>/dev/null; then
    skip_all "env --default-signal (coreutils >= 8.31) is needed to send SIGINT to a background job"
fi
dfl="env --default-signal=INT,TERM,HUP"     # a word list, so $! is the runner itself
two_running() { [ "$(qn "$1" running)" -eq 2 ] && [ "$(jcount "$1" start)" -ge 2 ]; }

for sig in INT TERM; do
    c=s$sig
    mk_campaign "$c" "records = sine:5:2" "pga_g = 0.01:0.01:0.04" "solver.test_mode = sleep" \
        "solver.test_sleep_s = 0.8"
    rq plan "jobs/$c.campaign" >/dev/null 2>&1
    $dfl "$RQ_BIN" run "$c" -j 2 --grace 30 >"$c.out" 2>"$c.err" &
    pid=$!
    wait_for 10 two_running "$c"
    check "SIG$sig: the check for job processes sees the 2 running ones" \
        [ "$(procs "$c" | wc -l)" -eq 2 ]
    kill -s "$sig" "$pid"
    wait "$pid"
    rc=$?
    check "SIG$sig: the runner exits 1" [ "$rc" -eq 1 ]
    check "SIG$sig: it says it is stopping and how to resume" \
        sh -c "grep -q 'stopping: no new jobs' $c.err && grep -q \"interrupted: 2 running jobs put back to pending; 'railquake run $c' resumes\" $c.err"
    check "SIG$sig: every job is pending again" [ "$(qn "$c" pending)$(qn "$c" running)$(qn "$c" failed)" = "400" ]
    check "SIG$sig: only the 2 running jobs had started" [ "$(jcount "$c" start)" -eq 2 ]
    check "SIG$sig: journaled as interrupted, not failed" \
        [ "$(grep -c 'outcome=interrupted' "jobs/$c/journal")" -eq 2 ]
    check "SIG$sig: no job process left" no_procs "$c"
    check "SIG$sig: status.json says interrupted" grep -q '"state": "interrupted"' "jobs/$c/status.json"
    rq run "$c" -j 2 >/dev/null 2>&1
    check "SIG$sig: the next run finishes the campaign (exit 0)" \
        sh -c "[ $? -eq 0 ] && [ $(qn "$c" done) -eq 4 ] && [ $(jcount "$c" start) -eq 6 ]"
done

# Jobs that ignore SIGTERM, a 1000 s grace: only the second SIGINT can end them.
mk_campaign s2 "records = sine:5:2" "pga_g = 0.01:0.01:0.04" "solver.test_mode = hang" \
    "solver.test_ignore_term = 1"
rq plan jobs/s2.campaign >/dev/null 2>&1
$dfl "$RQ_BIN" run s2 -j 2 --grace 1000 >s2.out 2>s2.err &
pid=$!
wait_for 10 two_running s2
# the jobs ignore SIGTERM only once they have set it: wait until both logs say so (under
# ASan a job takes long enough to start that a SIGINT could reach it before)
wait_for 20 sh -c "[ \$(grep -l 'SIGTERM ignored' jobs/s2/logs/*.log 2>/dev/null | wc -l) -ge 2 ]"
kill -INT "$pid"
wait_for 10 grep -q 'stopping: no new jobs' s2.err
sleep 0.2
check "after one SIGINT the runner still waits for its jobs (they ignore SIGTERM)" kill -0 "$pid"
kill -INT "$pid"
# a watchdog, so a runner that ignores the second SIGINT fails the test, not hangs it
( sleep 20; kill -9 "$pid" 2>/dev/null ) &
dog=$!
wait "$pid"
rc=$?
kill "$dog" 2>/dev/null
check "the second SIGINT ends the run (exit 1, not the watchdog's 137)" [ "$rc" -eq 1 ]
check "its jobs are pending again" [ "$(qn s2 pending)$(qn s2 running)" = "40" ]
check "no job process left" no_procs s2

# nohup: an ignored SIGHUP stays ignored and the run goes on.
mk_campaign hup "records = sine:5:2" "pga_g = 0.01, 0.02" "solver.test_mode = sleep" \
    "solver.test_sleep_s = 0.5"
rq plan jobs/hup.campaign >/dev/null 2>&1
nohup "$RQ_BIN" run hup -j 2 >hup.out 2>&1 &
pid=$!
wait_for 10 two_running hup
kill -HUP "$pid"
wait "$pid"
check "a SIGHUP ignored at start (nohup) does not stop the run" \
    sh -c "[ $? -eq 0 ] && [ $(qn hup done) -eq 2 ]"
done_testing
