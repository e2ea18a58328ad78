#!/bin/sh
# record_spec.t — one record, one spelling: plan and solve write a record spec in its
# canonical form before it enters the job's ID and job file (a path inside the project
# relative to the project, without ./, // or dir/..; a path outside it absolute; the
# numbers of sine: and the seed of stochastic: in one form), so that spellings of the
# same record are one job; a campaign that lists one record twice, however spelt, is
# refused at its FILE:LINE before anything is written; and the spellings of the shipped
# campaigns are canonical already (their job IDs do not change).
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1
mkdir -p proj/jobs proj/records proj/sub outside
printf 'name = x\n' >proj/records/x.rec
printf 'name = y\n' >outside/y.rec
cp "$RQ_TOP"/records/*.site proj/records/
cd proj || exit 1
here=$(pwd -P)
out=$(cd ../outside && pwd -P)

# the record line of the one job campaign NAME queued
queued_record() { sed -n 's/^record = //p' "jobs/$1"/queue/pending/*.job; }
queued_id() { ls "jobs/$1/queue/pending" | sed 's/\.job$//'; }

# same NAME SPEC CANONICAL: a campaign of the one record SPEC queues the job of CANONICAL
k=0
same() {
    k=$((k + 1))
    mk_campaign "s$k" "records = $1" "pga_g = 0.05"
    mk_campaign "c$k" "records = $2" "pga_g = 0.05"
    rq plan "jobs/s$k.campaign" >o 2>e && rq plan "jobs/c$k.campaign" >o 2>e
    _rc=$?
    _got=$(queued_record "s$k") _id=$(queued_id "s$k") _want=$(queued_id "c$k")
    if [ "$_rc" -eq 0 ] && [ "$_got" = "$2" ] && [ -n "$_id" ] && [ "$_id" = "$_want" ]; then
        ok "'$1' is queued as '$2', with its ID"
    else
        not_ok "'$1': expected record '$2' and ID $_want, got exit $_rc, '$_got', ID $_id: $(cat e)"
    fi
}
same ./records/x.rec records/x.rec
same records//x.rec records/x.rec
same records/./x.rec records/x.rec
same sub/../records/x.rec records/x.rec
same "$here/records/x.rec" records/x.rec
same "$here//sub/../records/x.rec" records/x.rec
same "../proj/records/x.rec" records/x.rec
same "$out/./y.rec" "$out/y.rec"
same "$out//y.rec" "$out/y.rec"
same sine:5:1.0 sine:5:1
same sine:5.0:2e0 sine:5:2
same sine:05:0.50:0.0050 sine:5:0.5:0.005
same sine:5:1:0.005 sine:5:1         # the default dt, 1 / (200 f), given
same sine:5:2:2.5e-3 sine:5:2
same stochastic:./records/medium-soil.site:01 stochastic:records/medium-soil.site:1
same stochastic:records/medium-soil.site stochastic:records/medium-soil.site:1

# a symlinked directory followed by '..' is not folded: the kernel's '..' is the link
# target's parent, so 'link/..' names another directory than the one link is in
mkdir -p ../far/records && printf 'name = z\n' >../far/records/z.rec && ln -s ../far/records lnk
mk_campaign sym "records = lnk/../records/z.rec" "pga_g = 0.05"
rq plan jobs/sym.campaign >o 2>e
check "a symlink followed by '..' keeps its spelling (the file it names is not records/z.rec)" \
    [ "$(queued_record sym)" = "lnk/../records/z.rec" ]

# one record listed twice, however spelt: exit 2 at its line, nothing written
twice() {
    mk_campaign dup "pga_g = 0.05" "$@"
    rq plan jobs/dup.campaign >o 2>e
    _rc=$? _line=$(($# + 2))
    if [ "$_rc" -eq 2 ] && grep -qF "jobs/dup.campaign:$_line: error:" e && grep -qF "listed twice" e &&
       [ ! -e jobs/dup ]; then
        ok "'$*' refused at FILE:LINE before any work"
    else
        not_ok "'$*': expected exit 2 and jobs/dup.campaign:$_line ... listed twice, got exit $_rc: $(cat e)"
    fi
    rm -rf jobs/dup
}
twice "records = records/x.rec, ./records/x.rec"
twice "records = records/x.rec, records//x.rec, $here/records/x.rec"
twice "records = sine:5:1, sine:5:1.0"
twice "records = sine:5:1, sine:5:1:0.005"
rq record info sine:5:1 | sed 1d >a.txt; rq record info sine:5:1:0.005 | sed 1d >b.txt
check "sine:5:1:0.005 (the default dt given) is sine:5:1's motion (the peaks and their times)" \
    sh -c "[ -s a.txt ] && cmp -s a.txt b.txt"
twice "records = stochastic:records/soft-soil.site:1, stochastic:records/soft-soil.site"
twice "states = A, C" "records = sine:5:2" "records.C = records/x.rec, records/../records/x.rec"

# the vertical component (solver.vertical, a motion of the 2D model) is written the same
# way, and listed twice is refused the same way
awk 'BEGIN { for (i = 0; i < 200; i++) printf "%.2f %.6f\n", i * 0.01, 0.1 * sin(0.1 * i) }' >records/v.dat
printf 'name = v\nfile = v.dat\nunits = g\n' >records/v.rec
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.05\nduration_s = 1\nsolver.vertical = none, ./records//v.rec\n' \
    >jobs/vert.campaign
rq plan jobs/vert.campaign >o 2>e
check "solver.vertical is queued in its canonical form" \
    grep -qx 'vertical = records/v.rec' jobs/vert/queue/pending/*.job
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.05\nsolver.vertical = records/v.rec, ./records/v.rec\n' \
    >jobs/vdup.campaign
rq plan jobs/vdup.campaign >o 2>e
check "solver.vertical listing one record twice: exit 2 at FILE:LINE, nothing written" \
    sh -c "[ $? -eq 2 ] && grep -q '^jobs/vdup.campaign:4: error: .*listed twice' e && [ ! -e jobs/vdup ]"

# solve on the command line gives the ID plan gives, whichever way the record is spelt
id_of() { rq solve --reproducible "$@" >o.csv 2>e && sed -n '2s/,.*//p' o.csv; }
want=$(queued_id c1)
for spec in ./records/x.rec records//x.rec "$here/records/x.rec"; do
    got=$(id_of model=test "record=$spec" pga_g=0.05)
    check "solve record=$spec has the ID plan gives records/x.rec ($want)" [ "$got" = "$want" ]
