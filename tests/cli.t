#!/bin/sh
# cli.t — the command line as people type it: options anywhere (GNU getopt_long), -j2,
# --jobs=2, --opt=value; a wrong option prints one error line first, then the
# synopsis; "did you mean" for verbs, options and keys; solve's solver.KEY spelling;
# 'help VERB'; the man page (man -l, and installed by make install).
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
out=$RQ_TMP/out
err=$RQ_TMP/err
first() { head -n 1 "$err"; }

# The 2D model reads models/crh-2d.params: solve runs from the project (writing only
# under RQ_TMP).
cd "$RQ_TOP" || exit 1
# ---- options anywhere ---------------------------------------------------------------
rq solve model=2d record=sine:5:2 pga_g=0.05 duration_s=1 --out "$RQ_TMP/x.csv" --reproducible 2>"$err"
check "solve KEY=VALUE... --out FILE exits 0" [ $? -eq 0 ]
rq solve --reproducible --out="$RQ_TMP/y.csv" model=2d record=sine:5:2 pga_g=0.05 duration_s=1 2>"$err"
check "solve --out=FILE KEY=VALUE... exits 0" [ $? -eq 0 ]
check "the same bytes whichever the order" cmp -s "$RQ_TMP/x.csv" "$RQ_TMP/y.csv"
rq solve model=2d record=sine:5:2 --reproducible pga_g=0.05 duration_s=1 >"$RQ_TMP/z.csv" 2>"$err"
check "an option between the keys" cmp -s "$RQ_TMP/x.csv" "$RQ_TMP/z.csv"

# ---- one params file, however written, is one job ID
for p in ./models/crh-2d.params models//crh-2d.params "$RQ_TOP/models/crh-2d.params"; do
    rq solve --reproducible model=2d record=sine:5:2 pga_g=0.05 duration_s=1 params="$p" >"$RQ_TMP/pp.csv" 2>"$err"
    check "params=$p: the ID and bytes of params=models/crh-2d.params" \
        sh -c "'$RQ_BIN' solve --reproducible model=2d record=sine:5:2 pga_g=0.05 duration_s=1 params=models/crh-2d.params | cmp -s - '$RQ_TMP/pp.csv'"
done

# ---- solver.KEY as a campaign spells it -----------------------------------------------
rq solve --reproducible model=2d record=sine:5:2 pga_g=0.05 duration_s=1 integrator=zhai >"$RQ_TMP/a.csv"
rq solve --reproducible model=2d record=sine:5:2 pga_g=0.05 duration_s=1 solver.integrator=zhai >"$RQ_TMP/b.csv"
check "solver.integrator=zhai is integrator=zhai (same ID, same bytes)" cmp -s "$RQ_TMP/a.csv" "$RQ_TMP/b.csv"
printf 'model = 2d\nrecord = sine:5:2\npga_g = 0.05\nduration_s = 1\nsolver.integrator = zhai\n' >"$RQ_TMP/p.job"
rq solve --reproducible "$RQ_TMP/p.job" >"$RQ_TMP/c.csv" 2>"$err"
check "a job file's solver.integrator too" cmp -s "$RQ_TMP/a.csv" "$RQ_TMP/c.csv"
printf 'integrator = cvode\n' >>"$RQ_TMP/p.job"
rq solve "$RQ_TMP/p.job" 2>"$err" >/dev/null
check "a job file with integrator and solver.integrator: exit 2" [ $? -eq 2 ]
check "  named as given twice" grep -q "given twice" "$err"

cd "$RQ_TMP" || exit 1

