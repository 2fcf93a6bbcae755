#!/usr/bin/env bash
# Known truth on the bridge: the coarse bridge, its trolley held along the rail by its
# braked travel drive (the TROLLEY_WHEELS_X springs at 1e7 N/m, tests/known_truth.py), with
# three values changed by factors typed in tests/known_truth.py (the WEBS plate thickness
# x 1.05, the TROLLEY_MASS point masses x 1.2, the TROLLEY_WHEELS_X springs x 1.5) is the
# "real" crane. `fehybrid update` starts from the nominal deck, with the sensors of
# [measured] sensors given by coordinates.
#  - From the changed deck's own modes (frequencies and shapes at the sensors, read out of
#    its modes.vtu by the test): every factor within 1 % (thickness, mass) or 5 % (spring)
#    and every frequency within 0.1 % of the changed deck's.
#  - From "measured" records: the changed deck's own modal transient under seeded random
#    forces at five points (960 s, 0.5 % damping; the exact modal scheme of *MODAL DYNAMIC,
#    no period error of its own), 5 % noise, then `oma --sensors` (2 to 44 Hz: the twelve
#    modes there, the trolley riding on its drive's springs among them), then `update` on
#    the oma.json: the same 1 %, 1 %, 5 % and 0.1 %. A pole of the identification that is
#    no mode of the changed deck is left out by the update (its MAC with every FE mode is
#    low), and said.
#  - The snapping agrees with the test's own nearest nodes, and a point off the structure is
#    warned of; three parameters on two measured modes are named unidentifiable; bad input
#    exits 2 with the reason.
source tests/lib.sh
plan 13
D="$TESTS_OUT/update_known_truth"
rm -rf "$D"; mkdir -p "$D"
F="$FEHYBRID"
H="python3 tests/known_truth.py"
$H nominal meshes/bridge_coarse.inp "$D/nominal.inp"
$H decks "$D/nominal.inp" "$D/changed.inp"
$H sensors "$D/nominal.inp" "$D/sensors.txt"
"$F" modes "$D/changed.inp" --nev 12 -o "$D/truth" >/dev/null 2>"$D/truth.err"
$H shapes "$D/truth/modes.vtu" "$D/sensors.txt" "$D/truth.csv"

# the case: the sensors by coordinates, the three parameters
case_toml() {   # case_toml MEASURED [SENSOR_LINE [UPDATE_KEY_LINE]]
  { printf '[structure]\nmesh = "nominal.inp"\n\n[measured]\nsensors = [\n'
    awk '{printf "  \"%s: %s %s %s +%s\",\n", $1, $4, $5, $6, $3}' "$D/sensors.txt"
    [ -n "${2:-}" ] && printf '  "%s",\n' "$2"
    printf ']\n\n[update]\nmeasured = "%s"\nnev = 14\n%s\n' "$1" "${3:-}"
    printf '[update.parameters.t_webs]\nkind = "thickness"\ntarget = "WEBS"\n'
    printf '[update.parameters.m_trolley]\nkind = "mass"\ntarget = "TROLLEY_MASS"\n'
    printf '[update.parameters.k_wheels]\nkind = "spring"\ntarget = "TROLLEY_WHEELS_X"\nlower = 0.2\nupper = 5\n'; }
}
# recovered: U.json TOL_T TOL_M TOL_K(or -) TOL_F: the factors of known_truth.py and the
# changed deck's frequencies (truth.csv) against update.json
recovered() {
  python3 - "$D" "$@" <<'PY'
import csv, json, sys
sys.path.insert(0, "tests")
import known_truth as kt
d, u, tt, tm, tk, tf = sys.argv[1:7]
r = json.load(open(u))
want = dict(zip(["t_webs", "m_trolley", "k_wheels"], [s for _, s in kt.CHANGES]))
f_true = [float(row["f_hz"]) for row in csv.DictReader(open(d + "/truth.csv"))]
ok = True
for name, tol in (("t_webs", tt), ("m_trolley", tm), ("k_wheels", tk)):
    e = r["parameters"][name] / want[name] - 1
    print("# %s: %.5f, true %.3f, error %+.2f %%" % (name, r["parameters"][name], want[name], 100 * e))
    ok &= tol == "-" or abs(e) <= float(tol)
for j, (fa, k) in enumerate(zip(r["frequencies_after_hz"], r["fe_modes"])):
    g = f_true[k] if k < len(f_true) else float("nan")
    e = fa / g - 1
    print("# mode %d: after %.5f Hz, true %.5f Hz (FE mode %d), error %+.4f %%" % (j + 1, fa, g, k + 1, 100 * e))
    ok &= abs(e) <= float(tf)
sys.exit(0 if ok and not r["unidentifiable"] else 1)
PY
}

