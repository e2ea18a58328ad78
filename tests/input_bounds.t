#!/bin/sh
# input_bounds.t — every absurd input is bad input: exit 2 with FILE:LINE (or "command
# line"), at once, before any work — never a hang, an exhausted memory, a run error
# that the spooler retries, or a status ok without dynamics. Each command runs under
# a 20 s timeout, so a hang fails the check instead of stopping the suite.
. "$RQ_TOP/tests/lib.sh"
cd "$RQ_TMP" || exit 1
P=params=$RQ_TOP/models/crh-2d.params
# bad DESCRIPTION WHERE CMD...: CMD exits 2 within 20 s and its message starts with WHERE
bad() {
    _d=$1 _w=$2
    shift 2
    timeout 20 "$@" >"$RQ_TMP/out" 2>"$RQ_TMP/err"
    _rc=$?
    if [ "$_rc" -eq 2 ] && grep -q "^$_w" "$RQ_TMP/err"; then
        ok "$_d"
    else
        not_ok "$_d (exit $_rc: $(head -c 300 "$RQ_TMP/err"))"
    fi
}

seq 1 1000 | awk '{ print 0.001 * sin($1) }' >v.txt
printf 'file = v.txt\nformat = plain\nunits = g\ndt = 1e-9\n' >dt9.rec
printf 'file = v.txt\nformat = plain\nunits = g\ndt = 1e-300\n' >dt300.rec
printf 'file = v.txt\nformat = plain\nunits = g\ndt = 50\n' >dt50.rec
bad "record dt = 1e-9 s (record info hung)" "dt9.rec:4:" "$RQ_BIN" record info dt9.rec
bad "record dt = 1e-300 s (undefined behaviour in intensity.c)" "dt300.rec:4:" "$RQ_BIN" record info dt300.rec
bad "record dt = 50 s" "dt50.rec:4:" "$RQ_BIN" record info dt50.rec
bad "a data file with --dt 1e-9" "command line:" "$RQ_BIN" record info v.txt --format plain --units g --dt 1e-9
bad "solve on a record with dt = 1e-9 s (hung)" "dt9.rec:4:" "$RQ_BIN" solve "$P" model=2d record=dt9.rec pga_g=0.05
bad "sine:499999:1 (785 MB and minutes)" "command line:" "$RQ_BIN" record info sine:499999:1
bad "sine:5:2:1e-9" "command line:" "$RQ_BIN" record info sine:5:2:1e-9
awk 'BEGIN { for (k = 0; k <= 400000; k++) printf "%.2f 0.001\n", k * 0.01 }' >long.txt
printf 'file = long.txt\nunits = g\n' >long.rec
bad "a record of 4000 s (over an hour)" "./long.txt:[0-9]" "$RQ_BIN" record info long.rec

bad "integrator=zhai dt_s=1e-12 (hung)" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 integrator=zhai dt_s=1e-12
bad "integrator=zhai dt_s=0.1 (derailed by 2.65 km)" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 integrator=zhai dt_s=0.1
bad "sample_dt_s=1e-12 (out of memory)" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 sample_dt_s=1e-12
bad "duration_s=25000 sample_dt_s=1e-5 (status ok, no dynamics)" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 duration_s=25000 sample_dt_s=1e-5
bad "duration_s=1e7 (status ok, no dynamics)" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 duration_s=1e7
bad "tail_s=1e7" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 tail_s=1e7
bad "rtol=1e-30" "command line:" "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 rtol=1e-30
printf 'model = 2d\nrecord = sine:5:2\npga_g = 0.05\nintegrator = zhai\ndt_s = 1e-12\n' >zhai.job
# the models' parameter files name their profiles relative to the project
cd "$RQ_TOP" || exit 1
bad "3D: sample_dt_s=1e-12" "command line:" "$RQ_BIN" solve model=3d state=C record=sine:5:2 pga_g=0.05 sample_dt_s=1e-12
bad "a job file's dt_s is named by FILE:LINE" "$RQ_TMP/zhai.job:5:" "$RQ_BIN" solve "$RQ_TMP/zhai.job" "$P"

