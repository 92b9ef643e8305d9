"""plan.png and plan.html layers (the HTML rendered in headless Chromium), and Ctrl-C at random moments."""

import dataclasses
import json
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from importlib import resources

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.colors import to_rgb
from matplotlib.image import imread
from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

from lakecover_planner.cli import main
from lakecover_planner.core.bathymetry import write_depth_geotiff
from lakecover_planner.core.planner import make_plan
from lakecover_planner.layers import length_text, lines_layers, plan_layers
from lakecover_planner.plot import START, UNREACHABLE, UNSEEN, axis_names, nice_length, plot_map
from lakecover_planner.plot_lines import REPAIRED, SWATH, TURN, lines_figure, plot_lines
from lakecover_planner.webmap import LAYER_NAMES, LINES_LAYER_NAMES, write_html_map

CHROMIUM_FLAGS = (
    '--headless',
    '--no-sandbox',
    '--disable-gpu',
    '--disable-quic',
    '--no-first-run',
    '--disable-background-networking',
    '--disable-component-update',
    '--disable-sync',
    '--host-resolver-rules=MAP * ~NOTFOUND',  # no network: the page must draw from what it holds
    '--virtual-time-budget=8000',
)


@pytest.fixture(scope='module')
def pond_plan(tmp_path_factory):
    """A small georeferenced plan: a 4 m deep pond with an island, 2 m cells, θ = 30°."""
    d = np.full((30, 40), 4.0)
    d[12:16, 18:22] = -1.0
    d[0, :] = -1.0
    path = tmp_path_factory.mktemp('pond') / 'pond.tif'
    write_depth_geotiff(path, d, 'EPSG:32617', (481500.0, 3767680.0), 2.0, nodata=-1.0)
    return make_plan({'bathymetry': str(path), 'half_angle_deg': 30.0, 'start_x': 481510.0, 'start_y': 3767630.0})


def test_axis_names_and_scale_bar():
    assert axis_names(_utm_wkt(), 'm') == (
        'easting (m), WGS 84 / UTM zone 17N',
        'northing (m), WGS 84 / UTM zone 17N',
    )
    assert axis_names(None, 'unit square')[0] == 'x (unit square, no CRS)'
    assert [nice_length(s) for s in (480.0, 1.0, 7000.0, 130.0)] == [50.0, 0.2, 1000.0, 20.0]


def _utm_wkt():
    from pyproj import CRS

    return CRS.from_epsg(32617).to_wkt()


def _pixels_near(image, colour, tol=0.02):
    return int(np.sum(np.all(np.abs(image[..., :3] - np.array(to_rgb(colour))) < tol, axis=-1)))


def test_png_draws_the_unreachable_and_unseen_masks_it_is_given(pond_plan, tmp_path):
    plot_map(plan_layers(pond_plan), tmp_path / 'plain.png')
    plain = imread(tmp_path / 'plain.png')  # the legend has both colours already
    blocked = np.zeros(pond_plan.survey.bathy.shape, dtype=bool)
    blocked[20:30, 30:40] = pond_plan.survey.bathy.water[20:30, 30:40]  # a fed-in unreachable basin
    layers = plan_layers(pond_plan, unreachable=blocked)
    assert not (layers.shallows & blocked).any()
    plot_map(layers, tmp_path / 'blocked.png')
    image = imread(tmp_path / 'blocked.png')
    # 100 of the 1200 cells of a 10-inch map: thousands of pixels more
    assert _pixels_near(image, UNREACHABLE) - _pixels_near(plain, UNREACHABLE) > 3000
    unseen = layers.unseen.copy()
    unseen[5, 5] = unseen[25, 10] = True
    plot_map(dataclasses.replace(layers, unseen=unseen), tmp_path / 'u.png')
    assert _pixels_near(imread(tmp_path / 'u.png'), UNSEEN, 0.05) > _pixels_near(plain, UNSEEN, 0.05) + 10


@pytest.fixture(scope='module', params=['EPSG:32617', None])
def lines_pond(request, tmp_path_factory):
    """A lines plan of the lines pond, with a UTM CRS or as a plain array in metres."""
    where = tmp_path_factory.mktemp('lines-pond')
    options = {'half_angle_deg': 45.0, 'nav_depth': 3.5, 'mode': 'lines', 'turn_radius': 3.0}
    if request.param:
        write_depth_geotiff(where / 'pond.tif', _lines_pond_depths(), request.param, (481500.0, 3767680.0), 2.0, -1.0)
        options |= {'bathymetry': str(where / 'pond.tif'), 'start_x': 481510.0, 'start_y': 3767630.0}
    else:
        np.save(where / 'pond.npy', _lines_pond_depths())
        options |= {'bathymetry': str(where / 'pond.npy'), 'cell_size': 2.0, 'nodata': '-1', 'start_x': 10.0}
        options['start_y'] = 10.0
    return make_plan(options)


