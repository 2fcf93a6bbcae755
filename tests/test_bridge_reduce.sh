#!/usr/bin/env bash
# `fehybrid reduce` (fem_reduce.h): c1 from a unit load spread over a node set, m1 from
# the mode that dominates the set's flexibility, b1 from a damping ratio. Checked on
# closed forms (a spring and a mass; an Euler-Bernoulli cantilever: c = 3EI/L^3,
# m1 = c/omega1^2 = 3 rho A L / 1.875104^4), then on the shipped bridge against the
# paper's Table 2 (c1 = 4.6e6 N/m within 5 %, m1 = 5000 kg within 10 %) and against beam
# theory for the girder (48EI/L^3 with shear, which the FE model must not beat by much:
# the end carriages and the girder's ends only make it softer).
source tests/lib.sh
plan 21
out="$TESTS_OUT/bridge_reduce"; rm -rf "$out"; mkdir -p "$out"
num() { awk -v k="\"$1\"" -F': *' '$1 ~ k { gsub(/[ ,]/, "", $2); print $2; exit }' "$2"; }
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { exit !(a == a + 0 && (a - b < 0 ? b - a : a - b) <= tol * (b < 0 ? -b : b)) }'; }

# 1. a spring k = 4e5 N/m and a mass m = 250 kg: c1 = k, m1 = m exactly
cp tests/data/inp/sdof_tip.inp "$out/sdof.inp"   # 250 kg on 4e5 N/m in z at TIP
if "$FEHYBRID" reduce "$out/sdof.inp" --at TIP --nev 1 --json > "$out/sdof.json" 2> "$out/sdof.err"; then
  check "spring-mass: c1 = k" within "$(num c1_n_per_m "$out/sdof.json")" 4e5 1e-9
  check "spring-mass: m1 = m" within "$(num m1_kg "$out/sdof.json")" 250 1e-9
  check "spring-mass: f1 = sqrt(k/m)/(2 pi)" within "$(num f1_hz "$out/sdof.json")" "$(awk 'BEGIN { printf "%.17g", sqrt(4e5/250)/(8*atan2(1,1)) }')" 1e-9
else fail "spring-mass reduce ran ($(head -c 300 "$out/sdof.err"))"; fi

# 2. steel cantilever 2 m, 50 mm square, 40 B31 elements, tip set
awk 'BEGIN { n = 40; L = 2.0
  print "*NODE"; for (i = 0; i <= n; i++) printf "%d, %.9g, 0, 0\n", i + 1, L * i / n
  print "*ELEMENT, TYPE=B31, ELSET=BEAM"; for (i = 1; i <= n; i++) printf "%d, %d, %d\n", i, i, i + 1
  print "*NSET, NSET=TIP"; print n + 1
  print "*MATERIAL, NAME=STEEL"; print "*ELASTIC"; print "2.1E11, 0.3"; print "*DENSITY"; print "7850."
  print "*BEAM SECTION, ELSET=BEAM, MATERIAL=STEEL, SECTION=RECT"; print "0.05, 0.05"; print "0., 1., 0."
  print "*BOUNDARY"; print "1, 1, 6" }' > "$out/cantilever.inp"
if "$FEHYBRID" reduce "$out/cantilever.inp" --at TIP --dir z --json > "$out/cant.json" 2> "$out/cant.err"; then
  c_ex=$(awk 'BEGIN { E = 2.1e11; a = 0.05; I = a^4 / 12; L = 2; print 3 * E * I / L^3 }')
  m_ex=$(awk 'BEGIN { b = 1.875104; print 3 * 7850 * 0.05^2 * 2 / b^4 }')
  check "cantilever: c1 within 0.5 % of 3EI/L^3 = $c_ex" within "$(num c1_n_per_m "$out/cant.json")" "$c_ex" 0.005
  check "cantilever: m1 within 1 % of 3 rho A L / 1.8751^4 = $m_ex" within "$(num m1_kg "$out/cant.json")" "$m_ex" 0.01
else fail "cantilever reduce ran ($(head -c 300 "$out/cant.err"))"; fi