# 1. from the changed deck's own modes
case_toml truth.csv >"$D/fast.toml"
"$F" update "$D/fast.toml" -o "$D/fast" >"$D/fast.out" 2>"$D/fast.err"
check "from the changed deck's modes: thickness and mass within 1 %, spring within 5 %, frequencies within 0.1 %" \
  recovered "$D/fast/update.json" 0.01 0.01 0.05 0.001
check "the sensors by coordinates are said with their node and distance" grep -q "sensor 'a16' at (9, -0.25, 1.4) read at node" "$D/fast.err"

# 2. from records: the changed deck's transient under random forces, 5 % noise, oma, update
# (the forces are linear between values every 5 ms, so a 5 ms step is exact; the probe
# histories are removed once the record is made)
$H dynamic "$D/changed.inp" "$D/sensors.txt" "$D/dynamic.inp" 960 0.005 0.005 1
"$F" transient "$D/dynamic.inp" -o "$D/tr" >"$D/tr.out" 2>"$D/tr.err"
$H record "$D/tr" "$D/sensors.txt" "$D/record.csv" 0.005 0.05 2
rm -rf "$D/tr" "$D/dynamic.inp"
case_toml oma/oma.json >"$D/chain.toml"
"$F" oma "$D/record.csv" --fmin 2 --fmax 44 --block-rows 60 --order-max 120 --stab-dzeta 0.3 \
  --sensors "$D/chain.toml" --model "$D/nominal.inp" -o "$D/oma" >"$D/oma.out" 2>"$D/oma.err"
check "oma.json: every channel at the node the test finds nearest, in its direction" python3 -c '
import json, sys
ch = json.load(open(sys.argv[1]))["channels"]
s = [l.split() for l in open(sys.argv[2])]
sys.exit(0 if len(ch) == len(s) and all(c["label"] == a and c["node"] == int(n) and c["direction"] == "+" + d.upper()
                                      for c, (a, n, d, *_) in zip(ch, s)) else 1)' "$D/oma/oma.json" "$D/sensors.txt"
check "oma: each of the twelve modes of the changed deck between 2 and 44 Hz found within 0.3 %" python3 -c '
import csv, json, sys
m = [x["f_hz"] for x in json.load(open(sys.argv[1]))["modes"]]
t = [float(r["f_hz"]) for r in csv.DictReader(open(sys.argv[2]))]
t = [g for g in t if 2 <= g <= 44]
e = [min((f / g - 1 for f in m), key=abs) for g in t]
print("# oma:", " ".join("%.4f (%+.3f %%)" % (g * (1 + x), 100 * x) for g, x in zip(t, e)))
print("# oma: %d modes, of which no mode of the changed deck within 1 %%: %s" % (len(m),
      " ".join("%.3f Hz" % f for f in m if min(abs(f / g - 1) for g in t) > 0.01) or "none"))
sys.exit(0 if len(t) == 12 and all(abs(x) < 0.003 for x in e) else 1)' "$D/oma/oma.json" "$D/truth.csv"
"$F" update "$D/chain.toml" -o "$D/chain" >"$D/chain.out" 2>"$D/chain.err"
check "from the records: thickness and mass within 1 %, spring within 5 %, frequencies within 0.1 %" \
  recovered "$D/chain/update.json" 0.01 0.01 0.05 0.001
