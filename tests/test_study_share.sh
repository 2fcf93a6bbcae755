#!/usr/bin/env bash
# The study assembles its bare bridge once and extends that system for the bridge
# with the hoist hung (structure modes) and with the drum (the transient), and factorises K
# once: the hung and drum models are solved with the reduce's LL^T of the bare K
# (src/fem/solvers/fem_bordered.h), which also serves the transient's static state, its
# modes and the modal static correction. This runs the coarse-bridge study
# (cases/case_loose.toml, modal transient, coupled drive, 1 s; then the force drive, direct,
# short; then the displacement drive, whose free static vectors come from the reduce's LL^T
# of the same bare K) with the sharing and with it turned off (`fehybrid run --no-share`: every model
# assembled and factorised by itself, as before), and checks that summary.json counts one
# assembly and two extended systems against three assemblies, one LL^T against three (the
# transient makes only its Sturm count; the structure modes' count comes from the
# transient's modes, and is the count the unshared run's own LDL^T makes), and that every figure of
# summary.json and every probe history, mode table and hoist history agree to 1e-9: scalars
# relative to themselves, an array or a CSV column relative to its largest entry (a history
# crosses zero, a mode's small components are set by round-off beside its large ones), mode
# shapes' participations up to the sign (a mode shape's sign is arbitrary), and the
# residuals (round-off level by construction) only in being below the checks' 1e-8. The
# CSVs hold 9 to 10 digits, so they agree to 1e-8 of their columns. With the loose rope the
# slack is wound in exactly at a step (t = 0.051 s), where the rope's elongation is zero to
# round-off and its damping force either acts or not: that one step's rope force and drive
# torque may differ (0 in one run), and only that one.
source tests/lib.sh
plan 11
out="$TESTS_OUT/study_share"
rm -rf "$out"; mkdir -p "$out"
run() {   # run NAME SHARE ARGS...
  local name="$1" share="$2"; shift 2
  local opt=(); [ "$share" = 0 ] && opt=(--no-share)
  "$FEHYBRID" cases/case_loose.toml -o "$out/$name" "${opt[@]}" "$@" >"$out/$name.log" 2>&1
}
modal=(--set 'transient.method="modal"' --set transient.end_s=1.0)
run shared 1 "${modal[@]}"; rc1=$?
run alone 0 "${modal[@]}"; rc2=$?
check "the modal study runs with and without the sharing" test "$rc1" = 0 -a "$rc2" = 0
py() { python3 - "$out" "$@"; }
check "shared: 1 assembly, 2 systems extended (hung model, transient); alone: 3 assemblies" py shared alone <<'PY'
import json, sys
a = json.load(open(sys.argv[1] + "/" + sys.argv[2] + "/summary.json"))["study_work"]
b = json.load(open(sys.argv[1] + "/" + sys.argv[3] + "/summary.json"))["study_work"]
print(a, b)
assert a["sharing"] and a["assemblies"] == 1 and a["systems_extended"] == 2
assert not b["sharing"] and b["assemblies"] == 3 and b["systems_extended"] == 0
PY
check "one LL^T (the reduce's) and one Sturm count (the transient's; the hung model's from its modes, the LDL^T count alone); 3 LL^T alone" py shared alone <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/" + sys.argv[2] + "/summary.json"))
e = json.load(open(sys.argv[1] + "/" + sys.argv[3] + "/summary.json"))
t, w = d["transient"]["timing"], d["study_work"]
print(t["factorisations"], w, e["study_work"])
assert t["factorisations"] == 1 and t["system_given"] and t["factor_given"] and d["transient"]["system_extended"]
assert d["transient"]["factor_shared"] and d["structure"]["timing"]["modes_factor_shared"]
assert d["structure"]["timing"]["modes_system_extended"]
# the reduce's first search takes no Sturm count (src/fem/fem_reduce.h, nev_more); the hung
# model's count comes from the transient's checked modes (docs/study_sharing.md): 1 LL^T and
# the transient's Sturm count, against 3 LL^T and two counts alone, where the hung model's
# own LDL^T finds the same count at the same shift
assert w["factorisations"] == 2 and w["factors_bordered"] == 2 and w["factorisations_structure_modes"] == 0
assert e["study_work"]["factorisations"] == 5 and e["study_work"]["factors_bordered"] == 0
c, ce = d["structure"]["modes"]["checks"], e["structure"]["modes"]["checks"]
assert c["sturm_factorisation"] == "none_from_transient_modes" and ce["sturm_factorisation"] != c["sturm_factorisation"]
assert c["sturm_count"] == ce["sturm_count"] == len(d["structure"]["modes"]["frequencies_hz"]), (c, ce)
assert abs(c["sturm_shift"] - ce["sturm_shift"]) <= 1e-9 * ce["sturm_shift"]
PY
# every number of summary.json that is not a time, and every CSV, to 1e-9
cat > "$out/same.py" <<'PY'
import csv, json, sys
root, a, b, what = sys.argv[1:5]
TIMES = {"timing", "stage_wall_s", "study_work", "wall_s", "hoist_s", "read_s", "system_extended", "total_s",
         "factor_shared", "modes_factor_shared", "coupling_iterations"}
worst = [0.0, ""]
def num(x, y, where, scale=None):
    s = scale if scale else max(abs(x), abs(y), 1e-30)
    d = abs(x - y) / s
    if abs(x - y) > 1e-300 and d > worst[0]: worst[:] = [d, where]
def residual(x, y, where):
    assert 0 <= x <= 1e-8 and 0 <= y <= 1e-8, (where, x, y)
