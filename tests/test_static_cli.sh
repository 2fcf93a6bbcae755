#!/usr/bin/env bash
# `fehybrid static` end to end: the JSON contract of DESIGN.md (dof, steps[].name,
# steps[].nsets of at most 20 nodes, reaction_sum, applied_load_sum), reactions that
# balance the applied load (whose total is worked out here by hand from the deck: pressure
# times area, weights from density and sizes, point mass, point load), a well-formed .vtu
# per step, and bad input (a mechanism, no *STATIC step, a load on a DOF nothing holds,
# a reader error, usage) exiting 2 with the file and line or the node and DOF named.
source tests/lib.sh
plan 43
T="$TESTS_OUT/static_cli"
rm -rf "$T"; mkdir -p "$T"

# A 1 x 0.6 m S4 plate (5 x 3 elements, 24 nodes) clamped along x = 0, a B31 stiffener
# along y = 0, a point mass and a SPRINGA to ground at the free corner.
nx=5; ny=3; a=1.0; b=0.6
{
  echo "*HEADING"
  echo "static CLI test plate"
  echo "*NODE"
  awk -v nx=$nx -v ny=$ny -v a=$a -v b=$b 'BEGIN{for(j=0;j<=ny;j++)for(i=0;i<=nx;i++)printf "%d, %.10g, %.10g, 0\n", 1+j*(nx+1)+i, a*i/nx, b*j/ny; print "100, 1.0, 0, -1.0"}'
  echo "*ELEMENT, TYPE=S4, ELSET=PLATE"
  awk -v nx=$nx -v ny=$ny 'BEGIN{e=1;for(j=0;j<ny;j++)for(i=0;i<nx;i++){c=1+j*(nx+1)+i;printf "%d, %d, %d, %d, %d\n", e++, c, c+1, c+1+nx+1, c+nx+1}}'
  echo "*ELEMENT, TYPE=B31, ELSET=STIFF"
  awk -v nx=$nx 'BEGIN{for(i=0;i<nx;i++)printf "%d, %d, %d\n", 101+i, 1+i, 2+i}'
  echo "*ELEMENT, TYPE=MASS, ELSET=PM"
  echo "200, $((nx+1))"
  echo "*ELEMENT, TYPE=SPRINGA, ELSET=SP"
  echo "300, $((nx+1)), 100"
  echo "*NSET, NSET=CLAMP"
  awk -v nx=$nx -v ny=$ny 'BEGIN{for(j=0;j<=ny;j++)printf "%d\n", 1+j*(nx+1)}'
  echo "*NSET, NSET=CORNER"
  echo "$((nx+1))"
  echo "*NSET, NSET=ALLN, GENERATE"
  echo "1, $(( (nx+1)*(ny+1) )), 1"
  echo "*NSET, NSET=GROUND"
  echo "100"
  echo "*MATERIAL, NAME=STEEL"
  echo "*ELASTIC"
  echo "2.1e11, 0.3"
  echo "*DENSITY"
  echo "7850"
  echo "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL"
  echo "0.01"
  echo "*BEAM SECTION, ELSET=STIFF, MATERIAL=STEEL, SECTION=RECT"
  echo "0.02, 0.04"
  echo "0, 0, -1"
  echo "*MASS, ELSET=PM"
  echo "25"
  echo "*SPRING, ELSET=SP"
  echo ""
  echo "2e5"
  echo "*BOUNDARY"
  echo "CLAMP, ENCASTRE"
  echo "GROUND, 1, 3"
} > "$T/plate_head.inp"
{
  cat "$T/plate_head.inp"
  echo "*STEP, NAME=LOADS"
  echo "*STATIC"
  echo "*CLOAD"
  echo "CORNER, 3, -500"
  echo "*DLOAD"
  echo "PLATE, P, 1000"
  echo ", GRAV, 9.81, 0, 0, -1"
  echo "*END STEP"
  echo "*STEP, NAME=SIDE PUSH"
  echo "*STATIC"
  echo "*CLOAD"
  echo "CORNER, 2, 300"
  echo "*END STEP"
} > "$T/plate.inp"

