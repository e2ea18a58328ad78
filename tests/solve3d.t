#!/bin/sh
# solve3d.t — the 3D model through the CLI: a State B peaks row with the static wheel
# load of weight / 8, bad keys and parameters rejected with FILE:LINE and exit 2, a
# blow-up failing as diverged (exit 1), never derailed.
. "$RQ_TOP/tests/lib.sh"
cd "$RQ_TOP" || exit 1
col() { # col NAME FILE: the value of column NAME in the one-row CSV
    awk -F, -v name="$1" 'NR == 1 { for (i = 1; i <= NF; i++) { h = $i; gsub(/\r/, "", h); if (h == name) c = i } }
        NR == 2 { v = $c; gsub(/\r/, "", v); print v }' "$2"
}
out=$RQ_TMP/b.csv
rq solve model=3d state=B speed_kmh=300 seed=3 duration_s=1 >"$out" 2>"$RQ_TMP/err"
check "State B at 300 km/h for 1 s exits 0" test $? -eq 0
p=$(col static_p_kn "$out")
check "static wheel load is an eighth of the weight ($p kN)" \
    awk -v v="$p" 'BEGIN { w = (30060 + 2 * 3890 + 4 * 1755) * 9.80665 / 8 / 1000; d = v - w; exit !(d < 1e-6 * w && -d < 1e-6 * w) }'
m2=$(col max_qp_2m "$out"); qp=$(col max_qp "$out")
check "the 2 m running mean ($m2) is below the raw peak ($qp)" awk -v a="$m2" -v b="$qp" 'BEGIN { exit !(a + 0 > 0 && a + 0 <= b + 0) }'
rq solve model=3d state=B speed_kmh=300 duration_s=1 >"$RQ_TMP/b2.csv" 2>"$RQ_TMP/err"
rq solve model=3d state=B speed_kmh=300 duration_s=1 seed=4 >"$RQ_TMP/b3.csv" 2>>"$RQ_TMP/err"
check "another seed, another irregular track" test "$(col max_qp "$RQ_TMP/b2.csv")" != "$(col max_qp "$RQ_TMP/b3.csv")"
# the class-6 sample at the paper's +-4 mm by default (sample_peak_mm of the spectrum
# file); none gives the spectrum's own sample (peaks ~9 mm); a bad value names FILE:LINE
rq solve --reproducible model=3d state=B speed_kmh=100 seed=3 duration_s=1 >"$RQ_TMP/p0.csv" 2>"$RQ_TMP/err"
rq solve --reproducible model=3d state=B speed_kmh=100 seed=3 duration_s=1 irregularity_peak_mm=4 >"$RQ_TMP/p4.csv" 2>>"$RQ_TMP/err"
rq solve --reproducible model=3d state=B speed_kmh=100 seed=3 duration_s=1 irregularity_peak_mm=none >"$RQ_TMP/pn.csv" 2>>"$RQ_TMP/err"
check "the default irregularity is the one scaled to 4 mm (max Q/P $(col max_qp "$RQ_TMP/p0.csv"))" \
    test "$(col max_qp "$RQ_TMP/p0.csv")" = "$(col max_qp "$RQ_TMP/p4.csv")"
check "... and irregularity_peak_mm=none the larger unscaled sample ($(col max_rel_lat_mm "$RQ_TMP/pn.csv") mm against $(col max_rel_lat_mm "$RQ_TMP/p0.csv"))" \
    awk -v a="$(col max_rel_lat_mm "$RQ_TMP/pn.csv")" -v b="$(col max_rel_lat_mm "$RQ_TMP/p0.csv")" 'BEGIN { exit !(a > 1.2 * b) }'
