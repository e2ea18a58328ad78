#!/bin/sh
# report.html in a real browser: headless Chromium renders it offline and takes a
# screenshot; every figure the HTML names is there, in its frame (colour 3d6e99, see
# report.h), at its size, and drawn: at least 2 % of the frame's pixels are not white
# (a gnuplot figure here has about 4-6 %, a missing image's icon and text about 0.6 %).
# A control page with blank SVGs shows that the check can fail.
# Needs Debian's chromium (make test installs it through tools/deps.sh) and the
# libpng test helper build/tools/pngregions.
. tests/lib.sh
. tests/reduce_data.sh
command -v chromium >/dev/null 2>&1 ||
    skip_all "Chromium not installed (Debian chromium; 'make test' installs it with tools/deps.sh)"
command -v gnuplot >/dev/null 2>&1 ||
    skip_all "gnuplot not installed (Debian gnuplot-nox; tools/deps.sh installs it): no figures to render"
regions=$(dirname "$RQ_BIN")/tools/pngregions
[ -x "$regions" ] || skip_all "test helper $regions not built (make tests builds it; needs libpng-dev)"
cd "$RQ_TMP" || exit 1
mkdir tmp home
export TMPDIR="$RQ_TMP/tmp" RAILQUAKE_RECORDS="$RQ_TOP/records"
rq_synthetic demo
rq reduce demo >/dev/null 2>&1
check "reduce demo" [ $? -eq 0 ]
r=results/demo/report.html

# the figures in the HTML: relative, present, SVG
grep -o '<img class="plot" src="[^"]*" width="[0-9]*" height="[0-9]*"' "$r" |
    sed 's/.*src="\([^"]*\)" width="\([0-9]*\)" height="\([0-9]*\)"/\1 \2 \3/' >figs
check "four figures in report.html (Q/P, dP/P, superposition, fragility)" [ "$(wc -l <figs)" -eq 4 ]
while read -r src w h; do
    check "$src: relative name of an SVG beside the report" [ -f "results/demo/$src" ]
    check "$src: an SVG with drawn paths" [ "$(grep -c '<path' "results/demo/$src")" -ge 10 ]
done <figs

shoot() { # HTML PNG: the whole page in one tall window (the demo report is ~6,000 px), fresh profile, no network
    HOME="$RQ_TMP/home" timeout 120 chromium --headless --no-sandbox --disable-gpu \
        --disable-background-networking --disable-component-update --disable-sync \
        --no-first-run --disable-quic --hide-scrollbars \
        --user-data-dir="$RQ_TMP/chromium-profile" --window-size=1100,9000 \
        --screenshot="$2" "file://$RQ_TMP/$1" >>chromium.log 2>&1
}
shoot "$r" shot.png
check "Chromium wrote a screenshot" [ -s shot.png ]
"$regions" shot.png 3d6e99 >frames
[ -s frames ] || diag "$(tail -5 chromium.log)"
check "four figure frames in the screenshot" [ "$(wc -l <frames)" -eq 4 ]
i=0
while read -r src w h; do
    i=$((i + 1))
    set -- $(sed -n "${i}p" frames)
    check "$src: frame of $w x $h px plus its border" \
        [ "$(($3 - $1 + 1)) x $(($4 - $2 + 1))" = "$((w + 4)) x $((h + 4))" ]
    check "$src: drawn (${6:-0} of ${5:-0} px not white, at least 2 %)" [ "${6:-0}" -ge "$((${5:-1} / 50))" ]
done <figs

# control: the same page with blank figures fails the "drawn" test
mkdir blank
cp "$r" blank/
while read -r src w h; do
    printf '<svg xmlns="http://www.w3.org/2000/svg" width="%s" height="%s"></svg>\n' "$w" "$h" >"blank/$src"
done <figs
shoot blank/report.html blank.png
"$regions" blank.png 3d6e99 >blank.frames
check "control: blank figures are found ..." [ "$(wc -l <blank.frames)" -eq 4 ]
check "control: ... and judged blank" awk '$6 >= $5 / 50 { bad = 1 } END { exit bad }' blank.frames
done_testing