# ---- solve from another directory: the models' parameter files found beside the program
rq solve model=2d record=sine:5:2 pga_g=0.05 duration_s=1 --reproducible --out "$RQ_TMP/w.csv" 2>"$err"
check "solve model=2d from another directory: exit 0" [ $? -eq 0 ]
check "  the same bytes as from the project" cmp -s "$RQ_TMP/x.csv" "$RQ_TMP/w.csv"
rq solve model=3d record=sine:5:2 pga_g=0.05 duration_s=0.2 --out "$RQ_TMP/w3.csv" 2>"$err"
check "solve model=3d from another directory (params and profiles): exit 0" [ $? -eq 0 ]
# a shipped manifest too (its data file from ../shared/records, found from the manifest's
# directory): before 0.5.1 "not found" from anywhere but the project
if [ -n "$RQ_SHARED" ]; then
    rq solve model=2d record=records/elcentro-1940-ns.rec pga_g=0.05 duration_s=1 --reproducible \
        --out "$RQ_TMP/m1.csv" 2>"$err"
    check "solve record=records/elcentro-1940-ns.rec from another directory: exit 0" [ $? -eq 0 ]
    (cd "$RQ_TOP" && rq solve model=2d record=records/elcentro-1940-ns.rec pga_g=0.05 duration_s=1 \
        --reproducible --out "$RQ_TMP/m2.csv" 2>"$err")
    check "  the same bytes and job ID as from the project (the manifest's content hashed)" \
        cmp -s "$RQ_TMP/m1.csv" "$RQ_TMP/m2.csv"
else
    ok "# SKIP ../shared/records absent: the manifest beside the program not checked"
fi

# ---- run: -j2, -j 2, --jobs=2, --jobs 2, options before and after the campaign --------
mk_campaign j "records = sine:5:2" "pga_g = 0.01:0.01:0.04"
rq plan jobs/j.campaign >/dev/null 2>&1
rq run -j2 j 2>"$err"
check "run -j2 NAME exits 0" [ $? -eq 0 ]
check "  with 2 workers" grep -q "2 workers" "$err"
for form in "-j 1" "--jobs=1" "--jobs 1" "--jobs=1 --no-wait"; do
    # shellcheck disable=SC2086
    rq run j $form 2>"$err"
    check "run NAME $form exits 0 with 1 worker" grep -q " 1 worker," "$err"
done
rq plan --dry-run jobs/j.campaign >"$out" 2>&1
check "plan --dry-run after the verb" [ $? -eq 0 ]
rq plan jobs/j.campaign -n >"$out" 2>&1
check "plan CAMPAIGN -n (short, after)" [ $? -eq 0 ]
rq status j >/dev/null 2>&1
check "status NAME" [ $? -eq 0 ]

# ---- a wrong option: one error line first, then the synopsis ----------------------------
for verb in "solve model=2d" "plan jobs/j.campaign" "run j" "status j" "worker j x" \
            "submit --slurm j" "reduce j" "record info sine:5:2"; do
    # shellcheck disable=SC2086
    rq $verb --bogus >"$out" 2>"$err"
    st=$?
    check "$verb --bogus: exit 2" [ $st -eq 2 ]
    check "  the first line is the error" grep -q "^command line: error: unknown option '--bogus'" "$(printf '%s' "$err")"
    check "  then the synopsis" sh -c "sed -n 2p '$err' | grep -q '^usage: railquake'"
    check "  at most 6 lines" [ "$(wc -l <"$err")" -le 6 ]
done
rq run j -j >/dev/null 2>"$err"
check "-j without N: says it needs an argument" sh -c "head -n 1 '$err' | grep -q \"option '-j' needs an argument\""
rq run j --jobs=zero >/dev/null 2>"$err"
check "--jobs=zero: a whole number is needed" sh -c "head -n 1 '$err' | grep -q 'needs a whole number'"
rq run j --jo=1 >/dev/null 2>"$err"
check "--jo=1: ambiguous, naming --jobs and --joblog" sh -c "head -n 1 '$err' | grep -q \"option '--jo' is ambiguous (--jobs, --joblog)\""
rq run j --quiet=yes >/dev/null 2>"$err"
check "--quiet=yes: takes no argument" sh -c "head -n 1 '$err' | grep -q 'takes no argument'"

# ---- did you mean -----------------------------------------------------------------------
rq rn j >/dev/null 2>"$err"
check "verb rn: exit 2" [ $? -eq 2 ]
check "  did you mean 'run'?" grep -q "unknown verb 'rn' (did you mean 'run'?)" "$err"
rq record inf x >/dev/null 2>"$err"
check "record inf: exit 2, did you mean 'record info', then the synopsis alone (6 lines in all)" \
    sh -c "[ $? -eq 2 ] && grep -q \"unknown 'record inf' (did you mean 'record info'?)\" '$err' && [ \$(wc -l <'$err') -eq 6 ] && tail -n 1 '$err' | grep -q \"See 'railquake help record'\""
