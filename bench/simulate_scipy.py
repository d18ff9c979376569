#!/usr/bin/env python3
"""The paper's hard platoon integrated by SciPy's solve_ivp (DOP853), as the baseline of
bench_simulate. The ODE is written here independently of mlpv, in numpy, from SPEC.md
"The realization": mass-normalised sine modes of a simply supported span and sprung-mass
vehicles with states (e = spring compression, vz = body velocity), downward positive:

    u'_i  = phi(zeta_i) . qdot + v phi'(zeta_i) . q     (0 off the span)
    y_i   = k e_i + c (vz_i - u'_i)                      (dynamic contact force)
    qddot = -w^2 q - 2 z w qdot + sum_i phi(zeta_i) (m g + y_i)
    e_i'  = vz_i - u'_i,   vz_i' = -y_i / m

The crossing is integrated piecewise between the times at which a vehicle enters or
leaves the span (the right-hand side jumps there), as mlpv does. `--method` picks the
integrator (DOP853, LSODA, Radau, BDF); the implicit ones get the exact Jacobian (the ODE is
linear in x on each piece: J = A(t), written out below). `--rows FILE` writes the output
rows, float64, one row per 1 ms: midspan deflection, then the five dynamic contact forces
(bench_simulate's work-precision table reads them). Prints one line:
    result time_s=<best wall time> cpu_s=<its CPU time> wmax=<peak midspan deflection>
           fmax=<peak |y|> nfev=<n> njev=<n>
"""
import argparse
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

L, MU, F1, ZETA_B = 20.0, 1.0e4, 2.0, 0.05  # span, kg/m, Hz, modal damping
MV, FV, ZETA_V = 3.0e4, 15.0, 0.10           # vehicle mass, frequency, damping ratio
NVEH, SPACING, SPEED, G = 5, 15.0, 30.0, 9.81
DT = 1e-3                                    # output step


