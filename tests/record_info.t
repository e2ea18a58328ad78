#!/bin/sh
# record_info.t — `railquake record info`: help and exit codes, the embedded motions,
# scaling, and (with ../shared/records) the six paper records' npts, dt and PGA as
# SOURCES.md gives them, from the project directory and from elsewhere.
. "$RQ_TOP/tests/lib.sh"

cd "$RQ_TOP" || exit 1
out=$RQ_TMP/out
has() { grep -qF -- "$1" "$out"; }

rq record info --help >"$out" 2>&1
check "record info --help exits 0" [ $? -eq 0 ]
check "--help names the options" has "--baseline none|mean|linear"
rq record --help >/dev/null 2>&1
check "record --help exits 0" [ $? -eq 0 ]
rq record >/dev/null 2>&1
check "record without 'info' exits 2" [ $? -eq 2 ]
rq record info >/dev/null 2>&1
check "record info without a record exits 2" [ $? -eq 2 ]
rq record info sine:5:2 --bogus 1 >/dev/null 2>&1
check "unknown option exits 2" [ $? -eq 2 ]
rq record info sine:5:2 --baseline quadratic >/dev/null 2>&1
check "unknown baseline exits 2" [ $? -eq 2 ]
rq record info sine:5:2 --pga-g -1 >/dev/null 2>&1
check "negative --pga-g exits 2" [ $? -eq 2 ]
rq record info nowhere.rec 2>"$out" >/dev/null
check "missing manifest exits 2" [ $? -eq 2 ]
check "and names the places tried" has "tried:"

rq record info sine:5:2 >"$out"
check "sine: exit 0" [ $? -eq 0 ]
check "sine: PGA 1 m/s^2" has "PGA 100.0 gal = 0.1020 g; signed +100.00 gal at t = 0.125 s"
check "sine: 1001 samples at 1/(200 f)" has "npts 1001"
check "sine: dt" has "dt 0.0025 s"
rq record info sine:5:2 --pga-g 0.3 >"$out"
check "sine scaled to 0.3 g" has "PGA 294.2 gal = 0.3000 g"
rq record info sine:5:2 --duration 1 >"$out"
check "sine trimmed to 1 s" has "npts 401 (of 1001, trimmed to 1 s)"
rq record info stochastic:records/medium-soil.site:5 >"$out"
check "stochastic default motion" has "format stochastic"
check "stochastic: 30 s at 0.01 s" has "npts 3001"

[ -n "$RQ_SHARED" ] || { ok "# SKIP ../shared/records absent: paper records not checked"; done_testing; exit $?; }

# name | PGA line | npts | dt  (SOURCES.md)
while IFS='|' read -r rec pga npts dt; do
    rq record info "records/$rec.rec" >"$out" 2>&1
    check "$rec: exit 0" [ $? -eq 0 ]
    check "$rec: $pga" has "$pga"
    check "$rec: npts $npts" grep -q "^npts $npts\\b" "$out"
    check "$rec: dt $dt s" has "dt $dt s"
done <<'EOF2'
elcentro-1940-ns|PGA 341.7 gal = 0.3484 g; signed +341.70 gal at t = 2.120 s|1501|0.02
chichi-1999-chy101-e|signed -346.06 gal at t = 36.985 s|18001|0.005
kobe-1995-kakogawa-kak090|signed +338.04 gal at t = 6.930 s|4091|0.01
tianjin-1976-ns|signed +145.80 gal at t = 7.640 s|1920|0.01
lomaprieta-1989-gilroy3-000|signed -544.29 gal at t = 5.125 s|7990|0.005
northridge-1994-castaic-orr090|signed +557.31 gal at t = 8.140 s|3989|0.01
elcentro-1940-ns-peknold|signed -312.66 gal at t = 2.020 s|1559|0.02
kobe-1995-kjma-kjm000|signed -818.10 gal at t = 8.520 s|7500|0.02
kobe-1995-nishiakashi-nis090|signed -493.03 gal at t = 7.090 s|4096|0.01
EOF2

rq record info records/lomaprieta-1989-gilroy3-000.rec >"$out"
check "the substitute says so" has "match substitute"
rq record info records/kobe-1995-kakogawa-kak090.rec --duration 25 --baseline linear --pga-g 0.05 >"$out"
check "cut, corrected and scaled: |peak| 0.05 g" has "PGA 49.0 gal = 0.0500 g"
check "cut to the paper's 25 s" has "npts 2501 (of 4091"
rq record info records/chichi-1999-chy101-e.rec --cut >"$out"
check "Chi-Chi cut (30 s from 26 s): npts 6001 of 18001, no trim claimed, no padding row inside" \
    sh -c "grep -qx 'npts 6001 (of 18001)' '$out' && grep -q 'the cut starts at 26 s' '$out'"
rq record info records/chichi-1999-chy101-e.rec >"$out"
check "... uncut: the padding row is the file's first sample" has "npts 18001 (the first row, t = 0, a = 0, is a padding row"
# from another directory: the manifest's directory leads to ../shared/records
(cd "$RQ_TMP" && "$RQ_BIN" record info "$RQ_TOP/records/elcentro-1940-ns.rec") >"$out" 2>&1
check "manifest found its data from another cwd" has "PGA 341.7 gal"
# --records and RAILQUAKE_RECORDS
mkdir -p "$RQ_TMP/man"
cp records/tianjin-1976-ns.rec "$RQ_TMP/man/"
(cd "$RQ_TMP" && "$RQ_BIN" record info man/tianjin-1976-ns.rec --records "$RQ_SHARED") >"$out" 2>&1
check "--records DIR" has "signed +145.80 gal"
(cd "$RQ_TMP" && RAILQUAKE_RECORDS="/nonexistent:$RQ_SHARED" "$RQ_BIN" record info man/tianjin-1976-ns.rec) >"$out" 2>&1
check "RAILQUAKE_RECORDS with two directories" has "signed +145.80 gal"
(cd "$RQ_TMP" && "$RQ_BIN" record info man/tianjin-1976-ns.rec) >"$out" 2>&1
check "without a path the copied manifest does not find its data (exit 2)" [ $? -eq 2 ]
done_testing
