#!/bin/sh
# reduce on a synthetic results directory (tests/reduce_data.sh): the four outputs and
# table6.csv exist, peaks.csv is sorted, thresholds.csv has the governing row at the
# known crossing, superposition errors are the constructed ones, the report names the
# published thresholds and the substitute, and nothing temporary is left behind.
. tests/lib.sh
. tests/reduce_data.sh
cd "$RQ_TMP" || exit 1
mkdir tmp
export TMPDIR="$RQ_TMP/tmp" RAILQUAKE_RECORDS="$RQ_TOP/records"
rq_synthetic demo
out=results/demo

rq reduce demo >reduce.out 2>reduce.err
check "reduce demo exits 0" [ $? -eq 0 ]
for f in peaks.csv thresholds.csv superposition.csv table6.csv report.html; do
    check "$f written" [ -s "$out/$f" ]
done
if command -v gnuplot >/dev/null 2>&1; then
    for f in fig_qp_vs_pga.svg fig_unloading_vs_pga.svg fig_superposition.svg; do
        check "$f is an SVG" grep -q '<svg' "$out/$f"
    done
else
    diag "gnuplot not installed: figure files not checked (tools/deps.sh installs gnuplot-nox)"
fi
check "summary names the warning threshold" grep -q 'warning threshold (State C, Q/P 0.20): 50.0 gal' reduce.out

# peaks.csv: one row per job, sorted by record, state, speed, PGA
check "peaks.csv: header + 31 rows" [ "$(wc -l <"$out/peaks.csv")" -eq 32 ]
check "peaks.csv: CRLF line ends (RFC 4180)" [ "$(tr -cd '\r' <"$out/peaks.csv" | wc -c)" -eq 32 ]
check "peaks.csv keeps the intensity columns" grep -q 'pgv_cm_s' "$out/peaks.csv"
check "peaks.csv: the job's identity first (job_id, model, state, record, params, seed, options)" \
    sh -c "head -n 1 '$out/peaks.csv' | grep -q '^job_id,model,state,record,params,seed,options,pga_g,pga_gal,speed_kmh,'"
check "peaks.csv: numbers at 7 significant digits at most" \
    sh -c "tr -d '\r' <'$out/peaks.csv' | tr ',' '\n' | grep -E '^-?[0-9.]+(e[-+][0-9]+)?$' | sed 's/e.*//; s/[-.]//g; s/^0*//' | awk 'length > 7' | grep -q . && exit 1 || exit 0"
awk -F, 'NR > 1 { print $4 "|" $3 "|" $10 "|" $9 }' "$out/peaks.csv" | tr -d '\r' >order.got
{
    for v in 100 200 300; do echo "|B|$v|0"; done
    for k in 1 2 3 4 5 6 7 8 9 10; do echo "'=HYPERLINK(1)|C|0|$(rq_level $k | cut -d' ' -f2)"; done
    for v in 100 200 300; do for k in 5 10; do
        echo "records/elcentro-1940-ns.rec|A|$v|$(rq_level $k | cut -d' ' -f2)"; done; done
    for k in 5 10; do echo "records/elcentro-1940-ns.rec|C|0|$(rq_level $k | cut -d' ' -f2)"; done
    for k in 1 2 3 4 5 6 7 8 9 10; do
        echo "records/kobe-1995-kjma-kjm000.rec|C|0|$(rq_level $k | cut -d' ' -f2)"; done
} >order.want
check "peaks.csv sorted by record, state, speed, PGA" cmp -s order.got order.want
check "peaks.csv carries the job file's seed" \
    [ "$(awk -F, 'NR > 1 && $2 == "3d"' "$out/peaks.csv" | tr -d '\r' | awk -F, '$6 == 7' | wc -l)" -eq 11 ]