def test_lines_png_draws_each_layer_in_the_crs_frame_with_a_legend_and_caption(lines_pond, tmp_path):
    plan, layers = lines_pond, lines_layers(lines_pond)
    rep = plan.report()
    fig = lines_figure(layers)
    ax = fig.axes[0]
    if plan.survey.bathy.crs:
        assert ax.get_xlabel() == 'easting (m), WGS 84 / UTM zone 17N'
        assert ax.get_ylabel() == 'northing (m), WGS 84 / UTM zone 17N'
    else:
        assert (ax.get_xlabel(), ax.get_ylabel()) == ('x (m, no CRS)', 'y (m, no CRS)')
    texts = [t.get_text() for t in ax.texts]
    assert ('N\n(grid)' if plan.survey.bathy.crs else 'N') in texts
    bars = [a for a in ax.artists if isinstance(a, AnchoredSizeBar)]
    assert [b.txt_label.get_text() for b in bars] == ['10 m']  # a fifth of the 80 m width, rounded down
    labels = {t.get_text() for t in ax.get_legend().get_texts()}
    n = rep['lines']
    assert n > 5 and rep['holidays_before_repair'] > 0  # every lines layer has something to draw
    for label in (
        f'swaths: the lakebed each line sees ({n})',
        'path: turns and connections',
        f'survey lines ({n})',
        f'holidays the sweep left, seen by repair runs ({rep["holidays_before_repair"]})',
        'start',
        'unreachable water (29 cells)',  # the 1 m column
        'nav depth 3.5 m: the boat keeps to deeper water',  # the 3 m column
        'unseen cells (0)',
    ):
        assert label in labels, (label, labels)
    # the artists hold the plan itself: one swath per line, the path whole, the lines, the holidays
    collections = ax.collections
    swaths = next(c for c in collections if isinstance(c, PathCollection) and len(c.get_paths()) == n)
    assert to_rgb(swaths.get_facecolor()[0]) == to_rgb(SWATH)
    for swath, line in zip(swaths.get_paths(), plan.lines, strict=True):  # within the footprint radius of its line
        reach = _distance_to(line, swath.vertices)
        assert reach.max() <= 4.0 + 1e-9 and reach.max() > 3.9  # r = depth at θ = 45°: 4 m, 3 m on the shelf
    segments = [c.get_segments() for c in collections if isinstance(c, LineCollection)]
    assert any(len(s) == 1 and np.array_equal(s[0], plan.path) for s in segments)
    lines = next(s for s in segments if len(s) == n)
    assert all(np.array_equal(a, b) for a, b in zip(lines, plan.lines, strict=True))
    holidays = [(h.x, h.y) for h in plan.holidays_before_repair]
    assert any(np.allclose(c.get_offsets(), holidays) for c in collections if len(c.get_offsets()) == len(holidays))
    caption = '\n'.join(t.get_text() for t in fig.texts)
    for part in (
        f'{n} survey lines; coverage {100 * rep["coverage"]:.2f} %',
        f'path {length_text(rep["path_length"], "m")} = {rep["path_per_l_star"]:.3f} L*',
        f'(L* = {length_text(rep["l_star"], "m")})',
        f'{100 * rep["turning_share"]:.1f} % of it turning',
        f'survey time {rep["survey_time_s"] / 3600:.2f} h at 1.5 m/s',
    ):
        assert part in caption, part
    plt.close(fig)


def test_lines_png_shows_the_path_turns_holidays_and_unreachable_water(lines_pond, tmp_path):
    """Pixels of each layer's colour, against the same map without that layer (the legend
    swatches have the colours too)."""
    layers = lines_layers(lines_pond)
    none = np.zeros_like(layers.unreachable)

    def pixels(colour, tol, **without):
        plot_lines(dataclasses.replace(layers, **without), tmp_path / 'm.png')
        return _pixels_near(imread(tmp_path / 'm.png'), colour, tol)

    full = {c: pixels(c, 0.12) for c in (TURN, REPAIRED, UNREACHABLE, START)}
    assert full[TURN] - pixels(TURN, 0.12, path=layers.path[:2]) > 2000  # turns: 40 % of 874 m at 15 px/m
    assert full[REPAIRED] - pixels(REPAIRED, 0.12, repaired=[]) > 200  # 11 circles
    assert full[UNREACHABLE] - pixels(UNREACHABLE, 0.12, unreachable=none) > 3000  # 29 cells of 30×30 px
    assert full[START] - pixels(START, 0.12, start=None) > 50  # a 14 pt star


