#!/bin/sh
# Running-safety limit curves (limitcurve.h) at their quasi-static end: a limit-curve
# campaign of one frequency, the rig (rig-2d) without its gib (bump_stop = none) under a
# one-cycle 0.1 Hz sine (its first mode is the car body's sway at 1.59 Hz, so the motion
# is quasi-static: dynamic amplification 1/(1 - (0.1/1.59)^2) - 1 = 0.4 %), planned, run,
# and refined (reduce --refine --refine-tol 1% --refine-bases max_unloading,max_lift_mm)
# to the amplitude at which dP/P reaches 0.6 and the wheel lift 25 mm (a derailed run
# reaches every limit). Both against the hand formula of the overturning moment below,
# within 8 % and 5 %: dP/P = k A / g, so dP/P = 0.6 at 0.6 g / k, and the wheel leaves the rail
# (the vehicle overturns: under a steady force the restoring moment only falls as it
# rolls over the outer rail) at dP/P = 1, A = g / k. limitcurve.csv's displacement is
# A / (2 pi f)^2.
. tests/lib.sh
cd "$RQ_TMP" || exit 1
mkdir jobs tmp
export TMPDIR="$RQ_TMP/tmp"
ln -s "$RQ_TOP/models" models
cat >jobs/q.campaign <<'EOF2'
name = q
model = 2d
params = models/rig-2d.params
records = sine:1:0.1
pga_g = 0.1:0.1:0.8
states = C
solver.bump_stop = none
EOF2
rq plan jobs/q.campaign >/dev/null && rq run q -j 2 --quiet >/dev/null 2>&1
check "plan and run: 8 levels" [ "$(ls results/q/jobs | wc -l)" -eq 8 ]
rq reduce q --qp-limits 0.2 --unloading-limits 0.6 --lift-limits 25 --refine --refine-tol 1% \
    --refine-bases max_unloading,max_lift_mm -j 2 --quiet >reduce.out 2>reduce.err
check "reduce --refine: exit 0" [ $? -eq 0 ]
check "limitcurve.csv written" [ -f results/q/limitcurve.csv ]
tr -d '\r' <results/q/limitcurve.csv >lc.csv

# The hand formula (tests/test_solve2d.c, the quasi-static check, for the rig): the
# vehicle under a steady lateral acceleration A on stuck wheels, each spring carrying
# its preload in its seat's frame: secondary (K2 spring nests) shear
# d_s = m_c (A - g phi_b) / (2 k_sy), primary shear d_p = (m_c + m_b) A / (2 n_w k_py),
# car body and bogie roll in equilibrium with gravity (K_s, K_p the roll stiffnesses
# less m g h of the raised masses), the centres of mass aside by y_b and y_c; the rails
# carry M = A (m_c h_c + m_b h_b + n_w m_w r0) + g (m_c y_c + m_b y_b), so
# Delta P = M / (2 b0 n_w) per real wheel, Pbar = (m_c + m_b + n_w m_w) g / (2 n_w),
# b0 = back_to_back / 2 + tape_to_back.
p() { sed -n "s/^$1 *= *\([^ #]*\).*/\1/p" models/rig-2d.params; }
k=$(awk -v mc="$(p car_body_mass_kg)" -v mb="$(p bogie_mass_kg)" -v mw1="$(p wheelset_mass_kg)" \
    -v nw="$(p wheelsets_per_section)" -v hc="$(p car_body_cg_height_m)" \
    -v hb="$(p bogie_cg_height_m)" -v hs="$(p secondary_height_m)" -v hp="$(p primary_height_m)" \
    -v r0="$(p wheel_radius_m)" -v bs="$(p secondary_semi_spacing_m)" \
    -v bp="$(p primary_semi_spacing_m)" -v ksy="$(p secondary_lateral_stiffness_n_per_m)" \
    -v ksz="$(p secondary_vertical_stiffness_n_per_m)" -v kpy1="$(p primary_lateral_stiffness_n_per_m)" \
    -v kpz="$(p primary_vertical_stiffness_n_per_m)" -v btb="$(p wheel_back_to_back_m)" \
    -v ttb="$(p tape_to_back_m)" 'BEGIN {
    g = 9.80665; a = g; mw = nw * mw1; kpy = nw * kpy1; b0 = btb / 2 + ttb
    ks = 2 * ksz * bs * bs; kp = 2 * nw * kpz * bp * bp; cs = mc * mc * g / (2 * ksy)
    k11 = ks - mc * g * (hc - hs); k12 = -ks
    k22 = ks + kp - g * (mc * (hs - hb) + (mc + mb) * (hb - hp)) - cs * g
    r1 = -a * mc * (hc - hs); r2 = -a * (mc * (hs - hp) + mb * (hb - hp)) - cs * a
    det = k11 * k22 - k12 * k12
    phc = (r1 * k22 - k12 * r2) / det; phb = (k11 * r2 - k12 * r1) / det
    ds = mc * (a - g * phb) / (2 * ksy); dp = (mc + mb) * a / (2 * kpy)
    yb = dp - (hb - hp) * phb; yc = yb + ds - (hs - hb) * phb - (hc - hs) * phc
    m = a * (mc * hc + mb * hb + mw * r0) + g * (mc * yc + mb * yb)
    pbar = (mc + mb + mw) * g / (2 * nw)
    printf "%.6f\n", m / (2 * b0 * nw) / pbar }')