# thresholds.csv: the governing Q/P 0.20 row of the 2d set is the warning threshold
col() { tr -d '\r' <"$1" | awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i } NR > 1 { print $c }'; }
tr -d '\r' <"$out/thresholds.csv" >thr.csv
warn=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i } NR > 1 && $h["warning_threshold"] == "yes" && $h["model"] == "2d"' thr.csv)
field() { echo "$warn" | awk -F, -v c="$(head -1 thr.csv | tr ',' '\n' | grep -nx "$1" | cut -d: -f1)" '{ print $c }'; }
check "one 2d warning row" [ "$(echo "$warn" | grep -c .)" -eq 1 ]
check "warning row is governing" [ "$(field row_type)" = governing ]
check "warning threshold 50 gal (0.05 + 0.003 gal = 0.20)" \
    awk -v x="$(field pga_gal)" 'BEGIN { exit !(x - 50 < 1e-6 && 50 - x < 1e-6) }'
check "warning threshold in g" awk -v x="$(field pga_g)" 'BEGIN { d = x - 50 / 980.665; exit !(d < 1e-9 && -d < 1e-9) }'
check "governed by the El Centro curve (formula-looking key escaped)" [ "$(field record)" = "'=HYPERLINK(1)" ]
check "governing PGV is kobe's 4.5 cm/s" awk -v x="$(field pgv_cm_s)" 'BEGIN { exit !(x - 4.5 < 1e-6 && 4.5 - x < 1e-6) }'
check "PGV governed by kobe" [ "$(field pgv_record)" = records/kobe-1995-kjma-kjm000.rec ]
kobe20=$(awk -F, '$1 == "record" && $4 ~ /kobe/ && $5 == "max_qp" && $6 == "0.2" { print $7 "," $8 }' thr.csv)
check "kobe reaches 0.20 at 90 gal" awk -v s="$kobe20" 'BEGIN { split(s, a, ","); exit !(a[1] == "reached" && a[2] - 90 < 1e-6 && 90 - a[2] < 1e-6) }'
check "kobe does not reach 0.25" grep -q '^record,2d,,records/kobe-1995-kjma-kjm000.rec,max_qp,0.25,not reached,' thr.csv
check "dP/P 0.3 governing at 75 gal" \
    awk -F, '$1 == "governing" && $2 == "2d" && $5 == "max_unloading" && $6 == "0.3" { f = 1; if ($8 - 75 > 1e-6 || 75 - $8 > 1e-6) exit 1 } END { exit !f }' thr.csv

# superposition.csv: A = B + C + V / 10000 for Q/P, + 0.05 for dP/P
tr -d '\r' <"$out/superposition.csv" >sp.csv
check "superposition: 6 A, B, C sets" [ "$(($(wc -l <sp.csv) - 1))" -eq 6 ]
check "superposition errors as constructed" awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    { v = $h["speed_kmh"]; e = v / 10000; a = 0.4 + e
      if ($h["qp_b_plus_c"] - 0.4 > 1e-9 || 0.4 - $h["qp_b_plus_c"] > 1e-9) bad = 1
      if ($h["qp_abs_err"] - e > 1e-9 || e - $h["qp_abs_err"] > 1e-9) bad = 1
      if ($h["qp_rel_err"] - e / a > 1e-9 || e / a - $h["qp_rel_err"] > 1e-9) bad = 1
      if ($h["unloading_abs_err"] - 0.05 > 1e-9 || 0.05 - $h["unloading_abs_err"] > 1e-9) bad = 1
      if ($h["seed"] != 7) bad = 1 }
    END { exit bad }' sp.csv
tr -d '\r' <"$out/table6.csv" >t6.csv
check "table6: per PGA, C once and B, A per speed (14 rows)" [ "$(($(wc -l <t6.csv) - 1))" -eq 14 ]
check "table6: C first, at 0 km/h" [ "$(sed -n 2p t6.csv | cut -d, -f6,7)" = "C,0" ]

# report.html
r=$out/report.html
check "report: warning threshold 50.0 gal" grep -q '<b>50.0 gal</b>' "$r"
check "report: the paper's 50 gal, El Centro" grep -q 'El Centro governing' "$r"
check "report: the paper's governing record as this campaign sees it" \
    grep -q 'Here its record elcentro-1940-ns (match: close) does not reach Q/P 0.20 up to 98.1 gal' "$r"
for t in 'Shinkansen' 'Mediterranean' 'Beijing'; do check "report: $t threshold listed" grep -q "$t" "$r"; done
check "report: published values 40, 65, 45 gal" \
    sh -c "grep -q '<td>40</td>' '$r' && grep -q '<td>65</td>' '$r' && grep -q '<td>45</td>' '$r'"
