#!/usr/bin/env bash
# The paper's coupled girder-load modes (section 5, REFERENCES.md): with the load hanging
# (m2 = 1800 kg on L0 = 10 m of rope), `fehybrid modes CASE.toml` on the shipped coarse
# bridge must show two vertical modes in which girder and load move together, at 3.8 Hz
# (in phase) and 7.5 Hz (in opposition), each within 5 %. They are picked by their motion
# (the load node moves vertically and the girder at TROLLEY moves with it), not by their
# index: the pendulum, horizontal and torsion modes come in between.
source tests/lib.sh
plan 10
out="$TESTS_OUT/bridge_modes"; rm -rf "$out"; mkdir -p "$out"
mesh="$PWD/meshes/bridge_coarse.inp"
# the shipped case, pointed at the coarse mesh whatever mesh it names
sed "s|^mesh *=.*|mesh = \"$mesh\"|" cases/case_loose.toml > "$out/case.toml"
check "case_loose names a mesh and an attach set" grep -Eq '^(mesh|attach) *=' cases/case_loose.toml
if ! "$FEHYBRID" modes "$out/case.toml" --nev 12 -o "$out/m" --json > "$out/modes.json" 2> "$out/err.txt"; then
  fail "fehybrid modes on the loaded coarse bridge ran ($(head -c 300 "$out/err.txt"))"; exit 0
fi
pass "fehybrid modes on the loaded coarse bridge ran"
tids=$(awk '/^\*NSET, *NSET=TROLLEY/{f=1;next} /^\*/{f=0} f' "$mesh" | tr -d ' \n')
# per mode: f, load uz, mean TROLLEY uz, largest |u| anywhere, load |ux|+|uy|
awk -v tids="$tids" -F'[ \t]+' '
  BEGIN { n = split(tids, t, ","); for (i = 1; i <= n; i++) want[t[i]] = 1 }
  /<DataArray/ { name = ""; if (match($0, /Name="[^"]*"/)) name = substr($0, RSTART + 6, RLENGTH - 7); k = 0; next }
  /<\/DataArray>/ { name = ""; next }
  name == "node_id" { id[k] = $2 + 0; if ($2 + 0 > maxid) { maxid = $2 + 0; load = k } k++; next }
  name ~ /^mode_/ { m = substr(name, 6) + 0; if (m > nm) nm = m
    ux = $2 + 0; uy = $3 + 0; uz = $4 + 0; a = sqrt(ux*ux + uy*uy + uz*uz); if (a > big[m]) big[m] = a
    if (k == load) { lz[m] = uz; lh[m] = (ux < 0 ? -ux : ux) + (uy < 0 ? -uy : uy) }
    if (id[k] in want) { tz[m] += uz; nt[m]++ }
    k++; next }
  END { for (m = 1; m <= nm; m++) printf "%d %.9g %.9g %.9g %.9g\n", m, lz[m], tz[m] / nt[m], big[m], lh[m] }
' "$out/m/modes.vtu" > "$out/shapes.txt"
awk -F, 'NR > 1 { print $1, $2 }' "$out/m/modes.csv" > "$out/freqs.txt"
join "$out/freqs.txt" "$out/shapes.txt" > "$out/table.txt"
# coupled: the load moves vertically (a third of the mode's largest motion or more, and
# more than sideways) and the girder at TROLLEY moves by at least a fifth of the load
awk 'function abs(x) { return x < 0 ? -x : x }
     abs($3) >= 0.33 * $5 && abs($3) > 3 * $6 && abs($4) >= 0.2 * abs($3) && $2 < 20 {
       print $1, $2, ($3 * $4 > 0 ? "in_phase" : "opposed") }' "$out/table.txt" > "$out/coupled.txt"
check "exactly two coupled girder-load modes below 20 Hz ($(tr '\n' ';' < "$out/coupled.txt"))" \
  test "$(wc -l < "$out/coupled.txt")" -eq 2
within() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { exit !(a > 0 && (a - b < 0 ? b - a : a - b) <= tol * b) }'; }
f_lo=$(awk 'NR == 1 { print $2 }' "$out/coupled.txt"); p_lo=$(awk 'NR == 1 { print $3 }' "$out/coupled.txt")
f_hi=$(awk 'NR == 2 { print $2 }' "$out/coupled.txt"); p_hi=$(awk 'NR == 2 { print $3 }' "$out/coupled.txt")
check "lower coupled mode ${f_lo:-none} Hz within 5 % of the paper's 3.8 Hz" within "${f_lo:-0}" 3.8 0.05
check "upper coupled mode ${f_hi:-none} Hz within 5 % of the paper's 7.5 Hz" within "${f_hi:-0}" 7.5 0.05
check "lower mode: girder and load in phase" test "$p_lo" = in_phase
check "upper mode: girder and load in opposition" test "$p_hi" = opposed
# the same frequencies are what --json reports
check "--json lists the coupled frequencies" awk -v a="$f_lo" -v b="$f_hi" '
  /"f_hz"/ { gsub(/[",]/, "", $2); if (($2 - a)^2 < 1e-12) x = 1; if (($2 - b)^2 < 1e-12) y = 1 } END { exit !(x && y) }' \
  FS=': *' "$out/modes.json"
# bad input in the case's [structure]: named, exit 2
sed "s|^mesh *=.*|mesh = \"$mesh\"|; s|^attach *=.*|attach = \"NOSUCH\"|" cases/case_loose.toml > "$out/bad_attach.toml"
expect_exit "an attach set the mesh lacks is named" 2 "attach.*NOSUCH" -- "$FEHYBRID" modes "$out/bad_attach.toml"
sed "s|^mesh *=.*|mesh = \"$out/nowhere.inp\"|" cases/case_loose.toml > "$out/bad_mesh.toml"
expect_exit "a missing mesh is named" 2 "nowhere.inp" -- "$FEHYBRID" modes "$out/bad_mesh.toml"
