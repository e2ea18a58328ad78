#!/bin/sh
# keys_check.t — job keys are checked before the work: an unknown (misspelt) key is an
# input error before the simulation starts (no --history file is written), a misspelt
# solver.KEY in a campaign fails 'plan' naming the campaign's FILE:LINE instead of every
# job at run time, and a key given twice on the command line is refused (a key word
# may still override the job file's key, and a word the job refuses is named as the
# command line's, not the job file's).
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TOP" || exit 1
T=$RQ_TMP

rq solve model=2d record=sine:5:2 pga_g=0.05 rtoll=1e-9 --history "$T/h.csv" >"$T/o" 2>"$T/e"
check "solve with rtoll=1e-9: exit 2" [ $? -eq 2 ]
check "... naming the key" grep -q "unknown key 'rtoll'" "$T/e"
check "... before the run: no history written" sh -c "[ ! -e '$T/h.csv' ] && [ -z \"\$(ls '$T' | grep tmp)\" ]"
rq solve model=3d state=C record=sine:5:2 pga_g=0.05 duration_s=0.2 creeep=off --history "$T/h3.csv" >"$T/o" 2>"$T/e"
check "3D: a misspelt key is refused" grep -q "unknown key 'creeep'" "$T/e"
check "... before the run: no history written" [ ! -e "$T/h3.csv" ]
# a guard, not a speed goal: the 30 s sleep must never start
timeout 10 "$RQ_BIN" solve model=test pga_g=0.05 test_mode=sleep test_sleep_s=30 test_slep_s=1 >"$T/o" 2>"$T/e"
check "test model: a misspelt key is refused before the outcome (exit 2, not the 30 s sleep)" \
    sh -c "[ $? -eq 2 ] && grep -q \"unknown key 'test_slep_s'\" '$T/e'"

rq solve model=2d record=sine:5:2 pga_g=0.01 duration_s=0.05 samplin=exact >"$T/o" 2>"$T/e"
check "a misspelt choice key is answered with it (samplin: sampling)" grep -q "did you mean 'sampling'" "$T/e"
rq solve model=3d state=C record=sine:5:2 pga_g=0.01 duration_s=0.05 trak=fe >"$T/o" 2>"$T/e"
check "... on the 3D model too (trak: track)" grep -q "did you mean 'track'" "$T/e"

# atol looser than the contact's micrometres (1e-7 m): wrong loads with exit 0 before
# (the lumped track at 1e-4: a 2,041 kN wheel load; the FE track at 1e-3 a blow-up called
# a derailment)
rq solve model=3d track=lumped state=C record=sine:5:2 pga_g=0.05 duration_s=0.2 atol=1e-6 >"$T/o" 2>"$T/e"
check "3D: atol=1e-6 is refused before the run (exit 2)" [ $? -eq 2 ]
check "... naming the key and the range" grep -q "atol = 1e-06 m is outside \[1e-14, 1e-07\] m" "$T/e"
rq solve model=2d record=sine:5:2 pga_g=0.05 duration_s=0.2 atol=2e-7 >"$T/o" 2>"$T/e"
check "2D: atol=2e-7 is refused (exit 2)" [ $? -eq 2 ]
rq solve model=2d record=sine:5:2 pga_g=0.05 duration_s=0.2 atol=1e-7 >"$T/o" 2>"$T/e"
check "... atol=1e-7 is accepted" [ $? -eq 0 ]

rq solve model=2d record=sine:5:2 pga_g=0.01 pga_g=0.02 >"$T/o" 2>"$T/e"
check "a key given twice on the command line: exit 2" [ $? -eq 2 ]
check "... saying so" grep -q "key 'pga_g' given twice" "$T/e"
rq solve model=2d record=sine:5:2 pga_g=0.01 solver.rtol=1e-6 rtol=1e-7 >"$T/o" 2>"$T/e"
check "... also as solver.KEY and KEY" [ $? -eq 2 ]
printf 'model = test\nrecord = sine:5:2\npga_g = 0.01\n' >"$T/x.job"
rq solve "$T/x.job" pga_g=0.02 >"$T/o" 2>"$T/e"
check "a word overriding the job file's key is still fine" [ $? -eq 0 ]
# a word the job refuses is blamed on the command line, not on the job file it follows
# (its line there, if any, is not where the value came from)
printf 'model = 2d\nrecord = sine:5:2\npga_g = 0.05\nduration_s = 1\n' >"$T/w.job"
for word in pga_g=7 pga_g=abc speed_kmh=-1 bogus=1 record=sine:0:2 solver.bump_stop=xx \
            rtol=1 duration_s=0 model=4d; do
    rq solve "$T/w.job" "$word" >"$T/o" 2>"$T/e"
    check "solve JOB $word: exit 2 naming the command line, not the job file" \
        sh -c "[ $? -eq 2 ] && grep -q '^command line: error: ' '$T/e' && ! grep -q 'w.job' '$T/e'"
