#!/usr/bin/env bash
# The crane types' figures a user waits for: the wall time of `fehybrid mesh crane --preset
# full` for each type (aim: 10 s each) and, unless BENCH_CRANE_STUDY=0, the whole study with
# the modal transient on the full double_box deck (cases/case_loose.toml's hoist on it; aim:
# 2 minutes), with its CPU time and peak RSS and where its time went. The machine may be
# shared: the load average is printed with the figures (under load CPU time is the steadier).
# Usage: bench_crane.sh FEHYBRID   (`make bench` runs it; TMPDIR says where its outputs go)
set -eu
exe="$1"
dir="${TMPDIR:-/tmp}/fehybrid_bench_crane"
rm -rf "$dir"; mkdir -p "$dir"
echo "bench_crane: load average $(cut -d' ' -f1-3 /proc/loadavg)"
for t in single_box double_box single_i; do
  t0=$(date +%s.%N)
  "$exe" mesh crane --type "$t" --preset full -o "$dir/$t.inp" 2> "$dir/$t.err"
  t1=$(date +%s.%N)
  n=$(grep -o '[0-9]* elements' "$dir/$t.err" | head -1)
  awk -v t="$t" -v a="$t0" -v b="$t1" -v n="$n" 'BEGIN { printf "bench_crane: mesh crane --type %-10s --preset full: %6.2f s (%s; aim 10 s)\n", t, b - a, n }'
done
[ "${BENCH_CRANE_STUDY:-1}" = 0 ] && exit 0
cp "$dir/double_box.inp" "$dir/crane.inp"
awk '/^\[measured\]/ { exit } { print }' cases/case_loose.toml | sed -e 's|^mesh = .*|mesh = "crane.inp"|' > "$dir/case.toml"
printf '\n[transient]\nmethod = "modal"\n' >> "$dir/case.toml"
# the study: wall and CPU time (user + system, all threads) and peak RSS, getrusage of the child
read -r wall cpu rss rc < <(python3 -c '
import resource, subprocess, sys, time
out, err, cmd = sys.argv[1], sys.argv[2], sys.argv[3:]
t0 = time.monotonic()
with open(out, "w") as o, open(err, "w") as e:
    rc = subprocess.call(cmd, stdout=o, stderr=e)
ru = resource.getrusage(resource.RUSAGE_CHILDREN)
print("%.1f %.1f %.2f %d" % (time.monotonic() - t0, ru.ru_utime + ru.ru_stime, ru.ru_maxrss / 1048576.0, rc))
' "$dir/study.out" "$dir/study.err" "$exe" "$dir/case.toml" -o "$dir/run")
echo "bench_crane: the study on the full double_box (modal transient): $wall s wall, $cpu s CPU, peak RSS $rss GiB, exit $rc (aim 120 s)"
# where its time went, from its summary.json (docs/study_sharing.md names the stages)
[ "$rc" = 0 ] && python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
t, m, tr, w = d["structure"]["timing"], d["structure"]["modes"], d["transient"]["timing"], d["stage_wall_s"]
c = m["checks"]
print("bench_crane:   reduce %.1f s (assemble %.1f, LL^T %.1f, %d modes %.1f); hung modes %.1f s (Lanczos %.1f, %d solves; "
      "Sturm %.1f s, %s); transient %.1f s (%d modes %.1f s: Lanczos %.1f, %d solves, Sturm %.1f); the rest %.1f s"
      % (t["reduce_s"], t["reduce_assemble_s"], t["reduce_factor_s"], t["reduce_modes"], t["reduce_modes_s"], t["modes_s"],
         m["timing"]["lanczos_s"], m["timing"]["nsolves"], m["timing"]["sturm_s"], c["sturm_factorisation"],
         w["transient"], d["inputs"]["transient_modes"], tr["modes_s"], tr["modes_lanczos_s"], tr["modes_nsolves"],
         tr["modes_sturm_s"], w["structure_and_hoist"] - t["read_s"] - t["reduce_s"] - t["modes_s"]))
' "$dir/run/summary.json"
echo "bench_crane: load average $(cut -d' ' -f1-3 /proc/loadavg)"
