"""plan.png in lines mode: the station map's areas, frame, legend and caption (plot.py), with
the swaths, the drivable path (orange where it turns or connects), the survey lines in black
over it, and circles where the sweep left a holiday that a repair run then saw."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from lakecover_planner.export_lines import Rings
from lakecover_planner.layers import LinesLayers
from lakecover_planner.plot import PT_PER_PX, TOUR, area_frame, draw_markers, finish_map, save_map

if TYPE_CHECKING:
    from matplotlib.figure import Figure
    from matplotlib.path import Path as MplPath

SWATH = 'gold'  # the lakebed a line sees
TURN = 'darkorange'  # the path off the survey lines: turns and connections
REPAIRED = '#c51b7d'  # circles where the sweep left a holiday that a repair run then saw


def plot_lines(layers: LinesLayers, path: str | Path) -> None:
    """Render a lines plan's ``layers`` to a PNG file."""
    save_map(lines_figure(layers), path)


def lines_figure(layers: LinesLayers) -> Figure:
    """The lines map of ``layers``. The path is drawn whole in orange and the survey
    lines over it in black, so what stays orange is where the boat turns or connects."""
    from matplotlib.collections import LineCollection, PathCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    frame = area_frame(layers)
    ax = frame.ax
    swept = [swath_path(polygons) for polygons in layers.swaths]
    ax.add_collection(PathCollection(swept, facecolor=SWATH, edgecolor='none', alpha=0.25))
    ax.add_collection(LineCollection([layers.path], colors=TURN, linewidths=0.9))
    ax.add_collection(LineCollection(layers.lines, colors=TOUR, linewidths=0.6))
    # a circle round each repaired holiday, as wide as the patch (3 to 10 pt, so many small ones stay apart)
    holes = np.array([[h.x, h.y] for h in layers.repaired]).reshape(-1, 2)
    wide = 2 * np.sqrt([h.area / np.pi for h in layers.repaired]) * frame.px_per_unit * PT_PER_PX
    ax.scatter(*holes.T, s=np.clip(wide, 3, 10) ** 2, facecolors='none', edgecolors=REPAIRED, linewidths=0.8, zorder=4)
    draw_markers(frame, layers)
    own = [
        Patch(facecolor=SWATH, alpha=0.5, label=f'swaths: the lakebed each line sees ({len(layers.swaths):,})'),
        Line2D([], [], color=TURN, lw=1.5, label='path: turns and connections'),
        Line2D([], [], color=TOUR, lw=1.0, label=f'survey lines ({len(layers.lines):,})'),
        Line2D(
            [], [], ls='', marker='o', mfc='none', mec=REPAIRED, ms=7,
            label=f'holidays the sweep left, seen by repair runs ({len(layers.repaired):,})',
        ),
    ]  # fmt: skip
    finish_map(frame, layers, own, 'start')
    return frame.fig


def swath_path(polygons: Rings) -> MplPath:
    """A swath (``export_lines.swath_polygons``: valid polygons, exteriors counter-clockwise,
    holes clockwise) as one matplotlib Path, the same geometry as the GeoJSON and the HTML."""
    from matplotlib.path import Path as MplPath

    rings = [ring for rings in polygons for ring in rings]
    return MplPath(np.concatenate(rings), np.concatenate([_closed_codes(len(ring)) for ring in rings]))


def _closed_codes(vertices: int) -> NDArray[np.uint8]:
    """Path codes of one closed polygon whose last vertex repeats its first."""
    from matplotlib.path import Path as MplPath

    return np.r_[MplPath.MOVETO, np.full(vertices - 2, MplPath.LINETO), MplPath.CLOSEPOLY].astype(MplPath.code_type)