check "the update leaves out just the oma modes that are no mode of the changed deck, and says so" python3 -c '
import csv, json, sys
m = [x["f_hz"] for x in json.load(open(sys.argv[1]))["modes"]]
t = [float(r["f_hz"]) for r in csv.DictReader(open(sys.argv[2]))]
r = json.load(open(sys.argv[3]))
spurious = [i for i, f in enumerate(m) if min(abs(f / g - 1) for g in t) > 0.01]
left = [x["index"] for x in r["left_out"]]
said = open(sys.argv[4]).read().count("is like no FE mode")
print("# left out:", " ".join("%.3f Hz (MAC %.2f)" % (x["f_hz"], x["mac"]) for x in r["left_out"]) or "none")
sys.exit(0 if left == spurious and said == len(left) and len(r["frequencies_measured_hz"]) == len(m) - len(left) else 1)' \
  "$D/oma/oma.json" "$D/truth.csv" "$D/chain/update.json" "$D/chain.err"

# 3. three parameters, two measured modes: the data cannot determine one
head -3 "$D/truth.csv" >"$D/two.csv"
case_toml two.csv "" "max_iterations = 1" >"$D/two.toml"
"$F" update "$D/two.toml" -o "$D/two" --json >"$D/two.json" 2>"$D/two.err"
check "three parameters on two modes: one named in unidentifiable[] and said" python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
sys.exit(0 if len(r["unidentifiable"]) == 1 and "cannot determine" in open(sys.argv[2]).read() else 1)' \
  "$D/two/update.json" "$D/two.err"

# 4. bad input
case_toml truth.csv "far: 10 0 50 +z" >"$D/far.toml"
expect_exit "a sensor 50 m above the bridge: on no node, the item named, exit 2" 2 \
  "measured.sensors item 17 \(column 'far'\): sensor on no node" -- "$F" update "$D/far.toml" -o "$D/x"
case_toml truth.csv "lost: 999999 +z" >"$D/lost.toml"
expect_exit "a sensor at a node id the mesh lacks: exit 2" 2 "sensor on no node: node 999999 is not in" -- \
  "$F" update "$D/lost.toml" -o "$D/x"
head -12001 "$D/record.csv" >"$D/minute.csv"   # 60 s: enough for --fmin 2, and quick
printf '[measured]\nsensors = ["a1 203 +z"]\n' >"$D/syntax.toml"
expect_exit "a sensor item without its ':': exit 2 naming the key and the form" 2 \
  'measured.sensors item 1 .*COLUMN: NODE DIR' -- "$F" oma "$D/minute.csv" --sensors "$D/syntax.toml" --model "$D/nominal.inp"
printf '[structure]\nmesh = "nominal.inp"\n\n[measured]\nsensors = ["a1: 10 1.2 0.2 +z"]\n' >"$D/aside.toml"
expect_exit "a sensor off the structure (beside the girder, inside the bridge's box): read at its nearest node, with a warning" 0 \
  "warning: measured.sensors item 1 \(column 'a1'\): the point \(10, 1.2, 0.2\) is 0\.[0-9]+ m from its nearest node" -- \
  "$F" oma "$D/minute.csv" --fmin 2 --fmax 30 --sensors "$D/aside.toml"
cut -d, -f1-5 "$D/truth.csv" >"$D/three.csv"
case_toml three.csv >"$D/three.toml"
expect_exit "twelve modes with shapes at three channels: fewer channels than modes, exit 2" 2 \
  "12 measured modes with shapes at only 3 channels" -- "$F" update "$D/three.toml" -o "$D/x"
head -2001 "$D/record.csv" >"$D/short.csv"
expect_exit "a 10 s record for --fmin 2: too short, how long it must be (50 s), exit 2" 2 "50 s" -- \
  "$F" oma "$D/short.csv" --fmin 2 --sensors "$D/chain.toml" --model "$D/nominal.inp"
