#!/usr/bin/env bash
# The report's "Operational modal analysis" and "Model updating" sections, from what
# `fehybrid oma -o DIR/oma --model` and `fehybrid update -o DIR/update` wrote. The record:
# the 5-DOF chain (25.91 kg masses on 10 kN/m springs, fixed-free, 2 % modal damping,
# white forces, accelerations at 100 Hz, 10 % noise) simulated from its closed-form modes by
# the exact discrete recurrence, as UFF 58 at nodes 2..6 (+X); the deck the same chain of
# SPRING2 and MASS elements; the case to update starts from a deck whose lower springs are
# 1/1.2 and lower masses 1/0.85 of the chain's. `fehybrid report DIR` (DIR holding only oma/
# and update/) must show, parsed from the page (tests/report_oma_check.py): a
# stabilisation diagram with marks of each kind, one mark per pole of oma.json; the modes
# table with oma.json's frequencies; the MAC heat map with a cell per identified and FE mode,
# coloured by oma.json's value; the before/after table with update.json's numbers and the
# parameters' scales, and (on a deck of one spring set and one mass set, of which the
# frequencies see only the ratio) the parameter update could not determine named; and no
# raw JSON key. The same page with a cell removed, a frequency, an after value or a mark
# changed and a raw key written in must fail those checks; the page loads in headless
# Chromium. Then the study: a case whose
# output folder holds oma/ and update/ gets both sections in its report.html, its own
# sections kept.
source tests/lib.sh
plan 10
D="$TESTS_OUT/report_oma_update"
rm -rf "$D"; mkdir -p "$D"
F="$FEHYBRID"

python3 - "$D" <<'PY'
import sys
sys.path.insert(0, "tests")
from chain_record import K as k, M as m, simulate, write_uff
d = sys.argv[1]
write_uff(d + "/chain.uff", simulate(7), [2, 3, 4, 5, 6])
def deck(path, k_low, m_low):
    with open(path, "w") as fh:
        fh.write("*NODE\n" + "".join("%d, %d, 0, 0\n" % (i, i - 1) for i in range(1, 7)))
        fh.write("*ELEMENT, TYPE=SPRING2, ELSET=K_LOW\n1, 1, 2\n2, 2, 3\n")
        fh.write("*ELEMENT, TYPE=SPRING2, ELSET=K_HIGH\n3, 3, 4\n4, 4, 5\n5, 5, 6\n")
        fh.write("*ELEMENT, TYPE=MASS, ELSET=M_LOW\n12, 2\n13, 3\n14, 4\n")
        fh.write("*ELEMENT, TYPE=MASS, ELSET=M_TOP\n15, 5\n16, 6\n")
        fh.write("*SPRING, ELSET=K_LOW\n1, 1\n%.12g\n*SPRING, ELSET=K_HIGH\n1, 1\n%.12g\n" % (k_low, k))
        fh.write("*MASS, ELSET=M_LOW\n%.12g\n*MASS, ELSET=M_TOP\n%.12g\n" % (m_low, m))
        fh.write("*BOUNDARY\n1, 1, 6\n" + "".join("%d, 2, 6\n" % i for i in range(2, 7)))
deck(d + "/chain.inp", k, m)
with open(d + "/chain_one.inp", "w") as fh:      # one spring set, one mass set: only k/m is seen
    fh.write("*NODE\n" + "".join("%d, %d, 0, 0\n" % (i, i - 1) for i in range(1, 7)))
    fh.write("*ELEMENT, TYPE=SPRING2, ELSET=KA\n" + "".join("%d, %d, %d\n" % (i, i, i + 1) for i in range(1, 6)))
    fh.write("*ELEMENT, TYPE=MASS, ELSET=MA\n" + "".join("%d, %d\n" % (10 + i, i) for i in range(2, 7)))
    fh.write("*SPRING, ELSET=KA\n1, 1\n%g\n*MASS, ELSET=MA\n%g\n" % (k, m))
    fh.write("*BOUNDARY\n1, 1, 6\n" + "".join("%d, 2, 6\n" % i for i in range(2, 7)))