def crossing(nmodes, rtol, cap, method="DOP853"):
    n = np.arange(1, nmodes + 1, dtype=float)
    w = 2 * math.pi * F1 * n**2
    amp = math.sqrt(2.0 / (MU * L))
    kv = MV * (2 * math.pi * FV) ** 2
    cv = 2 * ZETA_V * math.sqrt(kv * MV)
    x0 = -SPACING * np.arange(NVEH)
    N = nmodes

    # Absolute tolerances: rtol times the scale of each kind of state, as mlpv's set_atol
    # (sim.c) computes them before its per-mode refinement; without them states near zero
    # would be resolved to nothing.
    wtot = NVEH * MV * G
    s1 = np.max(np.abs(amp * np.sin(n * math.pi / 2) / w**2 * wtot))
    sv = max(MV * G / kv, 1e-6, 1e-3 * s1)
    atol = rtol * np.concatenate([np.full(N, s1), np.full(N, w[0] * s1), np.full(2 * NVEH, sv)])

    # An explicit method on lightly damped stiff modes: DOP853's error test alone lets a
    # step with h w_max ~ 15 through now and then (its stability limit on the 5 %-damped
    # ray is 6.2), the top mode grows 1000x for a few steps and puts a spurious 2.7e6 N
    # spike in the contact force (100 modes). A user would cap the step below the limit.
    max_step = cap / w[-1] if cap > 0 and method == "DOP853" else math.inf

    T = (L - x0.min()) / SPEED + 1.0
    nt = int(math.floor(T / DT + 1e-9)) + 1
    tout = DT * np.arange(nt)
    edges = sorted({t for t in np.concatenate([-x0 / SPEED, (L - x0) / SPEED]) if 0 < t < T})
    bounds = [0.0] + edges + [T]

    def make_rhs(active):
        idx = np.flatnonzero(active)

        def rhs(t, x):
            q, qd = x[:N], x[N:2 * N]
            e, vz = x[2 * N::2], x[2 * N + 1::2]
            arg = np.outer(n, (x0[idx] + SPEED * t) * (math.pi / L))  # N x active
            phi = amp * np.sin(arg)
            dphi = amp * (n * (math.pi / L))[:, None] * np.cos(arg)
            up = np.zeros(NVEH)
            up[idx] = qd @ phi + SPEED * (q @ dphi)
            y = kv * e + cv * (vz - up)
            out = np.empty_like(x)
            out[:N] = qd
            out[N:2 * N] = -w * w * q - 2 * ZETA_B * w * qd + phi @ (MV * G + y[idx])
            out[2 * N::2] = vz - up
            out[2 * N + 1::2] = -y / MV
            return out

        def jac(t, x):
            arg = np.outer(n, (x0[idx] + SPEED * t) * (math.pi / L))
            phi = amp * np.sin(arg)                                   # N x active
            dphi = amp * (n * (math.pi / L))[:, None] * np.cos(arg)
            # up_i = phi_i . qd + v dphi_i . q;  y_i = kv e_i + cv (vz_i - up_i)
            dy = np.zeros((NVEH, x.size))
            dy[np.arange(NVEH), 2 * N + 2 * np.arange(NVEH)] = kv
            dy[np.arange(NVEH), 2 * N + 2 * np.arange(NVEH) + 1] = cv
            dy[idx, :N] -= cv * SPEED * dphi.T
            dy[idx, N:2 * N] -= cv * phi.T
            J = np.zeros((x.size, x.size))
            J[:N, N:2 * N] = np.eye(N)
            J[N:2 * N, :N] = np.diag(-w * w)
            J[N:2 * N, N:2 * N] = np.diag(-2 * ZETA_B * w)
            J[N:2 * N] += phi @ dy[idx]
            e_rows = 2 * N + 2 * np.arange(NVEH)
            J[e_rows, 2 * N + 2 * np.arange(NVEH) + 1] = 1.0         # e' = vz - up
            J[e_rows[idx], :N] -= SPEED * dphi.T
            J[e_rows[idx], N:2 * N] -= phi.T
            J[e_rows + 1] = -dy / MV                                 # vz' = -y / m
            return J
        return rhs, jac

    x = np.zeros(2 * N + 2 * NVEH)
    X = np.empty((nt, x.size))
    nfev, njev, filled = 0, 0, 0
    for a, b in zip(bounds[:-1], bounds[1:]):
        zmid = x0 + SPEED * 0.5 * (a + b)  # which vehicles are on the span in (a, b)
        active = (zmid >= 0) & (zmid <= L)
        last = b == bounds[-1]
        sel = (tout >= a) & ((tout <= b) if last else (tout < b))
        te = tout[sel]
        if te.size == 0 or te[-1] != b:  # b too: the next piece starts from it
            te = np.append(te, b)
        rhs, jac = make_rhs(active)
        extra = {} if method == "DOP853" else {"jac": jac}
        sol = solve_ivp(rhs, (a, b), x, method=method, rtol=rtol, atol=atol,
                        t_eval=te, max_step=max_step, **extra)
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed in [{a}, {b}]: {sol.message}")
        nfev += sol.nfev
        njev += sol.njev
        k = np.count_nonzero(sel)
        X[filled:filled + k] = sol.y[:, :k].T
        filled += k
        x = sol.y[:, -1]
    assert filled == nt

    # peaks at the output times: midspan deflection, dynamic contact force (any vehicle)
    q, qd = X[:, :N], X[:, N:2 * N]
    wmid = q @ (amp * np.sin(n * math.pi * 10.0 / L))
    z = x0[None, :] + SPEED * tout[:, None]
    on = (z >= 0) & (z <= L)
    arg = z[:, None, :] * (n[None, :, None] * math.pi / L)  # nt x N x NVEH
    phi = np.where(on[:, None, :], amp * np.sin(arg), 0.0)
    dphi = np.where(on[:, None, :], amp * (n * math.pi / L)[None, :, None] * np.cos(arg), 0.0)
    up = np.einsum("tn,tnv->tv", qd, phi) + SPEED * np.einsum("tn,tnv->tv", q, dphi)
    y = kv * X[:, 2 * N::2] + cv * (X[:, 2 * N + 1::2] - up)
    return float(wmid.max()), float(np.abs(y).max()), nfev, njev, np.column_stack([wmid, y])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--modes", type=int, default=10)
    ap.add_argument("--rtol", type=float, default=1e-6)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--cap", type=float, default=5.0,
                    help="DOP853's max step = cap / w_max (0: no cap; it is stable to 6.2)")
    ap.add_argument("--method", default="DOP853", choices=["DOP853", "LSODA", "Radau", "BDF"])
    ap.add_argument("--rows", help="write the output rows here (float64, 6 per row)")
    a = ap.parse_args()
    best, best_cpu = math.inf, math.inf
    for _ in range(max(1, a.repeat)):
        t0, c0 = time.perf_counter(), time.process_time()
        wmax, fmax, nfev, njev, rows = crossing(a.modes, a.rtol, a.cap, a.method)
        best = min(best, time.perf_counter() - t0)
        best_cpu = min(best_cpu, time.process_time() - c0)
    if a.rows:
        np.ascontiguousarray(rows, dtype=np.float64).tofile(a.rows)
    print(f"result time_s={best:.6g} cpu_s={best_cpu:.6g} wmax={wmax:.17g} fmax={fmax:.17g} "
          f"nfev={nfev} njev={njev}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
