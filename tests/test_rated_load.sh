#!/usr/bin/env bash
# The study's rated-load check (docs/stress.md): the factored self-weight plus the factored
# rated load times EN 13001-2's phi2 at the attachment set. On a simply supported steel
# beam of B31 elements, loaded at mid-span, the largest von Mises stress of each ELSET
# is the closed form sigma = M c / I, with M from the factored self-weight's q x (L - x) / 2
# and the factored point load's P x / 2 (x the ELSET's point nearest mid-span), within
# 2 %: in the ELSET that ends a quarter span from the support (away from the load point)
# and in the one that holds mid-span. phi2 is worked out here from EN 13001-2's table
# for HC2/HD1. The coarse paper bridge's check runs in the study, finite, and is named in
# the report. A sweep over the rated load collects the utilisation as a figure, each the
# closed form. A utilisation above 1 warns. A yield strength or a partial factor <= 0 is exit 2 naming the key; an
# implausible yield strength warns with the usual range.
source tests/lib.sh
source tests/rated_beam.sh
plan 11
out="$TESTS_OUT/rated_load"
rm -rf "$out"; mkdir -p "$out"
rated_beam_deck "$out/beam.inp" "END:1:10 CENTRE:11:30 FAR:31:40"
rated_beam_case "$out/beam.toml" "simply supported beam, rated load at mid-span" 'attach = "TROLLEY"'
cat >> "$out/beam.toml" <<EOF2
[stress]
rated_load_kg = 5000.0
yield_pa = 355e6
gamma_m = 1.1
gamma_p_self = 1.22
gamma_p_load = 1.34
EOF2
"$FEHYBRID" "$out/beam.toml" -o "$out/beam" > "$out/beam.log" 2>&1
check "the study on the beam writes rated_load_check into summary.json and rated_load.csv" \
  test -s "$out/beam/summary.json" -a -s "$out/beam/rated_load.csv"
closed() { python3 - "$out/beam" "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))["rated_load_check"]
g = d["elsets"][sys.argv[2]]
L, b, h, rho, grav = 10.0, 0.2, 0.5, 7850.0, 9.81
phi2 = 1.10 + 0.34 * 0.208            # EN 13001-2 HC2: phi2,min 1.10, beta2 0.34; HD1: v_h = v_h,max (Table 2's v_p)
q = 1.22 * rho * b * h * grav         # factored self-weight per metre
P = 1.34 * phi2 * 5000.0 * grav       # factored rated load
x = {"END": L / 4, "CENTRE": L / 2}[sys.argv[2]]
M = q * x * (L - x) / 2 + P * x / 2
sigma = M * (h / 2) / (b * h ** 3 / 12)
u = sigma / (355e6 / 1.1)
ok = abs(g["max_mises_pa"] / sigma - 1) < 0.02 and abs(g["utilisation"] / u - 1) < 0.02
ok = ok and abs(g["coordinates"][0] - x) < 1e-9 and abs(d["phi2"] / phi2 - 1) < 1e-12
print("%s: sigma %.6g Pa, closed form %.6g Pa; utilisation %.6g, closed form %.6g" % (sys.argv[2], g["max_mises_pa"], sigma, g["utilisation"], u))
sys.exit(0 if ok else 1)
PY
}
check "a quarter span from the support (away from the load): sigma = M c / I and the utilisation within 2 %" closed END
check "at mid-span: sigma = M c / I of q L^2 / 8 + P L / 4 within 2 %; the governing ELSET is CENTRE" \
  bash -c "$(declare -f closed); out='$out'; closed CENTRE && python3 -c \"import json,sys; sys.exit(0 if json.load(open('$out/beam/summary.json'))['rated_load_check']['governing_elset'] == 'CENTRE' else 1)\""
"$FEHYBRID" "$out/beam.toml" --no-share -o "$out/beam_own" > "$out/beam_own.log" 2>&1
check "without the study's shared system the check solves its own unit states and gives the same stresses" \
  python3 - "$out/beam" "$out/beam_own" <<'PY'