done
printf 'model = 2d\nrecord = sine:5:2\npga_g = 7\n' >"$T/w7.job"
rq solve "$T/w7.job" speed_kmh=100 >"$T/o" 2>"$T/e"
check "... while the job file's own bad key is still named at its FILE:LINE" \
    grep -q "w7.job:3: error: pga_g = 7 is outside" "$T/e"

cd "$T" || exit 1
mk_campaign typo "records = sine:5:2" "pga_g = 0.01, 0.02" "solver.test_mod = ok"
rq plan jobs/typo.campaign >o 2>e
check "plan with solver.test_mod: exit 2" [ $? -eq 2 ]
check "... naming the campaign's line and the key as the campaign spells it" grep -q "^jobs/typo.campaign:4: .*unknown key 'solver.test_mod' (did you mean 'solver.test_mode'?)" e
check "... and queueing nothing" [ ! -e jobs/typo ]
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.rtoll = 1e-9\n' >jobs/typo2.campaign
rq plan jobs/typo2.campaign >o 2>e
check "a 2D campaign with solver.rtoll fails plan at its line" grep -q "^jobs/typo2.campaign:4: .*unknown key 'solver.rtoll' (did you mean 'solver.rtol'?)" e
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.integrator = cvode, zhia\n' >jobs/typo3.campaign
rq plan jobs/typo3.campaign >o 2>e
check "a bad value of a solver key fails plan at its line" grep -q "^jobs/typo3.campaign:4: .*zhia" e
# a word of a closed set (the params file's choice overridden) is checked at plan too
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.valley_law = vertical\n' >jobs/law.campaign
rq plan jobs/law.campaign >o 2>e
check "a 2D campaign with solver.valley_law = vertical fails plan at its line (exit 2)" \
    sh -c "[ $? -eq 2 ] && grep -q \"^jobs/law.campaign:4: .*valley_law 'vertical': expected gap or overlap\" e"
check "... and queues nothing" [ ! -e jobs/law ]
for kv in "slab = concrete:slab" "bump_stop = wood:bump_stop" "relative_roll = second:relative_roll" \
          "tread = new:tread"; do
    printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.%s\n' "${kv%%:*}" >jobs/word.campaign
    rq plan jobs/word.campaign >o 2>e
    check "2D: solver.${kv%%:*} fails plan at its line" \
        sh -c "[ $? -eq 2 ] && grep -q \"^jobs/word.campaign:4: .*${kv##*:} '\" e"
