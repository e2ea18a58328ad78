#!/bin/sh
# spool_readable.t — jobs named by what they are: labels in the run's lines and in
# status, "N already done, skipping", the longest-running job on the terminal line,
# --joblog (GNU Parallel's TSV), and the order: longest first when the journal knows
# the runtimes, else a curve at a time by rising PGA.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1

# 6 good and 6 failing jobs (solver.test_mode is a grid axis)
mk_campaign r "records = sine:5:2, sine:5:1" "pga_g = 0.01:0.01:0.03" "solver.test_mode = ok, exit1"
rq plan jobs/r.campaign >/dev/null 2>&1
rq run r -j 2 --joblog jl.tsv >run.out 2>&1
check "run with failures: exit 1" [ $? -eq 1 ]
check "a done line names the job (record, model, state, PGA, its solver option) and its ID" \
    grep -Eq '^railquake: done sine:5:[12] test C 0\.0[123] g test_mode=ok \[j[0-9a-f]{15}\]' run.out
check "a failed line too, with the reason" \
    grep -Eq '^railquake: failed sine:5:[12] test C 0\.0[123] g test_mode=exit1 \[j[0-9a-f]{15}\]: exit 1' run.out

# the job log
check "joblog: GNU Parallel's header (with CPU and the job's label)" \
    [ "$(head -n 1 jl.tsv)" = "$(printf 'Seq\tHost\tStarttime\tJobRuntime\tCPU\tExitval\tSignal\tJob\tJobID')" ]
check "joblog: one line per attempt (12)" [ "$(($(wc -l <jl.tsv) - 1))" -eq 12 ]
check "joblog: 9 tab-separated columns on every line" \
    [ "$(awk -F '\t' 'NF != 9' jl.tsv | wc -l)" -eq 0 ]
check "joblog: Seq 1 ... 12" [ "$(awk -F '\t' 'NR > 1 { print $1 }' jl.tsv | tr '\n' ' ')" = "1 2 3 4 5 6 7 8 9 10 11 12 " ]
now=$(date +%s)
check "joblog: Starttime is Unix time (within a minute of now)" \
    [ "$(awk -F '\t' -v now="$now" 'NR > 1 && ($3 < now - 60 || $3 > now + 1)' jl.tsv | wc -l)" -eq 0 ]
check "joblog: 6 exit 0 and 6 exit 1" \
    [ "$(awk -F '\t' 'NR > 1 { print $6 }' jl.tsv | sort | uniq -c | tr -s ' ' | tr '\n' ';')" = " 6 0; 6 1;" ]
check "joblog: runtime and CPU are seconds >= 0" \
    [ "$(awk -F '\t' 'NR > 1 && !($4 >= 0 && $5 >= 0 && $4 ~ /^[0-9.]+$/ && $5 ~ /^[0-9.]+$/)' jl.tsv | wc -l)" -eq 0 ]
check "joblog: the Job column is the label" grep -Eq "$(printf '\tsine:5:[12] test C 0\\.0[123] g test_mode=(ok|exit1)\tj')" jl.tsv

# status names the failures by what they are
rq status r >status.out 2>&1
check "status: each failed job with its label and reason" \
    [ "$(grep -Ec '^  j[0-9a-f]{15}  sine:5:[12] test C 0\.0[123] g test_mode=exit1: exit 1' status.out)" -eq 6 ]

# a second run: says what it skips; the joblog grows
rq run r -j 2 --joblog jl.tsv >run2.out 2>&1
check "second run: '6 of 12 jobs already done, skipping them; 6 to run'" \
    grep -q "^railquake: r: 6 of 12 jobs already done, skipping them; 6 to run" run2.out
check "joblog appended: 18 lines" [ "$(wc -l <jl.tsv)" -eq 19 ]
check "  under one header" [ "$(grep -c '^Seq' jl.tsv)" -eq 1 ]

