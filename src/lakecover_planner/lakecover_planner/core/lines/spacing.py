"""Depth-adaptive line spacing across a cell.

Lines run along u; they are placed at offsets v_0 < v_1 < … across it. A lakebed row at
offset v is seen from the line at v_k when |v − v_k| ≤ ρ(v), where ρ(v) is the smallest
footprint radius in that row shrunk by the overlap fraction, ρ = (1 − overlap)·(depth −
draft)·tanθ, taken as piecewise linear between rows. So each line's swath edge meets the
next one's: line k sees up to e_k, the first v with v − v_k = ρ(v), and the next line goes
as far on as still sees every row beyond, v_{k+1} = min over v ≥ e_k of (v + ρ(v)).
Constant depth gives the spacing 2ρ; a linear ρ = a + b·v gives
v_{k+1} = (v_k + a)(1 + b)/(1 − b) + a.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def line_offsets(v: NDArray[np.float64], rho: NDArray[np.float64]) -> list[float]:
    """Line offsets (increasing) whose swaths see every row (offsets ``v`` increasing, radii ``rho`` > 0)."""
    v = np.asarray(v, dtype=np.float64)
    rho = np.asarray(rho, dtype=np.float64)
    g = v + rho
    lines = [_reach(v, g, 0, float(v[0]))]
    while True:
        f = v - lines[-1] - rho  # > 0: the row is beyond the last line's swath
        beyond = np.flatnonzero(f > 1e-12 * max(1.0, abs(float(v[-1]))))
        if len(beyond) == 0:
            return lines
        j = int(beyond[0])
        if j == 0:
            edge = float(v[0])
        else:
            t = -f[j - 1] / (f[j] - f[j - 1])  # f is linear between rows: its root
            edge = float(v[j - 1] + t * (v[j] - v[j - 1]))
        nxt = _reach(v, g, j, edge)
        if nxt <= lines[-1]:  # cannot happen for ρ > 0; guards against a stall
            nxt = float(v[j])
        lines.append(nxt)


def _reach(v: NDArray[np.float64], g: NDArray[np.float64], j: int, edge: float) -> float:
    """min over offsets ≥ edge of (v + ρ(v)), with ρ linear between rows (row j is the first
    row beyond ``edge``), capped at the last row so a line never leaves the cell."""
    if j > 0 and edge < v[j]:
        t = (edge - v[j - 1]) / (v[j] - v[j - 1])
        at_edge = float(g[j - 1] + t * (g[j] - g[j - 1]))
    else:
        at_edge = float(g[j])
    return min(at_edge, float(g[j:].min()), float(v[-1]))
