"""Times a plain SciPy Newmark loop (splu factorised once, the step in Python) on the moving-load
reference problem of bench/bench_moving_load.cpp, and the tblad C++ engine on the same problem in
the same run, and prints the ratio. Usage: python3 bench/bench_scipy_moving_load.py [--repeat N]
"""
from __future__ import annotations

import argparse
import time

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from tblad import moving_load as ml


def beam_matrices(spans, EI, m, h):
    """Plane Hermite beam over point supports (w fixed at supports): K, M (scipy CSC), node x, dof map."""
    nodes = [0.0]
    supports = [0]
    x0 = 0.0
    for L in spans:
        ne = int(np.ceil(L / h - 1e-9))
        nodes += [x0 + L * e / ne for e in range(1, ne + 1)]
        x0 += L
        supports.append(len(nodes) - 1)
    nodes = np.array(nodes)
    nn = nodes.size
    dof = -np.ones(2 * nn, dtype=int)
    free = [i for i in range(2 * nn) if not (i % 2 == 0 and i // 2 in supports)]
    dof[free] = np.arange(len(free))
    rows, cols, kv, mv = [], [], [], []
    for e in range(nn - 1):
        L = nodes[e + 1] - nodes[e]
        k = EI / L**3 * np.array([[12, 6 * L, -12, 6 * L], [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                                  [-12, -6 * L, 12, -6 * L], [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
        me = m * L / 420 * np.array([[156, 22 * L, 54, -13 * L], [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                                     [54, 13 * L, 156, -22 * L], [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
        d = dof[[2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]]
        for a in range(4):
            for b in range(4):
                if d[a] >= 0 and d[b] >= 0:
                    rows.append(d[a]); cols.append(d[b]); kv.append(k[a, b]); mv.append(me[a, b])
    n = len(free)
    K = sp.csc_matrix((kv, (rows, cols)), shape=(n, n))
    M = sp.csc_matrix((mv, (rows, cols)), shape=(n, n))
    return K, M, nodes, dof


def scipy_run(spans, EI, m, h, offsets, loads, V, dt, alpha, beta):
    K, M, nodes, dof = beam_matrices(spans, EI, m, h)
    C = alpha * M + beta * K
    n = K.shape[0]
    Ltot = nodes[-1]
    t_end = (Ltot + offsets.max()) / V
    steps = int(np.ceil(t_end / dt - 1e-9))
    g, b = 0.5, 0.25
    a0, a1, a2, a3 = 1 / (b * dt * dt), g / (b * dt), 1 / (b * dt), 1 / (2 * b) - 1
    a4, a5 = g / b - 1, dt * (g / (2 * b) - 1)
    lu = spla.splu((K + a0 * M + a1 * C).tocsc())
    u = np.zeros(n); v = np.zeros(n); a = np.zeros(n)
    mid = 0.5 * spans[0]
    out = np.zeros(steps)
    t0 = time.perf_counter()
    for i in range(1, steps + 1):
        t = i * dt
        f = np.zeros(n)
        for off, P in zip(offsets, loads):
            x = V * t - off
            if x < 0 or x > Ltot:
                continue
            e = min(np.searchsorted(nodes, x, side="right") - 1, nodes.size - 2)
            L = nodes[e + 1] - nodes[e]
            s = (x - nodes[e]) / L
            N = np.array([1 - 3 * s * s + 2 * s**3, L * (s - 2 * s * s + s**3), 3 * s * s - 2 * s**3, L * (s**3 - s * s)])
            d = dof[[2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3]]
            for k in range(4):
                if d[k] >= 0:
                    f[d[k]] -= P * N[k]
        rhs = f + M @ (a0 * u + a2 * v + a3 * a) + C @ (a1 * u + a4 * v + a5 * a)
        un = lu.solve(rhs)
        an = a0 * (un - u) - a2 * v - a3 * a
        v = v + dt * ((1 - g) * a + g * an)
        u, a = un, an
        e = np.searchsorted(nodes, mid) 
        out[i - 1] = -u[dof[2 * e]]
    return time.perf_counter() - t0, steps, n, out.max()


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--repeat", type=int, default=3)
    args = p.parse_args()
    spans, m, f1, h = [27.0] * 3, 18e3, 4.64, 0.5
    EI = (2 * np.pi * f1) ** 2 * m * (27.0 / np.pi) ** 4
    K, M, _, _ = beam_matrices(spans, EI, m, h)
    w2 = scipy.linalg.eigh(K.toarray(), M.toarray(), eigvals_only=True, subset_by_index=[0, 1])
    f = np.sqrt(w2) / (2 * np.pi)
    alpha, beta = ml.rayleigh(f[0], f[1], 0.02)
    offsets, loads = ml.train_axles(6)
    V, dt = 80 / 3.6, 1e-3
    t_py = min(scipy_run(spans, EI, m, h, offsets, loads, V, dt, alpha, beta)[0] for _ in range(args.repeat))
    _, steps, n, dmax_py = scipy_run(spans, EI, m, h, offsets, loads, V, dt, alpha, beta)
    runs = [ml.run(spans_m=spans, EI_nm2=EI, mass_kg_per_m=m, axle_offsets_m=offsets, axle_loads_n=loads,
                   speed_m_s=V, element_length_m=h, rayleigh_alpha=alpha, rayleigh_beta=beta, dt_s=dt)
            for _ in range(args.repeat)]
    t_cpp = min(r.wall_s for r in runs)
    dmax_cpp = runs[0].deflection[:, 0].max()
    print(f"problem: {n} DOFs, {steps} steps, f1 = {f[0]:.3f} Hz, f2 = {f[1]:.3f} Hz")
    print(f"side-span max deflection: scipy {dmax_py * 1e3:.4f} mm, tblad {dmax_cpp * 1e3:.4f} mm")
    print(f"scipy loop: {t_py:.3f} s ({steps / t_py:.0f} steps/s, {t_py * 1e6 / (steps * n):.3f} us/DOF/step)")
    print(f"tblad C++:  {t_cpp:.4f} s ({steps / t_cpp:.0f} steps/s, {t_cpp * 1e6 / (steps * n):.4f} us/DOF/step)")
    print(f"ratio scipy/tblad: {t_py / t_cpp:.1f}x (goal >= 20x)")


if __name__ == "__main__":
    main()
