#!/bin/sh
# spool_campaign.t — bad campaign files: each is refused with exit 2 and a message
# naming FILE:LINE (FILE alone for a missing key), and nothing is written.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1
mkdir -p jobs records
printf 'name = x\n' >records/real.rec

# bad LINE_NO 'MESSAGE PART' CAMPAIGN_LINES...: line 1 is "model = test"
bad() {
    _line=$1 _msg=$2
    shift 2
    mk_campaign bad "$@"
    rq plan jobs/bad.campaign >bad.out 2>bad.err
    _rc=$?
    if [ "$_line" = 0 ]; then _where="jobs/bad.campaign: error:"; else _where="jobs/bad.campaign:$_line: error:"; fi
    if [ "$_rc" -eq 2 ] && grep -qF "$_where" bad.err && grep -qF "$_msg" bad.err &&
       [ ! -e jobs/bad ] && [ ! -e results ]; then
        ok "refused with exit 2 at ${_where% error:} ($_msg)"
    else
        not_ok "expected exit 2 and '$_where ... $_msg', got exit $_rc: $(cat bad.err)"
    fi
}
bad 3 "unknown key 'pgaa_g'" "records = sine:5:2" "pgaa_g = 0.05"
bad 3 "needs STEP > 0" "records = sine:5:2" "pga_g = 0.01:0:0.10"
bad 3 "needs STEP > 0 and STOP >= START" "records = sine:5:2" "pga_g = 0.10:0.01:0.01"
bad 3 "a range is START:STEP:STOP" "records = sine:5:2" "pga_g = 0.01:0.10"
bad 3 "is not START:STEP:STOP" "records = sine:5:2" "pga_g = 0.01:0.01:0.1:2"
bad 3 "'abc' is not a finite number" "records = sine:5:2" "pga_g = abc"
bad 3 "'nan' is not a finite number" "records = sine:5:2" "pga_g = nan"
bad 3 "6 is outside 0 ... 5" "records = sine:5:2" "pga_g = 6"
bad 2 "empty value in the list" "records =" "pga_g = 0.05"
bad 3 "empty value in the list" "records = sine:5:2" "pga_g ="
bad 2 "empty value in the list" "records = sine:5:2,,sine:5:1" "pga_g = 0.05"
bad 3 "value '0.05' is listed twice" "records = sine:5:2" "pga_g = 0.05, 0.050"
bad 3 "value 'sine:5:2' is listed twice" "pga_g = 0.05" "records = sine:5:2, sine:5:2"
bad 4 "give pga_g or pga_gal, not both" "records = sine:5:2" "pga_g = 0.05" "pga_gal = 50"
bad 0 "missing key 'records'" "pga_g = 0.05"
bad 0 "missing key 'pga_g'" "records = sine:5:2"
bad 4 "'D' is not A, B or C" "records = sine:5:2" "pga_g = 0.05" "states = C, D"
bad 4 "speeds_kmh: -10 is outside 0 ... 600" "records = sine:5:2" "pga_g = 0.05" "speeds_kmh = -10"
bad 4 "'1.5' is not an integer" "records = sine:5:2" "pga_g = 0.05" "seeds = 1.5"
bad 4 "params: cannot read 'models/none.params'" "records = sine:5:2" "pga_g = 0.05" "params = models/none.params"
bad 4 "duration_s: '-3' is not a duration" "records = sine:5:2" "pga_g = 0.05" "duration_s = -3"
bad 4 "pga_g is set by the campaign itself" "records = sine:5:2" "pga_g = 0.05" "solver.pga_g = 0.1"
bad 4 "'solver.' names no solver option" "records = sine:5:2" "pga_g = 0.05" "solver. = 1"
bad 2 "records: cannot read 'records/nope.rec'" "records = records/real.rec, records/nope.rec" "pga_g = 0.05"
bad 4 "name 'a b': use letters" "records = sine:5:2" "pga_g = 0.05" "name = a b"
bad 3 "expected 'key = value'" "records = sine:5:2" "pga_g 0.05"
bad 3 "key 'records' given twice" "records = sine:5:2" "records = sine:5:1"
bad 3 "has more than 1000000 values" "records = sine:5:2" "pga_gal = 0:0.000001:4"
bad 4 "the grid has more than 1000000 jobs" "records = sine:5:2" "pga_g = 0:0.001:1" \
    "seeds = 1:1:1000"
