#!/usr/bin/env bash
# The box-girder deck from `fehybrid mesh girder` runs unchanged in CalculiX (a peer, not
# the truth: ccx expands each S4 into a C3D8I brick), and its first six frequencies agree
# with ours mode by mode within 0.5 %.
#
# Why this deck and this limit: ccx's expanded thin plates converge slowly in plate
# bending, so on the bench's own plates (10 / 6 mm) a deck small enough for a test is
# not converged in ccx: at n = 8 its 3rd mode is 1.6 % and its 5th 9 % above ours, at
# n = 12 still 0.5 % and 2.4 % (ours moves by under 0.5 % from n = 8 to 16). With 30 mm
# plates the first six are beam modes in both programs and the gap closes as the mesh is
# refined (largest of the six: 0.49 % at n = 4, 0.30 % at n = 6, 0.25 % at n = 8,
# 0.18 % at n = 12; both from above, ccx slower), so n = 6 within 0.5 % is a check
# a wrong thickness, density, modulus or support would fail (E 2 % low moves every
# mode 1 %). The 0.1 % agreement of the issue is the bench's (n = 24 and 46, where ccx
# has converged). Skipped only when ccx is missing.
source tests/lib.sh
plan 8
names=("ccx runs the girder deck unchanged" "six frequencies from each" "mode 1" "mode 2" "mode 3" "mode 4" "mode 5" "mode 6")
if ! command -v ccx > /dev/null 2>&1; then
  for c in "${names[@]}"; do skip "$c" "ccx (calculix-ccx) is not installed"; done
  exit 0
fi
out="$TESTS_OUT/girder_ccx"; rm -rf "$out"; mkdir -p "$out"
"$FEHYBRID" mesh girder --n 6 --param nev=6 --param t_flange=0.03 --param t_web=0.03 --param t_diaphragm=0.03 \
  -o "$out/girder.inp" 2> "$out/mesh.err"
if ! (cd "$out" && OMP_NUM_THREADS=1 CCX_NPROC_EQUATION_SOLVER=1 ccx girder > ccx.log 2>&1) || grep -q '\*ERROR' "$out/ccx.log"; then
  fail "${names[0]} ($(grep -m3 ERROR "$out/ccx.log"))"
  for c in "${names[@]:1}"; do fail "$c (ccx failed)"; done
  exit 0
fi
pass "${names[0]}"
awk '/E I G E N V A L U E   O U T P U T/ { f = 1; next } f && NF == 5 && $1 + 0 > 0 { print $4 } f && /P A R T I C/ { exit }' \
  "$out/girder.dat" | head -6 > "$out/ccx.txt"
"$FEHYBRID" modes "$out/girder.inp" --json > "$out/ours.json" 2> "$out/ours.err"
python3 -c "import json,sys; [print(f) for f in json.load(open(sys.argv[1]))['frequencies_hz'][:6]]" "$out/ours.json" \
  > "$out/ours.txt" 2>> "$out/ours.err"
check "${names[1]}" test "$(wc -l < "$out/ccx.txt")" -eq 6 -a "$(wc -l < "$out/ours.txt")" -eq 6
paste "$out/ours.txt" "$out/ccx.txt" | awk '{ d = ($1 - $2) / $2; if (d < 0) d = -d
  printf "%s: mode %d ours %.6g Hz, ccx %.6g Hz, %.3f %% apart (limit 0.5 %%)\n", (d <= 0.005 ? "PASS" : "FAIL"), NR, $1, $2, 100 * d }'
n=$(paste "$out/ours.txt" "$out/ccx.txt" | wc -l)
for ((i = n + 1; i <= 6; i++)); do fail "mode $i (missing)"; done