# 3. the shipped bridge at TROLLEY
bridge=meshes/bridge_coarse.inp
if "$FEHYBRID" reduce "$bridge" --at TROLLEY --zeta 0.05 --json > "$out/bridge.json" 2> "$out/bridge.err"; then
  c1=$(num c1_n_per_m "$out/bridge.json"); m1=$(num m1_kg "$out/bridge.json")
  f1=$(num f1_hz "$out/bridge.json"); b1=$(num b1_n_s_per_m "$out/bridge.json")
  check "bridge: c1 = $c1 N/m within 5 % of Table 2's 4.6e6" within "$c1" 4.6e6 0.05
  check "bridge: m1 = $m1 kg within 10 % of Table 2's 5000" within "$m1" 5000 0.10
  check "bridge: f1 = sqrt(c1/m1)/(2 pi)" within "$f1" "$(awk -v c="$c1" -v m="$m1" 'BEGIN { printf "%.17g", sqrt(c/m)/(8*atan2(1,1)) }')" 1e-6
  check "bridge: b1 = 2 zeta sqrt(c1 m1)" within "$b1" "$(awk -v c="$c1" -v m="$m1" 'BEGIN { printf "%.17g", 2*0.05*sqrt(c*m) }')" 1e-6
  # beam theory from the mesh's own header: box of two flanges and two webs, shear in the webs
  beam=$(awk '/^\*\* span/ { gsub(/[;,]/, " ")
      for (i = 2; i < NF; i++) v[$i] = $(i + 1)
      L = v["span"]; h = v["depth"]; b = v["width"]; tt = v["t_top"]; tb = v["t_bottom"]; tw = v["t_web"]
      E = 2.1e11; G = E / 2.6
      A = b * tt + b * tb + 2 * h * tw; zc = (b * tt * h + 2 * h * tw * h / 2) / A
      I = b * tb * zc^2 + b * tt * (h - zc)^2 + 2 * (tw * h^3 / 12 + tw * h * (h / 2 - zc)^2)
      print 1 / (L^3 / (48 * E * I) + L / (4 * G * 2 * h * tw)); exit }' "$bridge")
  check "bridge: c1 $c1 below beam theory $beam and within 10 % of it" \
    awk -v c="$c1" -v b="$beam" 'BEGIN { exit !(c <= 1.001 * b && c >= 0.9 * b) }'
  check "bridge: the chosen mode carries most of TROLLEY's flexibility" \
    awk -v s="$(num flexibility_share "$out/bridge.json")" 'BEGIN { exit !(s >= 0.5 && s <= 1) }'
else fail "bridge reduce ran ($(head -c 300 "$out/bridge.err"))"; fi

# 4. --write-case (on the small spring-mass model, for speed): into a case without
#    [hoist] (appended) and into one with it (replaced in place)
cp cases/case_loose.toml "$out/case_a.toml"
printf 'title = "x"\n\n[hoist]\nm2 = 1800\nm1 = 1   # old\n\n[startup]\nmode = "loose"\n' > "$out/case_b.toml"
for c in a b; do
  "$FEHYBRID" reduce "$out/sdof.inp" --at TIP --nev 1 --json --write-case "$out/case_$c.toml" > "$out/w_$c.json" 2> "$out/w_$c.err"
  got=$(awk '/^\[/ { t = $0 } t == "[hoist]" && /^(m1|c1|b1) *=/ { printf "%s=%s;", $1, $3 }' "$out/case_$c.toml")
  want=$(printf 'm1=%.9g;c1=%.9g;b1=%.9g;' "$(num m1_kg "$out/w_$c.json")" "$(num c1_n_per_m "$out/w_$c.json")" "$(num b1_n_s_per_m "$out/w_$c.json")")
  check "--write-case ($c): [hoist] has m1, c1, b1 once each as computed ($got)" \
    test "$(echo "$got" | tr ';' '\n' | sort | tr '\n' ';')" = "$(echo "$want" | tr ';' '\n' | sort | tr '\n' ';')"
done
check "--write-case keeps the rest of the case as it was" \
  test "$(grep -Ev '^(m1|c1|b1) *=|^\[hoist\]$|^$' "$out/case_a.toml")" = "$(grep -Ev '^$' cases/case_loose.toml)"
check "--write-case replaces in place and keeps the other keys" \
  test "$(grep -Ev '^(m1|c1|b1) *=' "$out/case_b.toml" | tr '\n' '|')" = 'title = "x"||[hoist]|m2 = 1800||[startup]|mode = "loose"|'
check "the case reader accepts the written case" eval '"$FEHYBRID" lumped "$out/case_a.toml" --json > /dev/null 2>&1'

# 5. bad input
expect_exit "no such node set" 2 "NOSUCH" -- "$FEHYBRID" reduce "$bridge" --at NOSUCH
expect_exit "a set whose DOF is fixed names the node" 2 "SUPPORT4.*node [0-9]+.*fixed" -- "$FEHYBRID" reduce "$bridge" --at SUPPORT4
expect_exit "a bad direction" 2 "dir" -- "$FEHYBRID" reduce "$bridge" --at TROLLEY --dir w
expect_exit "--at is required" 2 "at" -- "$FEHYBRID" reduce "$bridge"
expect_exit "a missing model file" 2 "nowhere.inp" -- "$FEHYBRID" reduce "$out/nowhere.inp" --at TROLLEY