check "report: kobe named as a substitute" grep -q '1 substitute</b>, not the paper.s record: kobe-1995-kjma-kjm000' "$r"
check "report: offline (no script, no http)" sh -c "! grep -qi -e '<script' -e 'http:' -e 'https:' '$r'"
check "report: figures referenced relatively" grep -q '<img class="plot" src="fig_qp_vs_pga.svg"' "$r"

# deterministic, and nothing temporary left
mkdir first && cp "$out"/*.csv first/
rq reduce demo >/dev/null 2>&1
for f in peaks thresholds superposition table6; do
    check "$f.csv identical on a second reduce" cmp -s "first/$f.csv" "$out/$f.csv"
done
check "no temporaries left in results/demo" [ -z "$(find "$out" -name '*.tmp*')" ]
check "scratch directory removed" [ -z "$(ls tmp)" ]

# the same campaign named by its directories
rq reduce jobs/demo >/dev/null 2>&1
check "reduce jobs/demo (campaign directory)" [ $? -eq 0 ]
rq reduce results/demo >/dev/null 2>&1
check "reduce results/demo (results directory)" [ $? -eq 0 ]

# a level above the highest result failed: kobe's 0.25 (not reached up to 98.1 gal) may
# cross there, so it is "incomplete", not "not reached"; a failed job of another
# record changes nothing of kobe's
mkdir -p jobs/demo/queue/failed
printf 'model = 2d\nrecord = records/kobe-1995-kjma-kjm000.rec\npga_g = 0.12\n' >jobs/demo/queue/failed/j0000000000000f1.job
printf 'model = 2d\nrecord = records/other.rec\npga_g = 0.2\n' >jobs/demo/queue/failed/j0000000000000f2.job
rq reduce demo >reduce.out 2>reduce.err
check "reduce with failed jobs: exit 0, saying so" sh -c "[ $? -eq 0 ] && grep -q '2 jobs of demo failed' reduce.err"
tr -d '\r' <"$out/thresholds.csv" >thr2.csv
check "kobe's 0.25 is 'incomplete', the failed level named in its note" \
    grep -q '^record,2d,,records/kobe-1995-kjma-kjm000.rec,max_qp,0.25,incomplete,.*1 level above 98.07 gal failed or not done' thr2.csv
check "... its 0.20, reached at 90 gal, stays reached" \
    grep -q '^record,2d,,records/kobe-1995-kjma-kjm000.rec,max_qp,0.2,reached,90,' thr2.csv
check "... the report says incomplete" grep -q 'incomplete' "$out/report.html"
# a record whose every level failed keeps its rows (it was dropped, and the minimum over
# the others read as the warning threshold, with no word of it)
check "other.rec, whose one level failed: a record row, incomplete, saying why" \
    grep -q '^record,2d,,records/other.rec,max_qp,0.2,incomplete,.*all 1 level failed or not done' thr2.csv
check "... the warning threshold's row names it as one that may govern" \
    grep -q '^governing,2d,,.*,max_qp,0.2,reached,.*records/other.rec may govern: none of its 1 level has a result' thr2.csv
check "... the report's tables say no result, not '> nan'" \
    sh -c "grep -q 'no result: 1 level failed or not done' '$out/report.html' && ! grep -q '&gt; nan' '$out/report.html'"
check "... the Records table lists it, with no result" \
    grep -q '<td>records/other.rec</td>.*<td>no result (failed or not done)</td>' "$out/report.html"
check "... the summary counts it beside the curves" grep -q 'State C curves and 1 record without any result (failed or not done)' reduce.out
check "... and so does the summary line" \
    grep -q '^warning threshold (State C, Q/P 0.20): .* gal = .* g, governed by .* (records/other.rec may govern' reduce.out
check "a governing row not reached counts the levels run (the most of any record, not 0)" \
    sh -c "awk -F, '\$1 == \"governing\" && \$7 == \"not reached\" { n++; if (\$15 < 2) bad = 1 } END { exit bad || !n }' thr2.csv"
rm -r jobs/demo/queue/failed
done_testing
