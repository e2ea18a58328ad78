#!/bin/sh
# record_window.t — a job runs the window of its record it says it runs: the job's
# duration_s, else the manifest's duration_s (the paper's cut), else the whole record;
# the motion is cut BEFORE it is scaled to pga_g, so its PGV and SI are those of the
# window (the same numbers as 'record info --duration S --pga-g X'), and the peaks row
# names the window (motion_s, window).
. "$RQ_TOP/tests/lib.sh"
cd "$RQ_TMP" || exit 1

# col FILE NAME: the value of column NAME in the row of a peaks CSV (CRLF lines)
col() { awk -F, -v c="$2" '{ sub(/\r$/, "") } NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } NR == 2 { print $k }' "$1"; }
# pgv SPEC ARGS...: the PGV that record info prints, in cm/s
pgv() { rq record info "$@" | sed -n 's/^PGV \([0-9.]*\) cm\/s.*/\1/p'; }
# the 2D model's parameters from the project, whatever the working directory
set -- params="$RQ_TOP/models/crh-2d.params"
near() { awk -v a="$1" -v b="$2" 'BEGIN { d = a - b; exit !(d < 0.006 && d > -0.006) }'; }

# 10 s at 0.01 s: a small 1 Hz sine for 5 s, then a 0.5 g pulse at 8 s.
awk 'BEGIN { for (k = 0; k <= 1000; k++) { t = k * 0.01; a = t < 5 ? 0.002 * sin(6.283185307179586 * t) : 0;
      if (t >= 7.9 && t <= 8.1) a = 0.5; printf "%.2f %.6f\n", t, a } }' >w.dat
printf 'file = w.dat\nunits = g\nduration_s = 5\n' >w.rec
printf 'file = w.dat\nunits = g\n' >whole.rec

rq solve "$@" model=2d record=w.rec pga_g=0.05 >a.csv 2>e
check "a manifest with duration_s = 5: the job runs" [ $? -eq 0 ]
check "... 5 s of motion, from the manifest" [ "$(col a.csv motion_s),$(col a.csv window),$(col a.csv duration_s)" = "5,manifest,5" ]
want=$(pgv w.rec --duration 5 --pga-g 0.05)
check "... PGV of the first 5 s scaled to 0.05 g ($want cm/s)" near "$(col a.csv pgv_cm_s)" "$want"
whole=$(pgv w.rec --pga-g 0.05)
if near "$(col a.csv pgv_cm_s)" "$whole"; then not_ok "... not that of the whole file scaled ($whole cm/s)"
else ok "... not that of the whole file scaled ($whole cm/s)"; fi

rq solve "$@" model=2d record=w.rec pga_g=0.05 duration_s=2 >b.csv 2>e
check "the job's duration_s = 2 wins over the manifest" [ "$(col b.csv motion_s),$(col b.csv window),$(col b.csv duration_s)" = "2,duration_s,2" ]
check "... PGV of the first 2 s scaled" near "$(col b.csv pgv_cm_s)" "$(pgv w.rec --duration 2 --pga-g 0.05)"

rq solve "$@" model=2d record=whole.rec pga_g=0.05 >c.csv 2>e
check "no cut anywhere: the whole record, 10 s" [ "$(col c.csv motion_s),$(col c.csv window),$(col c.csv duration_s)" = "10,record,10" ]
check "... PGV of the whole record" near "$(col c.csv pgv_cm_s)" "$whole"

rq solve "$@" model=2d record=w.rec pga_g=0.05 duration_s=12 >d.csv 2>e
check "duration_s past the record's end: the whole motion, then free vibration to 12 s" \
    [ "$(col d.csv motion_s),$(col d.csv window),$(col d.csv duration_s)" = "10,duration_s,12" ]

# the manifest's content enters the job ID: a changed cut is a new job, never a stale result
id1=$(col a.csv job_id)
cp w.rec w-saved.rec
printf 'file = w.dat\nunits = g\nduration_s = 6\n' >w.rec
rq solve "$@" model=2d record=w.rec pga_g=0.05 >a6.csv 2>e
check "a manifest whose cut changed gives another job ID ($id1 -> $(col a6.csv job_id))" \
    sh -c "[ -n '$id1' ] && [ '$(col a6.csv job_id)' != '$id1' ]"
mv w-saved.rec w.rec
rq solve "$@" model=2d record=w.rec pga_g=0.05 >a5.csv 2>e
check "... and the same manifest the same ID" [ "$(col a5.csv job_id)" = "$id1" ]

# a cut that starts later: start_s = 7.5, duration_s = 1 holds the 0.5 g pulse at 8 s
printf 'file = w.dat\nunits = g\nstart_s = 7.5\nduration_s = 1\n' >late.rec
rq solve "$@" model=2d record=late.rec pga_g=0.05 >e.csv 2>e
check "a manifest with start_s = 7.5, duration_s = 1: 1 s of motion" \
    [ "$(col e.csv motion_s),$(col e.csv window),$(col e.csv duration_s)" = "1,manifest,1" ]
