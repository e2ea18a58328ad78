#!/bin/sh
# reduce refuses malformed job results with FILE:LINE and exit 2, and writes nothing:
# the outputs of the previous reduce stay byte for byte, no temporary is left. A gnuplot
# that fails is exit 1, also with nothing written; a missing gnuplot gives a report
# without figures that says so.
. tests/lib.sh
. tests/reduce_data.sh
cd "$RQ_TMP" || exit 1
mkdir tmp
export TMPDIR="$RQ_TMP/tmp" RAILQUAKE_RECORDS="$RQ_TOP/records"
rq_synthetic demo
jobs=results/demo/jobs
rq reduce demo >/dev/null 2>&1
check "a good reduce first" [ $? -eq 0 ]
snapshot() { (cd results/demo && cksum peaks.csv thresholds.csv superposition.csv table6.csv report.html fig_*.svg 2>/dev/null); }
snapshot >before

H='job_id,model,state,record,pga_g,pga_gal,speed_kmh,max_qp,max_unloading,status'
bad_case() { # description, expected line, file content (printf format)
    what=$1 line=$2
    shift 2
    printf "$@" >"$jobs/j0000000000000ff.csv"
    rq reduce demo >out 2>err
    status=$?
    check "$what: exit 2" [ "$status" -eq 2 ]
    check "$what: message names $jobs/j0000000000000ff.csv:$line" \
        grep -q "^$jobs/j0000000000000ff.csv:$line: error: " err
    snapshot >after
    check "$what: outputs untouched" cmp -s before after
    check "$what: no temporaries" [ -z "$(find results/demo -name '*.tmp*')" ]
    rm -f "$jobs/j0000000000000ff.csv"
}
bad_case "non-number in max_qp" 2 '%s\r\nj0000000000000ff,2d,C,x.rec,0.05,49,0,abc,0.1,ok\r\n' "$H"
bad_case "missing column max_qp" 1 'job_id,model,state,record,pga_g,max_unloading\r\nj0000000000000ff,2d,C,x.rec,0.05,0.1\r\n'
bad_case "header only" 1 '%s\r\n' "$H"
bad_case "two rows" 3 '%s\r\nj0000000000000ff,2d,C,x.rec,0.05,49,0,0.1,0.1,ok\r\nj0000000000000ff,2d,C,x.rec,0.06,59,0,0.1,0.1,ok\r\n' "$H"
bad_case "job_id is not the file name" 2 '%s\r\nj000000000000001,2d,C,x.rec,0.05,49,0,0.1,0.1,ok\r\n' "$H"
bad_case "state D" 2 '%s\r\nj0000000000000ff,2d,D,x.rec,0.05,49,0,0.1,0.1,ok\r\n' "$H"
bad_case "row with a missing cell" 2 '%s\r\nj0000000000000ff,2d,C,x.rec,0.05,49,0,0.1,ok\r\n' "$H"
bad_case "a bare quote in an unquoted field" 2 '%s\r\nj0000000000000ff,2d,C,x.rec,0.05,49,0,0.1,0.1,o"k\r\n' "$H"
bad_case "a status that is not ok, lifted or derailed" 2 '%s\r\nj0000000000000ff,2d,C,x.rec,0.05,49,0,0.1,0.1,weird\r\n' "$H"
bad_case "unterminated quote" 2 '%s\r\nj0000000000000ff,2d,C,"x.rec,0.05,49,0,0.1,0.1,ok\r\n' "$H"
bad_case "negative PGA" 2 '%s\r\nj0000000000000ff,2d,C,x.rec,-0.05,-49,0,0.1,0.1,ok\r\n' "$H"

# a temporary of an interrupted result write is not a result
printf 'garbage' >"$jobs/j0000000000000ff.csv.tmp.123"
rq reduce demo >/dev/null 2>&1
check "ID.csv.tmp.PID is skipped" [ $? -eq 0 ]
rm -f "$jobs/j0000000000000ff.csv.tmp.123"

# a result named by an all-hex ID (the IDs before 'j' IDs) is left out, and said so
printf '%s\r\n00000000000000aa,2d,C,x.rec,0.05,49,0,0.1,0.1,ok\r\n' "$H" >"$jobs/00000000000000aa.csv"
rows=$(wc -l <results/demo/peaks.csv)
rq reduce demo >out 2>&1
check "an all-hex result: exit 0" [ $? -eq 0 ]
check "  left out, and said so" grep -q "1 results under old all-hex IDs left out" out
check "  peaks.csv has the same rows" [ "$(wc -l <results/demo/peaks.csv)" -eq "$rows" ]
rm -f "$jobs/00000000000000aa.csv"
rq reduce demo >/dev/null 2>&1
snapshot >before

# gnuplot fails: exit 1, nothing replaced
RQ_GNUPLOT=/bin/false rq reduce demo >/dev/null 2>err
check "failing gnuplot: exit 1" [ $? -eq 1 ]
check "failing gnuplot: says so" grep -q 'gnuplot\|/bin/false' err
snapshot >after
check "failing gnuplot: outputs untouched" cmp -s before after
check "failing gnuplot: no temporaries" [ -z "$(find results/demo -name '*.tmp*')" ]

# gnuplot missing: a report without figures, and no stale figure left
RQ_GNUPLOT=/nonexistent/gnuplot rq reduce demo >/dev/null 2>err
check "missing gnuplot: exit 0" [ $? -eq 0 ]
check "missing gnuplot: warns" grep -q 'warning: gnuplot not found' err
check "missing gnuplot: report says the figures were not drawn" \
    sh -c "grep -q 'Figure not drawn: gnuplot was not found' results/demo/report.html && ! grep -q 'not drawn: not drawn' results/demo/report.html"
check "missing gnuplot: no stale figure" [ -z "$(ls results/demo/fig_*.svg 2>/dev/null)" ]

# no results at all
rq reduce nothing >/dev/null 2>err
check "unknown campaign: exit 2" [ $? -eq 2 ]
check "unknown campaign: names results/nothing/jobs" grep -q '^results/nothing/jobs: error: ' err
mkdir -p results/empty/jobs
rq reduce empty >/dev/null 2>err
check "empty results: exit 2" [ $? -eq 2 ]
check "empty results: nothing written" [ -z "$(ls results/empty | grep -v '^jobs$')" ]
rq reduce demo --qp-limits 0.1,x >/dev/null 2>err
check "bad --qp-limits: exit 2" [ $? -eq 2 ]
rq reduce demo --bogus >/dev/null 2>err
check "unknown option: exit 2" [ $? -eq 2 ]
rq reduce 'bad name!' >/dev/null 2>err
check "bad campaign name: exit 2" [ $? -eq 2 ]
done_testing
