#!/usr/bin/env bash
# A sweep over trolley positions on the FULL bridge mesh (about 837,000 equations;
# cases/bench_full.toml, modal transient with its 30 modes, coupled drive, the wheels on the
# RAIL set): the first case assembles and factorises the bare bridge; the study cache lends
# that system and its LL^T to the next positions (docs/sweep.md, "Shared FE work"), which
# reduce the girder and border their hung and transient models on it. Prints the first
# case's wall time and the mean and largest of the others against the aim (5 s a case after
# the first), how many of them were lent the bare LL^T, and where their time goes (the
# transient's modes of the model with the wheels' springs, which depend on the position).
# The positions lie between rail nodes (0.37 of a rail segment past a node), where the bare
# LL^T is in AMD's own order and so the same for every position.
# -j 1: one case at a time, about 6 GB each on the full mesh.
# The transient's modes are synthesised from the bare bridge's (transient.modes_method =
# "synthesis", docs/transient.md "Modes by synthesis"), which the first case solves and the
# study cache lends on with the bare LL^T; BENCH_MODES=lanczos solves each position's by
# Lanczos instead, for the comparison.
# Usage: bench_sweep_positions.sh FEHYBRID   (`make bench` runs it; BENCH_MESH
# (meshes/bridge_full.inp), BENCH_POSITIONS (20), BENCH_END (the lift's end time, 2 s),
# BENCH_MODES (synthesis) and TMPDIR (where its outputs go) tune it)
set -eu
exe="$1"
mesh="${BENCH_MESH:-$PWD/meshes/bridge_full.inp}"
npos="${BENCH_POSITIONS:-20}"
end="${BENCH_END:-2.0}"
modes="${BENCH_MODES:-synthesis}"
dir="${TMPDIR:-/tmp}/fehybrid_bench_sweep_positions"
rm -rf "$dir"; mkdir -p "$dir"
[ -s "$mesh" ] || "$exe" mesh bridge --preset full -o "$mesh" >/dev/null
case "$mesh" in /*) ;; *) mesh="$PWD/$mesh" ;; esac
load() { cut -d' ' -f1-3 /proc/loadavg; }
load0=$(load)

# npos positions from 10 % to 90 % of the RAIL set's length, each moved to 0.37 of the rail
# segment it falls in (so between two nodes), read from the mesh's *NODE and RAIL lines
vals=$(python3 - "$mesh" "$npos" <<'PY'
import math, sys
path, n = sys.argv[1], int(sys.argv[2])
xyz, rail, sec = {}, [], None
for line in open(path):
    if line.startswith("*"):
        u = line.upper().replace(" ", "")
        sec = "node" if u.strip() == "*NODE" else "rail" if u.strip() == "*NSET,NSET=RAIL" else None
        continue
    if sec == "node":
        f = line.split(",")
        if len(f) >= 4: xyz[int(f[0])] = tuple(float(v) for v in f[1:4])
    elif sec == "rail":
        rail += [int(v) for v in line.split(",") if v.strip()]
p0 = xyz[rail[0]]
s = [math.dist(xyz[k], p0) for k in rail]
out = []
for i in range(n):
    t = s[-1] * (0.1 + 0.8 * i / max(n - 1, 1))
    j = max(k for k in range(len(s) - 1) if s[k] <= t)
    out.append("%.6f" % (s[j] + 0.37 * (s[j + 1] - s[j])))
print(", ".join(out))
PY
)
cat > "$dir/positions.toml" <<EOF
[sweep]
case = "$PWD/cases/bench_full.toml"
figures = ["transient.dynamic_factor", "transient.timing.modes_s", "structure.timing.reduce_s", "rated_load_check.wall_s", "transient.timing.factor_s", "transient.wall_s", "study_work.bare_system_lent", "study_work.assemblies", "study_work.cpu_s"]
set = ["structure.mesh=\"$mesh\"", "transient.method=\"modal\"", "trolley.rail=\"RAIL\"", "transient.end_s=$end", "transient.modes_method=\"$modes\""]
[vary]
"trolley.position_m" = [$vals]
EOF
echo "bench_sweep_positions: fehybrid sweep of $npos trolley positions (between rail nodes) on $(basename "$mesh"), -j 1, modes by $modes"
t0=$(date +%s.%N)
"$exe" sweep "$dir/positions.toml" -o "$dir/out" -j 1 >"$dir/sweep.out" 2>&1 || { cat "$dir/sweep.out" >&2; exit 1; }
t1=$(date +%s.%N)
load1=$(load)
q() { sqlite3 "$dir/out/results.sqlite" "$1"; }
[ "$(q "SELECT count(*) FROM cases WHERE status = 'done'")" = "$npos" ] || { echo "bench_sweep_positions: not every case done" >&2; exit 1; }
first=$(q "SELECT wall_s FROM cases WHERE idx = 0")
mean=$(q "SELECT avg(wall_s) FROM cases WHERE idx > 0")
max=$(q "SELECT max(wall_s) FROM cases WHERE idx > 0")
cfirst=$(q "SELECT \"study_work.cpu_s\" FROM cases WHERE idx = 0")
cmean=$(q "SELECT avg(\"study_work.cpu_s\") FROM cases WHERE idx > 0")
cmax=$(q "SELECT max(\"study_work.cpu_s\") FROM cases WHERE idx > 0")
lent=$(q "SELECT count(*) FROM cases WHERE idx > 0 AND \"study_work.bare_system_lent\" = 1")
tmodes=$(q "SELECT avg(\"transient.timing.modes_s\") FROM cases WHERE idx > 0")
trw=$(q "SELECT avg(\"transient.wall_s\") FROM cases WHERE idx > 0")
asm=$(q "SELECT avg(\"study_work.assemblies\") FROM cases WHERE idx > 0")
red=$(q "SELECT avg(\"structure.timing.reduce_s\") FROM cases WHERE idx > 0")
rated=$(q "SELECT avg(\"rated_load_check.wall_s\") FROM cases WHERE idx > 0")
echo "  per case: $(q "SELECT group_concat(printf('%.1f s', wall_s), ', ') FROM (SELECT * FROM cases ORDER BY idx)")"
awk -v first="$first" -v mean="$mean" -v max="$max" -v cfirst="$cfirst" -v cmean="$cmean" -v cmax="$cmax" -v modes="$modes" -v lent="$lent" -v n="$npos" -v tmodes="$tmodes" -v trw="$trw" -v red="$red" -v rated="$rated" \
    -v asm="$asm" -v wall="$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" -v mesh="$(basename "$mesh")" \
    -v load0="$load0" -v load1="$load1" -v end="$end" 'BEGIN {
  printf "\nSweep of the trolley position on %s (coupled drive, modal, 30 modes by %s, %s s of lift), -j 1\n", mesh, modes, end
  printf "load average (1, 5, 15 min) at the start %s, at the end %s\n", load0, load1
  printf "  %-62s %12s\n", "figure", "value"
  printf "  %-62s %10.1f s, CPU %.1f s\n", "the first position (assembles and factorises the bare bridge)", first, cfirst
  printf "  %-62s %10.1f s / %.1f s, CPU %.1f s / %.1f s   (aim <= 5 s a case)\n", sprintf("the other %d positions: mean / max", n - 1), mean, max, cmean, cmax
  printf "  %-62s %10d of %d\n", "of them lent the bare system and its LL^T", lent, n - 1
  printf "  %-62s %10.1f\n", "of them: assemblies a case (the transient model with the wheels)", asm
  printf "  %-62s %10.1f s / %.1f s\n", "of them: the transient, of which its modes (mean)", trw, tmodes
  printf "  %-62s %10.1f s / %.1f s\n", "of them: the reduce / the rated-load check (mean)", red, rated
  printf "  %-62s %10.1f s\n", "the whole sweep", wall
}'
