#!/usr/bin/env python3
"""Turns CalculiX's .dat node print blocks into a time history for one node set, so a
peer run of a transient deck (tests/data/transient/) can be set beside fehybrid's probe
CSVs.

ccx writes, for every printed increment and every *NODE PRINT set,

     displacements (vx,vy,vz) for set S and time  0.1000000E-02
                                                       (a blank line)
           203  9.682725E-11  3.782234E-09 -1.129804E-08
           ...                                         (one line per node)

('velocities', 'accelerations' for the keys V and A). This script collects the blocks
of one quantity and one set, averages the set's nodes (the mean, as fehybrid's probe
CSV for a set of several nodes), and writes  t,ux,uy,uz  (SI units as the deck's).

    python3 tests/ccx_dat_probe.py JOB.dat SET [--quantity displacements] [-o OUT.csv]
                                   [--summary] [--after T] [--component uz]

--summary prints the peak |component| and its time, and the main frequency of the
component after time T (default 0): from the largest peak of the Fourier transform of
the mean-free signal (Hann window, zero-padded transform, refined by a parabola through
the three bins around it), and from the mean spacing of its zero crossings (of the
mean-free signal). Plain Python (no numpy: the project's installer does not bring it).
"""
import argparse
import cmath
import math
import re
import sys

HEAD = re.compile(r"^\s*(displacements|velocities|accelerations)\s*\([^)]*\)\s*for set\s+(\S+)\s+and time\s+(\S+)")


def read_blocks(path, quantity, nset):
    """[(t, [(node, x, y, z), ...]), ...] for the blocks of quantity and nset, in file order."""
    out = []
    cur = None
    with open(path, "r", errors="replace") as f:
        for line in f:
            m = HEAD.match(line)
            if m:
                cur = None
                if m.group(1) == quantity and m.group(2).upper() == nset.upper():
                    cur = []
                    out.append((float(m.group(3).replace("D", "E")), cur))
                continue
            if cur is None:
                continue
            parts = line.split()
            if not parts:
                if cur:        # the blank line after the nodes ends the block
                    cur = None
                continue
            try:
                node = int(parts[0])
                vals = [float(p.replace("D", "E")) for p in parts[1:4]]
            except ValueError:
                cur = None
                continue
            if len(vals) == 3:
                cur.append((node, vals[0], vals[1], vals[2]))
    return out


def history(blocks):
    """[(t, ux, uy, uz)] with the set's mean; a time printed twice keeps the last block."""
    rows = {}
    order = []
    for t, nodes in blocks:
        if not nodes:
            continue
        n = len(nodes)
        mean = tuple(sum(v[k] for v in nodes) / n for k in (1, 2, 3))
        if t not in rows:
            order.append(t)
        rows[t] = mean
    return [(t,) + rows[t] for t in sorted(order)]


def dft_peak(t, x):
    """Main frequency of x(t) (uniform steps): largest |X(f)|, f > 0, of the Hann-windowed
    signal on a 4x zero-padded grid, refined by a parabola through the log magnitudes of
    the three points around it."""
    n = len(x)
    if n < 8:
        return float("nan")
    dt = (t[-1] - t[0]) / (n - 1)
    x = [x[i] * (0.5 - 0.5 * math.cos(2 * math.pi * i / (n - 1))) for i in range(n)]
    pad = 4 * n
    best_k, mags = 0, []
    for k in range(pad // 2):
        w = -2j * math.pi * k / pad
        s = sum(x[i] * cmath.exp(w * i) for i in range(n))
        mags.append(abs(s))
    best_k = max(range(1, len(mags)), key=lambda k: mags[k])
    f = best_k / (pad * dt)
    if 1 <= best_k < len(mags) - 1 and min(mags[best_k - 1:best_k + 2]) > 0:
        a, b, c = (math.log(mags[best_k + d]) for d in (-1, 0, 1))
        den = a - 2 * b + c
        if den != 0:
            f = (best_k + 0.5 * (a - c) / den) / (pad * dt)
    return f


def zero_crossing_freq(t, x):
    """Frequency from the mean spacing of the crossings of zero (linear between samples)."""
    tz = []
    for i in range(1, len(x)):
        if (x[i - 1] < 0) != (x[i] < 0) and x[i] != x[i - 1]:
            tz.append(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]))
    if len(tz) < 3:
        return float("nan"), len(tz)
    return (len(tz) - 1) / (2 * (tz[-1] - tz[0])), len(tz)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dat")
    ap.add_argument("nset")
    ap.add_argument("--quantity", default="displacements", choices=["displacements", "velocities", "accelerations"])
    ap.add_argument("-o", "--output", help="CSV to write (default: standard output unless --summary)")
    ap.add_argument("--summary", action="store_true")
    ap.add_argument("--after", type=float, default=0.0, help="frequency from the part after this time [s]")
    ap.add_argument("--component", default="uz", choices=["ux", "uy", "uz"])
    a = ap.parse_args()
    rows = history(read_blocks(a.dat, a.quantity, a.nset))
    if not rows:
        sys.exit("ccx_dat_probe: no %s blocks for set %s in %s" % (a.quantity, a.nset, a.dat))
    if a.output or not a.summary:
        out = open(a.output, "w") if a.output else sys.stdout
        out.write("t,ux,uy,uz\n")
        for r in rows:
            out.write("%.9g,%.9e,%.9e,%.9e\n" % r)
        if a.output:
            out.close()
    if a.summary:
        c = {"ux": 1, "uy": 2, "uz": 3}[a.component]
        peak = max(rows, key=lambda r: abs(r[c]))
        tail = [r for r in rows if r[0] >= a.after]
        t = [r[0] for r in tail]
        mean = sum(r[c] for r in tail) / len(tail)
        x = [r[c] - mean for r in tail]
        fz, nz = zero_crossing_freq(t, x)
        print("rows %d, t %.6g .. %.6g" % (len(rows), rows[0][0], rows[-1][0]))
        print("peak |%s| %.6e at t = %.6g (signed %.6e)" % (a.component, abs(peak[c]), peak[0], peak[c]))
        print("mean %s after t = %.6g: %.6e" % (a.component, a.after, mean))
        print("main frequency after t = %.6g: FFT %.5g Hz, zero crossings %.5g Hz (%d crossings)"
              % (a.after, dft_peak(t, x), fz, nz))


if __name__ == "__main__":
    main()
