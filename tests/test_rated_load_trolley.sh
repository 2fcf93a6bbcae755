#!/usr/bin/env bash
# The rated-load check with the trolley at its position ([trolley] position_m on a rail):
# a simply supported steel beam of B31 elements (L = 10 m) with a rail along it; the
# factored load stands on the trolley's wheel at 0.25 L, at 0.5 L and between two rail
# nodes (0.26 L). The largest stress of the ELSET at mid-span (elements 4.75 to 5.25 m) is
# sigma = M c / I with M the largest over its nodes of the factored self-weight's
# q x (L - x) / 2 and the point load's P a (L - x) / L (x >= a; P x (L - a) / L before),
# within 1 %, and the point load's part at mid-span at 0.25 L is half of that at 0.5 L
# (P a / 2 against P L / 4) within 1 %. The check without the study's shared system (its
# own solve, under the wheels' coupling vector) gives the same stresses. On the coarse
# bridge (below) a sweep over trolley.position_m collects the hot spots' rated-load stress,
# the utilisation and the fatigue damage as figures.
source tests/lib.sh
source tests/rated_beam.sh
plan 7
out="$TESTS_OUT/rated_load_trolley"
rm -rf "$out"; mkdir -p "$out"
rated_beam_deck "$out/beam.inp" "LEFT_PART:1:19 MID:20:21 RIGHT_PART:22:40" RAIL
rated_beam_case "$out/beam.toml" "simply supported beam, the trolley on a rail"
cat >> "$out/beam.toml" <<EOF2
drive = "coupled"
[trolley]
rail = "RAIL"
position_m = 5.0
[stress]
rated_load_kg = 5000.0
yield_pa = 355e6
EOF2
for a in 2.5 5.0 2.6; do
  "$FEHYBRID" "$out/beam.toml" --set trolley.position_m=$a -o "$out/at_$a" > "$out/at_$a.log" 2>&1
done
"$FEHYBRID" "$out/beam.toml" --set trolley.position_m=2.5 --no-share -o "$out/own" > "$out/own.log" 2>&1
cat > "$out/closed.py" <<'PY'
import json, sys
L, b, h, rho, grav = 10.0, 0.2, 0.5, 7850.0, 9.81
phi2 = 1.10 + 0.34 * 0.208            # EN 13001-2 HC2: phi2,min 1.10, beta2 0.34; HD1: v_h = v_h,max
q = 1.22 * rho * b * h * grav         # factored self-weight per metre (gamma_p_self 1.22)
P = 1.34 * phi2 * 5000.0 * grav       # factored rated load (gamma_p_load 1.34)
W = b * h ** 2 / 6
def point(a, x): return P * a * (L - x) / L if x >= a else P * x * (L - a) / L
def sigma(a, xs=(4.75, 5.0, 5.25)): return max(q * x * (L - x) / 2 + point(a, x) for x in xs) / W
def got(d, a): return json.load(open("%s/at_%s/summary.json" % (d, a)))["rated_load_check"]
PY
check "the check stands on the trolley's wheel: summary.json names the rail and the position" python3 - "$out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/at_2.5/summary.json"))["rated_load_check"]
print(d["attach"], d["trolley_position_m"]); sys.exit(not (d["trolley_position_m"] == 2.5 and "RAIL" in d["attach"]))
PY
for a in 2.5 5.0 2.6; do
  check "trolley at $a m: the mid-span ELSET's largest stress is M c / I within 1 %" python3 - "$out" "$a" <<'PY'
import sys; sys.path.insert(0, sys.argv[1]); from closed import *
a = float(sys.argv[2]); g = got(sys.argv[1], sys.argv[2])["elsets"]["MID"]
print("a = %g m: %.6g Pa, closed form %.6g Pa" % (a, g["max_mises_pa"], sigma(a)))
sys.exit(not abs(g["max_mises_pa"] / sigma(a) - 1) < 0.01)
PY
done
check "the point load's part at mid-span: 0.25 L gives half of 0.5 L (P a / 2 against P L / 4) within 1 %" \
  python3 - "$out" <<'PY'
