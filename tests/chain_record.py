"""The 5-DOF chain of the OMA literature as a measured record, for the tests of `oma` and
`update` (test_oma_fe.sh, test_report_oma_update.sh): 25.91 kg masses on 10 kN/m springs,
fixed-free, 2 % damping in every mode, white forces at every mass, accelerations at 100 Hz,
30,001 samples, 10 % noise. It is simulated from its closed-form modes (f_j = 2 sqrt(k/m)
sin((2j-1) pi/22) / 2 pi, shapes sin(r (2j-1) pi/11)) by the exact discrete recurrence of
each mode under forces held over a step, so the record's truth is known to round-off."""
import math
import random

M, K, ZETA, DT, SAMPLES, N = 25.91, 1.0e4, 0.02, 0.01, 30001, 5


def omegas():
    return [2 * math.sqrt(K / M) * math.sin((2 * j + 1) * math.pi / 22) for j in range(N)]


def simulate(seed):
    """The N channels of accelerations (lists of SAMPLES values), noise included."""
    om = omegas()
    phi = []
    for j in range(N):
        v = [math.sin((r + 1) * (2 * j + 1) * math.pi / 11) for r in range(N)]
        s = math.sqrt(M * sum(x * x for x in v))
        phi.append([x / s for x in v])
    co = []
    for w in om:
        s = ZETA * w; wd = w * math.sqrt(1 - ZETA * ZETA); e = math.exp(-s * DT)
        c = math.cos(wd * DT); sn = math.sin(wd * DT)
        a00, a01, a10, a11 = e * (c + s / wd * sn), e * sn / wd, -e * w * w / wd * sn, e * (c - s / wd * sn)
        co.append((a00, a01, a10, a11, (1 - a00) / (w * w), a01))
    rng = random.Random(seed)
    q = [0.0] * N; v = [0.0] * N
    y = [[0.0] * SAMPLES for _ in range(N)]
    for t in range(SAMPLES):
        f = [rng.gauss(0, 1) for _ in range(N)]
        for j in range(N):
            p = sum(phi[j][r] * f[r] for r in range(N))
            acc = p - 2 * ZETA * om[j] * v[j] - om[j] ** 2 * q[j]
            for r in range(N):
                y[r][t] += phi[j][r] * acc
            a00, a01, a10, a11, b0, b1 = co[j]
            q[j], v[j] = a00 * q[j] + a01 * v[j] + b0 * p, a10 * q[j] + a11 * v[j] + b1 * p
    for r in range(N):
        sd = math.sqrt(sum(x * x for x in y[r]) / SAMPLES)
        y[r] = [x + 0.1 * sd * rng.gauss(0, 1) for x in y[r]]
    return y


def write_uff(path, y, nodes):
    """The channels as UFF 58 datasets, channel r at node nodes[r] in +X."""
    with open(path, "w") as fh:
        for r in range(N):
            fh.write("    -1\n    58\nNONE\nNONE\nNONE\nNONE\nNONE\n")
            fh.write("%5d%10d%5d%10d %-10s%10d%4d %-10s%10d%4d\n" % (1, 0, 0, 0, "NONE", nodes[r], 1, "NONE", 0, 0))
            fh.write("%10d%10d%10d%13.5E%13.5E%13.5E\n" % (4, SAMPLES, 1, 0.0, DT, 0.0))
            for lab in (("Time", "s", 17), ("Acceleration", "m/s^2", 12), ("NONE", "NONE", 0), ("NONE", "NONE", 0)):
                fh.write("%10d%5d%5d%5d %-20s %-20s\n" % (lab[2], 0, 0, 0, lab[0], lab[1]))
            for i in range(0, SAMPLES, 4):
                fh.write("".join("%20.12E" % x for x in y[r][i:i + 4]) + "\n")
            fh.write("    -1\n")
