#!/usr/bin/env bash
# One iteration of `fehybrid update` on the FULL bridge mesh against one modes run of the
# same mesh (the aim: at most 2x). An iteration is one modes run plus one pass of the
# element sums of the eigen-sensitivities (fem_sens.c: no factorisation per parameter), so
# its cost over a modes run is 1 + update.json's cost.sensitivities_per_modes_run. The
# measured frequencies are the mesh's own shifted by 1 %, so that the fit has a step to
# take; two parameters: the WEBS thickness (S4, semi-analytic) and the TROLLEY_MASS masses.
# Prints the modes run's wall and processor time, the update's modes runs, the time of one
# modes run and of one sensitivity pass inside it, and the ratio, in wall time and in
# processor time (every thread; the machine may be shared, so both are shown).
# Usage: bench_update_full.sh FEHYBRID   (`make bench` runs it; BENCH_MESH another mesh to
# try it out, e.g. meshes/bridge_coarse.inp; TMPDIR its outputs)
set -eu
exe="$1"
nev=16
dir="${TMPDIR:-/tmp}/fehybrid_bench_update"
rm -rf "$dir"; mkdir -p "$dir"
full="${BENCH_MESH:-$PWD/meshes/bridge_full.inp}"
[ -s "$full" ] || "$exe" mesh bridge --preset full -o "$full" >/dev/null
cp "$full" "$dir/deck.inp"
TIMEFORMAT='%R %U %S'   # bash's own timer: wall, user and system seconds of the command
{ time "$exe" modes "$dir/deck.inp" --nev "$nev" --json >"$dir/modes.json" 2>"$dir/modes.err"; } 2>"$dir/modes.time"
python3 - "$dir" "$nev" <<'PY'
import json, sys
d, nev = sys.argv[1], int(sys.argv[2])
f = json.load(open(d + "/modes.json"))["frequencies_hz"]
m = max(1, nev - 6)
open(d + "/measured.csv", "w").write("mode,f_hz\n" + "".join("%d,%.12g\n" % (i + 1, 1.01 * x) for i, x in enumerate(f[:m])))
open(d + "/case.toml", "w").write('''[structure]
mesh = "deck.inp"

[update]
measured = "measured.csv"
nev = %d
max_iterations = 1
[update.parameters.t_webs]
kind = "thickness"
target = "WEBS"
[update.parameters.m_trolley]
kind = "mass"
target = "TROLLEY_MASS"
''' % nev)
PY
{ time "$exe" update "$dir/case.toml" -o "$dir/out" >"$dir/update.out" 2>"$dir/update.err"; } 2>"$dir/update.time"
python3 - "$dir/out/update.json" "$dir/modes.time" "$dir/update.time" "$full" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
(mw, mu, ms), (uw, uu, us) = ([float(x) for x in open(f).read().split()[-3:]] for f in sys.argv[2:4])
c = r["cost"]
one, one_cpu = c["modes_s"] / c["modes_runs"], c["modes_cpu_s"] / c["modes_runs"]
sw, sc = c["sensitivities_per_modes_run"], c["sensitivities_per_modes_run_cpu"]
print("bench_update_full: %s" % sys.argv[4])
print("  modes run (fehybrid modes)                %8.2f s wall, %8.2f s CPU" % (mw, mu + ms))
print("  update, max_iterations = 1                %8.2f s wall, %8.2f s CPU  (%d modes runs, %d accepted steps)"
      % (uw, uu + us, c["modes_runs"], r["iterations"]))
print("  one modes run inside update               %8.2f s wall, %8.2f s CPU" % (one, one_cpu))
print("  one sensitivity pass                      %8.2f s wall, %8.2f s CPU  (%.3f, %.3f of a modes run)"
      % (sw * one, sc * one_cpu, sw, sc))
print("  one iteration / one modes run: wall %.2f, CPU %.2f (aim <= 2); / the fehybrid modes run: wall %.2f, CPU %.2f"
      % (1 + sw, 1 + sc, one * (1 + sw) / mw, one_cpu * (1 + sc) / (mu + ms)))
PY
