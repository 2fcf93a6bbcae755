#!/usr/bin/env bash
# Regenerates the rows of docs/performance.md's table from the output of `make bench`:
#
#   make bench 2>&1 | tee bench.log
#   bash bench/performance_table.sh bench.log > rows.md
#
# Each headline figure a bench prints becomes one row: the bench, the figure as printed,
# the machine it ran on (cores, CPU model, memory), the date and the commit. The machine,
# date and commit are this machine's and this checkout's now, so run it where and when
# `make bench` ran (or give them: PERF_MACHINE, PERF_DATE, PERF_COMMIT). Replace the
# table's rows in docs/performance.md with the output; rows of other machines may stay.
set -euo pipefail
log="${1:?usage: bash bench/performance_table.sh BENCH.log}"
[ -r "$log" ] || { echo "performance_table: cannot read $log" >&2; exit 2; }

cpu=$(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo 2> /dev/null || true)
mem=$(awk '/^MemTotal/ { printf "%.0f GiB", $2 / 1048576 }' /proc/meminfo 2> /dev/null || true)
machine="${PERF_MACHINE:-$(nproc) cores, ${cpu:-unknown CPU}, ${mem:-? GiB}}"
date="${PERF_DATE:-$(date -u +%Y-%m-%d)}"
commit="${PERF_COMMIT:-$(git rev-parse --short HEAD 2> /dev/null || echo unknown)}"

echo "| bench | figure | machine | date | commit |"
echo "| --- | --- | --- | --- | --- |"
# The current bench is the last "bench_NAME:" prefix seen; the headline lines of each bench
# are picked by the patterns below (the lines `make bench` prints that users care about).
awk -v m="$machine" -v d="$date" -v c="$commit" '
  function row(bench, fig) {
    gsub(/\|/, "\\|", fig); gsub(/^[ \t]+|[ \t]+$/, "", fig); gsub(/[ \t]+/, " ", fig)
    printf "| %s | %s | %s | %s | %s |\n", bench, fig, m, d, c
  }
  match($0, /^(bench_[a-z_]+):/) { cur = substr($0, RSTART, RLENGTH - 1) }
  /^lumped (rk4|adaptive) [0-9]+ s lift:/                 { row("bench_lumped", $0); next }
  /^inp read /                                            { row("bench_inp_read", $0); next }
  /^oma ssi-cov [0-9]+ channels/                          { row("bench_oma", $0); next }
  /assembly [0-9.]+ s, ordering \+ analysis/              { row("bench_static", $0); next }
  /^ +[0-9]+ modes: factorise .* total/                   { row("bench_modes", $0); next }
  /^ +S4 +[0-9]+ x +[0-9]+ .*ccx\/fehybrid/               { row("bench_modes", $0); next }
  /^bridge (coarse|medium|full) +[0-9]+ DOF: reduce/      { row("bench_bridge", $0); next }
  /^ +the aim: fehybrid.s solve/                          { row("bench_solve_bw", $0); next }
  /dgemm \/ own: /                                        { row("bench_lz_products", $0); next }
  /^ +study: one LL\^T/                                   { row("bench_bordered", $0); next }
  /^ +one step \(median\)/                                { row("bench_newmark", $0); next }
  /^aims: ccx\/fehybrid wall/                             { row("bench_girder_ccx", $0); next }
  /^wall, s +[0-9.]+ +[0-9.]+ /                           { row("bench_girder_ccx", "wall: fehybrid " $3 " s, ccx " $4 " s, ccx/fehybrid " $5); next }
  /^peak RSS, GB +[0-9.]+/                                { row("bench_girder_ccx", "peak RSS: fehybrid " $4 " GB, ccx " $5 " GB"); next }
  /structure stages together/                             { row("bench_study_full", $0); next }
  /^ +whole study: wall/                                  { row("bench_study_full", $0); next }
  /speed-up per case \(without \/ reusing\)/              { row("bench_sweep", $0); next }
  /^ +the other [0-9]+ positions: mean \/ max/            { row("bench_sweep_positions", $0); next }
  /^ +(direct|modal|factorise|timing).*wall [0-9.]+ s, peak RSS/ { row(cur == "" ? "bench_transient_full" : cur, $0); next }
  /^bench_girder_big: exit /                              { row("bench_girder_big", $0); next }
  /^ +moving force \/ fixed force, (direct|modal) /       { row("bench_moving_force", $0); next }
  /^ +ratio with \/ without: wall .* CPU /                { row("bench_hotspots", $0); next }
  /^rainflow \+ Miner \+ s_m, /                           { row("bench_rainflow", $0); next }
  /^ +stress field, best of /                             { row("bench_stress_full", $0); next }
  /^ +one iteration \/ one modes run: wall /              { row("bench_update_full", $0); next }
  /^bench_crane: mesh crane --type /                      { sub(/^bench_crane: /, ""); row("bench_crane", $0); next }
  /^bench_crane: the study on the full double_box/        { sub(/^bench_crane: /, ""); row("bench_crane", $0); next }
' "$log"
