#!/usr/bin/env bash
# The trolley at a position on rails ([trolley], `reduce --rail`, docs/trolley.md) on the
# shipped coarse bridge. Its rails are made here from the mesh (not the generator's): one line
# along the span through each node of the TROLLEY set, the top flange's nodes at that
# node's y and z ordered by x. At mid-span, where every rail has a node, the wheels stand
# on exactly TROLLEY's nodes: c1 and m1 by `reduce --rail ... --position` must equal
# `reduce --at TROLLEY` to 1e-6, and a case with trolley.position_m there must give the
# hung bridge the same frequencies as the case without it. Between nodes, c1 must lie
# between the neighbouring nodes' values. Bad input exits 2 naming the key: a position
# off the rail, a rail set that is not a line, a wheel between nodes under the displacement
# drive (which enforces the motion of nodes; tests/test_trolley_between_nodes.sh hangs
# the hoist between nodes for the other drives and the study). A sweep
# over trolley.position_m (mid-span and the next node) runs both cases, each with the c1 of
# `reduce --rail` at its position.
source tests/lib.sh
plan 13
out="$TESTS_OUT/trolley_position"; rm -rf "$out"; mkdir -p "$out"
num() { awk -v k="\"$1\"" -F': *' '$1 ~ k { gsub(/[ ,]/, "", $2); print $2; exit }' "$2"; }
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { exit !(a == a + 0 && (a - b < 0 ? b - a : a - b) <= tol * (b < 0 ? -b : b)) }'; }
bridge=meshes/bridge_coarse.inp
deck="$out/bridge_rails.inp"
# rails R1..R5 (one per TROLLEY node; the first node at each x, the flange's, not the
# trolley pads' node beside it) and BADRAIL (R1 with two nodes swapped) into
# rails.inp; rails.txt gets each rail's arc length at its TROLLEY node, at the next node
# and at its end
awk -v sets="$out/rails.inp" -v info="$out/rails.txt" -f tests/trolley_rails.awk "$bridge"
awk -v sets="$out/rails.inp" '/^\*STEP/ && !done { while ((getline l < sets) > 0) print l; done = 1 } { print }' "$bridge" > "$deck"
s_mid=$(awk 'NR == 1 { print $1 }' "$out/rails.txt"); s_next=$(awk 'NR == 1 { print $2 }' "$out/rails.txt")
len=$(awk 'NR == 1 { print $3 }' "$out/rails.txt")
same=$(awk -v s="$s_mid" '{ d = $1 - s; if (d * d > 1e-18) bad = 1 } END { print NR == 5 && !bad }' "$out/rails.txt")
check "five rails through TROLLEY's nodes, each with a node at the same arc length $s_mid m" test "$same" = 1
rails=R1,R2,R3,R4,R5
"$FEHYBRID" reduce "$deck" --at TROLLEY --json > "$out/at.json" 2> "$out/at.err"
"$FEHYBRID" reduce "$deck" --rail $rails --position "$s_mid" --json > "$out/rail.json" 2> "$out/rail.err"
c_at=$(num c1_n_per_m "$out/at.json"); c_rail=$(num c1_n_per_m "$out/rail.json")
check "c1 at mid-span on the rails ($c_rail) equals c1 at TROLLEY ($c_at) to 1e-6" within "$c_rail" "$c_at" 1e-6
check "m1 at mid-span on the rails equals m1 at TROLLEY to 1e-6" within "$(num m1_kg "$out/rail.json")" "$(num m1_kg "$out/at.json")" 1e-6
# between nodes: a third of a segment past mid-span, c1 between the two nodes' (the
# mid-span node sits on a diaphragm, the next one on the bare flange, softer)
"$FEHYBRID" reduce "$deck" --rail $rails --position "$(awk -v s="$s_mid" -v n="$s_next" 'BEGIN { printf "%.17g", s + (n - s) / 3 }')" --json > "$out/between.json" 2> "$out/between.err"
"$FEHYBRID" reduce "$deck" --rail $rails --position "$s_next" --json > "$out/next.json" 2> "$out/next.err"
check "c1 a third of a segment past mid-span lies between mid-span's and the next node's" \
  awk -v a="$c_at" -v b="$(num c1_n_per_m "$out/between.json")" -v c="$(num c1_n_per_m "$out/next.json")" \
    'BEGIN { exit !(a != c && (b - a) * (b - c) < 0) }'