rq solve model=2d record=sine:5:2 --ot x.csv >/dev/null 2>"$err"
check "--ot: did you mean '--out'?" grep -q "did you mean '--out'?" "$err"
rq solve model=2d record=sine:5:2 -out x.csv >/dev/null 2>"$err"
check "-out: did you mean '--out'?" grep -q "did you mean '--out'?" "$err"
(cd "$RQ_TOP" && rq solve model=2d record=sine:5:2 pga=0.05 duration_s=0.5) >/dev/null 2>"$err"
check "key pga: exit 2" [ $? -eq 2 ]
check "  did you mean 'pga_g'?" grep -q "unknown key 'pga' (did you mean 'pga_g'?)" "$err"
(cd "$RQ_TOP" && rq solve model=2d record=sine:5:2 pga_g=0.05 duration_s=0.5 solver.integratr=zhai) >/dev/null 2>"$err"
check "solver.integratr: did you mean 'integrator'?" grep -q "did you mean 'integrator'?" "$err"
mk_campaign k "record = sine:5:2" "pga_g = 0.01"
rq plan jobs/k.campaign >/dev/null 2>"$err"
check "campaign key 'record': did you mean 'records'?" grep -q "jobs/k.campaign:2: error: unknown key 'record' (did you mean 'records'?)" "$err"

# ---- help ---------------------------------------------------------------------------------
rq help run >"$out" 2>&1
check "help run exits 0" [ $? -eq 0 ]
check "  prints run's usage" grep -q "^usage: railquake run" "$out"
rq help >"$out" 2>&1
check "help lists the verbs" grep -q "reduce NAME|DIR" "$out"
rq help rn >/dev/null 2>"$err"
check "help rn: exit 2, did you mean 'run'" grep -q "did you mean 'run'" "$err"

# ---- the man page --------------------------------------------------------------------------
if command -v man >/dev/null 2>&1; then
    MANWIDTH=80 man -l "$RQ_TOP/man/railquake.1" >"$out" 2>"$err"
    check "man -l man/railquake.1 exits 0" [ $? -eq 0 ]
    check "  no groff warnings" [ ! -s "$err" ]
    check "  has NAME, SYNOPSIS, EXIT STATUS" sh -c "grep -q '^NAME' '$out' && grep -q '^SYNOPSIS' '$out' && grep -q '^EXIT STATUS' '$out'"
    for verb in record solve plan run status worker submit reduce help; do
        check "  describes $verb" grep -q "^       $verb" "$out"
    done
    for opt in --jobs --retries --timeout --halt --out --history --dry-run --prune --refine --throttle; do
        check "  names $opt" grep -q -- "$opt" "$out"
    done
else
    ok "# SKIP man is not installed"
fi
# -o: the binary under test is installed as it is (make builds nothing in the tree)
b=$(dirname "$RQ_BIN")
make -s -C "$RQ_TOP" -o "$b/railquake" install BUILD="$b" DESTDIR="$RQ_TMP/root" PREFIX=/usr >/dev/null 2>"$err"
check "make install DESTDIR=... exits 0" [ $? -eq 0 ]
check "  installs share/man/man1/railquake.1" [ -f "$RQ_TMP/root/usr/share/man/man1/railquake.1" ]
check "  and the binary" [ -x "$RQ_TMP/root/usr/bin/railquake" ]
"$RQ_TMP/root/usr/bin/railquake" solve model=2d record=sine:5:2 pga_g=0.05 duration_s=1 \
    --reproducible --out "$RQ_TMP/i.csv" 2>"$err"
check "the installed program solves from anywhere (PREFIX/share/railquake/models)" \
    cmp -s "$RQ_TMP/x.csv" "$RQ_TMP/i.csv"
mkdir -p "$RQ_TMP/elsewhere"
(cd "$RQ_TMP/elsewhere" && "$RQ_TMP/root/usr/bin/railquake" solve model=2d pga_g=0.05 duration_s=1 \
    record=stochastic:records/medium-soil.site:1 --reproducible >"$RQ_TMP/s1.csv" 2>"$err")
