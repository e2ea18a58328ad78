#!/bin/sh
# reduce_speeds.t — State C at several speeds (the 3D model: the train at rest and running
# on the smooth track under the earthquake) gives a threshold per speed, never one curve
# of the largest value at each level over the speeds, which crosses a limit where neither
# speed's own curve does.
#   0 km/h:   max_qp = 0.05 + 0.002 * gal  -> 0.20 at 75 gal exactly
#   300 km/h: max_qp = 0.199                -> 0.20 not reached
# The two merged would cross 0.20 between 68.6 gal (0.199) and 78.5 gal (0.207) at 69.9.
. tests/lib.sh
. tests/reduce_data.sh
cd "$RQ_TMP" || exit 1
mkdir tmp
export TMPDIR="$RQ_TMP/tmp"
rq_dir=results/sp/jobs rq_queue=jobs/sp/queue/done
mkdir -p "$rq_dir" "$rq_queue"
for k in 1 2 3 4 5 6 7 8 9 10; do
    set -- $(rq_level $k)
    rq_put 3d C records/elcentro-1940-ns.rec "$1" "$2" 0 "$(awk "BEGIN { print 0.05 + 0.002 * $2 }")" 0.1 1 1
    printf 'model = 3d\nstate = C\n' >"$rq_queue/$id.job"
    rq_put 3d C records/elcentro-1940-ns.rec "$1" "$2" 300 0.199 0.1 1 1
    printf 'model = 3d\nstate = C\n' >"$rq_queue/$id.job"
done
rq reduce sp >out 2>err
check "reduce: exit 0" [ $? -eq 0 ]
check "two State C curves, one per speed" grep -q "2 State C curves" out
col() { tr -d '\r' <results/sp/thresholds.csv | awk -F, -v want="$1" '
    NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    $h["row_type"] == "record" && $h["index"] == "max_qp" && $h["limit"] == "0.2" && $h["speed_kmh"] == want {
        printf "%s|%.1f\n", $h["status"], $h["pga_gal"] }'; }
check "thresholds.csv: at rest, Q/P 0.20 reached at 75.0 gal (its own curve)" [ "$(col 0)" = "reached|75.0" ]
check "... at 300 km/h not reached" [ "$(col 300 | cut -d'|' -f1)" = "not reached" ]
gov() { tr -d '\r' <results/sp/thresholds.csv | awk -F, -v want="$1" '
    NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    $h["row_type"] == "governing" && $h["index"] == "max_qp" && $h["limit"] == "0.2" && $h["speed_kmh"] == want {
        print $h["status"] "|" $h["warning_threshold"] }'; }
check "a governing row per speed: at rest reached, the warning threshold" [ "$(gov 0)" = "reached|yes" ]
check "... at 300 km/h: not reached, its own warning row" [ "$(gov 300)" = "not reached|yes" ]
check "no crossing at the merged curve's 69.9 gal anywhere" sh -c "! grep -q ',69\.88' results/sp/thresholds.csv"
check "the report names the speed of each set's thresholds" \
    sh -c "grep -q 'State C at 300 km/h' results/sp/report.html && grep -q 'State C at rest' results/sp/report.html"
# limit curves (sine motions) at two speeds: two sets, each named by its speed
rq_dir=results/lc/jobs rq_queue=jobs/lc/queue/done
mkdir -p "$rq_dir" "$rq_queue"
for k in 1 2 3 4 5; do
    set -- $(rq_level $k)
    rq_put 3d C sine:5:1 "$1" "$2" 0 "$(awk "BEGIN { print 0.005 * $2 }")" 0.1 1 1
    printf 'model = 3d\nstate = C\n' >"$rq_queue/$id.job"
    rq_put 3d C sine:5:1 "$1" "$2" 300 "$(awk "BEGIN { print 0.004 * $2 }")" 0.1 1 1
    printf 'model = 3d\nstate = C\n' >"$rq_queue/$id.job"
done
rq reduce lc >lc.out 2>&1
check "limit curves at 0 and 300 km/h: '2 sets of parameters and speed'" \
    grep -q "limitcurve.csv: [0-9]* points, 2 sets of parameters and speed" lc.out
check "... limitcurve.csv gives each point's speed (0 and 300)" \
    [ "$(tr -d '\r' <results/lc/limitcurve.csv | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next } { print $h["speed_kmh"] }' | sort -u | tr '\n' ' ')" = "0 300 " ]

# the bases table's "ours" at El Centro: the level nearest 0.1 g (Table 6's), here 0.1005 g
rq_dir=results/ec/jobs rq_queue=jobs/ec/queue/done
mkdir -p "$rq_dir" "$rq_queue"
rq_put 2d C records/elcentro-1940-ns.rec 0.0994 97.478 0 0.301 0.1 1 1
rq_put 2d C records/elcentro-1940-ns.rec 0.1005 98.557 0 0.312 0.1 1 1
rq reduce ec >/dev/null 2>&1
check "the bases table: El Centro at the level nearest 0.1 g (0.1005 g: Q/P 0.312), not an em dash" \
    sh -c "tr -d '\n' <results/ec/report.html | grep -o 'id=\"bases\".*' | grep -q 'ours: El Centro, the level nearest 0.1 g.*<td>0.312</td>'"

# superposition: an A is paired with the C of its record and PGA at rest, else at its own
# speed, never at a third one
rq_dir=results/tc/jobs rq_queue=jobs/tc/queue/done
mkdir -p "$rq_dir" "$rq_queue"
set -- $(rq_level 5)
rq_put 3d A records/elcentro-1940-ns.rec "$1" "$2" 300 0.4 0.3 1 1
rq_put 3d B "" 0 0 300 0.2 0.1 "" ""
rq_put 3d C records/elcentro-1940-ns.rec "$1" "$2" 100 0.1 0.1 1 1
printf 'model = 3d\nstate = C\n' >"$rq_queue/$id.job"
rq reduce tc >/dev/null 2>&1
check "A at 300 km/h, C only at 100 km/h: no pair" [ "$(tr -d '\r' <results/tc/superposition.csv | wc -l)" -eq 1 ]
rq_put 3d C records/elcentro-1940-ns.rec "$1" "$2" 300 0.15 0.1 1 1
printf 'model = 3d\nstate = C\n' >"$rq_queue/$id.job"
rq reduce tc >/dev/null 2>&1
check "... and a C at 300 km/h: paired with it (B + C = 0.35)" \
    sh -c "tr -d '\r' <results/tc/superposition.csv | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[\$i] = i; next } { n++; if (\$h[\"qp_b_plus_c\"] != 0.35) bad = 1 } END { exit bad || n != 1 }'"
rq_put 3d A records/elcentro-1940-ns.rec "$1" "$2" 200 0.4 0.3 1 1
rq reduce tc >/dev/null 2>&1
check "an A at 200 km/h without a B there: the report says it is in neither table" \
    grep -q "1 State A result has no B of its speed and seed or no C of its record and PGA: it is in neither table" results/tc/report.html
# the per-speed summary of the superposition over records, levels and seeds: C 0.1 at
# rest, B 0.2 at every speed and seed, so B + C = 0.3;
#   100 km/h: A 0.2 at both levels and all three seeds -> excess +50 %, no spread;
#   300 km/h: A 0.25 / 0.30 / 0.35 at 0.05 g and 0.40 thrice at 0.10 g -> excess
#   +20, 0, -14.3, -25, -25, -25 %: median -19.6 %, A above B + C in 4 of 6 sets;
#   spread (0.35 - 0.25) / 0.30 = 33.3 % and 0: median 16.7 %, largest 33.3 %.
rq_dir=results/ps/jobs rq_queue=jobs/ps/queue/done
mkdir -p "$rq_dir" "$rq_queue"
job() { printf 'model = 3d\nstate = %s\n%s' "$1" "${2:+seed = $2
}" >"$rq_queue/$id.job"; }
for k in 5 10; do
    set -- $(rq_level $k)
    rq_put 3d C records/elcentro-1940-ns.rec "$1" "$2" 0 0.1 0.1 1 1; job C
    for s in 1 2 3; do
        rq_put 3d A records/elcentro-1940-ns.rec "$1" "$2" 100 0.2 0.1 1 1; job A $s
        case $k.$s in 5.1) a=0.25 ;; 5.2) a=0.30 ;; 5.3) a=0.35 ;; *) a=0.40 ;; esac
        rq_put 3d A records/elcentro-1940-ns.rec "$1" "$2" 300 $a 0.1 1 1; job A $s
    done
