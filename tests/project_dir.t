#!/bin/sh
# project_dir.t — every path of a campaign resolves from its project, never from where
# a command was started: plan, run, status, worker and reduce given absolute paths from
# another directory find the same queue, parameter files and results as from the
# project itself; a done job is never put back to pending because of the directory a
# command started in; a campaign file kept outside jobs/ belongs to the directory plan
# was started in, which plan records.
. "$RQ_TOP/tests/lib.sh"
. "$RQ_TOP/tests/spool_lib.sh"
cd "$RQ_TMP" || exit 1
P=$RQ_TMP/proj
mkdir -p "$P/jobs" elsewhere
cp -R "$RQ_TOP/models" "$P/models"
# two 2D jobs whose parameter file (and its profiles) are relative to the project
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.01, 0.02\nduration_s = 0.5\nparams = models/crh-2d.params\n' \
    >"$P/jobs/demo.campaign"
cd "$P" || exit 1
rq plan jobs/demo.campaign >o 2>e && rq run demo -j 2 >o 2>e
check "in the project: plan and run finish both jobs" [ "$(qn demo done)" -eq 2 ]
check "plan recorded the project" [ "$(cat jobs/demo/project)" = "$P" ]
cp -R results/demo/jobs "$RQ_TMP/results-before"

cd "$RQ_TMP/elsewhere" || exit 1
rq run "$P/jobs/demo" -j 2 >o 2>e
check "from elsewhere: run /abs/jobs/demo exits 0" [ $? -eq 0 ]
check "... puts no done job back to pending" sh -c "! grep -q ' requeue ' '$P/jobs/demo/journal' && ! grep -q 'back to pending' e"
check "... and both are still done" [ "$(cd "$P" && qn demo done)" -eq 2 ]
rq status "$P/jobs/demo" >st 2>&1
check "status from elsewhere: 2 done, 0 failed" sh -c "grep -Eq '^  done +2\$' st && ! grep -Eq '^  failed +[1-9]' st"
rq plan "$P/jobs/demo.campaign" >o 2>e
check "plan /abs/demo.campaign from elsewhere: nothing new" grep -q "0 new, 2 already queued" o
check "... and no queue made here" [ ! -e jobs ]
rq reduce "$P/jobs/demo" >o 2>e
check "reduce /abs/jobs/demo from elsewhere reads the project's results" [ -s "$P/results/demo/peaks.csv" ]
check "... and says the paths it prints are the project's" grep -q "^reduce: in the project .* (the paths below are relative to it)" o
check "... and writes nothing here" [ ! -e results ]
check "the results are the same bytes as before" diff -r "$RQ_TMP/results-before" "$P/results/demo/jobs"

# A new campaign, planned and run from elsewhere only.
printf 'model = 2d\nrecords = sine:5:2\npga_g = 0.03\nduration_s = 0.5\nparams = models/crh-2d.params\n' \
    >"$P/jobs/far.campaign"
rq plan "$P/jobs/far.campaign" >o 2>e && rq run "$P/jobs/far" -j 1 >o 2>e
check "a campaign planned and run from elsewhere: done, its params found" [ "$(cd "$P" && qn far done)" -eq 1 ]
check "... its result in the project's results/" [ "$(cd "$P" && rn far)" -eq 1 ]
id=$(ls "$P/jobs/far/queue/done" | sed 's/\.job$//')
(cd "$P" && rq plan jobs/far.campaign >/dev/null 2>&1)
"$RQ_BIN" worker "$P/jobs/far" "$id" >o 2>e
check "worker /abs/jobs/far ID from elsewhere: already done" grep -q "already done" o

# A campaign file outside any jobs/ directory belongs to where plan started.
printf 'model = test\nrecords = sine:5:2\npga_g = 0.01\n' >"$RQ_TMP/loose.campaign"
(cd "$P" && rq plan "$RQ_TMP/loose.campaign" >/dev/null 2>&1)
check "plan of a loose campaign file from the project queues it there" [ "$(cd "$P" && qn loose pending)" -eq 1 ]
rq run "$P/jobs/loose" -j 1 >o 2>e
check "... and a run from elsewhere finishes it there" [ "$(cd "$P" && rn loose)" -eq 1 ]
done_testing
