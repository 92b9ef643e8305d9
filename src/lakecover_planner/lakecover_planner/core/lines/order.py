"""The order in which the survey lines are driven, and in which direction each.

One travelling-salesman tour (fast-tsp) over both ends of every line: the two ends of a
line are joined at no cost and every leg to one of an end's ``NEAR_ENDS`` nearest ends
costs its Dubins length, so the tour can skip to a line further off where turning onto the
next one would take a loop; every other leg costs its straight-line length plus up to two
turning radii for the turn it needs (none when the boat carries on in the direction it left
the last line, 2ρ when it must come about; symmetric, as a Dubins length is), plus a
constant, so the tour takes each line whole and the constant does not change which tour
is best. The start (dock) and a free end for an open route are two more nodes. Lines of a
cell are neighbours, so cells come out as runs, ordered from the start.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.spatial.distance import cdist

from lakecover_planner.core.lines.dubins import shortest_length
from lakecover_planner.core.route import default_budget

SCALE = 30_000  # the longest straight leg, in the solver's uint16 units
JOIN = 30_000  # added to every leg that is not a line itself
NEAR_ENDS = 20  # line ends joined at their true Dubins length (the rest: straight length + up to 2ρ)


def _dubins_near(d: NDArray[np.float64], pts: NDArray[np.float64], out: NDArray[np.float64], radius: float) -> None:
    """Put the true Dubins length into ``d`` for each end's ``NEAR_ENDS`` nearest other ends:
    leaving end x along out_x, entering end y against out_y (the same length both ways round,
    as a Dubins path driven backwards is one from y to x). Next to a line, where the straight
    estimate is worst (a turn onto a line closer than 2ρ takes a loop), the tour sees the cost."""
    n = len(pts)
    if n < 3:
        return
    yaw = np.arctan2(out[:, 1], out[:, 0])
    near = np.argsort(cdist(pts, pts), axis=1)[:, 1 : NEAR_ENDS + 2]
    pairs = {(min(x, int(y)), max(x, int(y))) for x in range(n) for y in near[x] if x // 2 != y // 2}
    for x, y in pairs:
        a = (float(pts[x, 0]), float(pts[x, 1]), float(yaw[x]))
        d[x, y] = d[y, x] = shortest_length(a, (float(pts[y, 0]), float(pts[y, 1]), float(yaw[y] + np.pi)), radius)


def order_lines(
    ends: NDArray[np.float64], outward: NDArray[np.float64], start: tuple[float, float] | None, turn_radius: float
) -> list[tuple[int, bool]]:
    """(line index, forward) in driving order, for lines with ends ``ends`` (K×2×2: a, b) and
    unit directions ``outward`` (K×2×2) in which the boat leaves each end."""
    k = len(ends)
    if k <= 1:
        return [(i, True) for i in range(k)]
    pts = ends.reshape(-1, 2)
    out = outward.reshape(-1, 2)
    d = cdist(pts, pts) + turn_radius * (1.0 + out @ out.T)  # leaving x along out_x, entering y against out_y
    _dubins_near(d, pts, out, turn_radius)
    if start is not None:
        home = np.asarray(start, dtype=np.float64)[None, :]
        d = np.block([[d, cdist(pts, home)], [cdist(home, pts), np.zeros((1, 1))]])
        pts = np.vstack([pts, home])
    d *= SCALE / max(float(d.max()), 1e-12)
    m = np.rint(d).astype(np.int64) + JOIN
    idx = np.arange(k)
    m[2 * idx, 2 * idx + 1] = m[2 * idx + 1, 2 * idx] = 0
    n = len(pts)
    free = np.full((n + 1, n + 1), JOIN, dtype=np.int64)  # a free end: the route need not come back
    free[:n, :n] = m
    if start is not None:
        free[n, n - 1] = free[n - 1, n] = 0  # … and it sits next to the start
    np.fill_diagonal(free, 0)
    import fast_tsp

    cycle = np.asarray(fast_tsp.find_tour(free.astype(np.uint16), default_budget(k), stop_when_converged=True))
    first = n - 1 if start is not None else n
    cycle = np.roll(cycle, -int(np.flatnonzero(cycle == first)[0]))
    if start is not None and cycle[1] == n:
        cycle = np.concatenate([cycle[:1], cycle[1:][::-1]])  # leave the start away from the free end
    out: list[tuple[int, bool]] = []
    done = np.zeros(k, dtype=bool)
    for node in cycle:
        if node < 2 * k and not done[node // 2]:
            done[node // 2] = True
            out.append((int(node // 2), node % 2 == 0))
    return out