import json, sys
a, b = (json.load(open(p + "/summary.json"))["rated_load_check"] for p in sys.argv[1:3])
ok = a["unit_states_from_reduce"] is True and b["unit_states_from_reduce"] is False
for k, g in a["elsets"].items():
    ok = ok and abs(b["elsets"][k]["max_mises_pa"] / g["max_mises_pa"] - 1) < 1e-9
sys.exit(0 if ok else 1)
PY
# the coarse paper bridge: the check runs in the study and the report names it
"$FEHYBRID" cases/case_loose.toml -o "$out/bridge" --set simulation.duration_s=0.6 --set transient.end_s=0.1 \
  --set structure.nev=2 > "$out/bridge.log" 2>&1
check "the coarse bridge's check: every utilisation finite and positive, the report's table names the governing ELSET" \
  python3 - "$out/bridge" <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1] + "/summary.json"))["rated_load_check"]
us = [g["utilisation"] for g in d["elsets"].values()]
html = open(sys.argv[1] + "/report.html").read()
ok = len(us) > 3 and all(math.isfinite(u) and u > 0 for u in us) and math.isfinite(d["max_utilisation"])
ok = ok and "Rated-load check" in html and d["governing_elset"] in html and "EN 13001-3-1" in html
print("max utilisation", d["max_utilisation"], "in", d["governing_elset"])
sys.exit(0 if ok else 1)
PY
expect_exit "stress.yield_pa = 0 is exit 2 naming the key" 2 "stress.*yield_pa" -- \
  "$FEHYBRID" "$out/beam.toml" -o "$out/bad1" --set stress.yield_pa=0
expect_exit "stress.gamma_m <= 0 is exit 2 naming the key" 2 "gamma_m" -- \
  "$FEHYBRID" "$out/beam.toml" -o "$out/bad2" --set stress.gamma_m=-1.1
expect_exit "stress.gamma_p_load = 0 is exit 2 naming the key" 2 "gamma_p_load" -- \
  "$FEHYBRID" "$out/beam.toml" -o "$out/bad3" --set stress.gamma_p_load=0
"$FEHYBRID" "$out/beam.toml" -o "$out/warn" --set stress.yield_pa=2e9 > /dev/null 2> "$out/warn.err"
check "stress.yield_pa = 2e9 warns with the usual range of structural steels" \
  grep -q "stress.yield_pa = 2e+09 Pa is outside the usual range" "$out/warn.err"
"$FEHYBRID" "$out/beam.toml" -o "$out/over" --set stress.yield_pa=20e6 > /dev/null 2> "$out/over.err"
check "a utilisation above 1 warns naming the ELSET and the report says the check is not met" \
  bash -c "grep -q 'utilisation .* > 1 in ELSET CENTRE' '$out/over.err' && grep -q 'the check is not met' '$out/over/report.html'"
cat > "$out/sweep.toml" <<EOF2
[sweep]
case = "beam.toml"
figures = ["rated_load_check.max_utilisation", "rated_load_check.rated_load_kg"]
[vary]
"stress.rated_load_kg" = [2000.0, 5000.0]
EOF2
"$FEHYBRID" sweep "$out/sweep.toml" -o "$out/sweep" -j 1 --csv "$out/sweep.csv" > "$out/sweep.log" 2>&1
check "a sweep over the rated load: each case's max_utilisation is the closed form at mid-span (2 %)" \
  python3 - "$out/sweep.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
L, b, h, rho, grav = 10.0, 0.2, 0.5, 7850.0, 9.81
phi2 = 1.10 + 0.34 * 0.208
ok = len(rows) == 2
for r in rows:
    m = float(r["stress.rated_load_kg"])
    M = 1.22 * rho * b * h * grav * L * L / 8 + 1.34 * phi2 * m * grav * L / 4
    u = M * (h / 2) / (b * h ** 3 / 12) / (355e6 / 1.1)
    got = float(r["rated_load_check.max_utilisation"])
    print("m %g kg: utilisation %.6g, closed form %.6g" % (m, got, u))
    ok = ok and r["status"] == "done" and abs(got / u - 1) < 0.02
sys.exit(0 if ok else 1)
PY
