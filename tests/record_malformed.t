#!/bin/sh
# record_malformed.t — malformed records and manifests: each is refused with exit code 2,
# a message naming FILE:LINE (the data file or manifest, and the offending line), nothing
# on stdout and nothing written. Edge cases that are valid (CRLF, no final newline,
# GB18030 header bytes, trailing blanks) are accepted with the right values.
. "$RQ_TOP/tests/lib.sh"

mdir=$RQ_TMP/m
mkdir -p "$mdir"
cd "$mdir" || exit 1

# reject NAME FILE:LINE SPEC [ARGS...]
reject() {
    name=$1 where=$2
    shift 2
    before=$(find "$mdir" | sort | cksum)
    rq record info "$@" >"$RQ_TMP/out" 2>"$RQ_TMP/err"
    st=$?
    if [ "$st" -eq 2 ] && grep -qF "$where: error:" "$RQ_TMP/err" && [ ! -s "$RQ_TMP/out" ] &&
       [ "$(find "$mdir" | sort | cksum)" = "$before" ]; then
        ok "$name: exit 2, '$where:' named, nothing written"
    else
        not_ok "$name: exit $st, want 2 and '$where: error:'"
        sed 's/^/# /' "$RQ_TMP/err"
    fi
}

# accept NAME PATTERN SPEC [ARGS...]: exit 0 and PATTERN (fixed string) in the output
accept() {
    name=$1 pat=$2
    shift 2
    rq record info "$@" >"$RQ_TMP/out" 2>"$RQ_TMP/err"
    st=$?
    if [ "$st" -eq 0 ] && grep -qF -- "$pat" "$RQ_TMP/out"; then
        ok "$name: accepted, '$pat'"
    else
        not_ok "$name: exit $st, want 0 and '$pat'"
        sed 's/^/# /' "$RQ_TMP/out" "$RQ_TMP/err"
    fi
}

: >empty.txt
reject "empty file" "empty.txt:1" empty.txt
printf 'Time[s] Accel[g]\n' >header.txt
reject "header only" "header.txt:1" header.txt
printf '0.1\n0.2\n' >nodt.txt
reject "one column without dt" "nodt.txt:1" nodt.txt --units g
printf 'Time[s] Accel[g]\n0 0\n0.01 nan\n' >nan.txt
reject "NaN value" "nan.txt:3" nan.txt
printf '0 0\n0.01 0.1\n0.02 -inf\n' >inf.txt
reject "infinite value" "inf.txt:3" inf.txt --units g
printf '0 nan\n0.01 0.1\n' >nanfirst.txt
reject "NaN on the first row (not taken for a header)" "nanfirst.txt:1" nanfirst.txt --units g
printf '0 0\n0.01 1\n0.01 2\n' >nonmono.txt
reject "time column not increasing" "nonmono.txt:3" nonmono.txt --units gal
printf '0 0\n0.01 1\n0.03 2\n0.04 1\n' >nonuni.txt
reject "time column not uniform: the row after the gap" "nonuni.txt:3" nonuni.txt --units gal
awk 'BEGIN { for (i = 0; i < 100; i++) printf "%.2f 0.01\n", (i < 50 ? i : i + 1) / 100 }' >gap.txt
reject "one gap in 100 rows: named at its row (not where the end-to-end step first strays)" "gap.txt:51" \
    gap.txt --units g
printf 'PEER\nX\nUNITS OF G\nNPTS=     5, DT= .01000 SEC\n 0.1 0.2 0.3 0.4\n' >npts.at2
reject "NPTS larger than the data" "npts.at2:4" npts.at2
printf 'PEER\nX\nUNITS OF G\nNPTS=     2, DT= .01000 SEC\n 0.1 0.2 0.3 0.4\n' >npts2.at2
reject "NPTS smaller than the data" "npts2.at2:5" npts2.at2
printf 'PEER\nX\nUNITS OF G\nNPTS= 2000000000, DT= .01000 SEC\n 0.1 0.2\n' >twogb.at2
reject "a 2 GB NPTS claim (refused before allocating)" "twogb.at2:4" twogb.at2
printf '0 0\n0.01\000\377\376garbage\n\001\002' >binary.dat
reject "binary garbage" "binary.dat:2" binary.dat --units g
printf 'Accel[g]\n0.1\n1e308\n' >huge.txt
reject "1e308 (non-physical, > 100 g)" "huge.txt:3" huge.txt --dt 0.01
printf 'Time[s] Accel[g]\n0 0\n0.01 200\n' >200g.txt
reject "200 g (non-physical)" "200g.txt:3" 200g.txt
printf '0 0\n0.01 1\n0.02 1 3\n' >mixed.txt
reject "mixed columns" "mixed.txt:3" mixed.txt --units g
printf '0.1\n0.2\nabc\n' >textmid.txt
reject "text among the values" "textmid.txt:3" textmid.txt --units g --dt 0.01
printf 'PEER\nX\nUNITS OF G\nNPTS=     2, DT= 0.0 SEC\n 0.1 0.2\n' >dt0.at2
reject "dt = 0 in an AT2 header" "dt0.at2:4" dt0.at2
printf 'PEER\nX\nUNITS OF G\nNPTS=     2, DT= -.01 SEC\n 0.1 0.2\n' >dtneg.at2
reject "dt < 0 in an AT2 header" "dtneg.at2:4" dtneg.at2
printf 'PEER\nX\nUNITS OF G\n3    0.0100    NPTS, DT\n 0.1 x.2 0.3\n' >text.at2
reject "a word among AT2 values" "text.at2:5" text.at2
printf '$header\n1.0\n$late header\n' >dollar.txt
reject "a '\$' line after the values" "dollar.txt:3" dollar.txt --units gal --dt 0.01
printf 'Origin Time       2011/03/11 14:46:00\nSampling Freq(Hz) 100Hz\nMemo.\n 1 2 3\n' >k.knet
reject "K-NET header without a scale factor" "k.knet:3" k.knet
printf '0 0\n' >one.txt
reject "a single row" "one.txt:1" one.txt --units g

