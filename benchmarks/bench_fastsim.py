"""FASTSIM speed on a 40 x 40 elliptic patch: compiled kernel vs a plain numpy implementation.

Run: python benchmarks/bench_fastsim.py
Prints time per call of (1) the numba kernel with preallocated arrays, (2) the public
``Fastsim().solve`` (validation, flexibilities, result object), (3) the batched entry point per
contact, and (4) a plain numpy FASTSIM (vectorised across strips, marching along x) as the baseline
measured in the same run. Target (issue 5): <= 0.05 ms per call; issue 14: public solve <= 2 x the
bare kernel.

The batch per contact is not the single solve's figure: 200 contacts return 200 x 1600 cells of
``px, py, sx, sy, slip`` (10.6 MB), fresh memory on every call, whose first touch (page faults) the
kernel pays; the single solve's 51 kB come back from the allocator warm. The line shows that share,
measured in the same run (allocating and touching arrays of the batch's output size), and the batch of
10 contacts (0.5 MB of output).
"""

from __future__ import annotations

import os

import numpy as np

from _timing import best
from turnout_wear.contact.normal.hertz import elliptic_strip_patch
from turnout_wear.contact.tangential.fastsim import (
    Fastsim,
    _fastsim_kernel,
    fastsim_batch,
    flexibilities,
    traction_bound_pressure,
)

A, B, N, MU = 6e-3, 4e-3, 62640.0, 0.35
XI, ETA, PHI = 1e-3, 5e-4, 0.3


def numpy_fastsim(pt, pb, L, xi, eta, phi, mu):
    """Same algorithm (midpoint scheme) in plain numpy: all strips at once, one step along x at a time."""
    ns, nx = pt.p.shape
    dx = pt.dx
    y = pt.y
    px = np.zeros((ns, nx))
    py = np.zeros((ns, nx))
    qx = np.zeros(ns)
    qy = np.zeros(ns)
    inside = np.zeros(ns, dtype=bool)
    for i in range(nx - 1, -1, -1):
        xc = pt.x_lead - (nx - i - 0.5) * dx
        step = np.where(inside, dx, 0.5 * dx)
        xw = np.where(inside, xc + 0.5 * dx, xc + 0.25 * dx)
        c = pt.p[:, i] > 0
        qx = np.where(c, qx - step * (xi / L[0] - phi * y / L[2]), 0.0)
        qy = np.where(c, qy - step * (eta / L[1] + phi * xw / L[2]), 0.0)
        g = mu * pb[:, i]
        mag = np.hypot(qx, qy)
        s = np.where(mag > g, g / np.maximum(mag, 1e-300), 1.0)
        qx = qx * s
        qy = qy * s
        px[:, i] = qx
        py[:, i] = qy
        inside = c
    dA = dx[:, None] * pt.dy
    x = pt.x
    return np.sum(px * dA), np.sum(py * dA), np.sum((x * py - y[:, None] * px) * dA)


def main() -> None:
    pt = elliptic_strip_patch(A, B, N, ns=40, nx=40)
    model = Fastsim()
    L = flexibilities(A, B, XI, ETA, PHI)
    pb = traction_bound_pressure(pt, "parabolic")
    # preallocated kernel arguments
    ns, nx = pt.p.shape
    args = (
        np.array([0, ns], dtype=np.int64), pt.y, pt.x_lead, pt.dx, np.full(ns, nx, dtype=np.int64),
        np.arange(ns, dtype=np.int64) * nx, np.array([pt.dy]), pt.p.ravel(), True,
        np.array([XI]), np.array([ETA]), np.array([PHI]), np.array([MU]),
        np.array([L[0]]), np.array([L[1]]), np.array([L[2]]), np.int64(0),
    )
    out = (np.zeros((1, 3)), *(np.zeros(ns * nx) for _ in range(4)), np.zeros(ns * nx, dtype=np.bool_))
    _fastsim_kernel(*args, *out)  # compile / load cache
    model.solve(pt, XI, ETA, PHI, MU)
    ref = numpy_fastsim(pt, pb, L, XI, ETA, PHI, MU)
    assert np.allclose(out[0][0], ref, rtol=1e-10), (out[0][0], ref)

    t_kernel = best(lambda: _fastsim_kernel(*args, *out), 2000)
    t_solve = best(lambda: model.solve(pt, XI, ETA, PHI, MU), 500)
    many = [pt] * 200
    t_batch = best(lambda: fastsim_batch(many, XI, ETA, PHI, MU), 5) / len(many)
    t_batch10 = best(lambda: fastsim_batch(many[:10], XI, ETA, PHI, MU), 100) / 10
    cells = len(many) * ns * nx

    def fresh_outputs():  # what the batch allocates for its outputs, each page written once
        for arr in (*(np.zeros(cells) for _ in range(4)), np.zeros(cells, dtype=np.bool_)):
            arr[:: 4096 // arr.itemsize] = 1

    t_touch = best(fresh_outputs, 5) / len(many)
    t_numpy = best(lambda: numpy_fastsim(pt, pb, L, XI, ETA, PHI, MU), 50)
    print("FASTSIM, 40 x 40 elliptic patch (1600 cells), times per call:")
    print(f"  numba kernel (preallocated)   {t_kernel * 1e3:8.4f} ms")
    print(f"  Fastsim().solve (public API)  {t_solve * 1e3:8.4f} ms")
    print(f"  fastsim_batch, per contact    {t_batch * 1e3:8.4f} ms   (200 contacts per call; allocating and first"
          f" touching its {cells * 33 / 1e6:.1f} MB of output alone: {t_touch * 1e3:.4f} ms per contact;"
          f" 10 contacts per call: {t_batch10 * 1e3:.4f} ms)")
    print(f"  plain numpy baseline          {t_numpy * 1e3:8.4f} ms")
    print(f"  speed-up kernel / numpy: {t_numpy / t_kernel:6.1f} x; solve / numpy: {t_numpy / t_solve:6.1f} x")
    print(f"  load average: {os.getloadavg()[0]:.1f} (2 shared cores; timings scale with the load)")
    print("  target: <= 0.05 ms per call ->", "met" if t_kernel <= 5e-5 else "NOT met", "(kernel),",
          "met" if t_solve <= 5e-5 else "NOT met", "(public solve)")
    ratio = t_solve / t_kernel
    print(f"  public solve / bare kernel: {ratio:.2f} x (issue 14 target <= 2 x:",
          "met)" if ratio <= 2.0 else "NOT met)")


if __name__ == "__main__":
    main()
