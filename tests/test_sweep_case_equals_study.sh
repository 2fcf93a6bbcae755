#!/usr/bin/env bash
# A sweep's case is the plain study of that case: the same stages on the same study cache
# (src/pipeline/study/study_cache.h), the in-study sharing of the bare bridge's system and
# its LL^T kept (the second case is lent the first one's, made from the same mesh and
# attachment), so that its results are those of `fehybrid CASE.toml --set ...` bit for bit.
# Two cases of the coarse bridge (cases/case_loose.toml shortened, hoist.m2 varied, the
# structure modes on, direct coupled transient), one worker, against two plain studies: every
# CSV the case wrote is byte for byte the plain study's, every figure of summary.json is the
# same number (times, the folder names and the study's work counters aside: the lent case
# assembles and factorises nothing for its reduce), and the case's summary.json names its
# final folder DIR/cases/ID, never the work folder it was written in. The same two cases by
# the modal method, the second taking the first one's transient modes from the study cache.
source tests/lib.sh
source tests/sweep_vs_study.sh
plan 8
out="$TESTS_OUT/sweep_case_equals_study"
rm -rf "$out"; mkdir -p "$out"
root=$PWD
cd "$out" || exit 1
cp "$root/cases/case_loose.toml" "$root/cases/measured_loose.csv" "$root/meshes/bridge_coarse.inp" .
sed -i 's#^mesh = .*#mesh = "bridge_coarse.inp"#' case_loose.toml
short=("transient.end_s=0.2" "simulation.duration_s=0.5")
# sweep_and_plain NAME [SET]: the sweep of the two cases into NAME_sw (one worker) and their
# plain studies into NAME_M2, with SET (one more setting) in both; pairs=(CASE_DIR:PLAIN_DIR...)
sweep_and_plain() {
  local sets=("${short[@]}") extra=""
  [ -n "${2:-}" ] && { sets+=("$2"); extra=", \"${2//\"/\\\"}\""; }
  printf '[sweep]\ncase = "case_loose.toml"\nstructure_modes = true\nset = ["%s", "%s"%s]\n[vary]\n"hoist.m2" = [5000, 6000]\n' \
    "${short[0]}" "${short[1]}" "$extra" > "$1.toml"
  "$FEHYBRID" sweep "$1.toml" -o "$1_sw" -j 1 >"$1_sw.log" 2>&1
  for m2 in 5000 6000; do
    local args=()
    for kv in "${sets[@]}"; do args+=(--set "$kv"); done
    "$FEHYBRID" case_loose.toml -o "$1_$m2" "${args[@]}" --set "hoist.m2=$m2" >"$1_$m2.log" 2>&1
  done
  pairs=()
  for d in "$1_sw"/cases/*/; do
    m2=$(sed -n 's/^hoist.m2=//p' "$d/params.txt"); pairs+=("${d%/}:$1_$m2")
  done
}
sweep_and_plain plain
check "the sweep's two cases and both plain studies ran" \
  test "${#pairs[@]}" = 2 -a -f plain_5000/summary.json -a -f plain_6000/summary.json
check "the second case was lent the first one's bare system and LL^T (no assembly, no read)" python3 - "${pairs[@]}" <<'PY'
import json, sys
w = [json.load(open(p.split(":")[0] + "/summary.json"))["study_work"] for p in sys.argv[1:]]
w.sort(key=lambda x: -x["mesh_reads"])
print(w)
assert w[0]["mesh_reads"] == 1 and w[0]["assemblies"] == 1 and w[0]["factorisations_reduce"] == 1
assert w[1]["mesh_reads"] == 0 and w[1]["assemblies"] == 0 and w[1]["factorisations_reduce"] == 0
assert w[1]["factors_bordered"] == w[0]["factors_bordered"] == 2
PY
check "every CSV of each case (probes, hoist, stresses, spectra, modes, lumped, compare) equals its plain study's, byte for byte" sweep_same_csv 20 "${pairs[@]}"
check "summary.json: every figure equals the plain study's, bit for bit (times, paths, work counters aside)" \
  sweep_same_summary "${pairs[@]}"
check "each case's summary.json names its final folder DIR/cases/ID (every file it names is there), no work folder" \
  python3 - "${pairs[@]}" <<'PY'
import json, os, sys
ok = True
for pr in sys.argv[1:]:
    d = pr.split(":")[0]
    text = open(d + "/summary.json").read()
    if ".tmp-" in text: print(d, "names a work folder"); ok = False
    n = 0
    def walk(x):
        global n, ok
        if isinstance(x, dict): [walk(v) for v in x.values()]
        elif isinstance(x, list): [walk(v) for v in x]
        elif isinstance(x, str) and x.startswith("plain_sw/"):
            n += 1
            if not x.startswith(d + "/") or not os.path.exists(x): print(d, "names", x); ok = False
    walk(json.load(open(d + "/summary.json")))
    if n < 10: print(d, "names only", n, "files"); ok = False
sys.exit(0 if ok else 1)
PY

# The same by the modal method: the second case takes the first one's transient modes from
# the study cache (no Lanczos, no factorisation), the system and factor from the bare ones
# the plain study borders its own from, so its results are still the plain study's.
sweep_and_plain modal 'transient.method="modal"'
check "modal: the second case took the first one's transient modes (no factorisation), each factor bordered" \
  test "${#pairs[@]} $(sqlite3 modal_sw/results.sqlite "SELECT group_concat(fe_modes, ' ') FROM (SELECT * FROM cases ORDER BY idx)") $(
    cat modal_sw/cases/*/transient/transient.json | grep -c '"factor_shared": true')" = "2 computed memory 2"
check "modal: every CSV of each case equals its plain study's, byte for byte" sweep_same_csv 20 "${pairs[@]}"
check "modal: summary.json: every figure equals the plain study's, bit for bit" sweep_same_summary "${pairs[@]}"