# applied Fz worked out from the deck: pressure (pushes against +z normal), the weights of
# plate, stiffener and point mass, and the point load
fz_hand=$(awk 'BEGIN{g=9.81; rho=7850; A=1.0*0.6; printf "%.12g", -(1000*A + g*(rho*0.01*A + rho*0.02*0.04*1.0 + 25) + 500)}')

out=$("$FEHYBRID" static "$T/plate.inp" --json -o "$T/out" 2>"$T/stderr.txt"); rc=$?
printf '%s\n' "$out" >"$T/out.json"
check "static_cli_exit_0" [ "$rc" -eq 0 ]
check "static_cli_stdout_is_one_json_document" bash -c '[ "$(head -c1 "$1")" = "{" ] && [ "$(tail -n1 "$1")" = "}" ]' _ "$T/out.json"
check "static_cli_warnings_on_stderr_only" bash -c '! grep -q warning "$1" && grep -q warning "$2"' _ "$T/out.json" "$T/stderr.txt"
for key in '"dof"' '"steps"' '"name": "LOADS"' '"name": "SIDE PUSH"' '"nsets"' '"reaction_sum"' '"applied_load_sum"' '"CORNER"' '"CLAMP"' '"node"' '"u"' '"rot"'; do
  check "static_cli_json_has_${key//[^a-zA-Z_]/}" grep -q -- "$key" "$T/out.json"
done
check "static_cli_json_omits_nset_over_20_nodes" bash -c '! grep -q "\"ALLN\"" "$1"' _ "$T/out.json"
check "static_cli_dof_positive" grep -Eq '^  "dof": [1-9][0-9]*,' "$T/out.json"

# reaction_sum + applied_load_sum = 0 per step; applied Fz of step 1 equals the hand total
arr() { grep "\"$1\"" "$T/out.json" | sed -n "${2}p" | sed 's/.*\[//; s/\].*//; s/,/ /g'; }
for s in 1 2; do
  R=$(arr reaction_sum $s); A=$(arr applied_load_sum $s)
  check "static_cli_step${s}_reactions_balance_applied_load" awk -v r="$R" -v a="$A" 'BEGIN{
    n=split(r,R," "); split(a,Q," "); s=0; m=0;
    for(i=1;i<=6;i++){d=R[i]+Q[i]; if(d<0)d=-d; if(d>m)m=d; v=Q[i]<0?-Q[i]:Q[i]; if(v>s)s=v}
    exit !(n==6 && s>0 && m<=1e-8*s)}'
done
A1=$(arr applied_load_sum 1)
check "static_cli_applied_fz_is_pressure_weight_and_point_load" awk -v a="$A1" -v want="$fz_hand" 'BEGIN{
  split(a,Q," "); d=Q[3]-want; if(d<0)d=-d; exit !(d <= 1e-9*(want<0?-want:want))}'
A2=$(arr applied_load_sum 2)
check "static_cli_step2_applied_is_the_side_push" awk -v a="$A2" 'BEGIN{split(a,Q," "); exit !(Q[2]==300 && Q[3]==0)}'
check "static_cli_second_step_reuses_factorisation" bash -c 'grep "reused_factorisation" "$1" | sed -n 2p | grep -q true' _ "$T/out.json"
# the clamped nodes do not move; the corner moves down under the step-1 loads
clamp_u=$(awk '/"CLAMP": \[/{f=1; next} f && /^ *\],?$/{exit} f && /"(u|rot)"/{print}' "$T/out.json")
check "static_cli_clamped_nodes_fixed" bash -c '[ "$(printf "%s\n" "$1" | grep -c "\[0, 0, 0\]")" -eq 8 ] && [ "$(printf "%s\n" "$1" | wc -l)" -eq 8 ]' _ "$clamp_u"
uz=$(awk '/"CORNER"/{f=1} f&&/"u"/{sub(/.*\[/,""); sub(/\].*/,""); split($0,u,","); print u[3]; exit}' "$T/out.json")
check "static_cli_corner_moves_down" awk -v z="$uz" 'BEGIN{exit !(z+0 < 0)}'