# three ranges of ~10^6 values: refused when the values in all pass 2 x 10^6 (each value
# was a realloc of the whole list, so such a file held the parser for minutes)
bad 4 "the campaign lists more than 2000000 values in all" "records = sine:5:2" \
    "pga_gal = 0:0.001:999" "seeds = 1:1:999999" "speeds_kmh = 0:0.0005:499"
bad 4 "speeds_kmh.A: State A is not in 'states'" "records = sine:5:2" "pga_g = 0.05" "speeds_kmh.A = 100"
bad 5 "seeds.B: State B is not in 'states'" "records = sine:5:2" "pga_g = 0.05" "states = A, C" "seeds.B = 1"
bad 5 "pga_gal.A: State A has this axis already" "records = sine:5:2" "pga_g = 0.05" "pga_g.A = 0.1" "pga_gal.A = 50"
bad 5 "speeds_kmh: -1 is outside 0 ... 600" "records = sine:5:2" "pga_g = 0.05" "states = A" "speeds_kmh.A = -1"
# one params file two ways is one parameter set: listed twice (it gave two sets of jobs)
mkdir -p models && cp "$RQ_TOP/models/crh-2d.params" models/
bad 4 "params: value 'models/crh-2d.params' is listed twice" "records = sine:5:2" "pga_g = 0.05" "params = models/crh-2d.params, ./models//crh-2d.params"
rm -r models
bad 4 "unknown key 'speeds_kmh.D'" "records = sine:5:2" "pga_g = 0.05" "speeds_kmh.D = 100"
# on the 3D model a State B job has no motion: a record of its own is a contradiction
printf 'model = 3d\nrecords = sine:5:2\npga_g = 0.05\nstates = A, B\nrecords.B = sine:5:1\nduration_s = 4\n' >jobs/b3.campaign
rq plan jobs/b3.campaign >o 2>e
check "3D: records.B is refused (exit 2, FILE:LINE: a State B job has no record)" \
    sh -c "[ $? -eq 2 ] && grep -qF 'jobs/b3.campaign:5: error: records.B: on the 3D model a State B job has no record' e && [ ! -e jobs/b3 ]"

# a 3D campaign of State B alone (the irregular track at speed, no earthquake) needs no
# records or PGA: its jobs have neither
printf 'model = 3d\nstates = B\nspeeds_kmh = 100, 200\nseeds = 1, 2\nduration_s = 0.2\n' >jobs/bonly.campaign
rq plan jobs/bonly.campaign >o 2>e
check "3D State B alone, no records or pga_g: plans its 4 jobs (speeds x seeds)" \
    sh -c "[ $? -eq 0 ] && [ \$(ls jobs/bonly/queue/pending | wc -l) -eq 4 ] && ! grep -q '^record\|^pga' jobs/bonly/queue/pending/*.job"

rq plan jobs/none.campaign >o 2>e
check "a missing campaign file: exit 2 naming it" sh -c "[ $? -eq 2 ] && grep -q 'jobs/none.campaign: error: cannot open' e"
rq run nosuch >o 2>e
check "run of an unplanned campaign: exit 2" sh -c "[ $? -eq 2 ] && grep -q 'not a campaign queue' e"
rq status nosuch >o 2>e
check "status of an unplanned campaign: exit 2" [ $? -eq 2 ]
rq run >o 2>e
check "run without a campaign: exit 2" [ $? -eq 2 ]
rq run x -j 0 >o 2>e
check "run -j 0: exit 2" [ $? -eq 2 ]
rq run x --halt sometime >o 2>e
check "run --halt sometime: exit 2" [ $? -eq 2 ]
rq worker x >o 2>e
check "worker without a job: exit 2" [ $? -eq 2 ]
check "nothing was written by the refusals" [ ! -e jobs/bad ] && [ ! -e jobs/nosuch ] && [ ! -e jobs/x ]

# The good twin of a refused file plans (the checks above fail for the right reason).
mk_campaign good "records = records/real.rec, sine:5:2" "pga_g = 0.01:0.01:0.03" "states = A, C"
rq plan jobs/good.campaign >o 2>e
check "a good campaign plans (exit 0, 12 jobs)" sh -c "[ $? -eq 0 ] && [ \$(ls jobs/good/queue/pending | wc -l) -eq 12 ]"
done_testing