printf '0.5\n-1.5\n' >data.txt
printf 'name = x\nfile = data.txt\nunits = gal\ndt = 0.01\ncolour = red\n' >unknown.rec
reject "manifest with an unknown key" "unknown.rec:5" unknown.rec
printf 'name = x\nstaton = y\nfile = data.txt\nunits = gal\ndt = 0.01\n' >near.rec
rq record info near.rec >"$RQ_TMP/out" 2>"$RQ_TMP/err"
check "manifest with a misspelt key: exit 2 at its line, the known key suggested" \
    sh -c "[ $? -eq 2 ] && grep -q \"near.rec:2: error: unknown key 'staton' .*did you mean 'station'\" '$RQ_TMP/err'"
printf 'name = x\nfile = nowhere.txt\nunits = gal\ndt = 0.01\n' >missing.rec
reject "manifest whose file is missing" "missing.rec:2" missing.rec
check "the missing-file message lists the places tried" grep -q "tried: .*nowhere.txt, .*records/nowhere.txt" "$RQ_TMP/err"
printf 'name = x\nfile = data.txt\nunits = gal\ndt = 0\n' >dtzero.rec
reject "manifest dt = 0" "dtzero.rec:4" dtzero.rec
printf 'name = x\nfile = data.txt\nunits = gal\ndt = -0.02\n' >dtneg.rec
reject "manifest dt < 0" "dtneg.rec:4" dtneg.rec
printf 'name = x\nfile = data.txt\nunits = furlongs\ndt = 0.01\n' >units.rec
reject "manifest with unknown units" "units.rec:3" units.rec
printf 'name = x\nfile = data.txt\nformat = at3\ndt = 0.01\n' >format.rec
reject "manifest with an unknown format" "format.rec:3" format.rec
printf 'Time[s] Accel[g]\n0 0\n0.01 0.1\n0.02 0\n' >tc.txt
printf 'name = x\nfile = tc.txt\ndt = 0.02\n' >dtclash.rec
reject "manifest dt against the time column" "dtclash.rec:3" dtclash.rec
printf 'name = x\nfile = tc.txt\nunits = gal\n' >unitclash.rec
reject "manifest units against the file header" "unitclash.rec:3" unitclash.rec
printf 'name = x\nfile = npts.at2\nformat = at2-old\n' >fmtclash.rec
reject "format = at2-old for a keyword AT2 header" "npts.at2:4" fmtclash.rec
printf 'name = x\nfile = data.txt\nunits = gal\ndt = 0.01\nname = y\n' >dup.rec
reject "manifest key given twice" "dup.rec:5" dup.rec
printf 'name = x\nfile = data.txt\nunits = gal\ndt = 0.01\nmatch = maybe\n' >match.rec
reject "manifest with an unknown match" "match.rec:5" match.rec

# accepted edge cases, with their values
printf 'Time[s] Accel[g]\r\n0.00\t0.0100\r\n0.01\t-0.2500\r\n0.02\t0.1000\r\n' >crlf.txt
accept "CRLF line ends" "signed -245.17 gal at t = 0.010 s" crlf.txt
accept "CRLF line ends: npts" "npts 3" crlf.txt
printf '$header\n1.5 \n-3.25  \n2.0' >nofinal.txt
accept "no final newline, trailing blanks" "signed -3.25 gal at t = 0.020 s" nofinal.txt --units gal --dt 0.02
accept "no final newline: the last value counts" "npts 3" nofinal.txt --units gal --dt 0.02
# GB18030 bytes of "宁河天津波" and "单位：" before an ASCII unit
printf '$\304\376\272\323\314\354\275\362\262\250\n$\265\245\316\273\243\272CM/SEC/SEC\n12.5\n-40.0\n7\n' >gb.txt
accept "GB18030 header bytes" "signed -40.00 gal at t = 0.010 s" gb.txt --dt 0.01
accept "GB18030 header: units from its ASCII" "(units gal)" gb.txt --dt 0.01
printf 'PEER\nX\nUNITS OF G\nNPTS =      3 , DT =   .020 SEC ,        \n  -.1000000E-01   .2000000E-01 \t \n  .5000000E-02\n' >ok.at2
accept "NGA-West2 header with trailing blanks" "signed +19.61 gal at t = 0.020 s" ok.at2
# a manifest read from another working directory finds its data beside it
mkdir -p "$mdir/sub"
printf 'name = x\nfile = data.txt\nunits = gal\ndt = 0.01\n' >x.rec
(cd "$mdir/sub" && rq record info ../x.rec >"$RQ_TMP/out" 2>&1)
check "manifest's own directory is searched from another cwd" grep -qF "signed -1.50 gal at t = 0.010 s" "$RQ_TMP/out"
done_testing