# the .vtu of each step: well-formed, counts consistent with the model
vtu1="$T/out/step1_LOADS.vtu"; vtu2="$T/out/step2_SIDE_PUSH.vtu"
check "static_cli_vtu_per_step" bash -c '[ -s "$1" ] && [ -s "$2" ]' _ "$vtu1" "$vtu2"
check "static_cli_json_names_vtu" grep -q "\"vtu\": \"$vtu1\"" "$T/out.json"
vtu_ok() {   # FILE NPOINTS NCELLS
  awk -v np="$2" -v nc="$3" '
    /<DataArray/ { open++; name=$0; sub(/.*Name="/,"",name); sub(/".*/,"",name); inarr=1; cnt=0; comp=1;
                   if ($0 ~ /NumberOfComponents="3"/) comp=3; if ($0 !~ /Name=/) name="Points"; next }
    /<\/DataArray>/ { close_++; inarr=0; vals[name]=cnt; next }
    inarr { for (i=1;i<=NF;i++) { cnt++; if (name=="types" && $i!=9 && $i!=5 && $i!=3 && $i!=1) badtype=1;
                                  if ($i ~ /nan|inf/) bad=1 } if (name=="offsets") last=$NF; next }
    /<Piece/ { p=$0; sub(/.*NumberOfPoints="/,"",p); sub(/".*/,"",p); c=$0; sub(/.*NumberOfCells="/,"",c); sub(/".*/,"",c) }
    /<VTKFile/ { vtk=1 } /<\/VTKFile>/ { endvtk=1 }
    END { ok = vtk && endvtk && open==close_ && p==np && c==nc && !bad && !badtype &&
               vals["Points"]==3*np && vals["displacement"]==3*np && vals["rotation"]==3*np &&
               vals["von_mises_top"]==nc && vals["von_mises_bottom"]==nc && vals["types"]==nc &&
               vals["offsets"]==nc && last==vals["connectivity"];
          exit !ok }' "$1"
}
check "static_cli_vtu_well_formed_step1" vtu_ok "$vtu1" 25 22
check "static_cli_vtu_well_formed_step2" vtu_ok "$vtu2" 25 22
if command -v xmllint >/dev/null; then check "static_cli_vtu_is_xml" xmllint --noout "$vtu1"
else skip "static_cli_vtu_is_xml" "xmllint is not installed"; fi
# where VTK's own Python bindings are installed (Debian python3-vtk9; not required), its
# XML reader, the one ParaView uses, must read the file with the same counts
if /usr/bin/python3 -c 'import vtk' 2>/dev/null; then
  check "static_cli_vtk_reader_opens_vtu" /usr/bin/python3 -c '
import sys, vtk
r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(sys.argv[1]); r.Update(); g = r.GetOutput()
ok = r.GetErrorCode() == 0 and g.GetNumberOfPoints() == 25 and g.GetNumberOfCells() == 22
ok = ok and g.GetPointData().GetArray("displacement") is not None and g.GetCellData().GetArray("von_mises_top") is not None
sys.exit(0 if ok else 1)' "$vtu1"
else
  skip "static_cli_vtk_reader_opens_vtu" "python3 has no vtk module"
fi
check "static_cli_vtu_has_nonzero_von_mises" awk '/Name="von_mises_top"/{f=1;next} f&&/<\/DataArray>/{exit !m} f&&$1+0>0{m=1}' "$vtu1"
check "static_cli_no_temporary_files_left" bash -c '! ls "$1" | grep -q tmp' _ "$T/out"