def is_num(x): return isinstance(x, (int, float)) and not isinstance(x, bool)
def walk(x, y, p, key=""):
    if isinstance(x, dict):
        for k in x:
            if k in TIMES or k.endswith("_s") and k not in ("dt_s", "end_s", "liftoff_s", "t_max_rope_force_s", "t_max_s"): continue
            assert k in y, p + "/" + k + " missing"
            if k.endswith("_diff_hz"): continue   # f_sim - f_meas: both are compared themselves
            if "residual" in k or "orth" in k:
                if is_num(x[k]): residual(float(x[k]), float(y[k]), p + "/" + k)
                continue
            walk(x[k], y[k], p + "/" + k, k)
    elif isinstance(x, list) and x and all(is_num(u) for u in x):
        assert len(x) == len(y), p
        sign = "participation" in key
        u, v = ([abs(a) for a in x], [abs(b) for b in y]) if sign else (x, y)
        scale = max(max(abs(a) for a in u), max(abs(b) for b in v), 1e-30)
        for i, (a, b) in enumerate(zip(u, v)): num(float(a), float(b), "%s[%d]" % (p, i), scale)
    elif isinstance(x, list):
        assert len(x) == len(y), p
        for i, (u, v) in enumerate(zip(x, y)): walk(u, v, "%s[%d]" % (p, i), key)
    elif is_num(x): num(float(x), float(y), p)
if what == "json":
    walk(json.load(open(f"{root}/{a}/summary.json")), json.load(open(f"{root}/{b}/summary.json")), "")
else:
    for name in what.split(","):
        ra = list(csv.reader(open(f"{root}/{a}/{name}"))); rb = list(csv.reader(open(f"{root}/{b}/{name}")))
        assert len(ra) == len(rb) and len(ra) > 2, name
        head = ra[0]
        def val(s, j):
            x = float(s)
            return abs(x) if "participation" in head[j] else x
        scale = {}
        for j, h in enumerate(head):
            try: scale[j] = max(max(abs(val(r[j], j)) for r in ra[1:]), max(abs(val(r[j], j)) for r in rb[1:]), 1e-30)
            except ValueError: pass
        events = {}
        for i, (u, v) in enumerate(zip(ra, rb)):
            assert len(u) == len(v), (name, i)
            for j, (s, t) in enumerate(zip(u, v)):
                if i > 0 and head[j] in ("residual", "residual_1"): residual(float(s), float(t), f"{name}:{i}:{j}"); continue
                if i > 0 and head[j] in ("rope_force", "drive_torque", "rope_force_n", "drive_torque_nm") and (float(s) == 0) != (float(t) == 0):
                    events[j] = events.get(j, 0) + 1   # the step the rope takes the load (see above)
                    assert events[j] == 1, (name, i, j, "more than one step differs in whether the rope is taut")
                    continue
                try: num(val(s, j), val(t, j), f"{name}:{i}:{j}", scale.get(j) if i > 0 else None)
                except ValueError: assert s == t, (name, i, j, s, t)
print("largest relative difference %.3g at %s" % tuple(worst))
assert worst[0] <= (1e-9 if what == "json" else 1e-8)
PY
check "modal: every figure of summary.json agrees to 1e-9 (frequencies, reduce, dynamic factor, peaks, spectra, compare)" \
  python3 "$out/same.py" "$out" shared alone json
check "modal: the probe histories S, S1, S2 and the hoist's history agree to 1e-9" \
  python3 "$out/same.py" "$out" shared alone transient/probe_S.csv,transient/probe_S1.csv,transient/probe_S2.csv,transient/hoist.csv
check "modal: modes.csv and the spectra agree to 1e-9" \
  python3 "$out/same.py" "$out" shared alone modes.csv,spectra/S.csv,spectra/S1.csv
force=(--set 'transient.drive="force"' --set transient.end_s=0.3 --set structure.nev=4)
run fshared 1 "${force[@]}"; rc1=$?
run falone 0 "${force[@]}"; rc2=$?
check "the force drive (direct Newmark) runs with and without the sharing, extended there too" py fshared <<PY
import json, sys
assert $rc1 == 0 and $rc2 == 0
d = json.load(open(sys.argv[1] + "/" + sys.argv[2] + "/summary.json"))
assert d["transient"]["system_extended"] and d["study_work"]["assemblies"] == 1, d["study_work"]
PY
check "force: every figure of summary.json agrees to 1e-9" python3 "$out/same.py" "$out" fshared falone json
check "force: the probe histories agree to 1e-9" \
  python3 "$out/same.py" "$out" fshared falone transient/probe_S.csv,transient/probe_S1.csv,transient/hoist.csv
disp=(--set 'transient.drive="displacement"' --set transient.end_s=0.3 --set structure.nev=4)
run dshared 1 "${disp[@]}"; rc1=$?
run dalone 0 "${disp[@]}"; rc2=$?
check "displacement: the free static vectors come from the reduce's LL^T (2 assemblies, 3 factorisations against 4 and 5)" py dshared dalone <<PY
import json, sys
assert $rc1 == 0 and $rc2 == 0
a = json.load(open(sys.argv[1] + "/" + sys.argv[2] + "/summary.json"))
b = json.load(open(sys.argv[1] + "/" + sys.argv[3] + "/summary.json"))
print(a["study_work"], b["study_work"])
assert a["transient"]["free_static_shared"] and not b["transient"]["free_static_shared"]
assert (a["study_work"]["assemblies"], a["study_work"]["factorisations"]) == (2, 3)
assert (b["study_work"]["assemblies"], b["study_work"]["factorisations"]) == (4, 5)
PY
check "displacement: summary.json and the probe histories agree to 1e-9" bash -c \
  "python3 '$out/same.py' '$out' dshared dalone json && python3 '$out/same.py' '$out' dshared dalone transient/probe_S.csv,transient/probe_S2.csv"