with open(d + "/unid.toml", "w") as fh:
    fh.write('[structure]\nmesh = "chain_one.inp"\nnev = 5\n\n[update]\nmeasured = "run/oma/oma.json"\nnev = 5\n'
             '[update.parameters.k_all]\nkind = "spring"\ntarget = "KA"\n'
             '[update.parameters.m_all]\nkind = "mass"\ntarget = "MA"\n')
deck(d + "/start.inp", k / 1.2, m / 0.85)
with open(d + "/case.toml", "w") as fh:
    fh.write('[structure]\nmesh = "start.inp"\nnev = 5\n\n[update]\nmeasured = "run/oma/oma.json"\nnev = 5\n'
             '[update.parameters.k_low]\nkind = "spring"\ntarget = "K_LOW"\n'
             '[update.parameters.m_low]\nkind = "mass"\ntarget = "M_LOW"\n')
PY

R="$D/run"
"$F" oma "$D/chain.uff" --model "$D/chain.inp" -o "$R/oma" >"$D/oma.log" 2>&1; rc_oma=$?
(cd "$D" && "$F" update case.toml -o run/update >"$D/update.log" 2>&1); rc_upd=$?
"$F" report "$R" >"$D/report.log" 2>&1; rc=$?
check "oma -o DIR/oma --model, update -o DIR/update, then report DIR (no summary.json): all exit 0" \
  test "$rc_oma$rc_upd$rc" = 000 -a -s "$R/report.html"
C="python3 tests/report_oma_check.py"
check "the stabilisation diagram: marks of each kind, each a pole of oma.json, all poles accounted for" \
  $C stab "$R/report.html" "$R/oma/oma.json"
check "the modes table: oma.json's frequencies, damping ratios and pole counts" $C modes "$R/report.html" "$R/oma/oma.json"
check "the MAC heat map: 5 x 5 cells of oma.json's values, darker for higher, axes labelled; the pairs' errors" \
  $C mac "$R/report.html" "$R/oma/oma.json"
(cd "$D" && "$F" update unid.toml -o unid/update >"$D/unid.log" 2>&1) && "$F" report "$D/unid" >>"$D/report.log" 2>&1
check "the updating tables: update.json's frequencies, errors, MAC, scales, singular values; an unidentifiable one named" bash -c '
  $1 update "$2/run/report.html" "$2/run/update/update.json" && $1 update "$2/unid/report.html" "$2/unid/update/update.json" &&
  python3 -c "import json,sys; sys.exit(0 if len(json.load(open(sys.argv[1]))[\"unidentifiable\"]) == 1 else 1)" "$2/unid/update/update.json"' \
  _ "$C" "$D"
check "no raw key of oma.json or update.json is shown" bash -c \
  'python3 tests/report_content_check.py rawkeys "$1" "$2" && python3 tests/report_content_check.py rawkeys "$1" "$3"' \
  _ "$R/report.html" "$R/oma/oma.json" "$R/update/update.json"

if command -v chromium >/dev/null 2>&1; then
  mkdir -p "$D/profile"
  timeout 120 chromium --headless --no-sandbox --disable-gpu --user-data-dir="$D/profile" --enable-logging=stderr --v=0 \
    --window-size=900,2400 --screenshot="$D/page.png" --dump-dom "file://$R/report.html" >"$D/page.dom" 2>"$D/page.log"
  check "in headless Chromium: the page's script ran, no script error, not blank; the diagram and heat map as loaded" bash -c '
    python3 tests/report_page_check.py "$1/page.dom" "$1/page.png" "$1/page.log" 0 >"$1/page.check" &&
    $2 stab "$1/page.dom" "$3" >>"$1/page.check" && $2 mac "$1/page.dom" "$3" >>"$1/page.check"' _ "$D" "$C" "$R/oma/oma.json"
