"""plan.png: depth map, footprints, the tour, and any unseen cells in red."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import Plan
from lakecover_planner.export import station_radii
from lakecover_planner.plot_lines import plot_lines


def plot_plan(plan: Plan | LinesPlan, path: str | Path) -> None:
    """Render the plan to a PNG file."""
    if isinstance(plan, LinesPlan):
        return plot_lines(plan, path)
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle

    b = plan.survey.bathy
    xmin, ymin, xmax, ymax = b.bounds()
    extent = (xmin, xmax, ymin, ymax) if b.dy < 0 else (xmin, xmax, ymax, ymin)
    fig, ax = plt.subplots(figsize=(9, 9 * (ymax - ymin) / max(xmax - xmin, 1e-9) + 0.8), dpi=110)
    depth = np.ma.masked_invalid(b.depth)
    img = ax.imshow(depth, extent=extent, origin='upper', cmap='Blues', interpolation='nearest')
    fig.colorbar(img, ax=ax, shrink=0.7, label=f'depth ({b.units})')
    circles = [Circle((x, y), r) for (x, y), r in zip(plan.stations, station_radii(plan), strict=False)]
    ax.add_collection(PatchCollection(circles, facecolor='none', edgecolor='darkorange', linewidth=0.4, alpha=0.8))
    route = plan.route.xy
    ax.plot(route[:, 0], route[:, 1], '-', color='black', linewidth=0.5)
    ax.plot(plan.stations[:, 0], plan.stations[:, 1], '.', color='black', markersize=1.5)
    if plan.start is not None:
        ax.plot(*plan.start, marker='*', color='green', markersize=12, label='start')
    unseen = plan.survey.surveyed & (plan.counts == 0)
    if unseen.any():
        rows, cols = np.nonzero(unseen)
        xy = b.centres(rows, cols)
        ax.plot(xy[:, 0], xy[:, 1], 's', color='red', markersize=2, label='unseen')
    rep = plan.coverage
    ax.set_title(
        f'{b.name}: {plan.options["method"]}, θ = {plan.survey.half_angle_deg:g}°, {rep.stations} stations '
        f'({rep.stations_per_n_star:.2f} N*)\ncoverage {100 * rep.coverage:.2f} %, overlap {100 * rep.overlap:.1f} %, '
        f'tour {plan.tour_length:.0f} {b.units}',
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
