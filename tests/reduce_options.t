#!/bin/sh
# reduce options and cases: --help, --qp-limits / --unloading-limits, two parameter
# sets reduced separately, a campaign without State A/B (empty superposition table with
# a note), a record whose lowest level already reaches the limit.
. tests/lib.sh
. tests/reduce_data.sh
cd "$RQ_TMP" || exit 1
mkdir tmp
export TMPDIR="$RQ_TMP/tmp" RAILQUAKE_RECORDS="$RQ_TOP/records"

rq reduce --help >help.out 2>&1
check "--help exits 0" [ $? -eq 0 ]
check "--help names the outputs and options" \
    sh -c 'grep -q thresholds.csv help.out && grep -q -- --qp-limits help.out && grep -q -- --unloading-limits help.out'

rq_synthetic demo
rq reduce demo --qp-limits 0.3,0.25 --unloading-limits 0.5 >/dev/null 2>&1
check "custom limits: exit 0" [ $? -eq 0 ]
tr -d '\r' <results/demo/thresholds.csv >thr.csv
lims=$(awk -F, '$1 == "record" && ($5 == "max_qp" || $5 == "max_unloading") && $4 ~ /kobe/ { print $5 ":" $6 }' thr.csv | tr '\n' ' ')
check "custom limits: Q/P 0.2 (always), 0.25, 0.3 and dP/P 0.5" \
    [ "$lims" = "max_qp:0.2 max_qp:0.25 max_qp:0.3 max_unloading:0.5 " ]

# two parameter sets of one record: two curves, two warning thresholds
mkdir -p results/two/jobs jobs/two/queue/done
n=0
for p in rig crh; do
    for k in 1 2 3 4 5 6 7 8 9 10; do
        n=$((n + 1))
        id=$(printf 'j%015x' $n)
        set -- $(rq_level $k)
        slope=0.003
        [ $p = crh ] && slope=0.006
        qp=$(awk "BEGIN { printf \"%.10g\", $slope * $2 }")
        printf 'job_id,model,state,record,pga_g,pga_gal,speed_kmh,max_qp,max_unloading\r\n%s,2d,C,x.rec,%s,%s,0,%s,0\r\n' \
            "$id" "$1" "$2" "$qp" >results/two/jobs/$id.csv
        printf 'model = 2d\nparams = models/%s.params\n' $p >jobs/two/queue/done/$id.job
    done
done
rq reduce two >two.out 2>&1
check "two sets: exit 0" [ $? -eq 0 ]
tr -d '\r' <results/two/thresholds.csv >two.csv
w=$(awk -F, '$18 == "yes" { print $3 "=" $8 }' two.csv | sort | tr '\n' ' ')
check "two sets: a warning threshold each (0.2 / slope)" \
    awk -v w="$w" 'BEGIN { n = split(w, a, "[ =]"); exit !(a[1] == "models/crh.params" && a[2] - 0.2 / 0.006 < 1e-6 && 0.2 / 0.006 - a[2] < 1e-6 && a[3] == "models/rig.params" && a[4] - 0.2 / 0.003 < 1e-6 && 0.2 / 0.003 - a[4] < 1e-6) }'
check "two sets: peaks.csv has the params column" grep -q ',models/rig.params,' results/two/peaks.csv

# no State A or B: empty superposition table with a note
check "two sets: superposition.csv is the header alone" [ "$(wc -l <results/two/superposition.csv)" -eq 1 ]
check "two sets: table6.csv is the header alone" [ "$(wc -l <results/two/table6.csv)" -eq 1 ]
check "two sets: the report says why" grep -q 'The superposition table is empty: no State A' results/two/report.html
check "two sets: reduce says why" grep -q 'superposition: empty: no State A' two.out

# the lowest level already reaches the limit
mkdir -p results/low/jobs
for k in 1 2; do
    id=$(printf 'j%015x' $k)
    set -- $(rq_level $k)
    printf 'job_id,model,state,record,pga_g,pga_gal,speed_kmh,max_qp,max_unloading\r\n%s,2d,C,x.rec,%s,%s,0,0.5,0\r\n' \
        "$id" "$1" "$2" >results/low/jobs/$id.csv
