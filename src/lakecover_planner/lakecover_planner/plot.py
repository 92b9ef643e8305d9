"""plan.png: a printable map of a plan, with every layer in the legend and the coverage in a caption.

Axes are in the CRS's units with its name, with a scale bar and a north arrow (grid north).
Footprints are thin outlines while they are big enough to read; on denser plans the cells
seen twice or more are shaded instead, so the map never turns into a solid mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from lakecover_planner.layers import AreaLayers, MapLayers

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

LAND = '#e8e3d3'
SHALLOWS = '#f2c14e'
UNREACHABLE = '#fb6a4a'  # a light red area: water to survey that the boat cannot reach
UNSEEN = '#d7191c'
OUTSIDE = '#ffffff'  # a veil over water outside the survey boundary
FOOTPRINT = '#e66101'
TOUR = '#252525'
START = '#1a9641'
NAV_LINE = '#7b3294'  # dashed: the nav-depth line, shallower water the boat keeps off
MIN_FOOTPRINT_PX = 5.0  # footprints with a smaller radius on the page are shaded, not outlined
WIDTH_IN, DPI = 10.0, 150
PT_PER_PX = 72.0 / DPI


def axis_names(crs_wkt: str | None, units: str) -> tuple[str, str]:
    """Labels of the x and y axes: the CRS's axis names, units and name."""
    if crs_wkt is None:
        return f'x ({units}, no CRS)', f'y ({units}, no CRS)'
    from pyproj import CRS

    crs = CRS.from_wkt(crs_wkt)
    names = [a.name.lower() for a in crs.axis_info[:2]] or ['easting', 'northing']
    return f'{names[0]} (m), {crs.name}', f'{names[1]} (m), {crs.name}'


def nice_length(span: float) -> float:
    """A round scale-bar length near a fifth of ``span`` (1, 2 or 5 × 10^k)."""
    target = span / 5
    k = 10 ** math.floor(math.log10(target))
    return max(f * k for f in (1, 2, 5) if f * k <= target)


def _mask_image(mask: np.ndarray, colour: str, alpha: float = 1.0) -> np.ndarray:
    from matplotlib.colors import to_rgba

    rgba = np.zeros((*mask.shape, 4))
    rgba[mask] = to_rgba(colour, alpha)
    return rgba


@dataclass(frozen=True)
class MapFrame:
    """A map figure with its areas drawn: what each mode draws its own layers on."""

    fig: Figure
    ax: Axes  # in grid units
    show: dict[str, Any]  # imshow keywords that lay a grid-shaped image over the map
    px_per_unit: float  # page pixels per grid unit


def area_frame(layers: AreaLayers) -> MapFrame:
    """A figure sized for the grid, with the depths, the left-out shallows, the unreachable
    water, the veil outside the boundary and the dashed nav-depth line drawn."""
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    b = layers.bathy
    xmin, ymin, xmax, ymax = b.bounds()
    extent = (xmin, xmax, ymin, ymax) if b.dy < 0 else (xmin, xmax, ymax, ymin)
    aspect = (ymax - ymin) / max(xmax - xmin, 1e-12)
    fig, ax = plt.subplots(figsize=(WIDTH_IN, WIDTH_IN * 0.82 * aspect + 0.6), dpi=DPI)
    ax.set_facecolor(LAND)
    show = {'extent': extent, 'origin': 'upper', 'interpolation': 'nearest'}
    depth = np.ma.masked_invalid(np.where(b.water, b.depth, np.nan))
    img = ax.imshow(depth, cmap='Blues', vmin=0.0, **show)
    fig.colorbar(img, ax=ax, shrink=0.75, pad=0.02, label='depth (m)' if b.units == 'm' else f'depth ({b.units} units)')
    ax.imshow(_mask_image(layers.shallows, SHALLOWS), **show)
    ax.imshow(_mask_image(layers.unreachable, UNREACHABLE), **show)
    ax.imshow(_mask_image(layers.outside, OUTSIDE, 0.6), **show)
    if _nav_line(layers):  # where the water gets too shallow for the boat
        ax.contour(
            layers.navigable.astype(float),
            levels=[0.5],
            colors=NAV_LINE,
            linewidths=0.6,
            linestyles='dashed',
            extent=extent,
            origin='upper',
        )
    return MapFrame(fig, ax, show, WIDTH_IN * DPI * 0.8 / max(xmax - xmin, 1e-12))


def _nav_line(layers: AreaLayers) -> bool:
    """Whether the map has water shallower than the nav depth, and so a nav-depth line."""
    return bool((layers.bathy.water & ~layers.navigable).any())


def draw_markers(frame: MapFrame, layers: AreaLayers) -> None:
    """The start (a star) and the unseen cells (red squares), over everything else."""
    if layers.start is not None:
        frame.ax.plot(*layers.start, marker='*', color=START, markersize=14, mec='white', mew=0.8, zorder=5)
    if layers.unseen.any():
        rows, cols = np.nonzero(layers.unseen)
        xy = layers.bathy.centres(rows, cols)
        frame.ax.plot(xy[:, 0], xy[:, 1], 's', color=UNSEEN, markersize=3.5, mec='white', mew=0.3, zorder=6)


