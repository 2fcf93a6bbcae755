#!/usr/bin/env bash
# An element defined in an *INCLUDEd file that turns out bad only at assembly (here a
# quad with two nodes at one place) is reported with the included file's name and its
# line, by `static` and `modes` alike, with exit status 2 — not with the top file's name.
source tests/lib.sh
plan 2
d="$TESTS_OUT/include_element_errors"; rm -rf "$d"; mkdir -p "$d/parts"
cat > "$d/parts/mesh.inp" <<'INP'
** a quad whose corners 2 and 3 coincide
*NODE
1, 0, 0, 0
2, 1, 0, 0
3, 1, 0, 0
4, 0, 1, 0
*ELEMENT, TYPE=S4, ELSET=P
1, 1, 2, 3, 4
INP
cat > "$d/top.inp" <<'INP'
*INCLUDE, INPUT=parts/mesh.inp
*MATERIAL, NAME=S
*ELASTIC
2.1e11, 0.3
*DENSITY
7850.
*SHELL SECTION, ELSET=P, MATERIAL=S
0.01
*BOUNDARY
1, 1, 6
*STEP
*STATIC
*CLOAD
3, 3, 1.
*END STEP
INP
expect_exit "static names the included file and line of a degenerate element" 2 "parts/mesh\.inp:8: element 1" -- \
  "$FEHYBRID" static "$d/top.inp" -o "$d/out"
expect_exit "modes names the included file and line of a degenerate element" 2 "parts/mesh\.inp:8: element 1" -- \
  "$FEHYBRID" modes "$d/top.inp"