expect_exit "reduce: a position off the rail exits 2" 2 "off the rail" -- "$FEHYBRID" reduce "$deck" --rail R1 --position "$(awk -v l="$len" 'BEGIN { print l + 1 }')"
expect_exit "reduce: a rail set out of order exits 2" 2 "BADRAIL is not a line" -- "$FEHYBRID" reduce "$deck" --rail BADRAIL --position 1
# the case: the hung bridge's modes with the trolley at mid-span on the rails, and without
mkcase() { { printf '[structure]\nmesh = "%s"\nattach = "TROLLEY"\n' "$(cd "$out" && pwd)/bridge_rails.inp"; printf '%s\n' "$@"; } > "$out/$name.toml"; }
name=plain; mkcase
name=mid; mkcase '[trolley]' "rail = \"$rails\"" "position_m = $s_mid"
"$FEHYBRID" modes "$out/plain.toml" --json > "$out/plain.json" 2> "$out/plain.err"
"$FEHYBRID" modes "$out/mid.toml" --json > "$out/mid.json" 2> "$out/mid.err"
fr() { awk '/"frequencies_hz"/ { gsub(/.*\[|\].*/, ""); print; exit }' "$1"; }
check "case: the hung bridge's frequencies with trolley.position_m at mid-span equal those without" \
  awk -v a="$(fr "$out/plain.json")" -v b="$(fr "$out/mid.json")" 'BEGIN { n = split(a, x, /, */); m = split(b, y, /, */)
    ok = n == m && n > 3; for (i = 1; i <= n; i++) { d = x[i] - y[i]; if (d * d > 1e-12 * x[i] * x[i]) ok = 0 } exit !ok }'
name=off; mkcase '[trolley]' "rail = \"$rails\"" "position_m = $(awk -v l="$len" 'BEGIN { print l + 1 }')"
"$FEHYBRID" modes "$out/off.toml" > /dev/null 2> "$out/off.err"; rc=$?
check "case: a position off the rail exits 2 naming trolley.position_m" test "$rc" = 2 -a -n "$(grep -l 'trolley.position_m' "$out/off.err")"
name=between; mkcase '[trolley]' "rail = \"$rails\"" "position_m = $(awk -v s="$s_mid" -v n="$s_next" 'BEGIN { printf "%.17g", s + (n - s) / 3 }')"
"$FEHYBRID" transient "$out/between.toml" --drive displacement > /dev/null 2> "$out/between_case.err"; rc=$?
check "case: the displacement drive between rail nodes exits 2 naming trolley.position_m" test "$rc" = 2 -a -n "$(grep -l 'trolley.position_m' "$out/between_case.err")"
name=badrail; mkcase '[trolley]' 'rail = "BADRAIL"' 'position_m = 1'
"$FEHYBRID" modes "$out/badrail.toml" > /dev/null 2> "$out/badrail.err"; rc=$?
check "case: a rail set that is not a line exits 2 naming trolley.rail" test "$rc" = 2 -a -n "$(grep -l 'trolley.rail' "$out/badrail.err")"
"$FEHYBRID" transient "$out/plain.toml" --set "trolley.rail=\"$rails\"" --set "trolley.position_m=$(awk -v l="$len" 'BEGIN { print l + 1 }')" > /dev/null 2> "$out/set.err"; rc=$?
check "--set trolley.position_m off the rail exits 2 naming the key" test "$rc" = 2 -a -n "$(grep -l 'trolley.position_m' "$out/set.err")"
# a sweep over the position: two cases, each reduced at its own place
printf '[simulation]\nduration_s = 0.2\n[structure]\nmesh = "bridge_rails.inp"\ngirder_from_mesh = true\n[transient]\ndrive = "displacement"\nend_s = 0.05\n[trolley]\nrail = "%s"\n' "$rails" > "$out/sw_case.toml"
printf '[sweep]\ncase = "sw_case.toml"\nfigures = ["transient.dynamic_factor"]\n[vary]\n"trolley.position_m" = [%s, %s]\n' "$s_mid" "$s_next" > "$out/sw.toml"
"$FEHYBRID" sweep "$out/sw.toml" -o "$out/sw_out" --json > "$out/sw.json" 2> "$out/sw.err"
check "a sweep over trolley.position_m runs its two cases" grep -q '"done": 2, "failed": 0' "$out/sw.json"
sweep_c1() { python3 - "$out/sw_out" "$1" <<'PY'
import glob, json, sys
for f in glob.glob(sys.argv[1] + "/cases/*/summary.json"):
    s = json.load(open(f)).get("structure", {})
    if abs(s.get("trolley_position_m", -1) - float(sys.argv[2])) < 1e-9: print(repr(s["reduce"]["c1_n_per_m"]))
PY
}
a=$(sweep_c1 "$s_mid"); b=$(sweep_c1 "$s_next")
check "the sweep's c1 at $s_mid m ($a) and $s_next m ($b) are reduce --rail's" \
  sh -c "awk -v a='$a' -v b='$c_at' 'BEGIN { exit !(a != \"\" && (a - b)^2 <= 1e-12 * b * b) }' && awk -v a='$b' -v b='$(num c1_n_per_m "$out/next.json")' 'BEGIN { exit !(a != \"\" && (a - b)^2 <= 1e-12 * b * b) }'"
