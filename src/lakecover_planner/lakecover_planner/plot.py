"""plan.png: depth map, footprints, the tour, the nav-depth line, unseen cells and unreachable water in red."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lakecover_planner.core.coverage import CoverageReport
from lakecover_planner.core.lines.plan import LinesPlan
from lakecover_planner.core.planner import Plan
from lakecover_planner.export import station_radii
from lakecover_planner.plot_lines import plot_lines


def _against_bound(rep: CoverageReport) -> str:
    if rep.bound_kind == 'cell_centres':
        return f'{rep.stations_per_bound:.2f} x cell-centre bound'
    return f'{rep.stations_per_n_star:.2f} N*'


def plot_plan(plan: Plan | LinesPlan, path: str | Path) -> None:
    """Render the plan to a PNG file."""
    if isinstance(plan, LinesPlan):
        return plot_lines(plan, path)
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.collections import PatchCollection
    from matplotlib.colors import ListedColormap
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
    unreachable = plan.survey.unreachable_surveyed
    if unreachable is not None and unreachable.any():
        red = np.ma.masked_where(~unreachable, np.ones(unreachable.shape))
        ax.imshow(red, extent=extent, origin='upper', cmap=ListedColormap(['red']), alpha=0.6, interpolation='nearest')
        ax.plot([], [], 's', color='red', alpha=0.6, label='unreachable water to survey')
    shallow = plan.survey.bathy.water & ~plan.survey.navigable
    if shallow.any():
        ax.contour(
            plan.survey.navigable.astype(float),
            levels=[0.5],
            extent=extent,
            origin='upper',
            colors='purple',
            linewidths=0.6,
            linestyles='dashed',
        )
        ax.plot([], [], '--', color='purple', linewidth=0.6, label=f'nav depth {plan.survey.nav_depth:g} {b.units}')
    rep = plan.coverage
    ax.set_title(
        f'{b.name}: {plan.options["method"]}, θ = {plan.survey.half_angle_deg:g}°, {rep.stations} stations '
        f'({_against_bound(rep)})\ncoverage {100 * rep.coverage:.2f} %, overlap {100 * rep.overlap:.1f} %, '
        f'tour {plan.tour_length:.0f} {b.units}',
        fontsize=10,
    )
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect('equal')
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc='upper right', fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
