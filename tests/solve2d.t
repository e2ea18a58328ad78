#!/bin/sh
# solve2d.t — the 2D model through the CLI: a peaks row with finite indices, the
# static wheel load, bad keys and parameters rejected with FILE:LINE and exit 2; a
# numerical blow-up is a failed run (exit 1, "diverged", no peaks row), a physical
# derailment (derailment.h) a result (exit 0, status derailed).
. "$RQ_TOP/tests/lib.sh"
cd "$RQ_TOP" || exit 1
col() { # col NAME FILE: the value of column NAME in the one-row CSV
    awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) { h = $i; gsub(/\r/, "", h); if (h == name) c = i } }
        NR == 2 { v = $c; gsub(/\r/, "", v); print v }' "$2"
}
out=$RQ_TMP/sine.csv
rq solve model=2d state=C record=sine:5:2 pga_g=0.05 >"$out" 2>"$RQ_TMP/err"
check "solve sine:5:2 at 0.05 g exits 0" test $? -eq 0
qp=$(col max_qp "$out")
check "max_qp is a finite number ($qp)" awk -v v="$qp" 'BEGIN { exit !(v + 0 > 0.005 && v + 0 < 1.2) }'
check "status ok" test "$(col status "$out")" = ok
check "no wheel lifted: max_lift_mm 0 and no time of it (an empty cell, not t = 0)" \
    test "$(col max_lift_mm "$out"),$(col t_max_lift_s "$out")" = "0,"
p=$(col static_p_kn "$out")
# crh-2d: (15030 + 3890 + 2 x 1755) kg x g / 4 wheels
check "static wheel load is a quarter of the weight ($p kN)" \
    awk -v v="$p" 'BEGIN { w = (15030 + 3890 + 2 * 1755) * 9.80665 / 4 / 1000; d = v - w; exit !(d < 1e-6 * w && -d < 1e-6 * w) }'
rq solve model=2d record=sine:5:2 pga_g=0.05 integrator=rk4 >/dev/null 2>"$RQ_TMP/err"
check "integrator=rk4 is bad input (exit 2)" test $? -eq 2
check "... and the message names the key" grep -q "integrator 'rk4'" "$RQ_TMP/err"
rq solve model=2d record=sine:5:2 pga_g=0.05 fricton=off >/dev/null 2>"$RQ_TMP/err"
check "a misspelt key is bad input" test $? -eq 2
sed 's/^car_body_mass_kg = 15030/car_body_mass_kg = -1/' models/crh-2d.params >"$RQ_TMP/bad.params"
rq solve model=2d record=sine:5:2 pga_g=0.05 params="$RQ_TMP/bad.params" >/dev/null 2>"$RQ_TMP/err"
check "a negative mass is bad input" test $? -eq 2
check "... naming FILE:LINE" grep -q "bad.params:[0-9]*: error: car_body_mass_kg" "$RQ_TMP/err"
rq solve model=2d pga_g=0.05 >/dev/null 2>"$RQ_TMP/err"
check "no record is bad input" test $? -eq 2
rq solve --history "$RQ_TMP/h.csv" model=2d record=sine:2:2 pga_g=0.05 >/dev/null 2>&1
check "--history writes a time history" test -s "$RQ_TMP/h.csv"
check "... with a header naming the DOF and the wheel forces" \
    sh -c "head -1 '$RQ_TMP/h.csv' | grep -q 'car_y_m.*q_l_kn.*p_r_kn'"
rows=$(wc -l <"$RQ_TMP/h.csv")
check "... one row per 5 ms over 1 s plus the header ($rows lines)" test "$rows" -eq 202
# Zhai's explicit method beyond its stability limit: past 1e-4 s the step is refused as
# bad input before any work; at 1e-4 s the flange contact of sine:3:2 at 0.4 g (CVODE and
# Zhai at 2e-5 s agree: max Q/P 1.21, lift 0.5 mm) makes it blow up: a failed run, where
# it was once a result (max Q/P 86, lift 33 mm, exit 0)
for dt in 3e-4 4e-4; do
    rq solve model=2d record=sine:5:2 pga_g=0.1 integrator=zhai dt_s=$dt >/dev/null 2>"$RQ_TMP/err"
    check "Zhai at dt_s=$dt: refused as bad input (exit 2)" test $? -eq 2