# default output folder: out/MODEL under the current folder
( cd "$T" && "$FEHYBRID" static plate.inp >/dev/null 2>&1 )
check "static_cli_default_output_folder" [ -s "$T/out/plate/step1_LOADS.vtu" ]

# bad input: exit 2, file:line or node and DOF named, no CHOLMOD code, no .vtu
sed '/^\*BOUNDARY/,/^GROUND/d' "$T/plate.inp" > "$T/free.inp"
expect_exit "static_cli_mechanism_exit_2_names_node_and_dof" 2 'free\.inp: the structure is not fully supported: node [0-9]+ DOF [1-6] \((ux|uy|uz|rx|ry|rz)\) is free to move' -- "$FEHYBRID" static "$T/free.inp" -o "$T/bad1"
check "static_cli_mechanism_message_has_no_cholmod" bash -c '! "$1" static "$2" -o "$3" 2>&1 | grep -qi cholmod' _ "$FEHYBRID" "$T/free.inp" "$T/bad1"
check "static_cli_mechanism_writes_no_vtu" bash -c '! ls "$1"/*.vtu >/dev/null 2>&1' _ "$T/bad1"
# a deck with only a *FREQUENCY step
{ cat "$T/plate_head.inp"; echo "*STEP"; echo "*FREQUENCY"; echo "5"; echo "*END STEP"; } > "$T/nostatic.inp"
expect_exit "static_cli_no_static_step_exit_2" 2 'nostatic\.inp: .*\*STATIC' -- "$FEHYBRID" static "$T/nostatic.inp" -o "$T/bad2"
# a moment on the spring's ground node, whose rotations no element holds
{ cat "$T/plate_head.inp" | sed 's/^GROUND, 1, 3$/GROUND, 1, 2/'; echo "*STEP"; echo "*STATIC"; echo "*CLOAD"; echo "GROUND, 4, 10"; echo "*END STEP"; } > "$T/rotload.inp"
expect_exit "static_cli_load_on_unheld_dof_exit_2" 2 'rotload\.inp:[0-9]+: .*node 100 DOF 4 \(rx\)' -- "$FEHYBRID" static "$T/rotload.inp" -o "$T/bad3"
# a reader error names file:line
{ cat "$T/plate_head.inp"; echo "*STEP"; echo "*STATIC"; echo "*CLOAD"; echo "NOSUCHSET, 3, 1"; echo "*END STEP"; } > "$T/badset.inp"
line=$(grep -n NOSUCHSET "$T/badset.inp" | cut -d: -f1)
expect_exit "static_cli_reader_error_exit_2_with_file_line" 2 "badset\.inp:$line" -- "$FEHYBRID" static "$T/badset.inp" -o "$T/bad4"
expect_exit "static_cli_missing_model_is_usage_error" 2 'usage' -- "$FEHYBRID" static
expect_exit "static_cli_unknown_option_is_usage_error" 2 'unknown option' -- "$FEHYBRID" static "$T/plate.inp" --frobnicate
expect_exit "static_cli_missing_file_exit_2" 2 'nosuchfile\.inp' -- "$FEHYBRID" static "$T/nosuchfile.inp"
# a degenerate element (a beam between two nodes at one place) names its line
{ cat "$T/plate_head.inp" | sed 's/^100, 1.0, 0, -1.0$/100, 1.0, 0, -1.0\n101, 1.0, 0, -1.0/' | sed 's/^\*ELEMENT, TYPE=MASS, ELSET=PM$/400, 100, 101\n*ELEMENT, TYPE=MASS, ELSET=PM/'
  echo "*STEP"; echo "*STATIC"; echo "*CLOAD"; echo "CORNER, 3, -1"; echo "*END STEP"; } > "$T/degenerate.inp"
line=$(grep -n '^400, 100, 101$' "$T/degenerate.inp" | cut -d: -f1)
expect_exit "static_cli_degenerate_element_exit_2_with_file_line" 2 "degenerate\.inp:$line: element 400" -- "$FEHYBRID" static "$T/degenerate.inp" -o "$T/bad5"