check "... PGV of that window scaled (record info --cut)" \
    near "$(col e.csv pgv_cm_s)" "$(pgv late.rec --cut --pga-g 0.05)"
rq record info late.rec --cut >late.info 2>e
check "... the window's t = 0 is 7.5 s of the file: the pulse from 0.4 to 0.6 s" \
    grep -q '^PGA 490.3 gal = 0.5000 g; signed +490.33 gal at t = 0.400 s' late.info
rq solve "$@" model=2d record=late.rec pga_g=0.05 duration_s=0.8 >e2.csv 2>e
check "... with the job's duration_s = 0.8 the row names both: the manifest's start, then duration_s" \
    [ "$(col e2.csv motion_s),$(col e2.csv window),$(col e2.csv duration_s)" = "0.8,start_s+duration_s,0.8" ]
printf 'file = w.dat\nunits = g\nstart_s = 12\n' >past.rec
rq solve "$@" model=2d record=past.rec pga_g=0.05 >/dev/null 2>e
check "start_s past the record's end is bad input (exit 2) naming the manifest" \
    sh -c "[ $? -eq 2 ] && grep -q 'past.rec:3: error: start_s = 12' e"
# a cut that runs past the file's end would run a shorter window than the manifest says
printf 'file = w.dat\nunits = g\nstart_s = 7.5\nduration_s = 5\n' >over.rec
rq solve "$@" model=2d record=over.rec pga_g=0.05 >over.csv 2>e
check "a cut from 7.5 s for 5 s of a 10 s file is bad input (exit 2) at its duration_s line" \
    sh -c "[ $? -eq 2 ] && grep -q 'over.rec:4: error: duration_s = 5 s from 7.5 s runs past the record.s end (10 s)' e"
check "... before any work: no row" [ ! -s over.csv ]
printf 'file = w.dat\nunits = g\nduration_s = 12\n' >long.rec
rq record info long.rec >/dev/null 2>e
check "a 12 s cut of the 10 s file: record info refuses it too (exit 2)" \
    sh -c "[ $? -eq 2 ] && grep -q 'long.rec:3: error: duration_s = 12 s' e"
printf 'file = w.dat\nunits = g\nstart_s = 7.505\nduration_s = 1\n' >between.rec
rq record info between.rec --cut >/dev/null 2>e
check "a cut from between two samples (7.505 s, dt 0.01 s) is bad input at start_s" \
    sh -c "[ $? -eq 2 ] && grep -q 'between.rec:3: error: start_s = 7.505 s is not on the file.s samples' e"
printf 'file = w.dat\nunits = g\nduration_s = 10\n' >exact.rec
rq solve "$@" model=2d record=exact.rec pga_g=0.05 duration_s=0.5 >x.csv 2>e
check "a cut to the file's last sample (10 s) is the whole file: the job runs" [ $? -eq 0 ]

if [ -n "$RQ_SHARED" ]; then
    rq solve "$@" model=2d record="$RQ_TOP/records/chichi-1999-chy101-e.rec" pga_g=0.05 >cc.csv 2>e
    check "Chi-Chi runs its manifest's 30 s, not the file's 90 s" \
        [ "$(col cc.csv motion_s),$(col cc.csv window),$(col cc.csv duration_s)" = "30,manifest,30" ]
    check "... its PGV is that of the 30 s cut" \
        near "$(col cc.csv pgv_cm_s)" "$(pgv "$RQ_TOP/records/chichi-1999-chy101-e.rec" --cut --pga-g 0.05)"
    rq record info "$RQ_TOP/records/chichi-1999-chy101-e.rec" --cut >cc.info 2>e
    check "... the cut starts at 26 s: it holds the record's peak, -346.06 gal at 36.985 s of the file" \
        grep -q '^PGA 346.1 gal = 0.3529 g; signed -346.06 gal at t = 10.985 s' cc.info
else
    ok "# SKIP Chi-Chi: ../shared/records not found"
    ok "# SKIP Chi-Chi: ../shared/records not found"
    ok "# SKIP Chi-Chi: ../shared/records not found"
fi
# the report names the window each record ran: a campaign's duration_s over a manifest's
# own cut is said in bold (a threshold set beside the paper's 30 s ones without a word)
printf 'file = w.dat\nunits = g\nduration_s = 5\n' >win.rec
mkdir -p jobs
printf 'name = win\nmodel = 2d\nrecords = win.rec, whole.rec\npga_g = 0.02, 0.04\nduration_s = 3\n' >jobs/win.campaign
rq plan jobs/win.campaign >/dev/null 2>&1 && rq run win --quiet >/dev/null 2>&1 && rq reduce win >/dev/null 2>&1
check "report: each record's window run, 3.0 s (set by duration_s)" \
    sh -c "[ \$(grep -o '<td>3.0 s (set by duration_s)</td>' results/win/report.html | wc -l) -eq 2 ]"
check "... and the one with a manifest cut of its own named as run over the campaign's window" \
    grep -q '<b>1 record run over the campaign.s own window</b>' results/win/report.html
done_testing
