#!/usr/bin/env bash
# tests/ccx_dat_probe.py, the reader of CalculiX's .dat node prints that the transient
# peer checks rely on, gets a made-up .dat right: a set of two nodes whose mean is
# uz(t) = -2e-3 - 1e-3 sin(2 pi 5 t) (the nodes at +-1e-4 around it), printed in ccx's
# layout between blocks of another set and of velocities that must be left out. The
# mean, the peak and the main frequency (5 Hz, by FFT and by zero crossings) are the
# closed form's. Needs only python3 (the project's installer brings it).
source tests/lib.sh
plan 5
out="$TESTS_OUT/ccx_dat_probe"; rm -rf "$out"; mkdir -p "$out"
if ! command -v python3 > /dev/null 2>&1; then
  for i in 1 2 3 4 5; do skip "ccx_dat_probe check $i" "python3 is not installed"; done; exit 0
fi
awk 'BEGIN { pi = atan2(0, -1)
  for (i = 1; i <= 400; i++) { t = i * 0.0025; uz = -2e-3 - 1e-3 * sin(2 * pi * 5 * t)
    printf " displacements (vx,vy,vz) for set OTHER and time  %.7E\n\n        9  1.0E+00  1.0E+00  1.0E+00\n\n", t
    printf " displacements (vx,vy,vz) for set S and time  %.7E\n\n", t
    printf "       203  %.6E  0.000000E+00  %.6E\n", 1e-5, uz + 1e-4
    printf "       204  %.6E  0.000000E+00  %.6E\n\n", 3e-5, uz - 1e-4
    printf " velocities (vx,vy,vz) for set S and time  %.7E\n\n       203  5.0E+00  5.0E+00  5.0E+00\n\n", t } }' \
  > "$out/job.dat"
python3 tests/ccx_dat_probe.py "$out/job.dat" S -o "$out/S.csv" --summary > "$out/summary.txt" 2>&1
check "one row a printed time, header t,ux,uy,uz" test "$(head -1 "$out/S.csv")" = "t,ux,uy,uz" -a "$(wc -l < "$out/S.csv")" -eq 401
awk -F, 'NR == 2 { t = $1; ux = $2; uz = $4 } END { pi = atan2(0, -1); want = -2e-3 - 1e-3 * sin(2 * pi * 5 * t)
  d = uz - want; if (d < 0) d = -d; e = ux - 2e-5; if (e < 0) e = -e
  exit !(t == 0.0025 && d < 1e-9 && e < 1e-12) }' "$out/S.csv"
check "the mean of the set's nodes, other sets and velocities left out" test $? -eq 0
peak=$(awk '/^peak/ { print $3 }' "$out/summary.txt")
check "peak |uz| is 3e-3 (got $peak)" awk -v p="$peak" 'BEGIN { d = p - 3e-3; exit !(d < 1e-8 && d > -1e-8) }'
fft=$(awk '/^main frequency/ { print $8 }' "$out/summary.txt"); zc=$(awk '/^main frequency/ { print $12 }' "$out/summary.txt")
check "main frequency by FFT is 5 Hz within 1 % (got $fft)" awk -v f="$fft" 'BEGIN { exit !(f > 4.95 && f < 5.05) }'
check "main frequency by zero crossings is 5 Hz within 1 % (got $zc)" awk -v f="$zc" 'BEGIN { exit !(f > 4.95 && f < 5.05) }'
