#!/bin/sh
# Install the Debian packages railquake needs, only those that are missing.
#
#   sh tools/deps.sh            what the program and its main job need (make demo,
#                               make paper): the compiler, SUNDIALS, SuiteSparse (KLU),
#                               FFTW, and gnuplot for the report's figures
#   sh tools/deps.sh --tests    and what only the test suite needs (make test)
#   --list                      print the selected packages, one a line; install nothing
#   --dry-run                   print what is missing and the apt-get command; install
#                               nothing
# RQ_DEPS_TESTS=1 is --tests; RQ_DEPS_EXTRA="PKG ..." adds packages to the selection.
# Idempotent: when everything is present it costs one dpkg-query per package.
#
# Services: the test set holds daemons (munge, slurmctld, slurmd; tests/slurm.t starts
# its own single-node Slurm with tools/slurm-ci.sh). While they are installed a
# policy-rc.d forbids starting any service, and the ones installed here are disabled
# afterwards, so none is left running or enabled at boot.
set -eu
# The program and the main job. (libsuitesparse-dev brings liblapack-dev with it: a
# dependency of the package, not of railquake, which does not link LAPACK.)
main="make gcc libc6-dev libsundials-dev libsuitesparse-dev libfftw3-dev gnuplot-nox"
# Only the tests: LAPACKE (eigenvalues in test_model2d/3d), libpng (tools/pngregions.c),
# GNU Parallel (bench_spool's comparison), Slurm and munge (tests/slurm.t), man-db
# (tests/cli.t reads the man page with man -l).
tests="liblapacke-dev liblapack-dev libpng-dev parallel slurmctld slurmd slurm-client munge man-db"
# Only the tests, and allowed to fail (the two tests that need them say they are
# skipped): LibreOffice Calc and Chromium open the reducer's CSV files and report.
tests_optional="libreoffice-calc chromium"
services="munge slurmctld slurmd"

mode=install with_tests=${RQ_DEPS_TESTS:-0}
for a in "$@"; do
    case $a in
    --tests) with_tests=1 ;;
    --list) mode=list ;;
    --dry-run | -n) mode=dry-run ;;
    *) echo "usage: sh tools/deps.sh [--tests] [--list | --dry-run]" >&2; exit 2 ;;
    esac
done
need="$main ${RQ_DEPS_EXTRA:-}"
optional=""
if [ "$with_tests" = 1 ]; then
    need="$need $tests"
    optional=$tests_optional
fi
if [ "$mode" = list ]; then
    # shellcheck disable=SC2086
    printf '%s\n' $need $optional
    exit 0
fi

missing_of() {
    for p in "$@"; do
        if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
            printf ' %s' "$p"
        fi
    done
}
# shellcheck disable=SC2086
missing=$(missing_of $need)
# shellcheck disable=SC2086
optional_missing=$(missing_of $optional)
if [ -z "$missing$optional_missing" ]; then
    [ "$mode" = dry-run ] && echo "deps: nothing to install (every package is there)"
    exit 0
fi
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
# The services among what will be installed.
new_services=""
for s in $services; do
    case " $missing " in *" $s "*) new_services="$new_services $s" ;; esac
done
apt="$sudo apt-get install -y -qq -o DPkg::Lock::Timeout=300 --no-install-recommends"
if [ "$mode" = dry-run ]; then
    [ -n "$missing" ] && echo "deps: would install:$missing" && echo "  $apt$missing"
    [ -n "$optional_missing" ] && echo "deps: would install for the tests (may fail):$optional_missing" &&
        echo "  $apt$optional_missing"
    [ -n "$new_services" ] && echo "deps: would keep from starting and disable:$new_services"
    exit 0
fi

# policy-rc.d (Debian's invoke-rc.d policy): exit 101 = "action forbidden", so dpkg
# starts no service while the packages are installed. An existing one is left alone.
policy=/usr/sbin/policy-rc.d
own_policy=0
if [ -n "$new_services" ] && [ ! -e "$policy" ]; then
    $sudo sh -c "printf '#!/bin/sh\nexit 101\n' >$policy && chmod 0755 $policy"
    own_policy=1
    trap '$sudo rm -f "$policy"' EXIT
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq || true
# DPkg::Lock::Timeout: wait for another apt-get holding the lock (parallel builds on
# one machine) instead of failing at once.
if [ -n "$missing" ]; then
    echo "deps: installing$missing"
    # shellcheck disable=SC2086
    $apt $missing
fi
if [ -n "$optional_missing" ]; then
    echo "deps: installing for the tests$optional_missing"
    # shellcheck disable=SC2086
    $apt $optional_missing ||
        echo "deps: could not install$optional_missing; the tests that need them will be skipped"
fi
# Not enabled at boot: systemd's and sysvinit's links of the services installed here.
for s in $new_services; do
    if command -v deb-systemd-helper >/dev/null 2>&1; then
        $sudo deb-systemd-helper disable "$s.service" >/dev/null 2>&1 || true
    fi
    if [ -e "/etc/init.d/$s" ] && command -v update-rc.d >/dev/null 2>&1; then
        $sudo update-rc.d "$s" disable >/dev/null 2>&1 || true
    fi
    if [ -d /run/systemd/system ]; then
        $sudo systemctl stop "$s.service" >/dev/null 2>&1 || true
    fi
done
[ -n "$new_services" ] && echo "deps: installed and disabled (not started at boot):$new_services"
[ "$own_policy" = 1 ] && $sudo rm -f "$policy" && trap - EXIT
exit 0