def finish_map(frame: MapFrame, layers: AreaLayers, own: list[Artist], start_label: str) -> None:
    """Axes in the CRS's units, scale bar, north arrow, the legend (the water, the mode's own
    handles ``own``, then the start and the areas) and, under it, the title and caption."""
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from matplotlib.ticker import MaxNLocator, ScalarFormatter
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    fig, ax, b = frame.fig, frame.ax, layers.bathy
    xmin, ymin, xmax, ymax = b.bounds()
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_aspect('equal')
    xlabel, ylabel = axis_names(b.crs, b.units)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(6))
        fmt = ScalarFormatter(useOffset=False)
        fmt.set_scientific(False)
        axis.set_major_formatter(fmt)
    ax.tick_params(labelsize=8)
    bar = nice_length(xmax - xmin)
    bar_label = (f'{bar / 1000:g} km' if bar >= 1000 else f'{bar:g} m') if b.units == 'm' else f'{bar:g} ({b.units})'
    scalebar = AnchoredSizeBar(
        ax.transData, bar, bar_label, 'lower left', frameon=True, size_vertical=(ymax - ymin) / 150, pad=0.4, sep=4
    )
    scalebar.patch.set_alpha(0.85)
    ax.add_artist(scalebar)
    ax.annotate(
        '',
        xy=(0.955, 0.90),
        xytext=(0.955, 0.79),
        xycoords='axes fraction',
        arrowprops={'facecolor': 'black', 'edgecolor': 'white', 'width': 3, 'headwidth': 11, 'headlength': 11},
    )
    north = 'N' if b.crs is None else 'N\n(grid)'
    ax.text(0.955, 0.915, north, transform=ax.transAxes, ha='center', va='bottom', fontsize=12, fontweight='bold')
    outside = int(layers.outside.sum())
    handles = [
        Patch(facecolor=plt.get_cmap('Blues')(0.65), label='water: depth (colour bar)'),
        *own,
        Line2D([], [], ls='', marker='*', color=START, ms=11, label=start_label),
        Patch(facecolor=SHALLOWS, label=f'left-out shallows ({int(layers.shallows.sum()):,} cells)'),
        Patch(facecolor=UNREACHABLE, label=f'unreachable water ({int(layers.unreachable.sum()):,} cells)'),
        Patch(facecolor='#c6dbef', edgecolor='0.6', label=f'outside the boundary ({outside:,} cells)'),
        Line2D([], [], ls='', marker='s', color=UNSEEN, ms=5, label=f'unseen cells ({int(layers.unseen.sum()):,})'),
        Patch(facecolor=LAND, edgecolor='0.6', label='land / no data'),
    ]
    if _nav_line(layers):
        label = f'nav depth {layers.nav_depth:g} {b.units}: the boat keeps to deeper water'
        handles.insert(len(own) + 3, Line2D([], [], color=NAV_LINE, lw=0.8, ls='--', label=label))
    legend = ax.legend(
        handles=handles, loc='upper center', bbox_to_anchor=(0.5, -0.08), ncol=3, fontsize=8, frameon=False
    )
    ax.set_title(layers.title, fontsize=10)
    fig.canvas.draw()  # to place the caption under the legend
    below = fig.transFigure.inverted().transform(legend.get_window_extent().p0)[1]
    fig.text(0.5, below - 0.01, layers.caption, ha='center', va='top', fontsize=8, linespacing=1.5)


def save_map(fig: Figure, path: str | Path) -> None:
    """Write a finished map figure to a PNG file and free it."""
    import matplotlib.pyplot as plt

    fig.savefig(path, bbox_inches='tight', pad_inches=0.15)
    plt.close(fig)


def plot_map(layers: MapLayers, path: str | Path) -> None:
    """Render ``layers`` to a PNG file."""
    save_map(map_figure(layers), path)


def map_figure(layers: MapLayers) -> Figure:
    """The station map of ``layers``: the areas, footprints, tour and stations."""
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Patch

    frame = area_frame(layers)
    ax, px_per_unit = frame.ax, frame.px_per_unit
    typical = float(np.median(layers.radii)) if len(layers.radii) else 0.0
    outlines = typical * px_per_unit >= MIN_FOOTPRINT_PX
    if outlines:
        lw = 0.5 if typical * px_per_unit > 12 else 0.25
        circles = [Circle((x, y), r) for (x, y), r in zip(layers.stations, layers.radii, strict=True)]
        ax.add_collection(PatchCollection(circles, facecolor='none', edgecolor=FOOTPRINT, linewidth=lw, alpha=0.75))
        label = f'sensor footprints ({len(layers.radii):,})'
        footprint_handle = Line2D([], [], ls='', marker='o', mfc='none', mec=FOOTPRINT, ms=9, label=label)
    else:
        ax.imshow(_mask_image(layers.surveyed & (layers.counts >= 2), FOOTPRINT, 0.45), **frame.show)
        footprint_handle = Patch(
            facecolor=FOOTPRINT, alpha=0.45, label='footprints overlap (cells seen ≥ 2×; too small to outline)'
        )
    # Where stations crowd (small footprints, short legs) dots and legs are drawn finer, so the
    # shore band stays readable: dot diameter ~ r/4, leg width ~ leg length/30 (page pixels).
    route = layers.route
    legs = np.stack([route[:-1], route[1:]], axis=1)
    leg_px = np.hypot(*(legs[:, 1] - legs[:, 0]).T) * px_per_unit
    ax.add_collection(LineCollection(legs, colors=TOUR, linewidths=np.clip(leg_px / 30, 0.2, 0.55), alpha=0.85))
    dot_pt = np.clip(layers.radii * px_per_unit / 4 * PT_PER_PX, 0.5, 2.6)
    ax.scatter(layers.stations[:, 0], layers.stations[:, 1], s=dot_pt**2, color=TOUR, linewidths=0, zorder=4)
    draw_markers(frame, layers)
    own = [
        footprint_handle,
        Line2D([], [], color=TOUR, lw=1.0, label='tour'),
        Line2D([], [], ls='', marker='o', color=TOUR, ms=3, label=f'stations ({len(layers.stations):,})'),
    ]
    finish_map(frame, layers, own, 'start' if layers.start else 'start: first station')
    return frame.fig