done
rq reduce low >low.out 2>&1
check "at the lowest level: said so" grep -q 'at most 9.8 gal' low.out
check "at the lowest level: status in thresholds.csv" grep -q '^governing,2d,,x.rec,max_qp,0.2,at lowest level,9.80665,' results/low/thresholds.csv
# two tracks (solver.track = lumped, fe): A pairs only with the B and C of its own track
mkdir -p results/tr/jobs jobs/tr/queue/done
n=0
for t in lumped fe; do
    off=0
    [ $t = fe ] && off=1
    for st in C B A; do
        n=$((n + 1))
        id=$(printf 'j%015x' $n)
        case $st in
            C) rec=x.rec g=0.1 gal=98.0665 v=0 qp=$((1 + off)) seed="" ;;
            B) rec="" g="" gal="" v=300 qp=$((2 + 2 * off)) seed="seed = 1" ;;
            A) rec=x.rec g=0.1 gal=98.0665 v=300 qp=$((3 + 3 * off)) seed="seed = 1" ;;
        esac
        printf 'job_id,model,state,record,pga_g,pga_gal,speed_kmh,max_qp,max_unloading\r\n%s,3d,%s,%s,%s,%s,%s,0.%s,0\r\n' \
            "$id" $st "$rec" "$g" "$gal" $v $qp >results/tr/jobs/$id.csv
        printf 'model = 3d\nstate = %s\ntrack = %s\n%s\n' $st $t "$seed" >jobs/tr/queue/done/$id.job
    done
done
rq reduce tr >tr.out 2>&1
check "two tracks: exit 0" [ $? -eq 0 ]
tr -d '\r' <results/tr/superposition.csv >trs.csv
check "two tracks: one A, B, C set per track, each within its track (A = B + C exactly)" awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i; next }
    { n++; if ($h["qp_abs_err"] > 1e-12) bad = 1; seen[$h["options"]] = $h["qp_a"] }
    END { exit bad || n != 2 || seen["track=lumped"] != 0.3 || seen["track=fe"] != 0.6 }' trs.csv
tr -d '\r' <results/tr/table6.csv >trt.csv
check "two tracks: peaks.csv names each row's options (3 track=fe, 3 track=lumped)" \
    sh -c "[ \$(tr -d '\\r' <results/tr/peaks.csv | grep -c ',track=fe,') -eq 3 ] && [ \$(tr -d '\\r' <results/tr/peaks.csv | grep -c ',track=lumped,') -eq 3 ]"
check "two tracks: table6.csv has C, B, A per track, named in its options column" \
    sh -c "[ \$(grep -c ',track=fe\$' trt.csv) -eq 3 ] && [ \$(grep -c ',track=lumped\$' trt.csv) -eq 3 ]"
check "two tracks: the report's Table 6 names each track" \
    sh -c "grep -q '<td>track=fe</td>' results/tr/report.html && grep -q '<td>track=lumped</td>' results/tr/report.html"
check "two tracks: the superposition table's rows name their track" \
    sh -c "grep -Eq '( %|—)</td><td>track=fe</td></tr>' results/tr/report.html && grep -Eq '( %|—)</td><td>track=lumped</td></tr>' results/tr/report.html"
check "two tracks: the headline's two sets read apart (', track=fe' and ', track=lumped')" \
    sh -c "grep -q '<p class=\"verdict\">model 3d, parameters (the model&#39;s default), track=fe, State C at rest:' results/tr/report.html && grep -q '<p class=\"verdict\">model 3d, parameters (the model&#39;s default), track=lumped, State C at rest:' results/tr/report.html"
check "... and so do the summary's lines" \
    sh -c "grep -q 'warning threshold (State C, Q/P 0.20, track=fe)' tr.out && grep -q 'warning threshold (State C, Q/P 0.20, track=lumped)' tr.out"
# vertical shaking on A and C: B (no earthquake) carries no vertical option, yet is the B
# of both the A without and the A with it (the superposition check was empty)
mkdir -p results/vz/jobs jobs/vz/queue/done
n=100
for vr in "" "vertical_ratio = 0.5"; do
    for st in C B A; do
        [ $st = B ] && [ -n "$vr" ] && continue
        n=$((n + 1))
        id=$(printf 'j%015x' $n)
        case $st in
            C) rec=x.rec g=0.1 gal=98.0665 v=0 qp=1 seed="" ;;
            B) rec="" g="" gal="" v=300 qp=2 seed="seed = 1" ;;
            A) rec=x.rec g=0.1 gal=98.0665 v=300 qp=3 seed="seed = 1" ;;
        esac
        printf 'job_id,model,state,record,pga_g,pga_gal,speed_kmh,max_qp,max_unloading\r\n%s,3d,%s,%s,%s,%s,%s,0.%s,0\r\n' \
            "$id" $st "$rec" "$g" "$gal" $v $qp >results/vz/jobs/$id.csv
        v_line=$vr
        [ $st = B ] && v_line=""
        printf 'model = 3d\nstate = %s\n%s\n%s\n' $st "$v_line" "$seed" >jobs/vz/queue/done/$id.job
    done