done
check "... and its peaks row names records/x.rec" grep -q "^$want,test,C,records/x.rec," o.csv
got=$(id_of model=test record=sine:5:1.0 pga_g=0.05)
check "solve record=sine:5:1.0 has the ID of sine:5:1" [ "$got" = "$(queued_id c10)" ]

# the shipped campaigns' spellings are canonical: every record and vertical component
# they list is queued exactly as written (so their job IDs are unchanged)
cp -r "$RQ_TOP/records/." records/
specs=$(sed -n 's/^ *\(records\|records\.[ABC]\|solver\.vertical\) *= *//p' "$RQ_TOP"/jobs/*.campaign |
        tr ',' '\n' | sed 's/^ *//; s/ *$//' | grep -v '^none$' | sort -u)
bad=""
for spec in $specs; do
    mk_campaign shipped "records = $spec" "pga_g = 0.05"
    rm -rf jobs/shipped
    rq plan jobs/shipped.campaign >o 2>e
    [ "$(queued_record shipped)" = "$spec" ] || bad="$bad $spec"
done
check "every record spelling of the shipped campaigns is canonical ($(echo $specs | wc -w) specs)" \
    [ -n "$specs" -a -z "$bad" ]
[ -z "$bad" ] || diag "not canonical:$bad"

done_testing