done
printf 'model = 3d\nstates = C\nrecords = sine:5:2\npga_g = 0.01\nsolver.track = flexible\n' >jobs/track.campaign
rq plan jobs/track.campaign >o 2>e
check "3D: solver.track = flexible fails plan at its line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^jobs/track.campaign:5: .*track 'flexible': expected rigid, lumped or fe\" e"
printf 'model = 2d\nrecord = sine:5:2\npga_g = 0.01\nvalley_law = Overlap\n' >law.job
rq solve law.job >o 2>e
check "solve of a job file with valley_law = Overlap: exit 2 naming the job file's line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^law.job:4: .*valley_law 'Overlap'\" e"
printf 'model = 3d\nstates = C\nrecords = sine:5:2\npga_g = 0.01\nsolver.wheel_profile = cone\n' >jobs/cone.campaign
rq plan jobs/cone.campaign >o 2>e
check "3D: solver.wheel_profile = cone (the 2D model's wheel) fails plan at its line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^jobs/cone.campaign:5: .*wheel_profile = cone: .*model 3d takes a profile file\" e"
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.wheel_profile = models/profiles/s1003.prof\n' >jobs/prof.campaign
rq plan jobs/prof.campaign >o 2>e
check "2D: a profile file that is nowhere fails plan at its line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^jobs/prof.campaign:4: .*wheel_profile 'models/profiles/s1003.prof': no such profile file\" e"
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.wheel_profile = models/profiles/s1002.prof, cone\n' >jobs/prof2.campaign
rq plan jobs/prof2.campaign >o 2>e
check "... and the program's own profile (from another folder) and the cone plan (2 jobs)" [ "$(qn prof2 pending)" -eq 2 ]
# the values inside a params file are checked at plan too, once per model of the grid
sed 's/^car_body_mass_kg = 15030 /car_body_mass_kg = -15030/' "$RQ_TOP/models/crh-2d.params" >neg.params
line=$(grep -n '^car_body_mass_kg = -15030' neg.params | cut -d: -f1)
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01, 0.02\nparams = neg.params\n' >jobs/neg.campaign
rq plan jobs/neg.campaign >o 2>e
check "2D: a params file with a negative car body mass fails plan (exit 2) at the file's line" \
    sh -c "[ $? -eq 2 ] && [ -n '$line' ] && grep -q \"^neg.params:$line: .*car_body_mass_kg = -15030 must be > 0\" e"
check "... and queues nothing" [ ! -e jobs/neg ]
cp "$RQ_TOP/models/crh-2d.params" typo.params && echo 'car_body_mas_kg = 15030' >>typo.params
line=$(wc -l <typo.params)
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nparams = typo.params\n' >jobs/ptypo.campaign
rq plan jobs/ptypo.campaign >o 2>e
check "2D: a misspelt key of the params file fails plan at its line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^typo.params:$line: .*unknown key 'car_body_mas_kg'\" e"
sed 's/^bogie_mass_kg/bogie_mas_kg/' "$RQ_TOP/models/crh-2d.params" >renamed.params
line=$(grep -n '^bogie_mas_kg' renamed.params | cut -d: -f1)
rq solve model=2d record=sine:5:2 pga_g=0.01 params=renamed.params >o 2>e
check "2D: a required key misspelt (so missing) is refused at the misspelling's line, naming both" \
    sh -c "[ $? -eq 2 ] && [ -n '$line' ] && grep -q \"^renamed.params:$line: .*missing key 'bogie_mass_kg' .*'bogie_mas_kg'\" e"
sed 's|^wheel_profile = .*|wheel_profile = cone|' "$RQ_TOP/models/crh-3d.params" >cone3d.params
line=$(grep -n '^wheel_profile = cone' cone3d.params | cut -d: -f1)
printf 'model = 3d\nstates = C\nrecords = sine:5:2\npga_g = 0.01\nparams = cone3d.params\n' >jobs/cone3d.campaign
rq plan jobs/cone3d.campaign >o 2>e
check "3D: a params file saying wheel_profile = cone fails plan at the file's line" \
    sh -c "[ $? -eq 2 ] && [ -n '$line' ] && grep -q \"^cone3d.params:$line: .*wheel_profile = cone: .*model 3d takes a profile file\" e"
