#!/usr/bin/env bash
# report.html and the side-by-side page opened in headless Chromium (Debian's chromium,
# from scripts/install-deps.sh) from file://, as a reader would: every plot has a drawn
# series, the page's own script ran and counted them all, the console shows no script
# error, and the screenshot is not blank (tests/report_page_check.py). The run is short:
# the lumped girder as the FE structure (tests/data/transient), loose and pre-tensioned,
# the loose one compared with cases/measured_loose.csv. A copy of the page with one plot's
# lines removed and a script that throws must fail the same checks, so they can fail.
source tests/lib.sh
plan 6
if ! command -v chromium >/dev/null 2>&1; then
  for i in 1 2 3 4 5 6; do skip "report in headless Chromium ($i)" "chromium is not installed (scripts/install-deps.sh)"; done
  exit 0
fi
out="$TESTS_OUT/report_browser"
rm -rf "$out"; mkdir -p "$out/profile"
sets=(--set simulation.h_s=1e-4 --set transient.dt_s=1e-3 --set structure.nev=2
      --set "measured.file=\"$PWD/cases/measured_loose.csv\"")
"$FEHYBRID" tests/data/transient/girder_case.toml tests/data/transient/girder_case_tensioned.toml \
  -o "$out" "${sets[@]}" >"$out/run.log" 2>&1
check "two cases in one command write both reports and the side-by-side page" \
  test -s "$out/girder_case/report.html" -a -s "$out/girder_case_tensioned/report.html" -a -s "$out/compare.html"

# open PAGE NAME: Chromium's DOM after load, its screenshot and its console, into $out/NAME.*
open_page() {
  timeout 120 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$out/profile" \
    --enable-logging=stderr --v=0 --window-size=900,5200 --force-device-scale-factor=0.5 \
    --screenshot="$out/$2.png" --dump-dom "file://$1" >"$out/$2.dom" 2>"$out/$2.log"
}
page_ok() { python3 tests/report_page_check.py "$out/$1.dom" "$out/$1.png" "$out/$1.log" "$2" >"$out/$1.check"; }

open_page "$out/girder_case/report.html" single
check "report.html: 7 plots (hoist 3, dynamic factor, acceleration, spectrum, measured), all drawn, no script error, not blank" \
  page_ok single 7
open_page "$out/compare.html" pair
check "compare.html: 4 overlaid plots, all drawn, no script error, not blank" page_ok pair 4
check "compare.html states the relative difference of the dynamic factors" \
  grep -Eq 'Dynamic factor \(lumped model, load part\): B [0-9.]+ is <b>[0-9.]+ % (smaller|larger)</b>' "$out/compare.html"

# the checks can fail: one plot's series emptied, and a script that throws
python3 - "$out/girder_case/report.html" "$out/broken.html" <<'PY'
import re, sys
s = open(sys.argv[1], encoding="utf-8").read()
s = re.sub(r'(<path class="series"[^>]* d=")[^"]*"', r'\1"', s, count=2)   # the first plot's two series
s = s.replace("</body>", "<script>window.reportHelper.draw();</script></body>")
open(sys.argv[2], "w", encoding="utf-8").write(s)
PY
open_page "$out/broken.html" broken
page_ok broken 7
check "a page with an undrawn plot fails the check" grep -q "plot 1 has no drawn series" "$out/broken.check"
check "a page whose script throws fails the check" grep -q "console: .*Uncaught" "$out/broken.check"