done
rq solve model=2d record=sine:3:2 pga_g=0.4 integrator=zhai dt_s=1e-4 >"$RQ_TMP/z.csv" 2>"$RQ_TMP/err"
check "Zhai at dt_s=1e-4 on sine:3:2 at 0.4 g blows up: a failed run (exit 1)" test $? -eq 1
check "... reported as diverged" grep -q "diverged" "$RQ_TMP/err"
check "... with no peaks row" test ! -s "$RQ_TMP/z.csv"
# sine:3:1 at 0.8 g rocks the vehicle until a wheel lifts by the flange height (28 mm)
rq solve model=2d record=sine:3:1 pga_g=0.8 >"$RQ_TMP/d.csv" 2>"$RQ_TMP/err"
check "sine:3:1 at 0.8 g: a derailment is a result (exit 0)" test $? -eq 0
check "... with status derailed" test "$(col status "$RQ_TMP/d.csv")" = derailed
lift=$(col max_lift_mm "$RQ_TMP/d.csv")
check "... at a wheel lift of the flange height ($lift mm >= 28)" \
    awk -v v="$lift" 'BEGIN { exit !(v + 0 >= 28.0 && v + 0 < 30) }'
# relative_roll (contact.h): a word outside the set is bad input naming the key. exact
# (the default) searches the rolled gap profiles; at the El Centro threshold the rails
# roll 4-6 mrad relative to the wheelset, where the first order misses the gauge-shoulder
# contact (81 um of gap at 3 mrad): a run with first_order stops with exit 1 once a wheel
# rolls beyond its 1 mrad (CONTACT_FIRST_ORDER_MAX_RAD) instead of giving that answer.
rq solve model=2d record=sine:5:2 pga_g=0.05 relative_roll=second_order >/dev/null 2>"$RQ_TMP/err"
check "relative_roll=second_order is bad input (exit 2)" test $? -eq 2
check "... and the message names the key" grep -q "relative_roll" "$RQ_TMP/err"
rq solve model=2d record=records/elcentro-1940-ns.rec pga_g=0.155 relative_roll=first_order >"$RQ_TMP/fo.csv" 2>"$RQ_TMP/err"
check "El Centro 0.155 g, relative_roll=first_order: the run fails (exit 1)" test $? -eq 1
check "... saying the wheel rolled beyond the first order and what to use" \
    grep -q "beyond the 1.0 mrad where relative_roll = first_order holds.*use relative_roll = exact" "$RQ_TMP/err"
rq solve model=2d record=records/elcentro-1940-ns.rec pga_g=0.155 >"$RQ_TMP/ex.csv" 2>"$RQ_TMP/err"
ex=$(col max_qp_005 "$RQ_TMP/ex.csv")
check "El Centro 0.155 g at the defaults (exact): the 0.05 s Q/P $ex (0.1754 when measured; first order 0.153)" \
    awk -v b="$ex" 'BEGIN { exit !(b + 0 > 0.170 && b + 0 < 0.181) }'
# exact's passages between valleys are sharp: at the first order's tolerances the rig's
# flange contact left a raw spike (El Centro 0.06 g: max Q/P 0.375 against 0.126 at rtol
# 1e-7 / atol 5e-9, its defaults under exact)
rq solve model=2d params=models/rig-2d.params record=records/elcentro-1940-ns.rec pga_g=0.06 relative_roll=exact >"$RQ_TMP/rig.csv" 2>"$RQ_TMP/err"
rig=$(col max_qp "$RQ_TMP/rig.csv")
check "rig-2d, El Centro 0.06 g, relative_roll=exact: no spike at the default tolerances (max Q/P $rig)" \
    awk -v v="$rig" 'BEGIN { exit !(v + 0 > 0.1 && v + 0 < 0.15) }'
# a flange contact resting on the root's plateau at the flange-zone angle (crh-2d, 1.12 Hz
# sine, 0.32 g, t = 0.74-0.75 s: 117 kN of lateral force, the rail rolled 45 mrad): when
# its point crossed that angle between two Newton iterations the tangential force jumped
# from one bristle's to the other's, and CVODE took 264,000 steps of 1e-8 s and 244,000
# Jacobians for 0.1 s (43 s of CPU for the job): now the bristles share the load across
# the angle (contact_zone_share)
c=$RQ_TMP/plateau.csv
timeout 120 "$RQ_BIN" solve model=2d record=sine:5:1.12 pga_g=0.32 tail_s=3 duration_s=0.8 >"$c" 2>"$RQ_TMP/err"
check "flange contact on the root's plateau (crh-2d, 0.32 g, 1.12 Hz, 0.8 s): exit 0 in $(col steps "$c") steps (267,365 before), $(col jac_evals "$c") Jacobians (244,839)" \
    awk -v s="$(col steps "$c")" -v j="$(col jac_evals "$c")" 'BEGIN { exit !(s > 0 && s < 100000 && j < 60000) }'
done_testing
