#!/usr/bin/env bash
# The hoist hung between rail nodes (docs/trolley.md, src/pipeline/study/case_model.c): the drum
# axle joined to each wheel's point by a distributing spring, c3/n [1, -w^T; -w, w w^T]
# through the rail's coupling vector w, and the study's reduction loaded by the same w.
# - A simply supported B31 beam (span 10 m, 0.1 m square, 40 elements) whose density is
#   1/1000 of steel's, so that its mass (0.8 kg) is small against the drum's 1000 kg: the
#   hung drum's vertical frequency at a point between nodes must be the spring-mass one,
#   1/(2 pi) sqrt(k_eff / m3) with 1/k_eff = 1/c3 + a^2 b^2 / (3 EI L) + a b / (kappa G A L),
#   within 1 % (at 1.1 m and 6.62 m, where the nearest node's figure is 5 % and 1.5 % off).
# - The shipped coarse bridge with five rails through TROLLEY's nodes (as in
#   tests/test_trolley_position.sh): with the wheels on a node (mid-span) the hung
#   bridge's frequencies and the study's c1 equal those of the case without [trolley] to
#   1e-12; the hung bridge's first vertical frequency (the first mode with over 10 % of
#   the mass in z) and c1 just before, at and just after a node (1e-5 m either side) agree
#   to 1e-5, and a third and two thirds of the way between two nodes they lie between the
#   nodes' values. The frequency's check between nodes takes c3 a tenth of Table 2's
#   (1.8e7 N/m, still four times c1): with Table 2's c3, forty times c1, the five wheels
#   are all but rigidly tied to the drum, and the frequency follows the flange's local
#   bending between the nodes, which dips some 0.15 % below both nodes' values in the
#   middle of the segment (docs/trolley.md). The study between nodes runs (coupled
#   drive) and its c1 is that of `reduce --rail` at its position, to 1e-9.
source tests/lib.sh
plan 10
out="$TESTS_OUT/trolley_between_nodes"; rm -rf "$out"; mkdir -p "$out"
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { exit !(a == a + 0 && (a - b < 0 ? b - a : a - b) <= tol * (b < 0 ? -b : b)) }'; }
between() { awk -v a="$1" -v x="$2" -v b="$3" 'BEGIN { exit !(a != b && (x - a) * (x - b) < 0) }'; }
# the first mode with over 10 % of the model's mass in z, from `modes --json`
fvert() { python3 - "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
tot = d["total_mass_kg"][2]
print(next(repr(m["f_hz"]) for m in d["modes"] if m["effective_mass_kg"][2] > 0.1 * tot))
PY
}
json_num() { python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
for k in sys.argv[2].split("."): d = d[k]
print(repr(d))' "$1" "$2"; }

# ---- the B31 beam against the closed form
awk 'BEGIN { n = 40; L = 10
  print "*NODE"; for (i = 0; i <= n; i++) printf "%d, %.17g, 0, 0\n", i + 1, L * i / n
  print "*ELEMENT, TYPE=B31, ELSET=BEAM"; for (i = 1; i <= n; i++) printf "%d, %d, %d\n", i, i, i + 1
  print "*NSET, NSET=RAIL"; for (i = 1; i <= n + 1; i++) print i
  print "*NSET, NSET=TROLLEY"; print n / 2 + 1
  print "*MATERIAL, NAME=STEEL"; print "*ELASTIC"; print "2.1E11, 0.3"; print "*DENSITY"; print "7.85"
  print "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT"; print "0.1, 0.1"; print "0., 1., 0."
  print "*BOUNDARY"; print "1, 1, 4"; print n + 1 ", 2, 3" }' > "$out/beam.inp"
for a in 1.1 6.62; do
  printf '[hoist]\nm3 = 1000.0\nm2 = 0.001\nc3 = 1000000.0\n[structure]\nmesh = "beam.inp"\nnev = 8\n[trolley]\nposition_m = %s\n' "$a" > "$out/beam_$a.toml"
  if "$FEHYBRID" modes "$out/beam_$a.toml" --json > "$out/beam_$a.json" 2> "$out/beam_$a.err"; then
    got=$(fvert "$out/beam_$a.json")
    want=$(awk -v a="$a" 'BEGIN { E = 2.1e11; G = E / 2.6; A = 0.01; I = 1e-4 / 12; L = 10; b = L - a; pi = 4 * atan2(1, 1)
      fl = 1 / 1e6 + a * a * b * b / (3 * E * I * L) + a * b / (5 / 6 * G * A * L); printf "%.17g", sqrt(1 / fl / 1000) / (2 * pi) }')
    check "B31 beam, drum at $a m (between nodes): vertical frequency $got Hz within 1 % of the spring-mass $want Hz" \
      within "$got" "$want" 0.01
  else fail "B31 beam, drum at $a m: modes ran ($(head -c 300 "$out/beam_$a.err"))"; fi
done

