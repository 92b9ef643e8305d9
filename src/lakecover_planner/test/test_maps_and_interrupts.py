"""plan.png and plan.html layers (the HTML rendered in headless Chromium), and Ctrl-C at random moments."""

import dataclasses
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread

from lakecover_planner.core.bathymetry import write_depth_geotiff
from lakecover_planner.core.planner import make_plan
from lakecover_planner.layers import plan_layers
from lakecover_planner.plot import UNREACHABLE, UNSEEN, axis_names, nice_length, plot_map
from lakecover_planner.webmap import LAYER_NAMES, write_html_map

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
    assert dom.count('leaflet-image-layer') >= 4  # depth, shallows, unreachable, outside the boundary
    assert 'leaflet-control-scale' in dom if case == 'pond' else 'grid units, no CRS' in dom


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