sed 's/^sample_peak_mm = 4/sample_peak_mm = -4/' models/irregularity-class6.params >"$RQ_TMP/irr.params"
rq solve model=3d state=B speed_kmh=100 duration_s=1 irregularity_params="$RQ_TMP/irr.params" >/dev/null 2>"$RQ_TMP/err"
check "sample_peak_mm = -4 is bad input (exit 2)" test $? -eq 2
check "... naming FILE:LINE" grep -q "irr.params:[0-9]*: .*sample_peak_mm" "$RQ_TMP/err"
rq solve model=3d state=A speed_kmh=300 >/dev/null 2>"$RQ_TMP/err"
check "State A without a record is bad input (exit 2)" test $? -eq 2
rq solve model=3d state=B speed_kmh=300 duration_s=1 track=flexible >/dev/null 2>"$RQ_TMP/err"
check "track=flexible is bad input" test $? -eq 2
check "... and the message names the tracks there are" grep -q "expected rigid, lumped or fe" "$RQ_TMP/err"
rq solve model=3d state=B track_length_m=100 >/dev/null 2>"$RQ_TMP/err"
check "a track length at rest is bad input" test $? -eq 2
sed 's/^wheelset_mass_kg = 1755/wheelset_mass_kg = 0/' models/crh-3d.params >"$RQ_TMP/bad.params"
rq solve model=3d state=B speed_kmh=100 duration_s=1 params="$RQ_TMP/bad.params" >/dev/null 2>"$RQ_TMP/err"
check "a zero mass is bad input" test $? -eq 2
check "... naming FILE:LINE" grep -q "bad.params:[0-9]*: error: wheelset_mass_kg" "$RQ_TMP/err"
rq solve --history "$RQ_TMP/h.csv" model=3d state=C speed_kmh=100 record=sine:5:2 pga_g=0.05 duration_s=0.5 >/dev/null 2>"$RQ_TMP/err"
check "--history writes a time history" test -s "$RQ_TMP/h.csv"
check "... with a header naming the DOF, the rails and the wheel forces" \
    sh -c "head -1 '$RQ_TMP/h.csv' | grep -q 'car_y_m.*rail_w4r_z_m.*q_w1l_kn.*p_w4r_kn'"
rows=$(wc -l <"$RQ_TMP/h.csv")
check "... one row per 5 ms over 0.5 s plus the header ($rows lines)" test "$rows" -eq 102
# one spelling for both models' histories (history.h): NAME_rate_UNIT for every DOF, and
# per wheel q, p, qp, lift, ds (3D named its rates rate_NAME_per_s and had no qp)
rq solve --history "$RQ_TMP/h2.csv" model=2d record=sine:5:2 pga_g=0.05 duration_s=0.5 >/dev/null 2>&1
same_names() {
    tr -d '\r' <"$1" | awk -F, -v wheels="$2" 'NR == 1 {
        for (i = 1; i <= NF; i++) h[$i] = i
        for (i = 1; i <= NF; i++) {
            n = $i
            if (n ~ /_m$/ && n !~ /bristle/ && !(substr(n, 1, length(n) - 2) "_rate_m_s" in h)) bad = bad " " n
            if (n ~ /_rad$/ && n !~ /^(tread|flange)_angle/ && !(substr(n, 1, length(n) - 4) "_rate_rad_s" in h)) bad = bad " " n
        }
        k = split(wheels, w, " ")
        for (j = 1; j <= k; j++)
            for (c = 1; c <= 5; c++) {
                split("q_%_kn p_%_kn qp_% lift_%_mm ds_%_mm", f, " "); col = f[c]; sub("%", w[j], col)
                if (!(col in h)) bad = bad " " col
            }
        next }
    NR > 2 { for (j = 1; j <= k; j++) { q = $h["q_" w[j] "_kn"]; p = $h["p_" w[j] "_kn"]; r = $h["qp_" w[j]]
        if (p > 0 && (r - q / p > 1e-8 || q / p - r > 1e-8)) bad = bad " qp_" w[j] "@" NR } }
    END { if (bad != "") print bad; exit bad != "" }' | grep . && return 1; return 0; }
both_same() { same_names "$RQ_TMP/h2.csv" 'l r' && same_names "$RQ_TMP/h.csv" 'w1l w1r w2l w2r w3l w3r w4l w4r'; }
check "2D and 3D histories: every DOF's rate NAME_rate_UNIT, every wheel's q, p, qp = q / p, lift, ds" both_same
# Zhai's explicit method past its stability limit blows up (bristles 20 times stiffer
# than Mindlin's, so that the allowed dt 1e-4 s is too long): the run fails as diverged
# (exit 1), it is never reported as a derailment.
sed 's/^tangential_stiffness_ratio = 0.824/tangential_stiffness_ratio = 20/' models/crh-3d.params >"$RQ_TMP/stiff.params"
rq solve model=3d state=C speed_kmh=0 record=sine:5:2 pga_g=0.1 duration_s=0.5 integrator=zhai dt_s=1e-4 \
    params="$RQ_TMP/stiff.params" >"$RQ_TMP/z.csv" 2>"$RQ_TMP/err"
