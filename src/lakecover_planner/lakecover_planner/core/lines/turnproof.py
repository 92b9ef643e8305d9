"""Proofs that no pose at a point is free to turn, so that a search which must end free to turn
there (a repair run's, :func:`.tour.free_to_turn`) is not run when it cannot succeed.

A pose is free to turn when the polygon of ``samples`` sides inscribed in its left or right
turning circle (first vertex on the pose) lies over navigable water, checked at its vertices
and at points along its chords (:func:`.tour.chords_on_water`). The circles through a point Q
have their centres ρ from it, in every direction φ, and as φ changes the whole polygon turns
rigidly about Q. So over an arc of directions of width δ a checked point at distance d from Q
stays within d·δ/2 of where it is at the arc's middle: if every cell that box touches is off
the water (or the box is off the grid), every circle of that arc has a point off water. If
each of the arcs has such a point, no pose at Q is free to turn. That is a proof, not a
screen: an arc not proved off only means the search is run.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.core.bathymetry import grid_index
from lakecover_planner.core.passage import SAMPLES_PER_CELL
from lakecover_planner.core.survey import Survey

ARC_CELLS = 0.25  # the arcs of directions are narrow enough that no checked point moves more than this many cells
SLACK = 1e-6  # grid units kept spare: a search ends within rounding of its goal point, and the points are rounded
CHUNK_ARCS = 64  # arcs of directions whose points are checked together (bounds the memory; see TurnProof)
NEAR_INTEGER = 1e-6  # a chord this near a whole number of check steps may be split either way: its points are not used


def ring_points(radius: float, samples: int, cell: float) -> NDArray[np.float64]:
    """The points checked on the polygon of a turning circle through the origin whose centre lies
    on +x (P×2): its vertices, and the points along its chords where every chord is split alike."""
    turn = 2 * math.pi * np.arange(samples + 1) / samples
    ring = radius * (np.array([1.0, 0.0]) - np.column_stack([np.cos(turn), np.sin(turn)]))
    steps = 2 * radius * math.sin(math.pi / samples) / (cell / SAMPLES_PER_CELL)
    if abs(steps - round(steps)) < NEAR_INTEGER * max(1.0, steps):
        return ring
    n = math.ceil(steps)
    t = np.arange(1, n) / n
    along = ring[:-1, None, :] + t[None, :, None] * (ring[1:] - ring[:-1])[:, None, :]
    return np.vstack([ring, along.reshape(-1, 2)])


class TurnProof:
    """Proves points where no pose is free to turn at ``radius`` on a survey's grid (see the module
    text): the points checked on a turning circle's polygon (of ``samples`` sides), turned to the
    middle of each arc of directions, CHUNK_ARCS arcs at a time (the points of every arc at once
    grow as (ρ / cell)²: 145 MB at ρ = 120 cells)."""

    def __init__(self, survey: Survey, radius: float, samples: int):
        b = survey.bathy
        self.bathy = b
        self.bounds = b.bounds()
        cell = min(abs(b.dx), abs(b.dy))
        w0 = ring_points(radius, samples, cell)
        d = np.hypot(w0[:, 0], w0[:, 1])
        self.arcs = max(8, math.ceil(2 * math.pi * float(d.max()) / (2 * ARC_CELLS * cell)))
        width = 2 * math.pi / self.arcs
        phi = (np.arange(self.arcs) + 0.5) * width
        self.cos, self.sin = np.cos(phi)[:, None], np.sin(phi)[:, None]
        half = d * width / 2 + SLACK  # half the side of the box a point keeps to
        self.stages = [(w0[: samples + 1], half[: samples + 1]), (w0[samples + 1 :], half[samples + 1 :])]

    def never_free(self, nav: NDArray[np.bool_], q: NDArray[np.float64]) -> bool:
        """Whether it is proved that no pose at the point Q is free to turn on ``nav`` water (every
        polygon inscribed in a turning circle through Q has a checked point off water); False
        where not proved. The vertices are tried first, the points along the chords only for the
        arcs of directions they leave unproved, and the answer is False at the first arc those
        leave unproved too."""
        stages = [(w, half) for w, half in self.stages if len(w)]
        todo = np.arange(self.arcs)
        for k, (w, half) in enumerate(stages):
            left = []
            for a0 in range(0, len(todo), CHUNK_ARCS):
                arcs = todo[a0 : a0 + CHUNK_ARCS]
                unproved = arcs[~self._proved(nav, q, w, half, arcs)]
                if len(unproved) and k == len(stages) - 1:
                    return False
                left.append(unproved)
            todo = np.concatenate(left)
            if not len(todo):
                return True
        return False

    def _proved(
        self, nav: NDArray[np.bool_], q: NDArray[np.float64], w: NDArray[np.float64], half: NDArray[np.float64],
        arcs: NDArray[np.intp],
    ) -> NDArray[np.bool_]:  # fmt: skip
        """For each of the ``arcs``, whether one of the points ``w`` (turned to its middle about Q)
        keeps to a box of side 2·``half`` whose every cell is off ``nav`` water, or that is off the grid."""
        c, s = self.cos[arcs], self.sin[arcs]
        x = q[0] + (c * w[None, :, 0] - s * w[None, :, 1])
        y = q[1] + (s * w[None, :, 0] + c * w[None, :, 1])
        wet = np.zeros(x.shape, dtype=bool)
        b, (h, w_) = self.bathy, self.bathy.depth.shape
        cols = [grid_index((xs - b.x0) / b.dx, w_) for xs in (x - half, x + half)]
        for r in [grid_index((ys - b.y0) / b.dy, h) for ys in (y - half, y + half)]:
            for col in cols:  # the box's corners' cells, as cell_of finds them
                wet |= nav[r, col]
        xmin, ymin, xmax, ymax = self.bounds
        gone = (x + half < xmin) | (x - half > xmax) | (y + half < ymin) | (y - half > ymax)
        return (~wet | gone).any(axis=1)