# ---- the coarse bridge with five rails through TROLLEY's nodes
bridge=meshes/bridge_coarse.inp
deck="$out/bridge_rails.inp"
awk -v sets="$out/rails.inp" -v info="$out/rails.txt" -f tests/trolley_rails.awk "$bridge"
awk -v sets="$out/rails.inp" '/^\*STEP/ && !done { while ((getline l < sets) > 0) print l; done = 1 } { print }' "$bridge" > "$deck"
s0=$(awk 'NR == 1 { print $1 }' "$out/rails.txt"); s1=$(awk 'NR == 1 { print $2 }' "$out/rails.txt")
rails=R1,R2,R3,R4,R5
# mkcase NAME [POSITION [C3]]
mkcase() { { printf '[simulation]\nduration_s = 0.2\n[structure]\nmesh = "bridge_rails.inp"\nattach = "TROLLEY"\ngirder_from_mesh = true\n[transient]\nend_s = 0.02\n'
             [ -n "$2" ] && printf '[trolley]\nrail = "%s"\nposition_m = %s\n' "$rails" "$2"
             [ -n "$3" ] && printf '[hoist]\nc3 = %s\n' "$3"; } > "$out/$1.toml"; }
at() { awk -v a="$1" -v b="$2" -v f="$3" 'BEGIN { printf "%.17g", a + (b - a) * f }'; }
# on a node: the same as without [trolley]
mkcase plain ""; mkcase node "$s0"
for n in plain node; do
  "$FEHYBRID" modes "$out/$n.toml" --json > "$out/$n.modes.json" 2> "$out/$n.modes.err"
  "$FEHYBRID" run "$out/$n.toml" -o "$out/$n.run" > /dev/null 2> "$out/$n.run.err"
done
check "wheels on a node: the hung bridge's frequencies equal those without [trolley] to 1e-12" python3 -c '
import json, sys
a, b = (json.load(open(f))["frequencies_hz"] for f in sys.argv[1:3])
sys.exit(not (len(a) == len(b) > 3 and all(abs(x - y) <= 1e-12 * abs(x) for x, y in zip(a, b))))' \
  "$out/plain.modes.json" "$out/node.modes.json"
cp=$(json_num "$out/plain.run/summary.json" structure.reduce.c1_n_per_m 2> /dev/null)
cn=$(json_num "$out/node.run/summary.json" structure.reduce.c1_n_per_m 2> /dev/null)
check "wheels on a node: the study's c1 $cn equals that without [trolley] ($cp) to 1e-12" within "$cn" "$cp" 1e-12
# through the node s1 (the one after mid-span) and between s0 and s1
c1_at() { "$FEHYBRID" reduce "$deck" --rail $rails --position "$1" --json | python3 -c 'import json, sys; print(repr(json.load(sys.stdin)["c1_n_per_m"]))'; }
f_at() { mkcase "p$2" "$1" "$3"; "$FEHYBRID" modes "$out/p$2.toml" --json > "$out/p$2.json" 2> "$out/p$2.err" && fvert "$out/p$2.json"; }
near() { awk -v s="$s1" -v d="$1" 'BEGIN { printf "%.17g", s + d }'; }
agree() { awk -v a="$1" -v b="$2" -v c="$3" 'BEGIN { t = 1e-5 * b; exit !(b > 0 && (a - b)^2 <= t * t && (c - b)^2 <= t * t) }'; }
fb=$(f_at "$(near -1e-5)" before); fn=$(f_at "$s1" at); fa=$(f_at "$(near 1e-5)" after)
check "the first vertical frequency 1e-5 m before, at and after the node at $s1 m ($fb, $fn, $fa Hz) agrees to 1e-5" \
  agree "$fb" "$fn" "$fa"
cb=$(c1_at "$(near -1e-5)"); cN=$(c1_at "$s1"); ca=$(c1_at "$(near 1e-5)")
check "c1 1e-5 m before, at and after the node at $s1 m ($cb, $cN, $ca N/m) agrees to 1e-5" agree "$cb" "$cN" "$ca"
c3=1.8e7
f0=$(f_at "$s0" node_soft "$c3"); f1=$(f_at "$s1" next_soft "$c3")
ok=1; okc=1; list=""; listc=""; c0=$(c1_at "$s0")
for q in 1 2; do
  p=$(at "$s0" "$s1" "$(awk -v q=$q 'BEGIN { print q / 3 }')")
  f=$(f_at "$p" "third$q" "$c3"); c=$(c1_at "$p"); list="$list $p m: $f Hz;"; listc="$listc $p m: $c N/m;"
  between "$f0" "$f" "$f1" || ok=0
  between "$c0" "$c" "$cN" || okc=0
done
check "c3 = $c3: between the nodes at $s0 m ($f0 Hz) and $s1 m ($f1 Hz) the first vertical frequency lies between theirs:$list" test $ok = 1
check "between the nodes at $s0 m ($c0 N/m) and $s1 m ($cN N/m) c1 lies between theirs:$listc" test $okc = 1
# the study between nodes
pm=$(at "$s0" "$s1" 0.4)
mkcase mid "$pm"
if "$FEHYBRID" run "$out/mid.toml" -o "$out/mid.run" > /dev/null 2> "$out/mid.run.err"; then
  cs=$(json_num "$out/mid.run/summary.json" structure.reduce.c1_n_per_m); cr=$(c1_at "$pm")
  check "the study at $pm m (between nodes) runs; its c1 $cs is reduce --rail's ($cr) to 1e-9" within "$cs" "$cr" 1e-9
else fail "the study at $pm m (between nodes) ran ($(head -c 300 "$out/mid.run.err"))"; fi
expect_exit "the displacement drive between nodes exits 2 naming trolley.position_m" 2 "trolley.position_m.*between nodes" -- \
  "$FEHYBRID" transient "$out/mid.toml" --drive displacement
