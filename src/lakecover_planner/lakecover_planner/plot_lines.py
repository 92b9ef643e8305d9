"""plan.png in lines mode: the station map's areas, frame, legend and caption (plot.py), with
the swaths, the drivable path (orange where it turns or connects), the survey lines in black
over it, and circles where the sweep left a holiday that a repair run then saw."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from lakecover_planner.layers import LinesLayers
from lakecover_planner.plot import TOUR, area_frame, draw_markers, finish_map, save_map

SWATH = 'gold'  # the lakebed a line sees
TURN = 'darkorange'  # the path off the survey lines: turns and connections
REPAIRED = '#c51b7d'  # circles where the sweep left a holiday that a repair run then saw


def plot_lines(layers: LinesLayers, path: str | Path) -> None:
    """Render a lines plan's ``layers`` to a PNG file."""
    save_map(lines_figure(layers), path)


def lines_figure(layers: LinesLayers) -> Any:
    """The lines map of ``layers`` (a Figure). The path is drawn whole in orange and the survey
    lines over it in black, so what stays orange is where the boat turns or connects."""
    from matplotlib.collections import LineCollection, PolyCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    frame = area_frame(layers)
    ax = frame.ax
    ax.add_collection(PolyCollection(layers.swaths, facecolor=SWATH, edgecolor='none', alpha=0.3))
    ax.add_collection(LineCollection([layers.path], colors=TURN, linewidths=0.9))
    ax.add_collection(LineCollection(layers.lines, colors=TOUR, linewidths=0.6))
    holes = np.array([[h.x, h.y] for h in layers.repaired]).reshape(-1, 2)
    ax.scatter(holes[:, 0], holes[:, 1], s=40, facecolors='none', edgecolors=REPAIRED, linewidths=1.0, zorder=4)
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