sed 's/^k = 0.25/k = -0.25/' "$RQ_TOP/models/irregularity-class6.params" >irr.params
printf 'model = 3d\nstates = C\nrecords = sine:5:2\npga_g = 0.01\nsolver.irregularity_params = irr.params\n' >jobs/irrc.campaign
printf 'model = 3d\nstates = B\nrecords = sine:5:2\nspeeds_kmh = 100\npga_g = 0.01\nduration_s = 1\nsolver.irregularity_params = irr.params\n' >jobs/irrb.campaign
rq plan jobs/irrc.campaign >o 2>e
check "3D: State C does not read the irregularity spectrum (1 job planned)" [ "$(qn irrc pending)" -eq 1 ]
rq plan jobs/irrb.campaign >o 2>e
check "... State B fails plan at the spectrum's bad line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^irr.params:[0-9]*: .*\<k\>\" e && [ ! -e jobs/irrb ]"
# the ground motion is read at plan as the run reads it: a record whose data file is
# missing or has a bad line fails plan at that file's line, horizontal or vertical
printf 'file = gone.txt\nunits = g\n' >gone.rec
printf '0.01\n0.02\nabc\n0.01\n' >bad.txt
printf 'file = bad.txt\nunits = g\ndt = 0.01\n' >bad.rec
# plan_refused NAME CAMPAIGN PATTERN: plan of CAMPAIGN (printf text) exits 2 with PATTERN
# on stderr and queues nothing
plan_refused() {
    printf "$2" >"jobs/$1.campaign"
    rq plan "jobs/$1.campaign" >o 2>e
    [ $? -eq 2 ] && grep -q "$3" e && [ ! -e "jobs/$1" ]
}
check "a record whose data file is missing fails plan (exit 2) at its manifest's line" \
    plan_refused gone 'model = 2d\nrecords = gone.rec\npga_g = 0.01\n' "^gone.rec:1: .*data file 'gone.txt' not found"
check "... a data file with a bad line at that line" \
    plan_refused badrec 'model = 2d\nrecords = bad.rec\npga_g = 0.01\n' "bad.txt:3: .*'abc' is not a finite number"
check "... and a vertical record's missing data file too" \
    plan_refused vgone 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.vertical = gone.rec\n' "^gone.rec:1: .*not found"
# the run's limits (solver_keys_limits) hold at plan: a job the run would refuse is
# refused at the campaign's line, nothing queued
check "a sample step out of range fails plan (exit 2) at the campaign's line" \
    plan_refused sdt 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nduration_s = 1\nsolver.sample_dt_s = 0.5\n' \
    "^jobs/sdt.campaign:5: .*sample_dt_s = 0.5 s is outside"
check "... an rtol out of range on one value of a solver axis" \
    plan_refused rt 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.rtol = 1e-6, 1\n' \
    "^jobs/rt.campaign:4: .*rtol = 1 is outside"
check "... a tail_s that makes the run longer than an hour (the motion counted)" \
    plan_refused tail 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.tail_s = 3600\n' \
    "^jobs/tail.campaign:4: .*a run of 360[0-9.]* s is over the limit"
check "... and a 3D job's history step" \
    plan_refused h3 'model = 3d\nstates = C\nrecords = sine:5:2\npga_g = 0.01\nduration_s = 1\nsolver.history_dt_s = 2\n' \
    "^jobs/h3.campaign:6: .*history_dt_s = 2 s is outside"
# a bad motion spec, the campaign's duration_s and a params file's missing profile are
# named at their lines
check "records = sine:5:x fails plan at the records line" \
    plan_refused spec 'model = 2d\nrecords = sine:5:x\npga_g = 0.01\n' "^jobs/spec.campaign:2: .*'x' is not a positive number"
check "... a stochastic seed that is not a number too" \
    plan_refused sto 'model = 2d\nrecords = stochastic:records/medium-soil.site:x\npga_g = 0.01\n' "^jobs/sto.campaign:2: .*seed 'x' is not a whole number"
check "... and solver.vertical = sine:5:x at its line" \
    plan_refused vsp 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nsolver.vertical = sine:5:x\n' "^jobs/vsp.campaign:4: .*'x' is not a positive number"
check "duration_s = 5000 at the campaign's line" \
    plan_refused dur 'model = 2d\nrecords = sine:5:2\npga_g = 0.01\nduration_s = 5000\n' "^jobs/dur.campaign:4: .*duration_s = 5000 must be in"
sed 's|^wheel_profile .*|wheel_profile = models/profiles/nosuch.prof|' "$RQ_TOP/models/crh-2d.params" >prof.params
line=$(grep -n '^wheel_profile' prof.params | cut -d: -f1)
rq solve model=2d params=prof.params record=sine:5:2 pga_g=0.01 >/dev/null 2>e
check "a params file's missing wheel profile is bad input at that line ($line)" \
    sh -c "[ $? -eq 2 ] && grep -q '^prof.params:$line: error: wheel_profile = models/profiles/nosuch.prof: cannot read' e"
