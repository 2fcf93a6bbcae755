#!/usr/bin/env bash
# A plate meshed by Debian's gmsh (`gmsh -2 -format inp`, CPS4 or CPS3 surface elements,
# T3D2 edges, physical groups as ELSETs) is wrapped by tests/data/inp/gmsh_plate/plate_deck.inp
# (*INCLUDE of the mesh, a *SHELL SECTION on the surface ELSET, support node sets from the
# edge ELSETs) and solved by `fehybrid static`. Oracles: the applied pressure resultant is
# p * area and the self-weight rho * t * area * g, both balanced by the reactions; the tip
# deflection of the 2 m cantilever lies between cylindrical bending (D = E t^3 / 12(1-nu^2))
# and beam theory (E I, I = W t^3 / 12); bad wrapper decks exit 2 naming file:line.
source tests/lib.sh
plan 18
D="$TESTS_OUT/gmsh_read"
rm -rf "$D"; mkdir -p "$D"

json_num() {  # json_num FILE STEP KEY INDEX: the INDEX-th number of array KEY in step STEP (1-based)
  awk -v step="$2" -v key="\"$3\"" -v idx="$4" '
    /"name":/ { s++ }
    s == step && index($0, key ":") { sub(/.*\[/, ""); sub(/\].*/, ""); n = split($0, a, ","); printf "%.15g\n", a[idx] + 0; exit }' "$1"
}
tip_mean_uz() {  # mean z displacement of the TIP node set of step 1
  awk '/"name":/ { s++ } s == 1 && /"TIP": \[/ { t = 1; next }
       t && /^ *\]/ { exit } t && /"u":/ { sub(/.*\[/, ""); sub(/\].*/, ""); split($0, a, ","); sum += a[3]; n++ }
       END { if (n) printf "%.12g\n", sum / n; else print "nan" }' "$1"
}
within() { awk -v x="$1" -v w="$2" -v tol="$3" 'BEGIN { d = x - w; if (d < 0) d = -d; s = w < 0 ? -w : w; exit !(x == x && d <= tol * s) }'; }
between() { awk -v x="$1" -v a="$2" -v b="$3" 'BEGIN { exit !(x >= a && x <= b) }'; }

for kind in quad tri; do
  dir="$D/$kind"; mkdir -p "$dir"
  tri=0; [ "$kind" = tri ] && tri=1
  cp tests/data/inp/gmsh_plate/plate_deck.inp "$dir/"
  if ! gmsh -2 -format inp -setnumber tri $tri tests/data/inp/gmsh_plate/plate.geo -o "$dir/plate_mesh.inp" >"$dir/gmsh.log" 2>&1; then
    fail "gmsh_${kind}_mesh (gmsh failed: $(tail -n 3 "$dir/gmsh.log"))"; continue
  fi
  "$FEHYBRID" static "$dir/plate_deck.inp" --json -o "$dir/out" >"$dir/out.json" 2>"$dir/err.txt"
  rc=$?
  check "gmsh_${kind}_static_solves" test "$rc" -eq 0
  [ "$rc" -eq 0 ] || { sed 's/^/    /' "$dir/err.txt" | head -5; continue; }
  up=$( [ $kind = quad ] && echo CPS4 || echo CPS3 ); as=$( [ $kind = quad ] && echo S4 || echo S3 )
  check "gmsh_${kind}_warns_${up}_read_as_${as}" grep -Eq "plate_mesh.inp:[0-9]+: [0-9]+ $up elements \(plane stress\) read as $as" "$dir/err.txt"
  check "gmsh_${kind}_warns_t3d2_skipped" grep -Eq "plate_mesh.inp:[0-9]+: 4 T3D2 elements skipped" "$dir/err.txt"
  # pressure 1 kPa on 2 m x 0.5 m downward: -1000 N; weight 7850 * 0.01 * 1 m^2 * 9.81
  fz=$(json_num "$dir/out.json" 1 applied_load_sum 3); rz=$(json_num "$dir/out.json" 1 reaction_sum 3)
  check "gmsh_${kind}_pressure_resultant_p_times_area ($fz)" within "$fz" -1000 1e-9
  check "gmsh_${kind}_reactions_balance_pressure ($rz)" within "$rz" 1000 1e-6
  gz=$(json_num "$dir/out.json" 2 applied_load_sum 3)
  check "gmsh_${kind}_weight_rho_t_area_g ($gz)" within "$gz" -770.085 1e-9
  w=$(tip_mean_uz "$dir/out.json")
  # q = p W = 500 N/m; w_beam = q L^4 / (8 E I), I = 0.5 * 0.01^3 / 12; plate: times (1 - nu^2)
  wb=$(awk 'BEGIN { I = 0.5 * 0.01^3 / 12; print 500 * 2^4 / (8 * 2.1e11 * I) }')
  wp=$(awk -v wb="$wb" 'BEGIN { print wb * (1 - 0.09) }')
  check "gmsh_${kind}_tip_between_plate_and_beam_theory (w $w, bounds -$wb .. -$wp)" between "$w" "-$wb" "-$wp"
  eval "tip_$kind=\$w"
done
if [ -n "${tip_quad:-}" ] && [ -n "${tip_tri:-}" ]; then
  check "gmsh_quad_and_tri_tips_agree_2pc ($tip_quad, $tip_tri)" within "$tip_tri" "$tip_quad" 0.02
fi

# Bad wrappers around a good gmsh mesh: exit 2, file:line in the message.
dir="$D/quad"
if [ -f "$dir/plate_mesh.inp" ]; then
  sed 's/ELSET=PLATE, MATERIAL/ELSET=PLATES, MATERIAL/' "$dir/plate_deck.inp" >"$dir/bad_elset.inp"
  line=$(grep -n 'ELSET=PLATES' "$dir/bad_elset.inp" | cut -d: -f1)
  expect_exit "gmsh_wrapper_unknown_elset_exit2_file_line" 2 "^fehybrid: .*bad_elset.inp:$line: element set PLATES is not defined" -- \
    "$FEHYBRID" static "$dir/bad_elset.inp" -o "$dir/out_bad"
  grep -v -e '^\*SHELL SECTION' -e '^0.01$' "$dir/plate_deck.inp" >"$dir/no_section.inp"
  expect_exit "gmsh_wrapper_no_shell_section_exit2_names_mesh_line" 2 "plate_mesh.inp:[0-9]+: element [0-9]+ \(CPS4\) has no section" -- \
    "$FEHYBRID" static "$dir/no_section.inp" -o "$dir/out_bad"
  check "gmsh_wrapper_errors_leave_no_output" test ! -e "$dir/out_bad/step1_pressure.vtu"
fi