else
  skip "the page in headless Chromium" "chromium is not installed (scripts/install-deps.sh)"
fi

# the checks can fail: a heat-map cell removed, a mode's frequency changed, the after
# frequency changed, a mark that is no pole, a raw key written in
python3 - "$R/report.html" "$D" <<'PY'
import re, sys
s = open(sys.argv[1], encoding="utf-8").read(); d = sys.argv[2]
def put(name, t):
    assert t != s, name
    open(d + "/" + name + ".html", "w", encoding="utf-8").write(t)
put("cell", re.sub(r'<rect class="cell".*?</rect>', "", s, count=1))
put("freq", re.sub(r'(<table class="oma-modes">.*?<td class="n">)([0-9.]+)', lambda m: m.group(1) + "%.4f" % (float(m.group(2)) * 1.01), s, count=1, flags=re.S))
put("after", re.sub(r'(<table class="update-freqs">(?:.*?<td class="n">){4})([0-9.]+)', lambda m: m.group(1) + "%.4f" % (float(m.group(2)) + 0.01), s, count=1, flags=re.S))
put("mark", re.sub(r'(<title>order [0-9]+: )([0-9.]+)', lambda m: m.group(1) + "%.4f" % (float(m.group(2)) + 0.5), s, count=1))
put("raw", s.replace("Parameters the data cannot determine", "unidentifiable f_error", 1))
PY
check "copies with a cell removed, a frequency, an after value or a mark changed, a raw key: each fails" bash -c '
  ! $1 mac "$2/cell.html" "$3" >/dev/null && ! $1 modes "$2/freq.html" "$3" >/dev/null &&
  ! $1 update "$2/after.html" "$4" >/dev/null && ! $1 stab "$2/mark.html" "$3" >/dev/null &&
  ! python3 tests/report_content_check.py rawkeys "$2/raw.html" "$3" >/dev/null' _ "$C" "$D" "$R/oma/oma.json" "$R/update/update.json"

# the study: its output folder already holds oma/ and update/
S="$D/study"
mkdir -p "$S/plain" "$S/case" && cp -r "$R/oma" "$R/update" "$S/case/"
sets=(--set simulation.h_s=1e-4 --set transient.dt_s=1e-3 --set structure.nev=2)
"$F" tests/data/transient/girder_case.toml -o "$S/plain" "${sets[@]}" >"$S/plain.log" 2>&1
"$F" tests/data/transient/girder_case.toml -o "$S/case" "${sets[@]}" >"$S/case.log" 2>&1
check "the study's report.html with oma/ and update/ in its folder: its own sections, then the two new ones" bash -c '
  h() { grep -o "<h2>[^<]*</h2>" "$1"; }
  test "$(h "$1/case/report.html")" = "$(h "$1/plain/report.html"; echo "<h2>Operational modal analysis</h2>"; echo "<h2>Model updating</h2>")" &&
  $2 mac "$1/case/report.html" "$3" >/dev/null && $2 update "$1/case/report.html" "$4" >/dev/null' \
  _ "$S" "$C" "$R/oma/oma.json" "$R/update/update.json"

mkdir -p "$D/bad/oma" "$D/none"
printf '{"modes": [1, \n' >"$D/bad/oma/oma.json"
"$F" report "$D/none" >/dev/null 2>"$D/none.err"; rc_none=$?
check "a broken oma.json: exit 2 naming file:line; a folder with neither a run nor oma/update: exit 2" bash -c '
  "$1" report "$2/bad" >/dev/null 2>"$2/bad.err"; test $? = 2 && grep -q "report: .*bad/oma/oma.json:2" "$2/bad.err" &&
  test "$3" = 2 && grep -q "is no finished run" "$2/none.err" && test ! -e "$2/bad/report.html"' _ "$F" "$D" "$rc_none"