check "a blown-up Zhai run exits 1" test $? -eq 1
check "... saying it diverged" grep -q "diverged" "$RQ_TMP/err"
check "... and writes no derailed row" sh -c "! grep -q derailed '$RQ_TMP/z.csv'"
# BDF order (max_order): at order 5 the rigid track's lightly damped contact modes ring,
# and a quasi-static base motion (one cycle at 0.02 Hz, 0.05 g) gave dP/P 0.1368 against
# 0.1239 at order 2, the default, and under the exact relative roll too (0.1239 at both;
# only the wheelset rolls on the rigid track). On the lumped track the rails roll with
# the load and move the contact toward the gauge shoulder: 0.1283, the 2D model's (same
# rail, same geometry). A limit outside 1 ... 5 is bad input.
rq solve model=3d state=C track=rigid record=sine:1:0.02 pga_g=0.05 >"$RQ_TMP/rigid.csv" 2>"$RQ_TMP/err"
rq solve model=3d state=C track=rigid record=sine:1:0.02 pga_g=0.05 relative_roll=exact >"$RQ_TMP/rigid_ex.csv" 2>>"$RQ_TMP/err"
rq solve model=3d state=C track=lumped record=sine:1:0.02 pga_g=0.05 >"$RQ_TMP/lumped.csv" 2>>"$RQ_TMP/err"
rq solve model=2d record=sine:1:0.02 pga_g=0.05 >"$RQ_TMP/two.csv" 2>>"$RQ_TMP/err"
ur=$(col max_unloading "$RQ_TMP/rigid.csv") ue=$(col max_unloading "$RQ_TMP/rigid_ex.csv")
ul=$(col max_unloading "$RQ_TMP/lumped.csv") u2=$(col max_unloading "$RQ_TMP/two.csv")
check "quasi-static, rigid track: dP/P $ur, under the exact roll $ue, both 0.1239 within 0.5 % (0.1368 at order 5)" \
    awk -v a="$ur" -v b="$ue" 'BEGIN { exit !(a > 0.1233 && a < 0.1245 && b > 0.1233 && b < 0.1245) }'
check "quasi-static, lumped track: dP/P $ul, the 2D model's $u2 within 0.5 %" \
    awk -v a="$ul" -v b="$u2" 'BEGIN { d = a - b; exit !(b + 0 > 0.1 && d < 0.005 * b && -d < 0.005 * b) }'
# The flange's root-to-flank passage (contact.h, valley_law): State B at 350 km/h for
# 10 s meets it at 9.37 s. Under solver-10's gap law a sample there gave 510 kN and raw
# Q/P 2.47 ("lifted", exit 0); under the overlap law, every params file's, max Q stays
# near 32 kN and the run is converged at the default tolerances (max Q/P within 0.5 % of
# rtol 1e-7 / atol 1e-9).
pass="model=3d state=B speed_kmh=350 seed=1 duration_s=10"
rq solve $pass >"$RQ_TMP/pass.csv" 2>"$RQ_TMP/err"
rq solve $pass rtol=1e-7 atol=1e-9 >"$RQ_TMP/pass_t.csv" 2>>"$RQ_TMP/err"
rq solve $pass valley_law=gap >"$RQ_TMP/pass_g.csv" 2>>"$RQ_TMP/err"
qa=$(col max_qp "$RQ_TMP/pass.csv") qt=$(col max_qp "$RQ_TMP/pass_t.csv") fa=$(col max_q_kn "$RQ_TMP/pass.csv")
fg=$(col max_q_kn "$RQ_TMP/pass_g.csv")
check "State B 350 km/h through the passage: max Q $fa kN (< 100), max Q/P $qa within 0.5 % of $qt at 1e-7 / 1e-9" \
    awk -v a="$qa" -v b="$qt" -v f="$fa" 'BEGIN { d = a - b; exit !(b + 0 > 0.2 && d < 0.005 * b && -d < 0.005 * b && f + 0 > 0 && f + 0 < 100) }'
check "... where valley_law=gap gives $fg kN (> 300: the defect, models/README.md)" \
    awk -v f="$fg" 'BEGIN { exit !(f + 0 > 300) }'
rq solve model=3d state=B speed_kmh=350 duration_s=1 valley_law=vertical >/dev/null 2>"$RQ_TMP/err"
check "valley_law=vertical is bad input (exit 2) naming the words there are" \
    sh -c "[ $? -eq 2 ] && grep -q \"valley_law 'vertical': expected gap or overlap\" '$RQ_TMP/err'"
rq solve model=3d state=C record=sine:1:1 pga_g=0.05 max_order=6 >/dev/null 2>"$RQ_TMP/err"
check "max_order=6 is bad input (exit 2)" test $? -eq 2
check "... and the message names the key" grep -q "max_order = 6" "$RQ_TMP/err"
# restarts at roots that chatter stop (integrator_cvode.c): at 300 km/h a 1.12 Hz sine of
# 0.08 g puts wheel 6's contact point on the flange zone's edge at t = 1.7956 s, where
# each restart's first step crossed it again: 15,697 restarts, 21,351 steps and 1.39
# million right-hand sides in 2.3 s of motion (at 0.07 g the job never ended)
c=$RQ_TMP/chatter.csv
timeout 120 "$RQ_BIN" solve model=3d state=C speed_kmh=300 record=sine:5:1.12 pga_g=0.08 duration_s=2.3 >"$c" 2>"$RQ_TMP/err"
check "a flange-edge chatter at 300 km/h: exit 0 in $(col steps "$c") steps (21,351 while every root restarted), $(col rhs_evals "$c") right-hand sides" \
    awk -v s="$(col steps "$c")" -v r="$(col rhs_evals "$c")" 'BEGIN { exit !(s > 0 && s < 10000 && r < 300000) }'