check "... and the demo's stochastic site from anywhere (PREFIX/share/railquake/records)" [ $? -eq 0 ]
(cd "$RQ_TOP" && rq solve model=2d pga_g=0.05 duration_s=1 record=stochastic:records/medium-soil.site:1 \
    --reproducible >"$RQ_TMP/s2.csv" 2>"$err")
check "... the same bytes (and job ID) as the site found in the project: its content is hashed" \
    cmp -s "$RQ_TMP/s1.csv" "$RQ_TMP/s2.csv"

# install takes the shipped campaigns, not a local campaign's queue and journal beside them
t=$RQ_TMP/tree
mkdir -p "$t/jobs/demo/queue/pending" "$t/tools"
for f in Makefile records models man; do ln -s "$RQ_TOP/$f" "$t/$f"; done
cp "$RQ_TOP"/jobs/*.campaign "$t/jobs/"
printf 'name = mine\nmodel = 2d\nrecords = sine:5:1\npga_g = 0.01\n' >"$t/jobs/mine-local.campaign"
echo 'model = test' >"$t/jobs/demo/queue/pending/j0123456789abcde.job"
echo 'start' >"$t/jobs/demo/journal"
make -s -C "$t" -o "$b/railquake" install BUILD="$b" DESTDIR="$RQ_TMP/root2" PREFIX=/usr >/dev/null 2>"$err"
inst=$RQ_TMP/root2/usr/share/railquake/jobs
shipped=$(sed -n '/^SHIPPED_CAMPAIGNS = /,/[^\\]$/p' "$RQ_TOP/Makefile" | sed 's/^SHIPPED_CAMPAIGNS = //; s/\\$//' | tr -s ' \n' '\n' | grep . | sort)
installed=$(ls "$inst" | sed 's/\.campaign$//' | sort)
check "make install copies the shipped campaigns ($(echo "$shipped" | wc -l)), not a local one" \
    [ "$installed" = "$shipped" ]
if [ -d "$RQ_TOP/.git" ] && command -v git >/dev/null 2>&1; then
    check "... the Makefile's list is every campaign the tree tracks" \
        [ "$(git -C "$RQ_TOP" ls-files 'jobs/*.campaign' | sed 's|^jobs/||; s|\.campaign$||' | sort)" = "$shipped" ]
else
    ok "# SKIP not a git checkout"
fi
check "  and nothing of a campaign run in the tree (no jobs/demo/)" [ ! -e "$inst/demo" ]
# ... and of records/ and models/ the shipped kinds alone, as regular files
t=$RQ_TMP/tree3
mkdir -p "$t/jobs" "$t/records" "$t/models/profiles"
for f in Makefile man; do ln -s "$RQ_TOP/$f" "$t/$f"; done
cp "$RQ_TOP"/jobs/*.campaign "$t/jobs/"
cp "$RQ_TOP"/records/*.rec "$RQ_TOP"/records/*.site "$t/records/"
cp "$RQ_TOP"/models/*.params "$RQ_TOP"/models/README.md "$t/models/"
cp "$RQ_TOP"/models/profiles/* "$t/models/profiles/"
echo scratch >"$t/records/my-notes.txt~"
echo old >"$t/models/crh-2d.params.orig"
make -s -C "$t" -o "$b/railquake" install BUILD="$b" DESTDIR="$RQ_TMP/root3" PREFIX=/usr >/dev/null 2>"$err"
share=$RQ_TMP/root3/usr/share/railquake
check "make install: every shipped record and parameter file" \
    sh -c "[ \$(ls '$share'/records/*.rec | wc -l) -eq $(ls "$RQ_TOP"/records/*.rec | wc -l) ] && [ -f '$share/models/crh-3d.params' ] && [ -f '$share/models/profiles/s1002.prof' ]"
check "  no editor backup or scratch file beside them" \
    sh -c "[ ! -e '$share/records/my-notes.txt~' ] && [ ! -e '$share/models/crh-2d.params.orig' ]"
done_testing
