"""The nearest point to a station of an intersection of discs within a box: where a moved station
may go and still see every point it must (:mod:`.between`'s moves). Exact, and in numpy: about
0.1 ms for 200 discs, against a millisecond or more for one call of a general LP solver."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

DISC_GROW = 4  # discs :func:`nearest_in_discs` adds to its active set per round
DISC_ROUNDS = 30
DISC_TOL = 1e-9  # relative tolerance (of the box) of a candidate on a rim
SIGNS = np.array([1.0, -1.0])  # the two crossings of a rim with a line: c + h and c − h


def nearest_in_discs(
    s: NDArray[np.float64], centres: NDArray[np.float64], radii: NDArray[np.float64], half: float
) -> NDArray[np.float64] | None:
    """The point nearest ``s`` of K = {x : |x − c_i| ≤ ρ_i for all i, |x − s|_∞ ≤ half}, or None if K
    is empty. Exact (up to DISC_TOL): K is convex, and the nearest point is s itself, the nearest
    point of one disc, or where two rims (a rim and a box edge) cross, so over an active set of
    discs it is the nearest candidate that lies in all of them; discs it misses join the set
    (DISC_GROW at a time, the most missed first) until it lies in every disc, or no candidate
    lies in the active ones (then K, inside their intersection, is empty)."""
    s = np.asarray(s, dtype=np.float64)
    centres = np.asarray(centres, dtype=np.float64).reshape(-1, 2)
    radii = np.asarray(radii, dtype=np.float64)
    if np.any(radii < 0):
        return None
    tol = DISC_TOL * max(half, float(np.max(radii, initial=0.0)), 1e-300)
    cx, cy = centres[:, 0], centres[:, 1]
    miss = np.hypot(s[0] - cx, s[1] - cy) - radii
    off = np.flatnonzero(miss > tol)  # the discs s misses: the first of the active set (the most missed)
    if off.size == 0:
        return s.copy()
    active = off[np.argsort(-miss[off], kind='stable')[:DISC_GROW]]
    lo, hi = s - half, s + half
    if _apart(centres, radii, off, lo, hi, tol):
        return None
    lo_tol, hi_tol = lo - tol, hi + tol
    edges = np.array([[lo[0], hi[0]], [lo[1], hi[1]]])  # (axis, lo/hi)
    for _ in range(DISC_ROUNDS):
        c, rho = centres[active], radii[active]
        cand = _rim_candidates(s, c, rho, edges)
        ok = ((cand >= lo_tol) & (cand <= hi_tol)).all(axis=1)
        ok &= (np.hypot(cand[:, None, 0] - c[None, :, 0], cand[:, None, 1] - c[None, :, 1]) <= rho + tol).all(axis=1)
        cand = cand[ok]
        if len(cand) == 0:
            return None
        x = np.minimum(np.maximum(cand[np.argmin(np.hypot(cand[:, 0] - s[0], cand[:, 1] - s[1]))], lo), hi)
        miss = np.hypot(x[0] - cx, x[1] - cy) - radii
        bad = np.flatnonzero(miss > tol)
        if bad.size == 0:
            return x
        active = np.concatenate([active, bad[np.argsort(-miss[bad], kind='stable')[:DISC_GROW]]])
    return None


def _apart(
    centres: NDArray[np.float64],
    radii: NDArray[np.float64],
    off: NDArray[np.intp],
    lo: NDArray[np.float64],
    hi: NDArray[np.float64],
    tol: float,
) -> bool:
    """Whether a disc off s (indices ``off``) misses the box, or misses another disc, by more than 2·tol (with a hair
    to spare): then no point lies within tol of all of them and the box, so K is empty (a quick
    answer; discs holding s meet each other at s)."""
    c, rho = centres[off], radii[off]
    near = np.minimum(np.maximum(c, lo), hi)  # the box's point nearest each centre
    if (np.hypot(near[:, 0] - c[:, 0], near[:, 1] - c[:, 1]) > rho + 4.0 * tol).any():
        return True
    gap = np.hypot(c[:, None, 0] - centres[None, :, 0], c[:, None, 1] - centres[None, :, 1])
    return bool((gap > rho[:, None] + radii[None, :] + 4.0 * tol).any())


def clashes(
    s: NDArray[np.float64],
    centres: NDArray[np.float64],
    radii: NDArray[np.float64],
    half: float,
    which: NDArray[np.intp],
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """For the discs ``which``: whether each is one :func:`nearest_in_discs` proves empty at once
    (:func:`_apart`), alone with the box (len(which)) or with each disc (len(which) × len(centres)),
    at the tolerance of all the discs. A call on any subset of the discs (radii as given) that
    holds a disc of ``which`` and one it clashes with returns None: its own tolerance is no larger,
    so its quick answer is the same."""
    tol = DISC_TOL * max(half, float(np.max(radii, initial=0.0)), 1e-300)
    c, rho = centres[which], radii[which]
    off = np.hypot(s[0] - c[:, 0], s[1] - c[:, 1]) - rho > tol
    near = np.minimum(np.maximum(c, s - half), s + half)
    box = off & (np.hypot(near[:, 0] - c[:, 0], near[:, 1] - c[:, 1]) > rho + 4.0 * tol)
    gap = np.hypot(c[:, None, 0] - centres[None, :, 0], c[:, None, 1] - centres[None, :, 1])
    pair = off[:, None] & (gap > rho[:, None] + radii[None, :] + 4.0 * tol)
    return box, pair


@lru_cache(maxsize=256)
def _pairs(n: int) -> tuple[NDArray[np.intp], NDArray[np.intp]]:
    """Every two of n indices (i < j)."""
    return np.triu_indices(n, 1)


def _rim_candidates(
    s: NDArray[np.float64], c: NDArray[np.float64], rho: NDArray[np.float64], edges: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Where the point of the discs (c, ρ) ∩ box nearest ``s`` can lie: s, each disc's point nearest s,
    the crossings of every two rims, and of every rim with the box's edges (``edges``: (axis, lo/hi))."""
    out = [s[None, :]]
    r2 = rho**2
    v = s - c
    d = np.hypot(v[:, 0], v[:, 1])
    off = d > 0
    if off.all():
        out.append(c + v * (rho / d)[:, None])
    else:
        out.append(c[off] + v[off] * (rho[off] / d[off])[:, None])
    if len(c) > 1:
        i, j = _pairs(len(c))
        dv = c[j] - c[i]
        dd = np.hypot(dv[:, 0], dv[:, 1])
        ri2 = r2[i]
        along = (ri2 - r2[j] + dd**2) / (2.0 * np.maximum(dd, 1e-300))
        h2 = ri2 - along**2
        cross = (dd > 0) & (h2 >= 0)
        if not cross.all():
            i, dv, dd, along, h2 = i[cross], dv[cross], dd[cross], along[cross], h2[cross]
        u = dv / dd[:, None]
        mid = c[i] + u * along[:, None]
        perp = u[:, ::-1] * np.sqrt(h2)[:, None]
        perp[:, 0] = -perp[:, 0]
        out += [mid + perp, mid - perp]
    h2 = r2[None, None, :] - (edges[:, :, None] - c.T[:, None, :]) ** 2  # (axis, edge, disc)
    meet = h2 >= 0
    if meet.any():
        h = np.sqrt(np.where(meet, h2, 0.0))
        q = np.empty((2, 2, 2, len(c), 2))  # (axis, edge, sign, disc, xy): a rim's crossings with a box edge
        q[0, :, :, :, 0] = edges[0][:, None, None]
        q[1, :, :, :, 1] = edges[1][:, None, None]
        q[0, :, :, :, 1] = c[:, 1] + SIGNS[:, None] * h[0][:, None, :]
        q[1, :, :, :, 0] = c[:, 0] + SIGNS[:, None] * h[1][:, None, :]
        out.append(q[meet[:, :, None, :].repeat(2, axis=2)])
    return np.concatenate(out)