# on the FE track the history's rail columns are the FE rails under each wheel (the
# state's own rail sections are held at zero): the static deflection under a wheel
h=$RQ_TMP/fe_hist.csv
rq solve --history "$h" model=3d track=fe state=C record=sine:5:2 pga_g=0.05 duration_s=0.1 >/dev/null 2>"$RQ_TMP/err"
z=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "rail_w1l_z_m") c = i } NR == 2 { print $c }' "$h")
check "FE history: the rail under wheel 1 left deflects by 0.1-1 mm at rest ($z m)" \
    awk -v z="$z" 'BEGIN { exit !(z < -1e-4 && z > -1e-3) }'
# State B is the track alone: a record, PGA or vertical motion given to it would be ignored
rq solve model=3d state=B speed_kmh=300 seed=1 duration_s=0.2 record=sine:5:2 pga_g=0.1 >"$RQ_TMP/bq.csv" 2>"$RQ_TMP/err"
check "state B with a record is bad input (exit 2) naming the key, before any work" \
    sh -c "[ $? -eq 2 ] && grep -q '^command line: error: record: state B' '$RQ_TMP/err' && [ ! -s '$RQ_TMP/bq.csv' ]"
rq solve model=3d state=B speed_kmh=300 seed=1 duration_s=0.2 vertical_ratio=0.5 >/dev/null 2>"$RQ_TMP/err"
check "... and with a vertical_ratio" sh -c "[ $? -eq 2 ] && grep -q 'vertical_ratio: state B' '$RQ_TMP/err'"
# creep = off on the FE track: the wheelsets' free spin is no equilibrium residual (its
# 4.3e-8 of the weight failed every such run, exit 1, before 0.5.1); its max Q/P the
# lumped track's within 2 %
rq solve model=3d track=fe state=C record=sine:5:2 pga_g=0.1 duration_s=0.3 creep=off >"$RQ_TMP/cf.csv" 2>"$RQ_TMP/err"
check "creep=off on the FE track: exit 0" test $? -eq 0
rq solve model=3d track=lumped state=C record=sine:5:2 pga_g=0.1 duration_s=0.3 creep=off >"$RQ_TMP/cl.csv" 2>"$RQ_TMP/err"
check "... max Q/P $(col max_qp "$RQ_TMP/cf.csv") against the lumped track's $(col max_qp "$RQ_TMP/cl.csv") (2 %)" \
    awk -v a="$(col max_qp "$RQ_TMP/cf.csv")" -v b="$(col max_qp "$RQ_TMP/cl.csv")" 'BEGIN { d = a / b - 1; exit !(a > 0 && d < 0.02 && -d < 0.02) }'
# initial_lateral_m (hunting checks) starts from the equilibrium with the wheelsets held
# there: before 0.5.1 the centred one moved over pressed a wheel into its rail, a 148 kN
# wheel load at t = 0 for 1 mm (522 kN for 3 mm) on the smooth track, against 55 kN
for tr in lumped rigid; do
    rq solve model=3d track=$tr state=C record=sine:5:2 pga_g=0.0001 speed_kmh=300 duration_s=0.1 \
        initial_lateral_m=0.003 >"$RQ_TMP/il.csv" 2>"$RQ_TMP/err"
    check "initial_lateral_m=0.003 on the $tr track: max P $(col max_p_kn "$RQ_TMP/il.csv") kN, under 1.2 times the static $(col static_p_kn "$RQ_TMP/il.csv")" \
        awk -v p="$(col max_p_kn "$RQ_TMP/il.csv")" -v s="$(col static_p_kn "$RQ_TMP/il.csv")" 'BEGIN { exit !(p > 0 && s > 0 && p < 1.2 * s) }'
done
# an offset onto the flange has no such equilibrium: the run fails (exit 1), where the
# centred one moved over gave a 5,214 kN wheel load with exit 0 at 8 mm
rq solve model=3d state=C record=sine:5:2 pga_g=0.01 duration_s=0.1 initial_lateral_m=0.008 >"$RQ_TMP/il8.csv" 2>"$RQ_TMP/err"
check "initial_lateral_m=0.008: exit 1, no row" sh -c "[ $? -eq 1 ] && [ ! -s '$RQ_TMP/il8.csv' ]"
check "... naming the offset" grep -q "held 8.0 mm off the track centre (initial_lateral_m) not found" "$RQ_TMP/err"
done_testing
