#!/bin/sh
# Vertical shaking (solver.h solver_keys_vertical, model2d.h and model3d.h ground_z): the
# 2D model under a horizontal and a vertical base motion together (the 3D model's hand
# checks and its comparison with the 2D model: tests/test_model3d_vertical.c, here its
# keys). Quasi-static check by hand: a
# steady vertical ground acceleration a_z changes every wheel load by a_z / g times the
# static load P (effective gravity g + a_z), so with vertical_ratio = 1 (a_z = a_y, in
# phase) the spread of the wheel loads (max P - min P) / Pbar grows by 2 a / g at the
# peaks of a one-cycle 0.02 Hz sine (the lean's change with the effective gravity adds
# on one wheel what it takes from the other); within 1 %. vertical = RECORD scales the
# vertical record by the horizontal's own factor; bad input on both models, before any
# work: both keys, a ratio out of 0 ... 2, a campaign's vertical manifest that cannot be
# read.
. tests/lib.sh
cd "$RQ_TMP" || exit 1
ln -s "$RQ_TOP/models" models
spread() {
    rq solve model=2d record=sine:1:0.02 pga_g=0.05 "$@" 2>/dev/null |
        awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i }
                 NR == 2 { print ($h["max_p_kn"] - $h["min_p_kn"]) / $h["static_p_kn"] }'
}
s0=$(spread)
s1=$(spread vertical_ratio=1)
s23=$(spread vertical_ratio=0.667)
note "wheel-load spread at 0.05 g, 0.02 Hz: $s0 alone, $s1 with vertical_ratio 1, $s23 with 2/3 (hand: + 0.1, + 0.0667)"
check "vertical_ratio = 1: the spread grows by 2 a / g = 0.1 within 1 %" \
    awk -v a="$s0" -v b="$s1" 'BEGIN { d = (b - a) / 0.1 - 1; exit !(a != "" && b != "" && d < 0.01 && d > -0.01) }'
check "vertical_ratio = 0.667: by 0.0667 within 1 %" \
    awk -v a="$s0" -v b="$s23" 'BEGIN { d = (b - a) / 0.0667 - 1; exit !(a != "" && b != "" && d < 0.01 && d > -0.01) }'
check "vertical_ratio = 0 and vertical = none: the horizontal run, byte for byte" \
    sh -c "[ '$(spread vertical_ratio=0)' = '$s0' ] && [ '$(spread vertical=none)' = '$s0' ]"
check "vertical = the same sine as a record: the same run as vertical_ratio = 1" [ "$(spread vertical=sine:1:0.02)" = "$s1" ]
rq solve model=2d record=sine:1:0.02 pga_g=0.05 vertical=sine:1:0.02 vertical_ratio=1 >/dev/null 2>err
check "vertical and vertical_ratio: exit 2" [ $? -eq 2 ]
rq solve model=2d record=sine:1:0.02 pga_g=0.05 vertical_ratio=2.5 >/dev/null 2>err
check "vertical_ratio = 2.5: exit 2" [ $? -eq 2 ]
rq solve model=3d state=C record=sine:1:1 pga_g=0.05 vertical=sine:1:1 vertical_ratio=1 >/dev/null 2>err
check "3D: vertical and vertical_ratio: exit 2" [ $? -eq 2 ]
rq solve model=3d state=C record=sine:1:1 pga_g=0.05 vertical_ratio=2.5 >/dev/null 2>err
check "3D: vertical_ratio = 2.5: exit 2" [ $? -eq 2 ]
# the 3D model at rest on a 1 s sine: the vertical changes the wheel loads, its absence
# (ratio 0, none) is the horizontal run byte for byte, a vertical record the same as the ratio
p3d() {
    rq solve model=3d state=C speed_kmh=0 record=sine:1:1 pga_g=0.05 "$@" 2>/dev/null |
        awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) h[$i] = i }
                 NR == 2 { print $h["max_qp"], $h["max_unloading"], $h["max_p_kn"], $h["min_p_kn"] }'
}
h3=$(p3d)
v3=$(p3d vertical_ratio=1)
note "3D at rest, 1 Hz sine at 0.05 g (max Q/P, dP/P, max P, min P): $h3 alone, $v3 with vertical_ratio 1"
check "3D: vertical_ratio = 1 changes the wheel loads" sh -c "[ -n '$h3' ] && [ -n '$v3' ] && [ '$h3' != '$v3' ]"
check "3D: vertical_ratio = 0 and vertical = none: the horizontal run" \
    sh -c "[ '$(p3d vertical_ratio=0)' = '$h3' ] && [ '$(p3d vertical=none)' = '$h3' ]"
