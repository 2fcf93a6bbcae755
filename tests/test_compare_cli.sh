#!/usr/bin/env bash
# `fehybrid compare` through the command line: on the synthetic logger record
# cases/measured_loose.csv against the simulated history it was made from
# (tests/data/compare/case_loose_S_az.csv) it finds the lag and the gain error that
# scripts/make_measured_record.py injected (oracle: that script's constants, not the
# program's output); --help on stdout; -o DIR writes the aligned pair; bad input exits 2
# naming the file (and the column).
source tests/lib.sh
plan 14
D="$TESTS_OUT/compare_cli"
rm -rf "$D"; mkdir -p "$D"
SIM=tests/data/compare/case_loose_S_az.csv
MEAS=cases/measured_loose.csv

# json_num FILE KEY: the first number written for "KEY"
json_num() { sed -n "s/^ *\"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -n 1; }

"$FEHYBRID" compare --help >"$D/help.out" 2>"$D/help.err"; rc=$?
check compare_help_stdout_exit_0 bash -c "[ $rc -eq 0 ] && grep -q 'lag_s' '$D/help.out' && [ ! -s '$D/help.err' ]"
"$FEHYBRID" compare "$SIM" "$MEAS" --json -h >/dev/null 2>&1
check compare_help_anywhere_exit_0 test $? -eq 0

"$FEHYBRID" compare "$SIM" "$MEAS" --json -o "$D/out" >"$D/c.json" 2>"$D/c.err"; rc=$?
check compare_json_exit_0 test "$rc" -eq 0
check compare_json_is_one_object bash -c "python3 -c 'import json,sys; json.load(open(sys.argv[1]))' '$D/c.json'"
for k in lag_s f_main_sim_hz f_main_meas_hz f_diff_hz peak_sim peak_meas rms_sim rms_meas correlation \
         sprague_geers peaks_simulated peaks_measured iso2631 a_w_sim a_w_meas vdv_sim vdv_meas mtvv_sim mtvv_meas; do
  grep -q "\"$k\":" "$D/c.json" || echo "missing key $k" >>"$D/missing"
done
check compare_json_has_every_key test ! -e "$D/missing"

# injected by scripts/make_measured_record.py: the logger started 0.2513 s before the
# simulated t = 0, and its analog 4th-order Butterworth at 200 Hz delays by
# 1 / (2 pi 200 sin(pi/8)) = 2.0795 ms at low frequency; so the simulated signal is
# EARLIER by their sum: lag_s = -0.2533795 s, to a quarter sample (0.5 ms) at 500 Hz
lag=$(json_num "$D/c.json" lag_s)
check compare_finds_injected_lag awk -v l="$lag" 'BEGIN { w = -(0.2513 + 1 / (2 * 3.14159265358979 * 200 * sin(3.14159265358979 / 8)));
  d = l - w; exit !(l != "" && d < 5e-4 && d > -5e-4) }'
# the sensor's +3 % gain: the simulation is 1/1.03 of the "measurement", M = 1/1.03 - 1
M=$(json_num "$D/c.json" M)
check compare_gain_error_in_M awk -v m="$M" 'BEGIN { w = 1 / 1.03 - 1; d = m - w; exit !(m != "" && d < 3e-3 && d > -3e-3) }'
fd=$(json_num "$D/c.json" f_diff_hz); r=$(json_num "$D/c.json" correlation)
check compare_same_main_frequency_and_correlated awk -v f="$fd" -v r="$r" 'BEGIN { exit !(f != "" && f < 0.01 && f > -0.01 && r > 0.99) }'

n=$(json_num "$D/c.json" overlap_samples)
check compare_o_writes_aligned_csv bash -c "head -n 1 '$D/out/compare_aligned.csv' | grep -qx 't \[s\],simulated \[m/s^2\],measured \[m/s^2\]' &&
  [ \$(( \$(wc -l <'$D/out/compare_aligned.csv') - 1 )) -eq '$n' ] && [ -s '$D/out/compare.json' ]"

expect_exit compare_missing_file_exit_2 2 "nosuch_meas\.csv" -- "$FEHYBRID" compare "$SIM" "$D/nosuch_meas.csv"
expect_exit compare_bad_column_exit_2 2 "measured_loose\.csv.*--column-meas vertical" -- \
  "$FEHYBRID" compare "$SIM" "$MEAS" --column-meas vertical
# text in a numeric column: the reader names file:line:column
sed '30s/,.*/,0.0x12/' "$MEAS" >"$D/corrupt.csv"
expect_exit compare_text_in_column_exit_2 2 "corrupt\.csv:30:" -- "$FEHYBRID" compare "$SIM" "$D/corrupt.csv"
expect_exit compare_one_file_exit_2 2 "needs two files" -- "$FEHYBRID" compare "$SIM"
expect_exit compare_bad_window_exit_2 2 "--window hamming" -- "$FEHYBRID" compare "$SIM" "$MEAS" --window hamming