import sys; sys.path.insert(0, sys.argv[1]); from closed import *
# the self-weight's part (the stress at mid-span of q L^2 / 8) taken off both
sw = q * L * L / 8 / W
s25 = got(sys.argv[1], "2.5")["elsets"]["MID"]["max_mises_pa"]
s50 = got(sys.argv[1], "5.0")["elsets"]["MID"]["max_mises_pa"]
# at 0.25 L the ELSET's largest total is at 4.75 m: its self-weight part there
x = 4.75; r = (s25 - q * x * (L - x) / 2 / W) / (s50 - sw)
want = point(2.5, x) / point(5.0, 5.0)
print("point-load parts: ratio %.6g, beam theory %.6g (P a (L - x) / L against P L / 4 at x = %g)" % (r, want, x))
sys.exit(not abs(r / want - 1) < 0.01)
PY
check "without the shared system the check solves under the wheels and gives the same stresses" \
  python3 - "$out" <<'PY'
import json, sys
a, b = (json.load(open(sys.argv[1] + p + "/summary.json"))["rated_load_check"] for p in ("/at_2.5", "/own"))
ok = a["unit_states_from_reduce"] is True and b["unit_states_from_reduce"] is False
for k, g in a["elsets"].items(): ok = ok and abs(b["elsets"][k]["max_mises_pa"] / g["max_mises_pa"] - 1) < 1e-9
sys.exit(not ok)
PY
# The coarse bridge: five rails along the top flange, one through each node of TROLLEY
# (the top flange's nodes at its y and z, ordered by x), and a sweep over the trolley's
# position (a quarter span and mid-span) and two rated loads. The bottom flange's hot spot
# at mid-span: its span stress is linear in the load, so the difference of the two rated
# loads is the point load's part alone, and its ratio between the rail nodes nearest a
# quarter span and mid-span is the simply supported girder's moment ratio at the hot
# spot's x (the span between the SUPPORT sets' lines, the end carriages') within 3 %. The sweep's table says mid-span is
# the worst position (the larger utilisation) and holds the fatigue figure.
bridge="$out/bridge"; mkdir -p "$bridge"
python3 - meshes/bridge_coarse.inp "$bridge/bridge_rails.inp" "$bridge/positions.txt" <<'PY'
import sys
lines = open(sys.argv[1]).read().split("\n")
xyz, kw, sets = {}, None, {}
for l in lines:
    if l.startswith("**"): continue
    if l.startswith("*"): kw = l.upper(); continue
    if kw and kw.startswith("*NODE") and "NSET" not in kw and l.strip():
        v = l.split(","); xyz[int(v[0])] = [float(w) for w in v[1:4]]
    if kw and kw.startswith("*NSET, NSET=") and l.strip():
        sets.setdefault(kw.split("NSET=")[1].strip(), []).extend(int(w) for w in l.split(",") if w.strip())
rails = []
for t in sets["TROLLEY"]:
    y, z = xyz[t][1], xyz[t][2]
    line, seen = [], set()
    for n in sorted(xyz, key=lambda n: (xyz[n][0], n)):
        if abs(xyz[n][1] - y) < 1e-9 and abs(xyz[n][2] - z) < 1e-9 and round(xyz[n][0], 9) not in seen:
            seen.add(round(xyz[n][0], 9)); line.append(n)
    rails.append(line)
out, done = [], False
for l in lines:
    if l.startswith("*STEP") and not done:
        for i, r in enumerate(rails):
            out.append("*NSET, NSET=R%d" % (i + 1)); out += [str(n) for n in r]
        done = True
    out.append(l)
open(sys.argv[2], "w").write("\n".join(out))
sx = [xyz[n][0] for k in ("SUPPORT1", "SUPPORT2", "SUPPORT3", "SUPPORT4") for n in sets[k]]
x0, L, r0 = min(sx), max(sx) - min(sx), xyz[rails[0][0]][0]
near = lambda x: min((xyz[n][0] for n in rails[0]), key=lambda v: abs(v - x))
xq, xm = near(x0 + L / 4), near(x0 + L / 2)
open(sys.argv[3], "w").write("%.17g %.17g %.17g %.17g %.17g\n" % (xq - r0, xm - r0, x0, L, r0))
print("rails from x = %g to %g m; supports at x = %g, span %g m; the trolley at x = %g and %g m" %
      (r0, xyz[rails[0][-1]][0], x0, L, xq, xm))