T=$RQ_TMP
sed 's/^car_body_mass_kg *=.*/car_body_mass_kg = 1e300/' models/crh-2d.params >"$T/big.params"
sed 's/^wheelset_mass_kg *=.*/wheelset_mass_kg = 1e-300/' models/crh-2d.params >"$T/small.params"
line=$(grep -n '^car_body_mass_kg' "$T/big.params" | cut -d: -f1)
bad "car_body_mass_kg = 1e300 (was a run error, exit 1, retried)" "$T/big.params:$line:" "$RQ_BIN" solve model=2d record=sine:5:2 pga_g=0.05 "params=$T/big.params"
line=$(grep -n '^wheelset_mass_kg' "$T/small.params" | cut -d: -f1)
bad "wheelset_mass_kg = 1e-300" "$T/small.params:$line:" "$RQ_BIN" solve model=2d record=sine:5:2 pga_g=0.05 "params=$T/small.params"
sed 's/^car_body_mass_kg *=.*/car_body_mass_kg = 1e300/' models/crh-3d.params >"$T/big3.params"
line=$(grep -n '^car_body_mass_kg' "$T/big3.params" | cut -d: -f1)
bad "3D: car_body_mass_kg = 1e300" "$T/big3.params:$line:" "$RQ_BIN" solve model=3d state=C record=sine:5:2 pga_g=0.05 "params=$T/big3.params"
cd "$T" || exit 1

# The bounds leave the ordinary runs alone, and a long run within them has dynamics.
timeout 60 "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 >short.csv 2>err
timeout 60 "$RQ_BIN" solve "$P" model=2d record=sine:5:2 pga_g=0.05 duration_s=600 >long.csv 2>err
qp() { awk -F, '{ sub(/\r$/, "") } NR == 1 { for (i = 1; i <= NF; i++) if ($i == "max_qp") k = i } NR == 2 { print $k }' "$1"; }
check "a 600 s run keeps the 2.5 s sine's max Q/P ($(qp short.csv) and $(qp long.csv))" \
    awk -v a="$(qp short.csv)" -v b="$(qp long.csv)" 'BEGIN { d = a - b; exit !(a > 0.03 && d < 1e-6 * a && -d < 1e-6 * a) }'
# a rail inclination its profile cannot take as z(s): a run error (exit 1, after the
# params were read) before 0.5.1, now bad input at the params file's line
sed 's/^rail_cant_inv *=.*/rail_cant_inv = 20/' "$RQ_TOP/models/crh-2d.params" >cant20.params
n=$(grep -n '^rail_cant_inv' cant20.params | cut -d: -f1)
bad "2D: rail_cant_inv = 20 (60E1 folds over at its gauge face)" "cant20.params:$n:" "$RQ_BIN" solve params=cant20.params model=2d record=sine:5:2 pga_g=0.05 duration_s=0.1
sed 's/^rail_cant_inv *=.*/rail_cant_inv = 20/' "$RQ_TOP/models/crh-3d.params" >cant20-3d.params
n=$(grep -n '^rail_cant_inv' cant20-3d.params | cut -d: -f1)
bad "3D: rail_cant_inv = 20" "cant20-3d.params:$n:" "$RQ_BIN" solve params=cant20-3d.params model=3d state=C record=sine:5:2 pga_g=0.05 duration_s=0.1
# the FE track's counts and spacing (their messages named a window of "0 slabs (0 m)",
# "1 ... 8, even", and a 0.315 m slab ran its fasteners at 0.315 m for the 0.63 asked)
fe_bad() { # fe_bad DESCRIPTION KEY VALUE MESSAGE
    sed "s/^$2 *=.*/$2 = $3/" "$RQ_TOP/models/crh-3d.params" >fe-$2.params
    n=$(grep -n "^$2 " fe-$2.params | cut -d: -f1)
    bad "$1" "fe-$2.params:$n:" "$RQ_BIN" solve params=fe-$2.params model=3d track=fe state=C record=sine:5:2 pga_g=0.05 duration_s=0.01
    check "... saying: $4" grep -q "$4" "$RQ_TMP/err"
}
fe_bad "FE track: track_fe_slabs = 7 (5 m slabs)" track_fe_slabs 7 "a window of 7 slabs (35 m) .*at least 8 slabs of 5 m"
fe_bad "FE track: track_fe_elements_per_fastener = 3" track_fe_elements_per_fastener 3 "must be 2, 4, 6 or 8"
sed 's/^track_slab_length_m *=.*/track_slab_length_m = 0.315/' "$RQ_TOP/models/crh-3d.params" >fe-slab.params
n=$(grep -n '^fastener_spacing_m ' fe-slab.params | cut -d: -f1)
bad "FE track: 0.315 m slabs, fastener_spacing_m 0.63: one fastener 0.315 m apart" "fe-slab.params:$n:" "$RQ_BIN" solve params=fe-slab.params model=3d track=fe state=C record=sine:5:2 pga_g=0.05 duration_s=0.01
done_testing