diag "hand formula: dP/P = $k A/g: dP/P 0.6 at $(awk -v k="$k" 'BEGIN { printf "%.1f", 0.6 * 980.665 / k }') gal, overturning at $(awk -v k="$k" 'BEGIN { printf "%.1f", 980.665 / k }') gal"
# amplitude (gal) of a basis and limit in limitcurve.csv
amp() { awk -F, -v ix="$1" -v l="$2" '$4 == ix && $5 == l && $10 == "reached" { print $11 }' lc.csv; }
# The formula is linear in A: at 0.37 g the car body rolls ~8 times its 0.05 g lean and the
# loaded contact moves across the tread, which it leaves out. Under the exact relative
# roll (solver-8) the campaign gives 369.2 and 636.8 gal (-6.5 %, -3.2 %); on rails that
# neither roll nor give the relative roll is 0.34 mrad and the first order and the exact
# roll agree (dP/P 0.5926 / 0.5928 at 0.37 g), so the gap is the formula's, not the
# geometry's; under the first-order roll the flexible rails happened to land within 3 %
# (385.5 gal). The small-amplitude formula is checked within 3 % at 0.05 g
# (tests/test_solve2d.c, 0.1 %).
near() { awk -v x="$1" -v h="$2" -v t="$3" 'BEGIN { d = (x - h) / h; exit !(x != "" && d < t && d > -t) }'; }
a06=$(amp max_unloading 0.6)
alift=$(amp max_lift_mm 25)
h06=$(awk -v k="$k" 'BEGIN { print 0.6 * 980.665 / k }')
hover=$(awk -v k="$k" 'BEGIN { print 980.665 / k }')
note "quasi-static end (rig-2d, no gib, 0.1 Hz): dP/P 0.6 at $a06 gal (hand $h06), lift 25 mm at $alift gal (hand overturning $hover)"
check "dP/P 0.6: the curve's amplitude within 8 % of the hand formula ($a06 / $h06 gal)" near "$a06" "$h06" 0.08
check "lift 25 mm: within 5 % of the quasi-static overturning limit ($alift / $hover gal)" near "$alift" "$hover" 0.05
check "the brackets are within 1 % (refined)" \
    awk -F, '($4 == "max_unloading" || $4 == "max_lift_mm") { n++; if ($15 - $14 > 0.01 * $15) bad = 1 } END { exit bad || n != 2 }' lc.csv
check "displacement = A / (2 pi f)^2 in mm, period = 1 / f" \
    awk -F, 'NR > 1 && $10 == "reached" { n++; w = 2 * 3.14159265358979 * $8; d = 10 * $11 / (w * w); if ((d - $13) / d > 1e-6 || (d - $13) / d < -1e-6 || $9 != 10) bad = 1 } END { exit bad || n < 2 }' lc.csv
check "the report has the limit-curve section" grep -q 'id="limitcurve"' results/q/report.html
if command -v gnuplot >/dev/null 2>&1; then
    check "fig_limitcurve.svg drawn" grep -q '<svg' results/q/fig_limitcurve.svg
fi
rq reduce q --refine-tol 0% >/dev/null 2>bad.err
check "--refine-tol 0%: bad input, exit 2" [ $? -eq 2 ]
rq reduce q --refine-bases max_qp,max_qp >/dev/null 2>&1
check "--refine-bases with a basis twice: exit 2" [ $? -eq 2 ]
done_testing