PY
sed -e 's#^mesh = .*#mesh = "bridge_rails.inp"#' -e 's#^file = "measured_loose.csv"#file = "'"$PWD"'/cases/measured_loose.csv"#' \
  cases/case_loose.toml > "$bridge/case.toml"
cat >> "$bridge/case.toml" <<'EOF2'
[trolley]
rail = "R1,R2,R3,R4,R5"
position_m = 10.0
EOF2
cat > "$bridge/sweep.toml" <<EOF2
[sweep]
case = "case.toml"
figures = ["rated_load_check.max_utilisation", "rated_load_check.points.bottom_flange_mid.span_pa",
           "rated_load_check.points.bottom_flange_mid.utilisation", "rated_load_check.points.bottom_flange_mid.element",
           "transient.fatigue_max_damage_per_lift"]
[vary]
"trolley.position_m" = [$(awk '{ print $1 ", " $2 }' "$bridge/positions.txt")]
"stress.rated_load_kg" = [1000.0, 2000.0]
"simulation.duration_s" = [0.6]
"transient.end_s" = [0.1]
"structure.nev" = [2]
EOF2
"$FEHYBRID" sweep "$bridge/sweep.toml" -o "$bridge/sweep" -j 1 --csv "$bridge/sweep.csv" > "$bridge/sweep.log" 2>&1
check "the bridge: the mid-span bottom flange's rated-load stress, a quarter span against mid-span, is the moment ratio (3 %); mid-span is the worst position" \
  python3 - "$bridge/sweep.csv" meshes/bridge_coarse.inp "$bridge/positions.txt" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
sq, sm, x0, L, r0 = (float(w) for w in open(sys.argv[3]).read().split())
fig = lambda s, m, k: float(next(r for r in rows if abs(float(r["trolley.position_m"]) - s) < 1e-9 and
                                 float(r["stress.rated_load_kg"]) == m)[k])
el = int(fig(sm, 1000.0, "rated_load_check.points.bottom_flange_mid.element"))
xyz, kw, conn = {}, None, None
for l in open(sys.argv[2]):
    if l.startswith("**"): continue
    if l.startswith("*"): kw = l.upper(); continue
    v = [w for w in l.split(",") if w.strip()]
    if kw.startswith("*NODE") and "NSET" not in kw: xyz[int(v[0])] = float(v[1])
    elif kw.startswith("*ELEMENT") and int(v[0]) == el: conn = [int(w) for w in v[1:]]
x = sum(xyz[n] for n in conn) / len(conn) - x0                   # from the first support line
M = lambda a: a * (L - x) / L if x >= a else x * (L - a) / L      # per unit load at a
a = lambda s: s + r0 - x0                                         # a rail position from the first support line
k = "rated_load_check.points.bottom_flange_mid.span_pa"
part = lambda s: fig(s, 2000.0, k) - fig(s, 1000.0, k)
r, want = part(sq) / part(sm), M(a(sq)) / M(a(sm))
u = "rated_load_check.max_utilisation"
worst = all(fig(sm, m, u) > fig(sq, m, u) for m in (1000.0, 2000.0))
dmg = all(math.isfinite(float(x["transient.fatigue_max_damage_per_lift"])) for x in rows)
print("hot spot %g m from the support, trolley at %g and %g m: load parts %.6g / %.6g Pa, ratio %.5g, beam theory %.5g; "
      "utilisation %.4g at mid-span, %.4g at a quarter" % (x, a(sq), a(sm), part(sq), part(sm), r, want,
                                                         fig(sm, 2000.0, u), fig(sq, 2000.0, u)))
sys.exit(not (len(rows) == 4 and all(x["status"] == "done" for x in rows) and abs(r / want - 1) < 0.03 and worst and dmg))
PY
