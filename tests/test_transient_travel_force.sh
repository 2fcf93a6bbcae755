#!/usr/bin/env bash
# The force drive following the trolley (docs/transient.md "Travel on the structure"): with
# transient.drive = "force" and a [travel.trolley] profile the lumped rope force acts at the
# trolley's wheels, s(t) -+ wheelbase/2 on the coarse bridge's RAIL, as the profile moves
# them from 5 m (a quarter of the 20 m span) to 10 m (mid-span); the drum and the trolley's
# parts hang at trolley.position_m = 10 m throughout. The structure is linear, so S's
# deflection under a vertical rope force Fv at the wheels at x is d0 + Fv g(x), with d0 the
# deflection under everything else and g(x) that per newton at the wheels; at x = 10 m both
# come from the fixed-position force drive's static references at S with the trolley at
# 10 m (transient.json's static_unloaded_m = d0, static_hanging_m = d0 + m2 g g(10 m)), and
# g(5 m) from the same at 5 m. Checked:
#  - at t = 0 (the static start, the rope tensioned, the wheels at 5 m) S's deflection is
#    below the static one with the load's weight at 10 m by at least 4 %: the load starts
#    where the profile starts, not at the drum;
#  - with the trolley at rest at 10 m, heavily damped (30 % of critical), at the step time
#    the swinging load passes the vertical (its horizontal force at the drum, which this
#    static reference does not hold, through zero), it is d0 + Fv g(10 m) within 0.5 %
#    (Fv the rope force's vertical part then), and at least 4 times that far from what a
#    hoist left at 5 m would give, d0 + Fv g(5 m);
#  - the displacement drive with the profile warns that it keeps the hoist at its
#    attachment (the coupled drive rides the rail: test_transient_coupled_travel.sh);
#  - bad input exits 2: a profile that takes a wheel off the rail (naming travel.trolley,
#    the time and the wheel's place), and a mesh without the rail set (naming trolley.rail).
source tests/lib.sh
source tests/travel_case.sh
plan 6
D="$TESTS_OUT/transient_travel_force"
rm -rf "$D"; mkdir -p "$D"
# mkcase NAME POSITION "[travel.trolley] lines or nothing"
mkcase() {
  travel_case "$D/$1.toml" "the force drive following the trolley" "$2" 2.5 "drive = \"force\"
method = \"direct\"
dt_s = 1e-2
zeta = 0.3
$3"
}
PROFILE='[travel.trolley]
kind = "move"
start_s = 0.1
from_m = 5.0
to_m = 10.0
v_max_m_s = 2.5
accel_m_s2 = 2.0
decel_m_s2 = 2.0'
mkcase travel 10.0 "$PROFILE"
mkcase at5 5.0 ""
mkcase at10 10.0 ""
"$FEHYBRID" transient "$D/travel.toml" -o "$D/travel" --json >"$D/travel.json" 2>"$D/travel.err"
for p in at5 at10; do
  "$FEHYBRID" transient "$D/$p.toml" --set transient.end_s=0.01 -o "$D/$p" --json >"$D/$p.json" 2>"$D/$p.err"