check "a stochastic site that is not there: at the records line" \
    plan_refused site 'model = 2d\nrecords = stochastic:records/nope.site:1\npga_g = 0.01\n' "^jobs/site.campaign:2: .*site file 'records/nope.site' not found"
sed 's|^wheel_profile |whee_profile_unused |' "$RQ_TOP/models/crh-2d.params" >noprof.params
rq solve model=2d params=noprof.params record=sine:5:2 pga_g=0.01 >/dev/null 2>e
check "a params file without wheel_profile: missing, with no other key named as meant" \
    sh -c "[ $? -eq 2 ] && grep -q \"missing key 'wheel_profile'\" e && ! grep -q \"is 'rail_profile' here meant\" e"
# a queued job file with a key word: the word is checked and named as the command line's
# (it makes another job, whose row goes to stdout); run from another directory, the job's
# relative paths are not its project's: the message names that directory
cp "$RQ_TOP/models/crh-2d.params" own.params
printf 'model = 2d\nparams = own.params\nrecords = sine:5:2\npga_g = 0.01\nduration_s = 0.05\n' >jobs/q2.campaign
rq plan jobs/q2.campaign >/dev/null 2>&1
qj=$(ls jobs/q2/queue/pending/*.job | head -1)
rq solve "$qj" sampling=fast >o 2>e
check "a queued job with a bad key word: exit 2 at the command line" \
    sh -c "[ $? -eq 2 ] && grep -q \"^command line: error: sampling 'fast'\" e && ! grep -q 'plan the campaign' e"
rq solve "$qj" pga_g=0.02 >o 2>e
check "... with a valid one: another job, run (its own ID in the row)" \
    sh -c "[ $? -eq 0 ] && ! grep -q \"^$(basename "$qj" .job),\" o && grep -q ',0.02,' o"
rq solve pga_g=0.02 "$qj" >o2 2>e
check "... the word before the job file: the same job" \
    sh -c "[ $? -eq 0 ] && [ \"\$(tail -1 o | cut -d, -f1)\" = \"\$(tail -1 o2 | cut -d, -f1)\" ]"
rq solve "$qj" "$qj" >o 2>e
check "two job files: exit 2, saying so" sh -c "[ $? -eq 2 ] && grep -q 'one job file' e"
rq solve model=2d record=sine:5:2 pga_g=0.01 integrator=zhai sampling=exact >o 2>e
check "sampling with integrator=zhai (whose samples are its steps): exit 2" \
    sh -c "[ $? -eq 2 ] && grep -q \"^command line: error: sampling applies to CVODE\" e"
mkdir -p elsewhere   # where own.params is another file: the project's is read
sed 's/^car_body_mass_kg = 15030/car_body_mass_kg = 15031/' own.params >elsewhere/own.params
(cd elsewhere && "$RQ_BIN" solve --reproducible "../$qj" --out row.csv >../o 2>../e)
check "... run from another directory: its project's files, its own ID, --out from here" \
    sh -c "[ $? -eq 0 ] && grep -q \"^$(basename "$qj" .job),\" elsewhere/row.csv"
(cd elsewhere && "$RQ_BIN" solve "../$qj" sampling=fast >../o 2>../e)
check "... and from there with a bad key word: the command line's" \
    sh -c "[ $? -eq 2 ] && grep -q \"^command line: error: sampling 'fast'\" e"
# plan from another directory works in the campaign's project: its messages say so
printf 'model = 2d\nrecords = sine:5:x\npga_g = 0.01\n' >jobs/far.campaign
mkdir -p far
(cd far && "$RQ_BIN" plan ../jobs/far.campaign >/dev/null 2>../e)
check "plan from another directory: exit 2, the line relative to the project, which is named" \
    sh -c "[ $? -eq 2 ] && grep -q '^jobs/far.campaign:2:' e && grep -q \"relative to the project directory $(pwd -P)\$\" e"
"$RQ_BIN" plan jobs/far.campaign >/dev/null 2>e
check "... from the project itself: no such note" sh -c "! grep -q 'relative to the project' e"
mk_campaign fine "records = sine:5:2" "pga_g = 0.01" "solver.test_mode = badinput"
rq plan jobs/fine.campaign >o 2>e
check "a valid campaign still plans (badinput is a valid test mode)" [ "$(qn fine pending)" -eq 1 ]
# the 2D model is the stationary train: states A and B, a speed or a track seed gave State
# C's numbers under other IDs (B + C = 2 A in superposition.csv); 3D A and B need a speed
check "model 2d: state B is bad input (exit 2) naming model 3d" \
    sh -c "'$RQ_BIN' solve model=2d record=sine:5:2 pga_g=0.05 state=B >/dev/null 2>e2; [ \$? -eq 2 ] && grep -q 'state B: model 2d is the stationary train.*model 3d' e2"
check "... a speed (speed_kmh=300) too" \
    sh -c "'$RQ_BIN' solve model=2d record=sine:5:2 pga_g=0.05 speed_kmh=300 >/dev/null 2>e2; [ \$? -eq 2 ] && grep -q 'speed_kmh = 300: model 2d' e2"
check "a negative seed (it seeds a 64-bit generator): exit 2" \
    sh -c "'$RQ_BIN' solve model=3d state=B speed_kmh=300 duration_s=0.1 seed=-1 >/dev/null 2>e3; [ \$? -eq 2 ] && grep -q 'seed = -1 must be a whole number >= 0' e3"
check "... and a seed" \
    sh -c "'$RQ_BIN' solve model=2d record=sine:5:2 pga_g=0.05 seed=3 >/dev/null 2>e2; [ \$? -eq 2 ] && grep -q 'seed: model 2d has no track irregularity' e2"
check "... a campaign with states = A, B, C on model 2d: plan refuses it at the states line" \
    plan_refused abc 'name = abc\nmodel = 2d\nrecords = sine:5:2\npga_g = 0.05\nstates = A, B, C\nspeeds_kmh = 200\n' "^jobs/abc.campaign:5: .*state A: model 2d"
check "... a 3D campaign with State B and no duration_s: at the states line, naming solver.track_length_m" \
    plan_refused nb 'name = nb\nmodel = 3d\nrecords = sine:5:2\npga_g = 0.05\nstates = A, B\nspeeds_kmh = 300\n' "^jobs/nb.campaign:5: .*state B on model 3d has no motion to end the run: .*solver.track_length_m"
check "3D State C (the smooth track) with a seed or an irregularity key: exit 2 at its line" \
    sh -c "for kv in seed=3 irregularity_peak_mm=4 irregularity_scale=2; do '$RQ_BIN' solve model=3d state=C record=sine:5:2 pga_g=0.1 duration_s=0.1 \$kv >/dev/null 2>e6; [ \$? -eq 2 ] && grep -q \"\${kv%%=*}: state C on model 3d is the smooth track\" e6 || exit 1; done"
check "... but with irregularity=on it has a track of its own: runs" \
    sh -c "'$RQ_BIN' solve model=3d state=C record=sine:5:2 pga_g=0.1 duration_s=0.1 irregularity=on seed=3 >/dev/null 2>&1"
check "track_length_m on State A (it would be ignored: A ends with its motion): exit 2 at its line" \
    sh -c "'$RQ_BIN' solve model=3d state=A speed_kmh=300 track_length_m=100 record=sine:5:2 pga_g=0.1 >/dev/null 2>e4; [ \$? -eq 2 ] && grep -q 'track_length_m: only a State B run without duration_s ends by it' e4"
check "... and on State B with duration_s too" \
    sh -c "'$RQ_BIN' solve model=3d state=B speed_kmh=300 track_length_m=100 duration_s=1 >/dev/null 2>e5; [ \$? -eq 2 ] && grep -q 'this run ends at duration_s' e5"
check "... a 3D campaign with states = A and no speed: at the states line" \
    plan_refused a3 'name = a3\nmodel = 3d\nrecords = sine:5:2\npga_g = 0.05\nstates = A\n' "^jobs/a3.campaign:5: .*state A on model 3d is the train running"
check "model 3d: state A at rest (no speed) is bad input" \
    sh -c "'$RQ_BIN' solve model=3d state=A record=sine:5:2 pga_g=0.05 duration_s=1 >/dev/null 2>e2; [ \$? -eq 2 ] && grep -q 'state A on model 3d is the train running.*speed_kmh > 0' e2"
done_testing
