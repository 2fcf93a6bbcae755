# Rails through the coarse bridge's TROLLEY nodes, for the tests of the trolley's position
# (test_trolley_position.sh, test_trolley_between_nodes.sh): one rail R1..R5 per TROLLEY
# node, the nodes of the mesh at that node's y and z ordered along x (the first node at
# each x: the flange's, not the trolley pads' node beside it), and BADRAIL, R1 with two
# nodes swapped. Writes the *NSET lines to the file `sets`, and to the file `info` one line
# a rail: its arc length at its TROLLEY node, at the next node and at its end.
# Usage: awk -v sets=FILE -v info=FILE -f tests/trolley_rails.awk MESH.inp
/^\*/ { innode = ($0 ~ /^\*NODE/); intro = ($0 ~ /^\*NSET, NSET=TROLLEY$/); next }
innode { split($0, f, /, */); x[f[1]] = f[2]; y[f[1]] = f[3]; z[f[1]] = f[4]; ids[++n] = f[1] }
intro { m = split($0, t, /, */); for (i = 1; i <= m; i++) if (t[i] != "") tr[++nt] = t[i] + 0 }
END {
  for (r = 1; r <= nt; r++) {
    k = 0; delete line
    for (i = 1; i <= n; i++) { id = ids[i]
      if ((y[id] - y[tr[r]])^2 < 1e-18 && (z[id] - z[tr[r]])^2 < 1e-18 && !((x[id] "") in taken)) {
        taken[x[id] ""] = 1; line[++k] = id } }
    delete taken
    for (i = 2; i <= k; i++) { v = line[i]; j = i - 1
      while (j > 0 && x[line[j]] > x[v]) { line[j + 1] = line[j]; j-- } line[j + 1] = v }
    print "*NSET, NSET=R" r > sets; for (i = 1; i <= k; i++) print line[i] > sets
    if (r == 1) { print "*NSET, NSET=BADRAIL" > sets
      for (i = 1; i <= k; i++) print line[i == 2 ? 3 : (i == 3 ? 2 : i)] > sets }
    for (i = 1; i <= k; i++) if (line[i] == tr[r]) nx = line[i + 1]
    printf "%.17g %.17g %.17g\n", x[tr[r]] - x[line[1]], x[nx] - x[line[1]], x[line[k]] - x[line[1]] > info
  }
}