done
for v in 100 300; do
    for s in 1 2 3; do
        rq_put 3d B "" 0 0 $v 0.2 0.1 "" ""; job B $s
    done
done
rq reduce ps >ps.out 2>&1
check "reduce: 12 A, B, C sets" grep -q "superposition: 12 A, B, C sets" ps.out
check "per speed: 100 km/h +50 % over 6 sets, A above in 0, no spread over 2 points" \
    grep -q "^  100 km/h: B + C - A of max Q/P +50.0 % of A (median; +50.0 to +50.0 %) over 6 sets, A above B + C in 0; A from seed to seed 0.0 % of its mean (median; at most 0.0 %) over 2 points" ps.out
check "... 300 km/h: median -19.6 % (-25 to +20 %), A above in 4, spread 16.7 % (at most 33.3 %)" \
    grep -q "^  300 km/h: B + C - A of max Q/P -19.6 % of A (median; -25.0 to +20.0 %) over 6 sets, A above B + C in 4; A from seed to seed 16.7 % of its mean (median; at most 33.3 %) over 2 points" ps.out
check "the report's per-speed table gives the same row" \
    sh -c "tr -d '\n' <results/ps/report.html | grep -q '<tr><td>300</td><td>6</td><td>-19.6 %</td><td>-25.0 %</td><td>+20.0 %</td><td>4</td><td>2</td><td>16.7 %</td><td>33.3 %</td>'"
check "table6.csv: A at 300 km/h, 0.05 g: the largest of its 3 runs 0.35, the least 0.25" \
    [ "$(tr -d '\r' <results/ps/table6.csv | awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
        $h["state"] == "A" && $h["speed_kmh"] == 300 && $h["pga_g"] == 0.05 { print $h["max_qp"] "|" $h["min_qp"] "|" $h["runs"] }')" = "0.35|0.25|3" ]
check "the report's Table 6 (0.1 g) gives the least of A's 3 runs, and a dash for C's one run" \
    sh -c "tr -d '\n' <results/ps/report.html | grep -q '<td>A</td><td>300</td><td>0.400</td><td>0.100</td><td>0&ndash;0.92</td><td>0&ndash;0.99</td><td>3</td><td>0.400</td><td>0.100</td>' &&
           tr -d '\n' <results/ps/report.html | grep -q '<td>C</td><td>0</td><td>0.100</td><td>0.100</td><td>0&ndash;0.33</td><td>0&ndash;0.85</td><td>1</td><td>—</td><td>—</td>'"
done_testing