def _distance_to(line, points):
    """Distance from each of ``points`` (…×2) to the polyline ``line`` (K×2)."""
    a, ab = line[:-1], np.diff(line, axis=0)
    p = np.asarray(points)[..., None, :]
    along = np.clip(((p - a) * ab).sum(-1) / (ab**2).sum(-1), 0.0, 1.0)
    return np.linalg.norm(p - (a + along[..., None] * ab), axis=-1).min(-1)


def _chromium() -> str:
    for name in ('chromium', 'chromium-browser', 'google-chrome'):
        if found := shutil.which(name):
            return found
    pytest.fail('Chromium is needed to render plan.html: apt-get install -y chromium')


def _rendered_layers(html, tmp_path):
    """The layers the page drew, as it records them in <body data-layers>, and the DOM."""
    dom = subprocess.run(
        [_chromium(), *CHROMIUM_FLAGS, f'--user-data-dir={tmp_path / "profile"}', '--dump-dom', html.as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    ).stdout
    marker = 'data-layers="'
    assert marker in dom, f'the page did not finish drawing: {dom[:300]!r}'
    raw = dom.split(marker, 1)[1].split('"', 1)[0]
    return json.loads(raw.replace('&quot;', '"')), dom


@pytest.mark.parametrize('case', ['pond', 'thesis'])
def test_html_map_renders_every_layer_offline(case, pond_plan, tmp_path):
    plan = pond_plan if case == 'pond' else make_plan({'sample': 'thesis', 'half_angle_deg': 2.3, 'method': 'uniform'})
    blocked = np.zeros(plan.survey.bathy.shape, dtype=bool)
    blocked[-3:, -3:] = plan.survey.bathy.water[-3:, -3:]
    layers = plan_layers(plan, unreachable=blocked)
    html = tmp_path / 'plan.html'
    write_html_map(layers, html)
    text = html.read_text()
    assert '<script src=' not in text and '<link ' not in text  # Leaflet and the rasters are inline
    drawn, dom = _rendered_layers(html, tmp_path)
    assert sorted(drawn) == sorted(LAYER_NAMES)
    for name in LAYER_NAMES:
        assert f'<span> {name}</span>' in dom  # in the layer switcher
    rep = plan.coverage
    assert drawn['stations'] == drawn['footprints'] == rep.stations
    assert drawn['tour'] == len(plan.route.xy) and drawn['start'] == (plan.start is not None)
    assert drawn['unseen cells'] == rep.unseen_cells and drawn['unreachable water'] == int(blocked.sum())
    assert drawn['left-out shallows'] == int(layers.shallows.sum()) and drawn['depth'] == int(
        plan.survey.bathy.water.sum()
    )
    assert drawn['outside the boundary'] == int(layers.outside.sum())
    assert drawn['shallower than the nav depth'] == int((plan.survey.surveyed & ~plan.survey.navigable).sum())
    assert dom.count('leaflet-image-layer') >= 5  # depth, shallows, unreachable, outside, under the nav depth
    assert 'leaflet-control-scale' in dom if case == 'pond' else 'grid units, no CRS' in dom


def _screenshot(html, tmp_path):
    png = tmp_path / 'shot.png'
    subprocess.run(
        [_chromium(), *CHROMIUM_FLAGS, f'--user-data-dir={tmp_path / "profile"}', '--window-size=1000,800',
         f'--screenshot={png}', html.as_uri()],
        capture_output=True,
        timeout=120,
        check=True,
    )  # fmt: skip
    return imread(png)


def _embedded(text):
    """The data plan.html draws (JSON reads the page's <\\/ as </) and the text it was read from."""
    raw = text.split('<script type="application/json" id="plan-data">', 1)[1].split('</script>', 1)[0]
    return json.loads(raw), raw


EXTERNAL = re.compile(r"""(?:\b(?:src|href)\s*=\s*["']?|url\(\s*["']?|@import\s+["']?)(?:https?:)?//""", re.I)


def _lines_pond_depths():
    """30×40 cells of 2 m, 4 m deep, for lines mode at θ = 45° and nav depth 3.5 m (r = depth)."""
    d = np.full((30, 40), 4.0)
    d[0, :] = -1.0  # land along the top
    d[12:16, 18:22] = -1.0  # an island
    d[1:, 39] = 3.0  # a shelf shallower than the nav depth 3.5 m, seen from deeper water (r = 3 m > one cell)
    d[1:, 0] = 1.0  # too shallow to see from deeper water (r = 1 m < one cell): unreachable
    return d


@pytest.mark.parametrize('crs', ['EPSG:32617', None])
def test_lines_mode_writes_a_self_contained_html_map_of_its_path(crs, tmp_path, capsys):
    """plan.html in lines mode: what it holds is plan.json's path and lines (and plan.geojson's
    swaths), and headless Chromium draws every layer, offline; without a CRS in grid units."""
    d = _lines_pond_depths()
    if crs:
        bathy = tmp_path / 'pond.tif'
        write_depth_geotiff(bathy, d, crs, (481500.0, 3767680.0), 2.0, nodata=-1.0)
        where = ['--start', '481510', '3767630']
    else:
        bathy = tmp_path / 'pond.npy'
        np.save(bathy, d)
        where = ['--cell-size', '2', '--nodata', '-1', '--start', '10', '10']
    out = tmp_path / 'plan'
    argv = [str(bathy), *where, '--mode', 'lines', '--half-angle-deg', '45', '--nav-depth', '3.5']
    assert main([*argv, '--turn-radius', '3', '--out', str(out), '--quiet']) == 0
    capsys.readouterr()
    wgs84 = ['mission.waypoints', 'plan.geojson'] if crs else []
    assert sorted(p.name for p in out.iterdir()) == sorted(['plan.html', 'plan.json', 'plan.png', 'plan_bag', *wgs84])
    doc = json.loads((out / 'plan.json').read_text())
    rep = doc['report']
    html = out / 'plan.html'
    text = html.read_text()
    assert '<script src=' not in text and '<link ' not in text  # Leaflet, its CSS and the rasters are inline
    leaflet = (resources.files('lakecover_planner') / 'data' / 'leaflet' / 'leaflet.js').read_text(encoding='utf-8')
    # nothing but Leaflet's own attribution (a link to leafletjs.com, switched off) names another site
    assert leaflet in text and not EXTERNAL.search(text.replace(leaflet, ''))

    data, raw = _embedded(text)
    overlays = {o['name']: o for o in data['overlays']}
    assert tuple(overlays) == LINES_LAYER_NAMES

    def drawn_as(points):  # Leaflet's order: [lat, lon], or [y, x] in grid units
        return [[b, a] for a, b in points]

    path = doc['path_lonlat'] if crs else doc['path']
    assert overlays['path']['parts'] == [drawn_as(path)] and overlays['path']['count'] == len(doc['path']) > 10
    assert overlays['start']['points'] == drawn_as(path[:1])
    assert overlays['waypoints']['points'] == drawn_as([path[i] for i in doc['waypoints']])
    assert overlays['survey lines']['count'] == len(doc['lines']) == rep['lines'] > 0
    assert overlays['swaths']['count'] == rep['lines']
    if crs:  # the lines and swaths as plan.geojson has them (the same transform and rounding)
        features = json.loads((out / 'plan.geojson').read_text())['features']
        lines = [f['geometry']['coordinates'] for f in features if f['properties']['kind'] == 'line']
        assert overlays['survey lines']['parts'] == [drawn_as(g) for g in lines]
        swaths = [f['geometry'] for f in features if f['properties']['kind'] == 'swath']
        polygons = [[g['coordinates']] if g['type'] == 'Polygon' else g['coordinates'] for g in swaths]
        assert overlays['swaths']['parts'] == [[[drawn_as(ring) for ring in rings] for rings in p] for p in polygons]
    else:
        assert overlays['survey lines']['parts'] == [drawn_as(line) for line in doc['lines']]

    drawn, dom = _rendered_layers(html, tmp_path)
    assert drawn == {name: o['count'] for name, o in overlays.items()}
    boxes = re.findall(r'<input ([^>]*)><span> ([^<]+)</span>', dom)  # the layer switcher
    assert sorted(name for _, name in boxes) == sorted(LINES_LAYER_NAMES)
    shown = {name for attrs, name in boxes if 'checked' in attrs}
    assert shown == set(LINES_LAYER_NAMES) - {'waypoints'}  # the mission's points crowd the turns: off at first
    assert drawn['unreachable water'] == 29 and drawn['shallower than the nav depth'] == 29  # the two columns
    assert drawn['depth'] == 29 * 40 - 16 and drawn['left-out shallows'] == drawn['outside the boundary'] == 0
    assert drawn['unseen cells'] == rep['unseen_cells'] and drawn['repaired holidays'] == rep['holidays_before_repair']
    assert drawn['start'] == 1
    assert leaflet in dom and not EXTERNAL.search(dom.replace(leaflet, ''))  # nor what the page added while drawing
    summary = (
        f'coverage {100 * rep["coverage"]:.2f} %',
        f'path {length_text(rep["path_length"], "m")} = {rep["path_per_l_star"]:.3f} L*',
        f'{100 * rep["turning_share"]:.1f} % of it turning',
        f'survey time {rep["survey_time_s"] / 3600:.2f} h at 1.5 m/s',
    )
    for part in summary:
        assert part in dom, part
    assert 'leaflet-control-scale' in dom if crs else 'grid units, no CRS' in dom
    # the path is drawn, not only listed: the page without it has far fewer pixels of its colour
    # (some hundreds more with it on this ~700 m path; a ratio, as the tour varies the length a little)
    next(o for o in data['overlays'] if o['name'] == 'path')['parts'] = []
    bare = tmp_path / 'bare.html'
    bare.write_text(text.replace(raw, json.dumps(data).replace('</', '<\\/')), encoding='utf-8')
    with_path, without = (_pixels_near(_screenshot(page, tmp_path), TURN, 0.12) for page in (html, bare))
    assert with_path > 3 * without and with_path - without > 200, (with_path, without)


def test_ctrl_c_at_random_moments_exits_130_and_writes_nothing(tmp_path):
    """SIGINT real runs at random moments (start-up, relaxation, settling, hole closing, polishing):
    a clean ``interrupted``, exit 130, no crash (scipy's cKDTree workers once segfaulted here)."""
    seed = random.randrange(1 << 30)
    rng = random.Random(seed)
    env = {**os.environ, 'PYTHONFAULTHANDLER': '1'}
    for k in range(4):
        out = tmp_path / f'o{k}'
        proc = subprocess.Popen(
            [sys.executable, '-m', 'lakecover_planner.cli', '--sample', 'lake', '--out', str(out)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=env,
        )
        delay = rng.uniform(0.5, 10.0)  # a plan of the sample lake takes 20 s or more
        time.sleep(delay)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        where = f'seed {seed}, run {k}, SIGINT after {delay:.1f} s: {err[-600:]}'
        if proc.returncode == -signal.SIGINT and not err:  # before Python took over SIGINT: the shell says 130
            continue
        assert proc.returncode == 130, where
        assert err.rstrip().endswith('lakecover-plan: interrupted'), where
        assert 'Traceback' not in err and 'Fatal Python error' not in err, where
        assert not out.exists() and list(tmp_path.iterdir()) == [], where


def test_ctrl_c_in_the_tour_solver_and_the_writing_is_clean_or_too_late(tmp_path):
    """A short plan (thesis, uniform: ordering ~1,000 stations with fast-tsp, then the outputs)
    SIGINTed at random moments up to past its end: either a whole plan and exit 0 (the Ctrl-C
    came too late) or exit 130 with nothing written; never a crash or a partial folder."""
    seed = random.randrange(1 << 30)
    rng = random.Random(seed)
    for k in range(4):
        out = tmp_path / f'o{k}'
        proc = subprocess.Popen(
            [sys.executable, '-m', 'lakecover_planner.cli', '--sample', 'thesis', '--method', 'uniform', '--out', out],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env={**os.environ, 'PYTHONFAULTHANDLER': '1'},
        )
        delay = rng.uniform(0.5, 3.5)  # the run takes about 3 s: imports, planning and tour, writing, done
        time.sleep(delay)
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
        where = f'seed {seed}, run {k}, SIGINT after {delay:.1f} s: {err[-600:]}'
        assert 'Traceback' not in err and 'Fatal Python error' not in err, where
        if proc.returncode == 0:
            assert sorted(p.name for p in out.iterdir()) == ['plan.html', 'plan.json', 'plan.png', 'plan_bag'], where
        else:
            assert proc.returncode == 130 and err.rstrip().endswith('lakecover-plan: interrupted'), where
            assert not out.exists(), where
    leftovers = [p.name for p in tmp_path.iterdir() if p.name.startswith('.')]
    assert leftovers == [], leftovers  # no scratch or old folder, whatever the outcome
