#!/usr/bin/env bash
# `fehybrid oma RECORD --model MODEL.inp`: identified modes against the model's at the
# sensors. The 5-DOF chain (25.91 kg masses on 10 kN/m springs, fixed-free, 2 % modal
# damping, white forces, accelerations at 100 Hz, 30,001 samples, 10 % noise), simulated
# below from its closed-form modes (f_j = 2 sqrt(k/m) sin((2j-1) pi/22) / 2 pi, shapes
# sin(r (2j-1) pi/11)) by the exact discrete recurrence, written as UFF 58 with the
# sensors' nodes and directions (2..6, +X), and the same chain as an .inp of SPRING2 and
# MASS elements. The FE frequencies must be the closed form's; the pairs must be mode j
# with FE mode j, MAC > 0.99 and within 1.5 % (one realisation's scatter: docs/oma.md);
# the MAC matrix nearly diagonal; one sensor cannot tell the FE modes apart (said out loud);
# and the bad inputs: a sensor on no node, a channel with no node, a fixed DOF.
source tests/lib.sh
plan 10
D="$TESTS_OUT/oma_fe"
rm -rf "$D"; mkdir -p "$D"
F="$FEHYBRID"

python3 - "$D" <<'PY'
import math, sys
sys.path.insert(0, "tests")
from chain_record import DT as dt, K as k, M as m, N, SAMPLES as n, omegas, simulate, write_uff
d = sys.argv[1]
om = omegas()
y = simulate(5)
def uff(path, nodes):
    write_uff(path, y, nodes)
uff(d + "/chain.uff", [2, 3, 4, 5, 6])
uff(d + "/chain99.uff", [2, 3, 4, 5, 99])
with open(d + "/plain.csv", "w") as fh:
    fh.write("t,a1,a2,a3,a4,a5\n")
    for t in range(0, n, 1):
        fh.write("%.2f," % (t * dt) + ",".join("%.6e" % y[r][t] for r in range(N)) + "\n")
with open(d + "/chain.inp", "w") as fh:
    fh.write("*NODE\n" + "".join("%d, %d, 0, 0\n" % (i, i - 1) for i in range(1, 7)))
    fh.write("*ELEMENT, TYPE=SPRING2, ELSET=K\n" + "".join("%d, %d, %d\n" % (i, i, i + 1) for i in range(1, 6)))
    fh.write("*ELEMENT, TYPE=MASS, ELSET=M\n" + "".join("%d, %d\n" % (10 + i, i) for i in range(2, 7)))
    fh.write("*SPRING, ELSET=K\n1, 1\n%g\n*MASS, ELSET=M\n%g\n" % (k, m))
    fh.write("*BOUNDARY\n1, 1, 6\n" + "".join("%d, 2, 6\n" % i for i in range(2, 7)))
with open(d + "/exact.txt", "w") as fh:
    fh.write(" ".join("%.12g" % (w / (2 * math.pi)) for w in om) + "\n")
PY

"$F" oma "$D/chain.uff" --model "$D/chain.inp" --json >"$D/fe.json" 2>"$D/fe.err"; rc=$?
check "exit 0, and the FE frequencies are the chain's closed form (1e-6)" python3 -c '
import json, sys
d = json.load(open(sys.argv[1])); ex = [float(x) for x in open(sys.argv[2]).read().split()]
fe = d["fe"]["frequencies_hz"]
sys.exit(0 if int(sys.argv[3]) == 0 and len(fe) == 5 and all(abs(a - b) / b < 1e-6 for a, b in zip(fe, ex)) else 1)' \
  "$D/fe.json" "$D/exact.txt" "$rc"
check "pairs: identified mode j with FE mode j, MAC > 0.99, frequency within 1.5 %" python3 -c '
import json, sys
p = json.load(open(sys.argv[1]))["fe"]["pairs"]
ok = len(p) == 5 and all(q["mode"] == j and q["fe_mode"] == j and q["mac"] > 0.99 and abs(q["f_error"]) < 0.015 for j, q in enumerate(p))
ok or print(p); sys.exit(0 if ok else 1)' "$D/fe.json"
check "the MAC matrix: diagonal > 0.99, every other entry < 0.05" python3 -c '
import json, sys
M = json.load(open(sys.argv[1]))["fe"]["mac"]
sys.exit(0 if all((M[i][j] > 0.99) if i == j else (M[i][j] < 0.05) for i in range(5) for j in range(5)) else 1)' "$D/fe.json"
check "five sensors tell the five FE modes apart: no indistinct pair, no warning" \
  bash -c 'python3 -c "import json,sys; sys.exit(len(json.load(open(sys.argv[1]))[\"fe\"][\"indistinct\"]))" "$1" && ! grep -q "cannot tell" "$2"' _ "$D/fe.json" "$D/fe.err"
"$F" oma "$D/chain.uff" --model "$D/chain.inp" -o "$D/out" >"$D/fe.txt" 2>/dev/null
check "-o DIR: mac.csv, a row per identified mode" test "$(grep -c '^[0-9]' "$D/out/mac.csv" 2>/dev/null)" = 5
"$F" oma "$D/chain.uff" --model "$D/chain.inp" --channels 6:+X --json >"$D/one.json" 2>"$D/one.err"; rc=$?
check "one sensor cannot tell FE modes apart: said out loud, and listed in fe.indistinct" \
  bash -c 'test "$1" = 0 && grep -q "warning: .*chain.inp: the 1 sensor cannot tell FE modes 1 (0.89 Hz) and 2 (2.598 Hz) apart: their auto-MAC at the sensors is 1.000" "$2" &&
           python3 -c "import json,sys; sys.exit(0 if len(json.load(open(sys.argv[1]))[\"fe\"][\"indistinct\"]) == 10 else 1)" "$3"' _ "$rc" "$D/one.err" "$D/one.json"
expect_exit "a sensor on no node: exit 2 naming it" 2 "channel '99:\+X': sensor on no node: node 99 is not in .*chain.inp" -- \
  "$F" oma "$D/chain99.uff" --model "$D/chain.inp" -o "$D/bad"
check "a refused run leaves no output folder" test ! -e "$D/bad"
expect_exit "a channel with no node: exit 2 saying how to give one" 2 \
  "channel 'a1' has no node and direction .* name the CSV column NODE:\+DIR \(e.g. 12:\+Z\)" -- \
  "$F" oma "$D/plain.csv" --model "$D/chain.inp"
sed '1s/.*/t,2:+X,3:+X,4:+X,5:+X,6:+Y/' "$D/plain.csv" >"$D/named.csv"
expect_exit "a sensor on a fixed DOF: exit 2" 2 "channel '6:\+Y': node 6 uy is fixed or has no stiffness or mass" -- \
  "$F" oma "$D/named.csv" --model "$D/chain.inp"
