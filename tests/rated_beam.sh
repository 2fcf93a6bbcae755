# Sourced by the rated-load tests on a simply supported B31 beam (test_rated_load.sh,
# test_rated_load_trolley.sh): L = 10 m, 40 elements, a 0.2 x 0.5 m steel section, pinned at
# LEFT (node 1) and on a roller at RIGHT, TROLLEY and S at mid-span; the closed forms of both
# tests are worked out for exactly this beam.
# rated_beam_deck FILE "NAME:FIRST:LAST ..." [RAIL]: the deck, its elements in those ELSETs
# (element numbers FIRST..LAST), with a RAIL set of every node when RAIL is given.
rated_beam_deck() {
  python3 - "$1" "$2" "${3:-}" <<'PY'
import sys
L, n = 10.0, 40
elsets = [(s.split(":")[0], int(s.split(":")[1]), int(s.split(":")[2])) for s in sys.argv[2].split()]
with open(sys.argv[1], "w") as f:
    f.write("*NODE, NSET=ALL\n")
    for i in range(n + 1):
        f.write("%d, %.6f, 0., 0.\n" % (i + 1, L * i / n))
    for name, a, b in elsets:
        f.write("*ELEMENT, TYPE=B31, ELSET=%s\n" % name)
        for e in range(a, b + 1):
            f.write("%d, %d, %d\n" % (e, e, e + 1))
    f.write("*NSET, NSET=LEFT\n1\n*NSET, NSET=RIGHT\n%d\n" % (n + 1))
    if sys.argv[3]:
        f.write("*NSET, NSET=RAIL\n" + "\n".join(str(i + 1) for i in range(n + 1)) + "\n")
    f.write("*NSET, NSET=TROLLEY\n%d\n*NSET, NSET=S\n%d\n" % (n // 2 + 1, n // 2 + 1))
    f.write("*MATERIAL, NAME=STEEL\n*ELASTIC\n2.1E11, 0.3\n*DENSITY\n7850.\n")
    for name, _, _ in elsets:
        f.write("*BEAM SECTION, ELSET=%s, MATERIAL=STEEL, SECTION=RECT\n0.2, 0.5\n0., 1., 0.\n" % name)
    f.write("*BOUNDARY\nLEFT, 1, 4\nRIGHT, 2, 3\n")
PY
}
# rated_beam_case FILE TITLE [STRUCTURE_LINE]: the case's common part, the paper's loose
# lift (HC2/HD1) on beam.inp, ending inside its [transient] table; the caller appends the
# rest of that table and its [trolley] and [stress] tables.
rated_beam_case() {
  cat > "$1" <<EOF2
title = "$2"
[startup]
mode = "loose"
slack_m = 0.010
[drive]
kind = "speed_limited"
torque_factor = 2
[simulation]
duration_s = 0.6
h_s = 1e-4
[en13001]
hoisting_class = "HC2"
drive_class = "HD1"
[structure]
mesh = "beam.inp"
nev = 2
${3:-}
[transient]
probes = ["S"]
end_s = 0.2
EOF2
}
