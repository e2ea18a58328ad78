#!/bin/sh
# safe_writes.t — no write follows a planted symlink or replaces a special file:
# --out onto a FIFO or a device node is refused (exit 2) and the node stays; symlinks
# at logs/ID.log and at the journal are refused and their targets untouched; a
# worker --list line that is not a job ID (../../../../tmpx) creates nothing outside
# the campaign.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1
set -- model=test pga_g=0.05 record=sine:5:2

mkfifo fifo
rq solve --out fifo "$@" >o 2>e
check "solve --out onto a FIFO: exit 2" [ $? -eq 2 ]
check "... naming it" grep -q "^fifo: .*not a regular file" e
check "... and the FIFO is still there" [ -p fifo ]
if [ "$(id -u)" -eq 0 ] && mknod nulldev c 1 3 2>/dev/null; then
    rq solve --out nulldev "$@" >o 2>e
    check "solve --out onto a device node: exit 2" [ $? -eq 2 ]
    check "... and the node is still a character device" [ -c nulldev ]
else
    ok "# SKIP a device node needs root"
    ok "# SKIP a device node needs root"
fi
echo precious >victim
ln -s victim link.csv
rq solve --out link.csv "$@" >o 2>e
check "solve --out onto a symlink: exit 2, the target untouched" \
    sh -c "[ $? -eq 2 ] && [ -L link.csv ] && [ \"\$(cat victim)\" = precious ]"

# A campaign whose log and journal are symlinks to a victim file.
mk_campaign s "records = sine:5:2" "pga_g = 0.01"
rq plan jobs/s.campaign >/dev/null 2>&1
id=$(ls jobs/s/queue/pending | sed 's/\.job$//')
mkdir -p jobs/s/logs
ln -s ../../../victim "jobs/s/logs/$id.log"
rq run s -j 1 >o 2>e
check "a run whose job log is a symlink fails" [ $? -ne 0 ]
check "... the victim is untouched" [ "$(cat victim)" = precious ]
check "... the message names the log" grep -q "logs/$id.log: .*symbolic link" e
rm "jobs/s/logs/$id.log"
mv jobs/s/journal jobs/s/journal.real 2>/dev/null
ln -s ../../victim jobs/s/journal
rq run s -j 1 >o 2>e
check "a run whose journal is a symlink fails" [ $? -ne 0 ]
check "... the victim is untouched" [ "$(cat victim)" = precious ]
rm jobs/s/journal
mv jobs/s/journal.real jobs/s/journal 2>/dev/null

# worker --list: every line is checked like the JOB_ID argument. The project is moved
# two levels down, so that jobs/s/logs/../../../../tmpx.log would land in $RQ_TMP/a.
mkdir -p a/b deep
mv jobs results a/b/
printf '../../../../tmpx\n' >deep/list
cd a/b || exit 1
rq worker s --index 0 --list "$RQ_TMP/deep/list" >o 2>e
check "worker --list with a path for an ID: exit 2" [ $? -eq 2 ]
check "... naming the list's line" grep -q "deep/list:1: .*no job ID" e
check "... and nothing created outside the campaign" [ -z "$(find "$RQ_TMP" -name 'tmpx*')" ]
printf 'ZZZZZZZZZZZZZZZZ\n' >"$RQ_TMP/deep/list2"
rq worker s --index 0 --list "$RQ_TMP/deep/list2" >o 2>e
check "worker --list with 16 non-hex characters: exit 2" [ $? -eq 2 ]
# solve --out into a directory that does not exist fails before the run, not after it
# (a job that would never end shows it: the refusal comes at once)
timeout 60 "$RQ_BIN" solve --out "$RQ_TMP/no/such/dir/x.csv" model=test pga_g=0.1 test_mode=hang >o 2>e
check "solve --out into a missing directory: exit 1 before any work (a hanging job not started)" \
    sh -c "[ $? -eq 1 ] && grep -q 'cannot write .*no/such/dir/x.csv: .*: No such file or directory' e"
timeout 60 "$RQ_BIN" solve --history "$RQ_TMP/no/h.csv" model=test pga_g=0.1 test_mode=hang >o 2>e
check "... and --history likewise" sh -c "[ $? -eq 1 ] && grep -q 'cannot write .*no/h.csv' e"
done_testing