# the same motion, scaled after (factor x record) rather than before the interpolation:
# equal to rounding, which moves CVODE's steps, so within 0.1 %
r3=$(p3d vertical=sine:1:1)
check "3D: vertical = the same sine as a record: vertical_ratio = 1's run within 0.1 % ($r3)" \
    awk -v a="$v3" -v b="$r3" 'BEGIN { n = split(a, x, " "); if (split(b, y, " ") != n || n != 4) exit 1
        for (i = 1; i <= n; i++) { d = (x[i] - y[i]) / x[i]; if (d > 1e-3 || d < -1e-3) exit 1 } }'
# the vertical manifest's content enters the job ID, as the record's does
mkdir -p jobs v
printf '0\n0.01\n-0.01\n0\n' >v/v.dat   # plan reads the motion as the run would
printf 'name = v\nfile = v.dat\nunits = g\ndt = 0.01\n' >v/v.rec
printf 'name = i\nmodel = 2d\nrecords = sine:1:1\npga_g = 0.05\nsolver.vertical = v/v.rec\n' >jobs/i.campaign
id1=$(rq plan --dry-run jobs/i.campaign 2>/dev/null | grep -o '^j[0-9a-f]*' | head -n 1)
printf 'name = v\nfile = v.dat\nunits = gal\ndt = 0.01\n' >v/v.rec
id2=$(rq plan --dry-run jobs/i.campaign 2>/dev/null | grep -o '^j[0-9a-f]*' | head -n 1)
check "another vertical manifest is another job (ID $id1, then $id2)" sh -c "[ -n '$id1' ] && [ -n '$id2' ] && [ '$id1' != '$id2' ]"
for m in 2d 3d; do
    printf 'name = m\nmodel = %s\nrecords = sine:1:1\npga_g = 0.05\nsolver.vertical = none, v/missing.rec\n' $m >jobs/m.campaign
    rq plan --dry-run jobs/m.campaign >/dev/null 2>err
    check "model $m: a vertical manifest that cannot be read: plan exits 2 naming its line" \
        sh -c "[ $? -eq 2 ] && grep -q 'jobs/m.campaign:5:.*v/missing.rec' err"
done
if [ -n "$RQ_SHARED" ]; then
    ln -s "$RQ_TOP/records" records
    out=$(RAILQUAKE_RECORDS="$RQ_SHARED" rq solve model=2d record=records/elcentro-1940-rsn6-180.rec \
        vertical=records/elcentro-1940-rsn6-up.rec pga_g=0.05 duration_s=5 2>&1)
    check "El Centro 180 + UP (NGA-West2 RSN6): runs" sh -c "echo '$out' | grep -q ',ok,'"
    out=$(RAILQUAKE_RECORDS="$RQ_SHARED" rq solve model=3d state=C speed_kmh=0 record=records/elcentro-1940-rsn6-180.rec \
        vertical=records/elcentro-1940-rsn6-up.rec pga_g=0.05 duration_s=5 2>&1)
    check "El Centro 180 + UP on the 3D model: runs" sh -c "echo '$out' | grep -q ',ok,'"
else
    ok "# SKIP ../shared/records not found (El Centro UP)"
fi
done_testing
