"""seen.png: the depth map with the cells seen (green), still unseen (red), the track and skipped waypoints."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from lakecover_progress.core.progress import Progress


def plot_progress(progress: Progress, path: str | Path) -> None:
    """Render the progress to a PNG file, zoomed to the track."""
    track = progress.track
    import matplotlib

    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    survey = progress.survey
    b = survey.bathy
    xmin, ymin, xmax, ymax = b.bounds()
    extent = (xmin, xmax, ymin, ymax) if b.dy < 0 else (xmin, xmax, ymax, ymin)
    fig, ax = plt.subplots(figsize=(9, 9 * (ymax - ymin) / max(xmax - xmin, 1e-9) + 0.8), dpi=110)
    img = ax.imshow(np.ma.masked_invalid(b.depth), extent=extent, origin='upper', cmap='Blues', interpolation='nearest')
    fig.colorbar(img, ax=ax, shrink=0.7, label='depth (m)')
    seen = progress.seen()
    unseen = survey.surveyed & ~seen
    layer = np.ma.masked_equal(np.where(seen, 1, np.where(unseen, 2, 0)), 0)
    ax.imshow(
        layer,
        extent=extent,
        origin='upper',
        cmap=ListedColormap(['#2ca02c', '#d62728']),
        vmin=1,
        vmax=2,
        alpha=0.55,
        interpolation='nearest',
    )
    if len(track):
        xy = np.asarray(track)
        ax.plot(xy[:, 0], xy[:, 1], '-', color='black', linewidth=0.6, label='track')
    skipped = [h['pose'] for h in progress.history if h['state'] == 'skipped']
    if skipped and progress.frames is not None:
        g = progress.frames.map_to_grid([p.x for p in skipped], [p.y for p in skipped])
        ax.plot(g[:, 0], g[:, 1], 'x', color='darkorange', markersize=7, label='skipped')
    s = progress.summary()
    ax.set_title(
        f'{b.name}: {100 * s.fraction_seen:.2f} % of the surveyed lakebed seen (green), unseen in red\n'
        f'{s.visited} stations visited, {s.skipped} skipped, boat time {s.boat_time_s:.0f} s',
        fontsize=10,
    )
    if len(track) or skipped:
        ax.legend(loc='upper right', fontsize=8)
        xy = np.asarray(track) if len(track) else None
        if xy is not None:
            pad = 30.0
            ax.set_xlim(max(xmin, xy[:, 0].min() - pad), min(xmax, xy[:, 0].max() + pad))
            ax.set_ylim(max(ymin, xy[:, 1].min() - pad), min(ymax, xy[:, 1].max() + pad))
    ax.set_aspect('equal')
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
