#!/usr/bin/env bash
# A plate meshed by Debian's gmsh (`gmsh -2 -format inp`, at test time) and wrapped by a
# short deck (tests/data/inp/gmsh_plate_static/plate.inp: *INCLUDE of the gmsh file, a
# *SHELL SECTION on its surface ELSET, supports from the edge ELSET) loads and solves, and
# agrees with the same plate meshed by hand here (a 16 x 16 S4 grid written by awk) and
# with the Kirchhoff closed form for a clamped square plate under uniform pressure,
# w = 0.00126532 q a^4 / D (Timoshenko & Woinowsky-Krieger, table 35, 0.00126; the
# more precise coefficient from the series solution). Quads (CPS4 -> S4) and
# unstructured triangles (CPS3 -> S3). Each comparison within 2 %.
source tests/lib.sh
plan 22
T="$TESTS_OUT/gmsh_plate"
rm -rf "$T"; mkdir -p "$T"
cp tests/data/inp/gmsh_plate_static/plate.geo tests/data/inp/gmsh_plate_static/plate.inp "$T/"
E=2.1e11; nu=0.3; t=0.01; q=1.0e4; a=1.0
w_kirchhoff=$(awk -v E=$E -v nu=$nu -v t=$t -v q=$q -v a=$a 'BEGIN{D=E*t^3/(12*(1-nu^2)); printf "%.12g", 0.00126532*q*a^4/D}')

within() { awk -v x="$1" -v y="$2" -v tol="$3" 'BEGIN{d=x-y; if(d<0)d=-d; s=y<0?-y:y; exit !(x!="" && y!="" && s>0 && d<=tol*s)}'; }
centre_uz() { awk '/"CENTRE"/{f=1} f&&/"u"/{sub(/.*\[/,""); sub(/\].*/,""); split($0,u,","); print u[3]+0; exit}' "$1"; }
fz_reaction() { grep '"reaction_sum"' "$1" | head -1 | sed 's/.*\[//; s/\].*//' | awk -F, '{print $3+0}'; }

# the hand-made mesh: (n-1) x (n-1) S4 on the unit square, edges clamped
n=17
{
  echo "*NODE"
  awk -v n=$n 'BEGIN{for(j=0;j<n;j++)for(i=0;i<n;i++)printf "%d, %.15g, %.15g, 0\n", 1+j*n+i, i/(n-1), j/(n-1)}'
  echo "*ELEMENT, TYPE=S4, ELSET=PLATE"
  awk -v n=$n 'BEGIN{e=1;for(j=0;j<n-1;j++)for(i=0;i<n-1;i++){c=1+j*n+i;printf "%d, %d, %d, %d, %d\n", e++, c, c+1, c+1+n, c+n}}'
  echo "*NSET, NSET=EDGEN"
  awk -v n=$n 'BEGIN{for(j=0;j<n;j++)for(i=0;i<n;i++)if(i==0||j==0||i==n-1||j==n-1)print 1+j*n+i}'
  echo "*NSET, NSET=CENTRE"
  echo $(( (n/2)*n + n/2 + 1 ))
  echo "*MATERIAL, NAME=STEEL"
  echo "*ELASTIC"
  echo "$E, $nu"
  echo "*SHELL SECTION, ELSET=PLATE, MATERIAL=STEEL"
  echo "$t"
  echo "*BOUNDARY"
  echo "EDGEN, ENCASTRE"
  echo "*STEP, NAME=PRESSURE"
  echo "*STATIC"
  echo "*DLOAD"
  echo "PLATE, P, $q"
  echo "*END STEP"
} > "$T/hand.inp"
"$FEHYBRID" static "$T/hand.inp" --json -o "$T/out_hand" >"$T/hand.json" 2>"$T/hand.err"
check "gmsh_plate_hand_mesh_solves" [ $? -eq 0 ]
w_hand=$(centre_uz "$T/hand.json")
check "gmsh_plate_hand_mesh_deflects_down" awk -v w="$w_hand" 'BEGIN{exit !(w+0<0)}'
check "gmsh_plate_hand_mesh_vs_kirchhoff_2pct" within "${w_hand#-}" "$w_kirchhoff" 0.02
# von Mises at the top surface of the element next to the centre (centroid 1/32 from it):
# equal biaxial bending there, sigma = 6 M / t^2 with M = 0.0231 q a^2 (same table), 5 %
vm_centre=$(awk -v k=$(( (n/2-1)*(n-1) + n/2 )) '/Name="von_mises_top"/{f=1; next} f{c++; if(c==k){print $1; exit}}' "$T/out_hand/step1_PRESSURE.vtu")
check "gmsh_plate_hand_mesh_von_mises_near_centre_5pct" within "$vm_centre" "$(awk -v q=$q -v a=$a -v t=$t 'BEGIN{printf "%.10g", 6*0.0231*q*a*a/(t*t)}')" 0.05

for kind in quads triangles; do
  [ $kind = quads ] && flag=1 || flag=0
  ( cd "$T" && gmsh -2 -format inp -setnumber quads $flag plate.geo -o mesh.inp ) >"$T/gmsh_$kind.log" 2>&1
  check "gmsh_plate_${kind}_meshed_by_gmsh" [ -s "$T/mesh.inp" ]
  want_type=$([ $kind = quads ] && echo CPS4 || echo CPS3)
  check "gmsh_plate_${kind}_mesh_has_${want_type}" grep -qi "type=$want_type" "$T/mesh.inp"
  # the node gmsh put at the centre (0.5, 0.5)
  c=$(awk -F, '/^\*/{f=0} f && ($2-0.5)^2+($3-0.5)^2<1e-12 {print $1+0; exit} /^\*NODE/{f=1}' "$T/mesh.inp")
  printf '*NSET, NSET=CENTRE\n%s\n' "$c" > "$T/centre.inp"
  check "gmsh_plate_${kind}_has_centre_node" [ -n "$c" ]
  "$FEHYBRID" static "$T/plate.inp" --json -o "$T/out_$kind" >"$T/$kind.json" 2>"$T/$kind.err"
  check "gmsh_plate_${kind}_wrapper_deck_solves" [ $? -eq 0 ]
  check "gmsh_plate_${kind}_warns_about_cps_and_t3d2" bash -c 'grep -q "CPS" "$1" && grep -q "T3D2" "$1"' _ "$T/$kind.err"
  w=$(centre_uz "$T/$kind.json")
  check "gmsh_plate_${kind}_vs_hand_mesh_2pct" within "$w" "$w_hand" 0.02
  check "gmsh_plate_${kind}_vs_kirchhoff_2pct" within "${w#-}" "$w_kirchhoff" 0.02
  check "gmsh_plate_${kind}_reactions_carry_q_a2" within "$(fz_reaction "$T/$kind.json")" "$(awk -v q=$q -v a=$a 'BEGIN{print q*a*a}')" 1e-9
  check "gmsh_plate_${kind}_vtu_written" [ -s "$T/out_$kind/step1_PRESSURE.vtu" ]
  echo "gmsh $kind: centre w = $w, hand S4 = $w_hand, Kirchhoff = -$w_kirchhoff"
done
