#!/bin/sh
# bench_sensitivity: the speed goal of issue 11, "the default sensitivity campaign and
# the limit curves of both 2D parameter sets: <= 10 min wall on two cores". Runs, in a
# scratch project (models and records linked, the records' data from ../shared/records),
# jobs/limitcurve.campaign as make limitcurve does (plan, run -j 2, reduce --refine to
# 4 %) and jobs/sensitivity.campaign as make sensitivity does, and prints the wall and
# CPU time of each and of both beside the goal. Long (tens of minutes on a shared
# machine): RQ_BENCH_SENSITIVITY=0 skips it.
set -u
build=${1:-build}
[ "${RQ_BENCH_SENSITIVITY:-1}" = 0 ] && { echo "skipped (RQ_BENCH_SENSITIVITY=0)"; exit 0; }
top=$(pwd)
rq=$(cd "$build" && pwd)/railquake
[ -d ../shared/records ] || { echo "skipped: ../shared/records not found (the paper records)"; exit 0; }
export RAILQUAKE_RECORDS="$(cd ../shared/records && pwd)"
dir=$(mktemp -d "${TMPDIR:-/tmp}/rq-bench-sensitivity.XXXXXX")
trap 'rm -rf "$dir"' EXIT
mkdir "$dir/jobs"
ln -s "$top/models" "$dir/models"
ln -s "$top/records" "$dir/records"
cp "$top/jobs/limitcurve.campaign" "$top/jobs/sensitivity.campaign" "$dir/jobs/"
cd "$dir" || exit 1
# wall and CPU (user + system of the children: the jobs) of one command
timed() {
    bash -c 'TIMEFORMAT="%R %U %S"; time "$@" >/dev/null 2>&1' timed "$@" 2>&1 | tail -n 1
}
lc=$(timed sh -c "'$rq' plan jobs/limitcurve.campaign && '$rq' run limitcurve -j 2; \
    '$rq' reduce limitcurve --qp-limits 0.2,0.8 --unloading-limits 0.6 --lift-limits 25 \
    --refine --refine-tol 4% --refine-bases max_qp,max_unloading,max_lift_mm --keep-going -j 2")
se=$(timed sh -c "'$rq' plan jobs/sensitivity.campaign && '$rq' run sensitivity -j 2; \
    '$rq' reduce sensitivity")
nlc=$(ls results/limitcurve/jobs | wc -l)
nse=$(ls results/sensitivity/jobs | wc -l)
echo "$lc" "$se" | awk -v a="$nlc" -v b="$nse" '{
    printf "limit curves (both 2D sets, 15 frequencies): %d jobs, %.0f s wall, %.0f s CPU\n", a, $1, $2 + $3
    printf "sensitivity (13 variations x 2 sets x 6 records, the ladder): %d jobs, %.0f s wall, %.0f s CPU\n", b, $4, $5 + $6
    printf "both: %.0f s wall   goal: <= 600 s on two cores\n", $1 + $4
}'