done
num() { awk -v k="\"$1\"" -F': *' '$1 ~ k { gsub(/[ ,]/, "", $2); print $2; exit }' "$2"; }
csvcol() { awk -F, -v c="$2" -v r="$3" 'NR == r + 1 { print $c; exit }' "$1"; }
U5=$(num static_unloaded_m "$D/at5.json"); H5=$(num static_hanging_m "$D/at5.json")
U10=$(num static_unloaded_m "$D/at10.json"); H10=$(num static_hanging_m "$D/at10.json")
S0=$(csvcol "$D/travel/probe_S.csv" 4 1)
# the rope force's vertical part, sqrt(F^2 - Fh_x^2 - Fh_y^2), from travel.csv's row at t = 0
F0=$(awk -F, 'NR == 2 { print sqrt($10 * $10 - $8 * $8 - $9 * $9); exit }' "$D/travel/travel.csv")
# after the trolley came to rest (a_x = 0 at 10 m) and 0.5 s more: the step time at which the
# swinging load's horizontal force at the drum passes through zero (the smallest |Fh_x| on
# the probes' time grid), its vertical force, its place and S there
read -r TE FE XE SE < <(awk -F, 'FNR == 1 { f++; next }
  f == 1 { p[sprintf("%.0f", $1 * 100)] = $4; next }
  $2 == 10 && $4 == 0 && rest == "" { rest = $1 }
  rest != "" && $1 >= rest + 0.5 && (sprintf("%.0f", $1 * 100) in p) && ($1 * 100 - sprintf("%.0f", $1 * 100))^2 < 1e-12 { a = $8 < 0 ? -$8 : $8
    if (best == "" || a < best) { best = a; t = $1; fv = sqrt($10 * $10 - $8 * $8 - $9 * $9); x = $2
      s = p[sprintf("%.0f", $1 * 100)] } }
  END { print t, fv, x, s }' "$D/travel/probe_S.csv" "$D/travel/travel.csv")
read -r low0 wantE still errE farE < <(awk -v u5="$U5" -v h5="$H5" -v u10="$U10" -v h10="$H10" -v s0="$S0" \
  -v se="$SE" -v fe="$FE" 'BEGIN { w = 1800 * 9.81; g5 = (h5 - u5) / w; g10 = (h10 - u10) / w
  a = (h10 + s0) / h10; b = u10 + fe * g10; c = u10 + fe * g5; e = (-se - b) / b; if (e < 0) e = -e
  f = (-se - c) / c; if (f < 0) f = -f; printf "%.6g %.12g %.12g %.6g %.6g\n", a, b, c, e, f }')
awk -v a="$low0" 'BEGIN { exit !(a != "" && a >= 0.04) }'
ok=$?
check "t = 0, wheels at 5 m (F(0) = $F0 N): S's deflection $(awk -v s="$S0" 'BEGIN{print -s}') m is $low0 below the load's weight at 10 m ($H10 m), at least 4 %" [ $ok = 0 ]
awk -v e="$errE" -v x="$XE" 'BEGIN { exit !(e != "" && e <= 0.005 && x == 10) }'
ok=$?
check "at t = $TE s, the trolley at rest at $XE m, the sway through the vertical: S's deflection $(awk -v s="$SE" 'BEGIN{print -s}') m is d0 + Fv g(10 m) = $wantE m within 0.5 % (off by $errE)" [ $ok = 0 ]
awk -v e="$errE" -v f="$farE" 'BEGIN { exit !(f >= 4 * 0.005 && f > 4 * e) }'
ok=$?
check "a hoist left at 5 m would give $still m then: $farE off, at least 4 x the tolerance" [ $ok = 0 ]
for drive in displacement; do
  "$FEHYBRID" transient "$D/travel.toml" --drive $drive --set transient.end_s=0.01 -o "$D/$drive" \
    >"$D/$drive.out" 2>"$D/$drive.err"
  rc=$?
  grep -q "keeps the hoist at its attachment.*the force and the coupled drive follow the trolley" "$D/$drive.err" && [ $rc = 0 ]
  ok=$?
  check "the $drive drive with [travel.trolley] runs (rc $rc) and warns that it keeps the hoist at its attachment" [ $ok = 0 ]
done
OFF="${PROFILE/to_m = 10.0/to_m = 19.5}"
mkcase offrail 15.0 "${OFF/from_m = 5.0/from_m = 15.0}"
"$FEHYBRID" transient "$D/offrail.toml" -o "$D/offrail" >"$D/offrail.out" 2>"$D/offrail.err"
rc=$?
[ $rc = 2 ] && grep -q "travel.trolley.*at t = [0-9.]* s .*a wheel at 20\.[0-9]* m, off rail RAIL" "$D/offrail.err" &&
  [ ! -e "$D/offrail/probe_S.csv" ]
ok=$?
check "a profile taking a wheel past the rail's end exits 2 ($rc) naming travel.trolley, the time and the place: $(head -c 300 "$D/offrail.err")" [ $ok = 0 ]
mkcase norail 5.0 "$PROFILE"
sed -i 's/^position_m = .*/rail = "NORAIL"/' "$D/norail.toml"
"$FEHYBRID" transient "$D/norail.toml" -o "$D/norail" >"$D/norail.out" 2>"$D/norail.err"
rc=$?
[ $rc = 2 ] && grep -q 'trolley.rail = "NORAIL"' "$D/norail.err" && [ ! -e "$D/norail/probe_S.csv" ]
ok=$?
check "the force drive with travel on a mesh without the rail set exits 2 ($rc) naming trolley.rail: $(head -c 300 "$D/norail.err")" [ $ok = 0 ]