done
rq reduce vz >vz.out 2>&1
check "vertical shaking: two A, B, C sets, the one B shared (not an empty check)" grep -q '^superposition: 2 A, B, C sets' vz.out
check "... the vertical set's row names its option" grep -q ',vertical_ratio=0.5' results/vz/superposition.csv

# a solver-option axis: one curve per option in the Q/P figure, named by its option
if command -v gnuplot >/dev/null 2>&1; then
    printf 'name = vo\nmodel = 2d\nrecords = sine:5:1\npga_g = 0.01:0.01:0.04\nsolver.vertical_ratio = 0, 0.5\n' >jobs/vo.campaign
    rq plan jobs/vo.campaign >/dev/null 2>&1 && rq run vo -q >/dev/null 2>&1 && rq reduce vo >/dev/null 2>&1
    check "an option axis: the figure's legend has one curve per option, each named once" \
        sh -c "[ \$(grep -o 'sine:5:1 (2d default, vertical_ratio=0)' results/vo/fig_qp_vs_pga.svg | wc -l) -ge 1 ] &&
               [ \$(grep -o 'sine:5:1 (2d default, vertical_ratio=0.5)' results/vo/fig_qp_vs_pga.svg | wc -l) -ge 1 ] &&
               [ \$(grep -o 'sine:5:1[^<]*' results/vo/fig_qp_vs_pga.svg | sort -u | wc -l) -eq 2 ]"
    check "the history figures' titles name each set's option (vertical_ratio=0, =0.5)" \
        sh -c "grep -q '2d, vertical_ratio=0: sine:5:1' results/vo/report.html && grep -q '2d, vertical_ratio=0.5: sine:5:1' results/vo/report.html"
    check "the report links every spreadsheet written (fragility.csv, limitcurve.csv)" \
        sh -c "grep -q '<a href=\"fragility.csv\">' results/vo/report.html && grep -q '<a href=\"limitcurve.csv\">' results/vo/report.html && [ -f results/vo/limitcurve.csv ]"
    # 48 curves (24 motions x 2 option values): beside the plot gnuplot drew 40 of their
    # key lines (and warned); below it in two columns, all of them (figure.h)
    recs=$(awk 'BEGIN { for (i = 0; i < 24; i++) printf "%s sine:5:%g", (i ? "," : ""), 0.5 + 0.05 * i }')
    printf 'name = kk\nmodel = test\nrecords = %s\npga_g = 0.01:0.01:0.03\nsolver.test_scatter = 0, 0.2\n' "$recs" >jobs/kk.campaign
    rq plan jobs/kk.campaign >/dev/null 2>&1 && rq run kk -q >/dev/null 2>&1 && rq reduce kk >kk.out 2>&1
    # each key line is a <text> and the curve's <title>: 2 x 48
    keys=$(grep -o '>sine:5:[0-9.]* (test default, test_scatter=0[.2]*)<' results/kk/fig_qp_vs_pga.svg | wc -l)
    check "48 curves: every one in the figure's key ($keys = 2 x 48), no gnuplot warning" \
        sh -c "[ $keys -eq 96 ] && ! grep -q 'difficulty fitting' kk.out"
    h=$(head -5 results/kk/fig_qp_vs_pga.svg | grep -o 'width="860" height="[0-9]*"' | head -1)
    check "... the figure taller for its key ($h), and the report's image as tall" \
        sh -c "[ -n '$h' ] && [ '$h' != 'width=\"860\" height=\"460\"' ] && grep -qF 'fig_qp_vs_pga.svg\" $h' results/kk/report.html"
else
    for i in 1 2 3 4 5; do ok "# SKIP gnuplot not found"; done
fi
done_testing
