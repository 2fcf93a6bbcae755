#!/usr/bin/env bash
# lumped.csv carries each quantity once, under the name the header gives it: no duplicate
# header names (the drum speed was written twice), every row as wide as the header, and
# the rate columns are the rates of their states (q1 and phi3 against the integrals of v1
# and w3 = the drum speed), the last column the drive torque, which the
# speed-limited drive of the reference case caps at twice the holding torque.
source tests/lib.sh
plan 5
D="$TESTS_OUT/lumped_csv_columns"
rm -rf "$D"; mkdir -p "$D"
"$FEHYBRID" lumped cases/case_tensioned.toml -o "$D" >/dev/null 2>"$D/err"
C="$D/lumped.csv"
check csv_header_names_each_column_once awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if (seen[$i]++) exit 1; exit !(NF == 12) }' "$C"
check csv_rows_as_wide_as_header awk -F, 'NR == 1 { n = NF } NR > 1 && NF != n { bad++ } END { exit !(NR > 100 && bad == 0) }' "$C"
# column of a header name
col() { head -n 1 "$C" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
# rate_matches STATE RATE: the state's change since t = 0 is the trapezoidal integral of the
# rate (to 1e-3 of its largest change; a wrong column is off by far more)
rate_matches() {
  awk -F, -v x="$(col "$1")" -v v="$(col "$2")" -v t="$(col t_s)" '
    NR == 2 { x0 = $x }
    NR > 2 { I += 0.5 * ($v + pv) * ($t - pt); d = $x - x0 - I; if (d < 0) d = -d; if (d > e) e = d }
    NR > 1 { pv = $v; pt = $t; a = $x - x0; if (a < 0) a = -a; if (a > m) m = a }
    END { exit !(x && v && m > 0 && e < 1e-3 * m) }' "$C"
}
check csv_w3_is_the_drum_speed rate_matches phi3_rad w3_rad_s
check csv_v1_is_the_girder_rate rate_matches q1_m v1_m_s
# last column: the drive torque, never above the case's cap of 2 x m2 g R3 / i_w = 4414.5 N m
check csv_last_column_is_drive_torque awk -F, 'NR == 1 { ok = ($NF == "drive_torque_nm") } NR > 1 && ($NF > 4414.5 * 1.000001 || $NF < 0) { ok = 0 } END { exit !ok }' "$C"
