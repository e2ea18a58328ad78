#!/bin/sh
# Vertical shaking (solver.h solver_keys_vertical, model2d.h ground_z): the 2D model
# under a horizontal and a vertical base motion together. Quasi-static check by hand: a
# steady vertical ground acceleration a_z changes every wheel load by a_z / g times the
# static load P (effective gravity g + a_z), so with vertical_ratio = 1 (a_z = a_y, in
# phase) the spread of the wheel loads (max P - min P) / Pbar grows by 2 a / g at the
# peaks of a one-cycle 0.02 Hz sine (the lean's change with the effective gravity adds
# on one wheel what it takes from the other); within 1 %. vertical = RECORD scales the
# vertical record by the horizontal's own factor; bad input: both keys, a ratio out of
# 0 ... 2, the key on the 3D model.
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
rq solve model=3d state=C record=sine:1:1 pga_g=0.05 vertical_ratio=1 >/dev/null 2>err
check "the 3D model has no vertical base motion: exit 2" [ $? -eq 2 ]
# the vertical manifest's content enters the job ID, as the record's does
mkdir -p jobs v
printf 'name = v\nfile = v.dat\nunits = g\ndt = 0.01\n' >v/v.rec
printf 'name = i\nmodel = 2d\nrecords = sine:1:1\npga_g = 0.05\nsolver.vertical = v/v.rec\n' >jobs/i.campaign
id1=$(rq plan --dry-run jobs/i.campaign 2>/dev/null | grep -o '^j[0-9a-f]*' | head -n 1)
printf 'name = v\nfile = v.dat\nunits = gal\ndt = 0.01\n' >v/v.rec
id2=$(rq plan --dry-run jobs/i.campaign 2>/dev/null | grep -o '^j[0-9a-f]*' | head -n 1)
check "another vertical manifest is another job (ID $id1, then $id2)" sh -c "[ -n '$id1' ] && [ -n '$id2' ] && [ '$id1' != '$id2' ]"
if [ -n "$RQ_SHARED" ]; then
    ln -s "$RQ_TOP/records" records
    out=$(RAILQUAKE_RECORDS="$RQ_SHARED" rq solve model=2d record=records/elcentro-1940-rsn6-180.rec \
        vertical=records/elcentro-1940-rsn6-up.rec pga_g=0.05 duration_s=5 2>&1)
    check "El Centro 180 + UP (NGA-West2 RSN6): runs" sh -c "echo '$out' | grep -q ',ok,'"
else
    ok "# SKIP ../shared/records not found (El Centro UP)"
fi
done_testing
