#!/usr/bin/env bash
# transient.modes_method = "synthesis" (docs/transient.md "Modes by synthesis") on the coarse
# bridge, the wheels between rail nodes, the coupled drive, the modal method with 30 modes:
# the study's peak vertical accelerations at S, S1 and S2 within 1 % of the same study whose
# transient solves its modes by Lanczos; transient.json and summary.json say how the modes
# were made; and a sweep over two positions with the synthesis lends the second case the bare
# bridge's LL^T and modes (no factorisation, no Lanczos there), each case equal to its plain
# study bit for bit; transient.bare_modes not above nmodes is refused before anything is
# solved.
source tests/lib.sh
source tests/sweep_vs_study.sh
plan 6
out="$TESTS_OUT/transient_modes_synthesis"
rm -rf "$out"; mkdir -p "$out"
root=$PWD
cd "$out" || exit 1
cp "$root/cases/case_loose.toml" "$root/cases/measured_loose.csv" "$root/meshes/bridge_coarse.inp" .
sed -i 's#^mesh = .*#mesh = "bridge_coarse.inp"#' case_loose.toml
set=(--set "transient.end_s=0.3" --set "simulation.duration_s=0.3" --set 'trolley.rail="RAIL"'
     --set 'transient.method="modal"' --set "transient.nmodes=30")
"$FEHYBRID" case_loose.toml -o lz "${set[@]}" --set "trolley.position_m=8.6" >lz.log 2>&1
"$FEHYBRID" case_loose.toml -o syn "${set[@]}" --set "trolley.position_m=8.6" \
  --set 'transient.modes_method="synthesis"' >syn.log 2>&1
"$FEHYBRID" case_loose.toml -o syn2 "${set[@]}" --set "trolley.position_m=11.35" \
  --set 'transient.modes_method="synthesis"' >syn2.log 2>&1
cat > s.toml <<'EOF'
[sweep]
case = "case_loose.toml"
structure_modes = true
set = ['transient.end_s=0.3', 'simulation.duration_s=0.3', 'trolley.rail="RAIL"', 'transient.method="modal"',
       'transient.nmodes=30', 'transient.modes_method="synthesis"']
[vary]
"trolley.position_m" = [8.6, 11.35]
EOF
"$FEHYBRID" sweep s.toml -o sw -j 1 >sw.log 2>&1
pairs=()
for i in 0 1; do
  id=$(sqlite3 sw/results.sqlite "SELECT id FROM cases WHERE idx = $i AND status = 'done'" 2>/dev/null)
  [ -n "$id" ] && pairs+=("sw/cases/$id:$([ $i = 0 ] && echo syn || echo syn2)")
done
check "the studies and the sweep ran" test -f lz/summary.json -a -f syn/summary.json -a -f syn2/summary.json \
  -a "${#pairs[@]}" = 2
check "peak az at S, S1, S2 by the synthesised modes within 1 % of the Lanczos modes' run" python3 - <<'PY'
import json
a, b = (json.load(open(d + "/transient/transient.json")) for d in ("lz", "syn"))
ok = True
for p in ("S", "S1", "S2"):
    x, y = b["probes"][p]["peak_accel_m_s2"][2], a["probes"][p]["peak_accel_m_s2"][2]
    print("%s: synthesis %.6g, Lanczos %.6g m/s2, rel %.2e" % (p, x, y, x / y - 1))
    ok = ok and abs(x / y - 1) < 0.01
raise SystemExit(not ok)
PY
check "transient.json and summary.json name how the modes were made (synthesis: 60 bare modes, the static vectors)" \
  python3 - <<'PY'
import json
a, b = (json.load(open(d + "/transient/transient.json")) for d in ("lz", "syn"))
s = json.load(open("syn/summary.json"))["transient"]
print(a["modes_method"], b["modes_method"], b.get("synthesis"), s["modes_method"])
sy = b.get("synthesis", {})
raise SystemExit(not (a["modes_method"] == "lanczos" and "synthesis" not in a and b["modes_method"] == "synthesis"
                      and s["modes_method"] == "synthesis" and sy.get("bare_modes") == 60 and sy.get("static_vectors", 0) > 0
                      and sy.get("appended_equations") == 3 and b["timing"]["factorisations"] == 0))
PY
check "the sweep's second case was lent the bare LL^T and modes: no factorisation for the reduce or the transient, no Lanczos in the reduce, no assembly" \
  python3 - "${pairs[@]}" <<'PY'
import json, sys
w = [json.load(open(p.split(":")[0] + "/summary.json")) for p in sys.argv[1:]]
for x in w: print(x["study_work"], x["structure"]["timing"]["reduce_lanczos_s"])
s = w[1]
raise SystemExit(not (s["study_work"]["bare_system_lent"] and s["study_work"]["factorisations_reduce"] == 0
                      and s["study_work"]["factorisations_transient"] == 0
                      and s["study_work"]["assemblies"] == 0 and s["structure"]["timing"]["reduce_lanczos_s"] == 0
                      and s["transient"]["modes_method"] == "synthesis"))
PY
check "each sweep case's summary.json and CSVs are its plain study's, bit for bit" \
  bash -c "$(declare -f sweep_same_summary sweep_same_csv); sweep_same_summary ${pairs[*]} && sweep_same_csv 10 ${pairs[*]}"
expect_exit "transient.bare_modes not above nmodes: exit 2 naming both keys, before any stage (no output)" 2 \
  "transient.bare_modes = 20 must be above transient.nmodes = 30" -- \
  "$FEHYBRID" case_loose.toml -o bad "${set[@]}" --set 'transient.modes_method="synthesis"' --set transient.bare_modes=20
