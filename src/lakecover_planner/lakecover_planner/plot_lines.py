"""plan.png in lines mode: depth map, swaths, the path (lines black, turns orange), holidays in red."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.lines.tour import LINE
from lakecover_planner.export_lines import swath_ring

SWATH = 'gold'  # the lakebed a line sees
TURN = 'darkorange'  # the path off the survey lines: turns and connections


def plot_lines(plan: LinesPlan, path: str | Path) -> None:
    """Render a lines plan to a PNG file."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection, PolyCollection

    b = plan.survey.bathy
    xmin, ymin, xmax, ymax = b.bounds()
    extent = (xmin, xmax, ymin, ymax) if b.dy < 0 else (xmin, xmax, ymax, ymin)
    fig, ax = plt.subplots(figsize=(9, 9 * (ymax - ymin) / max(xmax - xmin, 1e-9) + 0.8), dpi=110)
    img = ax.imshow(np.ma.masked_invalid(b.depth), extent=extent, origin='upper', cmap='Blues', interpolation='nearest')
    fig.colorbar(img, ax=ax, shrink=0.7, label=f'depth ({b.units})')
    rings = [swath_ring(plan, poly) for poly in plan.lines]
    ax.add_collection(PolyCollection(rings, facecolor=SWATH, edgecolor='none', alpha=0.15))
    xy = plan.path
    segs = np.stack([xy[:-1], xy[1:]], axis=1)
    on_line = plan.kind[1:] == LINE
    ax.add_collection(LineCollection(segs[on_line], colors='black', linewidths=0.6))
    ax.add_collection(LineCollection(segs[~on_line], colors=TURN, linewidths=0.6))
    if plan.start is not None:
        ax.plot(*plan.start, marker='*', color='green', markersize=12, label='start')
    unseen = plan.survey.surveyed & ~plan.seen
    if unseen.any():
        rows, cols = np.nonzero(unseen)
        pts = b.centres(rows, cols)
        ax.plot(pts[:, 0], pts[:, 1], 's', color='red', markersize=2, label='unseen')
    rep = plan.report()
    ax.set_title(
        f'{b.name}: survey lines, θ = {plan.survey.half_angle_deg:g}°, {rep["lines"]} lines, '
        f'turn radius {rep["turn_radius"]:g}\ncoverage {100 * rep["coverage"]:.2f} %, path {rep["path_length"]:.0f} '
        f'{b.units} ({rep["path_per_l_star"]:.2f} L*), turning {100 * rep["turning_share"]:.0f} %',
        fontsize=10,
    )
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect('equal')
    if plan.start is not None or unseen.any():
        ax.legend(loc='upper right', fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
