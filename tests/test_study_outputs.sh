#!/usr/bin/env bash
# The whole study (`fehybrid CASE.toml`) on the lumped girder as its FE structure
# (tests/data/transient/girder_case.toml: m1 on c1, the load on the rope): its spectra
# stage finds the first coupled girder-load mode that the closed form of the chain girder
# m1 on c1, drum axle m3 on c3, load m2 on the rope c_L = n A E / L0 (Table 2) gives; the spectrum CSV's largest amplitude
# lies at that frequency; the compare stage runs when [measured] names a record and its
# Sprague-Geers figures obey C^2 = M^2 + P^2; --set reaches the run; `fehybrid report`
# writes a report of two runs; and the [measured] keys are checked like every case key.
source tests/lib.sh
plan 10
out="$TESTS_OUT/study_outputs"
rm -rf "$out"; mkdir -p "$out"
case=tests/data/transient/girder_case.toml
sets=(--set simulation.h_s=1e-4 --set transient.dt_s=1e-3 --set structure.nev=2)
"$FEHYBRID" "$case" -o "$out/a" "${sets[@]}" --set transient.end_s=0.8 \
  --set "measured.file=\"$PWD/cases/measured_loose.csv\"" >"$out/a.log" 2>&1
check "the study runs and writes summary.json, spectra/S.csv, compare/aligned.csv, report.html" \
  test -s "$out/a/summary.json" -a -s "$out/a/spectra/S.csv" -a -s "$out/a/compare/aligned.csv" -a -s "$out/a/report.html"
py() { python3 - "$out/a" "$@"; }
check "main frequency of az at S is the closed form's first mode of girder, drum axle and load (within 0.05 Hz)" py <<'PY'
import json, math, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
m1, m3, m2, c1, c3 = 5000.0, 280.0, 1800.0, 4.6e6, 1.8e8   # Table 2 (the case keeps them)
cL = 4 * 5.53e-5 * 1.155e11 / 10.0                 # n_lin A_l E_l / L0, the drum locked
def det(w2):  # K - w2 M of the chain ground -c1- m1 -c3- m3 -cL- m2
    a, b, c = c1 + c3 - w2 * m1, c3 + cL - w2 * m3, cL - w2 * m2
    return a * (b * c - cL * cL) - c3 * c3 * c
lo, hi = 1.0, (2 * math.pi * 6) ** 2          # the lowest root lies below 6 Hz: bisect
assert det(lo) * det(hi) < 0
for _ in range(200):
    mid = 0.5 * (lo + hi)
    lo, hi = (mid, hi) if det(lo) * det(mid) > 0 else (lo, mid)
f1 = math.sqrt(lo) / (2 * math.pi)
f = d["spectra"]["probes"]["S"]["f_main_hz"]
print("f_main %.4f Hz, closed form %.4f Hz" % (f, f1))
sys.exit(0 if abs(f - f1) < 0.05 else 1)
PY
check "spectra/S.csv: its largest az amplitude within one bin of f_main, columns f_hz,ax,ay,az" py <<'PY'
import csv, json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))["spectra"]["probes"]["S"]
rows = list(csv.reader(open(sys.argv[1] + "/spectra/S.csv")))
ok = rows[0] == ["f_hz", "ax_m_s2", "ay_m_s2", "az_m_s2"]
f, a = max(((float(r[0]), float(r[3])) for r in rows[1:] if float(r[0]) > 1.0), key=lambda p: p[1])
sys.exit(0 if ok and abs(f - d["f_main_hz"]) <= d["df_hz"] else 1)
PY
check "peaks are strongest first; ISO 2631-1 a_w <= MTVV (the largest 1 s running RMS; a record under 1 s: equal)" py <<'PY'
import json, sys
p = json.load(open(sys.argv[1] + "/summary.json"))["spectra"]["probes"]["S"]
amps = [k["amplitude"] for k in p["peaks"]]
sys.exit(0 if amps == sorted(amps, reverse=True) and len(amps) >= 2 and p["iso2631_aw_m_s2"] <= p["iso2631_mtvv_m_s2"] * (1 + 1e-12) else 1)
PY
check "compare: Sprague-Geers C^2 = M^2 + P^2, correlation in [-1, 1], --set transient.end_s reached the run" py <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/summary.json"))
c = d["compare"]; sg = c["sprague_geers"]
ok = abs(sg["C"] ** 2 - sg["M"] ** 2 - sg["P"] ** 2) < 1e-9 and -1 <= c["correlation"] <= 1
sys.exit(0 if ok and abs(d["transient"]["end_s"] - 0.8) < 1e-12 else 1)
PY
"$FEHYBRID" "$case" -o "$out/b" "${sets[@]}" --set 'startup.mode="tensioned"' >"$out/b.log" 2>&1
"$FEHYBRID" report "$out/a" "$out/b" -o "$out/ab.html" >"$out/ab.log" 2>&1
check "fehybrid report DIR_A DIR_B writes the side-by-side page" grep -q "(A) against" "$out/ab.html"
expect_exit "report of a folder with no run: exit 2 naming it" 2 "nothing_here.*summary.json" -- \
  "$FEHYBRID" report "$out/nothing_here"
printf '[structure]\nmesh = "girder_sdof.inp"\n[measured]\nfile = "x.csv"\nunit = "kg"\n' >"$out/bad_unit.toml"
cp tests/data/transient/girder_sdof.inp "$out/"
expect_exit "measured.unit = \"kg\": exit 2 at file:line:column" 2 "bad_unit.toml:5:8" -- "$FEHYBRID" lumped "$out/bad_unit.toml"
expect_exit "measured.probe not among transient.probes: exit 2 naming the key" 2 "measured.probe = \"Q\"" -- \
  "$FEHYBRID" lumped "$case" --set 'measured.file="m.csv"' --set 'measured.probe="Q"'
expect_exit "a measured record that is not there: exit 2 naming measured.file and the file" 2 "measured.file.*no_such_record.csv" -- \
  "$FEHYBRID" "$case" -o "$out/c" "${sets[@]}" --set 'measured.file="no_such_record.csv"'