# the order: longest first from the journal's runtimes
mk_campaign o "records = sine:5:2" "pga_g = 0.01:0.01:0.04" "solver.test_mode = sleep" \
    "solver.test_sleep_s = 0.05, 0.5"
rq plan jobs/o.campaign >/dev/null 2>&1
rq run o -j 1 >/dev/null 2>&1
rm -f results/o/jobs/*.csv          # output missing: all 8 go back, their runtimes known
rq run o -j 1 >/dev/null 2>&1
second=$(awk '/ run id=| run jobs=/ { r++ } r == 2 && / start id=/ { sub(/.* id=/, ""); sub(/ .*/, ""); print }' jobs/o/journal)
slow=$(grep -l 'test_sleep_s = 0.5' jobs/o/queue/done/*.job | sed 's|.*/||; s|\.job||' | sort)
check "runtimes known: the four 0.5 s jobs run first" \
    [ "$(echo "$second" | head -n 4 | sort)" = "$slow" ]
# unknown runtimes: a curve at a time, by rising PGA
mk_campaign c "records = sine:5:2, sine:5:1" "pga_g = 0.03, 0.01, 0.02"
# run_order NAME KEY...: plans and runs jobs/NAME.campaign on one worker and prints, a
# job a line in the order they started, the values of those keys in its job file
run_order() {
    _n=$1
    shift
    rq plan "jobs/$_n.campaign" >/dev/null 2>&1
    rq run "$_n" -j 1 >/dev/null 2>&1
    _sed=$(for _k in "$@"; do printf 's/^%s = //p;' "$_k"; done)
    awk '/ start id=/ { sub(/.* id=/, ""); sub(/ .*/, ""); print }' "jobs/$_n/journal" |
        while read -r id; do sed -n "$_sed" "jobs/$_n/queue/done/$id.job" | tr '\n' ' '; echo; done
}
order=$(run_order c record pga_g)
check "unknown runtimes: one curve, then the other, each by rising PGA" \
    [ "$(echo "$order" | tr '\n' ';')" = "sine:5:1 0.01 ;sine:5:1 0.02 ;sine:5:1 0.03 ;sine:5:2 0.01 ;sine:5:2 0.02 ;sine:5:2 0.03 ;" ]

# a 3D campaign: the State B jobs (no record; every State A job of their speed is paired
# with one in superposition.csv) run before the records' curves
printf 'name = o3\nmodel = 3d\nrecords = sine:5:2\npga_g = 0.02, 0.01\nstates = A, B\nspeeds_kmh = 100\nduration_s = 0.2\n' >jobs/o3.campaign
order=$(run_order o3 state pga_g)
check "3D: the State B job first, then State A by rising PGA" \
    [ "$(echo "$order" | tr '\n' ';')" = "B ;0.01 A ;0.02 A ;" ]

# the longest-running job on the terminal line
if command -v script >/dev/null 2>&1; then
    mk_campaign t "records = sine:5:2" "pga_g = 0.01" "solver.test_mode = sleep" "solver.test_sleep_s = 1"
    rq plan jobs/t.campaign >/dev/null 2>&1
    script -qec "$RQ_BIN run t -j 1" tty.out >/dev/null 2>&1
    check "on a terminal: the longest-running job by its label" \
        sh -c "tr '\r' '\n' <tty.out | grep -q 'longest: sine:5:2 test C 0.01 g test_mode=sleep.* 0:0[01]'"
else
    ok "# SKIP script(1) not installed"
fi
# a relative --joblog is the working directory's, wherever the campaign's project is
mkdir -p elsewhere
(cd elsewhere && "$RQ_BIN" run "$RQ_TMP/jobs/r" -j 2 --joblog jl2.tsv >/dev/null 2>&1)
check "run from another directory: --joblog jl2.tsv is written there (the directory typed in)" \
    sh -c "[ -f elsewhere/jl2.tsv ] && [ ! -e jl2.tsv ]"
done_testing
