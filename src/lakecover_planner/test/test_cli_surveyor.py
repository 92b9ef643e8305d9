"""lakecover-plan as a surveyor uses it: defaults, warnings, --strict, output folders, inputs."""

import json
import math

import numpy as np
import pytest

from lakecover_planner.cli import build_parser, main
from lakecover_planner.core.bathymetry import load_bathymetry, write_depth_geotiff
from lakecover_planner.core.planner import make_plan
from lakecover_planner.core.survey import RESOLVED_CELLS, make_survey
from lakecover_planner.export import geojson_document


def run(argv, capsys):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture
def shore(tmp_path):
    """A georeferenced 2 m grid: 4 m deep, with a shore strip of water 1 cm and 30 cm deep."""
    d = np.full((30, 40), 4.0)
    d[:, :2] = 0.01
    d[:, 2:4] = 0.3
    d[:, 4:6] = 0.8
    d[0, :] = -1.0  # land
    path = tmp_path / 'shore.tif'
    write_depth_geotiff(path, d, 'EPSG:32617', (481500.0, 3767680.0), 2.0, nodata=-1.0)
    return path


def test_default_min_depth_is_draft_plus_sensor_range(shore):
    plan = make_plan({'bathymetry': str(shore), 'half_angle_deg': 30.0, 'draft': 0.2})
    assert plan.survey.min_depth == pytest.approx(0.2 + 0.5)
    # 1 cm and 30 cm water is left out, the 0.8 m strip is surveyed: 29 rows × 4 columns of 4 m²
    assert plan.report()['excluded_shallow_area'] == pytest.approx(29 * 4 * 4.0)
    assert plan.survey.surveyed[1:, 4:6].all() and not plan.survey.surveyed[:, :4].any()
    assert '(default: draft + sensor_min_range)' in build_parser().format_help().replace('\n', ' ').replace('  ', ' ')


def test_help_shows_defaults():
    text = ' '.join(build_parser().format_help().split())
    for shown in ('(default 0.5)', '(default 15.0)', '(default 1.5)', '(default adaptive)', '(default 0.0)'):
        assert shown in text


def test_footprints_smaller_than_a_cell_are_planned_at_what_the_grid_resolves(shore):
    # nav depth 0: the boat may go over all of it, so every cell is planned (the floor, not reach)
    plan = make_plan({'bathymetry': str(shore), 'half_angle_deg': 30.0, 'min_depth': 0.0, 'nav_depth': 0.0})
    survey, rep = plan.survey, plan.report()
    # 0.01 m and 0.3 m water: radii 0.0058 m and 0.17 m; 0.8 m water: 0.46 m; all below √½·2 m = 1.41 m
    floor = RESOLVED_CELLS * 2.0
    assert rep['smallest_footprint_radius'] == pytest.approx(0.01 * math.tan(math.radians(30)))
    assert rep['resolved_footprint_radius'] == pytest.approx(floor)
    assert rep['raised_footprint_cells'] == 29 * 6
    assert np.nanmin(survey.radius) == pytest.approx(floor)
    # at most one station per cell, however thin the water
    assert rep['stations'] <= rep['surveyed_cells'] and rep['coverage'] == 1.0
    assert any('smaller than a 2 m cell resolves' in w for w in rep['warnings'])


def test_unseen_cells_warn_even_when_quiet_and_strict_exits_3(tmp_path, capsys):
    argv = ['--sample', 'thesis', '--method', 'sigma2d', '--points', 100, '--no-plot', '--quiet']
    code, _, err = run([*argv, '--out', tmp_path / 'a'], capsys)
    doc = json.loads((tmp_path / 'a' / 'plan.json').read_text())
    unseen = doc['report']['unseen_cells']
    assert code == 0 and unseen > 0
    assert f'warning: {unseen} surveyed cells' in err and 'are seen by no station' in err
    assert any(w.startswith(f'{unseen} surveyed cells') for w in doc['report']['warnings'])
    assert 'adaptive' not in err and 'ordering' not in err  # --quiet hides progress, not warnings
    code, _, err = run([*argv, '--strict', '--out', tmp_path / 'b'], capsys)
    assert code == 3 and '--strict' in err and (tmp_path / 'b' / 'plan.json').is_file()


def test_diagnostics_carry_every_warning():
    from lakecover_common.backend import RosbagsBackend
    from lakecover_common.messages import DIAG_WARN
    from lakecover_common.types import typestore
    from lakecover_planner.messages import plan_diagnostics

    plan = make_plan({'sample': 'thesis', 'half_angle_deg': 2.3, 'method': 'sigma2d', 'points': 100})
    status = plan_diagnostics(RosbagsBackend(typestore()), plan, 0).status[0]
    values = {kv.key: kv.value for kv in status.values}
    assert status.level == DIAG_WARN and len(plan.warnings) == 2  # no CRS, unseen cells
    assert [values['warning 1'], values['warning 2']] == list(plan.warnings)


def test_out_that_is_a_file_fails_before_planning(tmp_path, capsys):
    target = tmp_path / 'taken'
    target.write_text('x')
    code, _, err = run(['--sample', 'lake', '--out', target], capsys)
    assert code == 2 and 'is a file' in err and 'cells to survey' not in err


def test_out_with_foreign_files_is_refused(tmp_path, capsys):
    (tmp_path / 'notes.txt').write_text('mine')
    code, _, err = run(['--sample', 'thesis', '--out', tmp_path], capsys)
    assert code == 2 and 'not a plan' in err and (tmp_path / 'notes.txt').read_text() == 'mine'


def test_a_path_option_that_is_no_string_in_a_params_file_is_one_line(tmp_path, capsys):
    params = tmp_path / 'params.yaml'
    params.write_text('lakecover_planner:\n  ros__parameters:\n    boundary: 1\n')
    code, _, err = run(['--sample', 'lake', '--params-file', params, '--out', tmp_path / 'plan'], capsys)
    assert code == 2 and err == 'lakecover-plan: error: boundary must be a string, got 1\n'
    assert not (tmp_path / 'plan').exists()


def test_the_bathymetry_inside_out_is_refused_before_planning(tmp_path, shore, capsys):
    code, _, _ = run([shore, '--half-angle-deg', 30, '--no-plot', '--quiet', '--out', tmp_path / 'plan'], capsys)
    assert code == 0
    inside = (tmp_path / 'plan' / 'shore.tif').write_bytes(shore.read_bytes())
    code, _, err = run([tmp_path / 'plan' / 'shore.tif', '--half-angle-deg', 30, '--out', tmp_path / 'plan'], capsys)
    assert code == 2 and err.count('\n') == 1 and 'replaces the folder whole' in err and 'cells to survey' not in err
    assert (tmp_path / 'plan' / 'shore.tif').stat().st_size == inside


def test_reused_out_folder_keeps_no_stale_file(tmp_path, shore, capsys):
    out = tmp_path / 'plan'
    code, _, _ = run([shore, '--half-angle-deg', 30, '--no-plot', '--quiet', '--out', out], capsys)
    assert code == 0 and (out / 'mission.waypoints').is_file() and (out / 'plan.geojson').is_file()
    code, _, err = run(['--sample', 'thesis', '--method', 'uniform', '--no-plot', '--out', out], capsys)
    assert code == 0 and 'no CRS' in err
    assert sorted(p.name for p in out.iterdir()) == ['plan.json', 'plan_bag']  # the mission and GeoJSON are gone
    assert sorted(p.name for p in tmp_path.iterdir()) == ['plan', 'shore.tif']  # no scratch folder left


def test_geojson_is_wgs84_only():
    plan = make_plan({'sample': 'thesis', 'method': 'uniform'})
    with pytest.raises(Exception, match='no CRS'):
        geojson_document(plan)


def test_csv_header_found_by_names_and_bad_rows_name_their_line(tmp_path):
    rows = ['depth;Northing;Easting'] + [f'{d};{y};{x}' for x, y, d in [(0, 0, 2), (10, 0, 3), (0, 10, 4), (10, 10, 5)]]
    path = tmp_path / 's.csv'
    path.write_text('\n'.join(rows) + '\n')
    bathy = load_bathymetry(path, cell_size=5.0, all_water=True)
    assert bathy.x0 == 0 and bathy.y0 == 10 and np.nanmax(bathy.depth) == pytest.approx(5.0)  # columns by name
    bad = tmp_path / 'bad.csv'
    bad.write_text('481550,3767650,NA\n481551,3767650,2\n481552,3767651,3\n')
    with pytest.raises(Exception, match=r'bad.csv:1: not a number'):
        load_bathymetry(bad)
    bad.write_text('x,y,z\n481550,3767650,NA\n481551,3767650,2\n')
    with pytest.raises(Exception, match=r'bad.csv:2: not a number'):
        load_bathymetry(bad)
    bad.write_text('x,y,z\n1,1,2\n2,1,-9999\n1,2,3\n2,2,4\n')
    assert np.isfinite(load_bathymetry(bad, nodata='-9999', cell_size=1.0, all_water=True).depth).sum() == 3


def test_npy_with_nan_land_needs_nodata(tmp_path, capsys):
    d = np.full((20, 20), 3.0)
    d[:2] = np.nan
    path = tmp_path / 'nan.npy'
    np.save(path, d)
    code, _, err = run([path, '--out', tmp_path / 'o'], capsys)
    assert code == 2 and '--nodata nan' in err and '"nodata" key' in err
    bathy = load_bathymetry(path, nodata='nan')
    assert int(np.isfinite(bathy.depth).sum()) == 18 * 20
    survey = make_survey(bathy, half_angle_deg=30.0)
    assert survey.surveyed.sum() == 18 * 20


def test_ctrl_c_while_writing_leaves_the_earlier_plan_whole_and_during_the_swap_is_dropped(tmp_path, monkeypatch):
    import signal

    # SIGINT handled as in the CLI's own process, whatever earlier tests of this session left
    # installed (rclpy installs its own handler on init): in one full CI run the signal was only
    # handled during the swap, where it is dropped by design, so the write was not cancelled
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _ctrl_c_while_writing(tmp_path, monkeypatch)
    finally:
        signal.signal(signal.SIGINT, previous)


def _ctrl_c_while_writing(tmp_path, monkeypatch):
    import os
    import signal

    from lakecover_planner import export

    plan = make_plan({'sample': 'thesis', 'half_angle_deg': 2.3, 'method': 'uniform'})
    out = tmp_path / 'o'
    export.write_outputs(plan, out, plot=False)
    before = {p.name: p.stat().st_mtime_ns for p in out.iterdir()}

    def ctrl_c(*_args, **_kwargs):
        os.kill(os.getpid(), signal.SIGINT)

    with monkeypatch.context() as m:
        m.setattr(export, 'write_bag', ctrl_c)  # Ctrl-C while the outputs are being written
        with pytest.raises(KeyboardInterrupt):
            export.write_outputs(plan, out, plot=False)
    assert {p.name: p.stat().st_mtime_ns for p in out.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir()] == ['o']  # no scratch folder left

    from lakecover_common import outdir

    real_rmtree = outdir.shutil.rmtree

    def rmtree_then_ctrl_c(path, *args, **kwargs):
        real_rmtree(path, *args, **kwargs)
        if '.old-' in str(path):  # Ctrl-C in the middle of the swap
            ctrl_c()

    monkeypatch.setattr(outdir.shutil, 'rmtree', rmtree_then_ctrl_c)
    export.write_outputs(plan, out, plot=False)  # completes: the plan is whole
    assert {p.name for p in out.iterdir()} == set(before) and (out / 'plan.json').stat().st_mtime_ns > before[
        'plan.json'
    ]
    assert [p.name for p in tmp_path.iterdir()] == ['o']
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


def test_ctrl_c_while_the_map_is_drawn_lets_the_drawing_end_then_writes_nothing(tmp_path, monkeypatch):
    """A Ctrl-C inside matplotlib's renderer once broke the draw with a ValueError ("Invalid
    bounding box") and a traceback; the drawing now runs to its end, then the write is cancelled."""
    import os
    import signal

    from matplotlib.backends.backend_agg import RendererAgg

    from lakecover_planner import export

    plan = make_plan({'sample': 'thesis', 'half_angle_deg': 2.3, 'method': 'uniform'})
    drawn = []
    real_draw_path = RendererAgg.draw_path

    def draw_path_with_ctrl_c(self, *args, **kwargs):
        drawn.append(len(drawn))
        if len(drawn) == 1:
            os.kill(os.getpid(), signal.SIGINT)
        return real_draw_path(self, *args, **kwargs)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)  # as in the CLI's process
    try:
        monkeypatch.setattr(RendererAgg, 'draw_path', draw_path_with_ctrl_c)
        with pytest.raises(KeyboardInterrupt):
            export.write_outputs(plan, tmp_path / 'o')
    finally:
        signal.signal(signal.SIGINT, previous)
    assert len(drawn) > 1  # the renderer went on after the Ctrl-C
    assert list(tmp_path.iterdir()) == []  # no plan, no scratch folder


def test_readme_examples_name_files_the_repo_ships():
    from pathlib import Path

    root = Path(__file__).resolve().parents[3]
    text = (root / 'README.md').read_text()
    named = {w for w in text.replace('\\', ' ').split() if w.startswith(('examples/', 'src/lakecover_planner/'))}
    named = {w.strip('`,.;()') for w in named}
    inputs = {w for w in named if w.endswith(('.csv', '.tif', '.geojson', '.yaml'))}
    assert {'examples/soundings.csv', 'examples/lake_dem.tif', 'examples/survey_boundary.geojson'} <= inputs
    for name in inputs:
        assert (root / name).is_file(), name
    # the soundings header is found by name and the default survey is one navigable basin
    from scipy import ndimage

    bathy = load_bathymetry(root / 'examples/soundings.csv', crs='EPSG:32617', cell_size=2.0)
    survey = make_survey(bathy, half_angle_deg=15.0, min_depth=0.5)
    assert ndimage.label(survey.navigable, structure=np.ones((3, 3)))[1] == 1


def test_footprints_as_large_as_the_lake_plan_in_bounded_time_and_memory():
    """θ = 30° on the unit-square thesis lakebed: footprints of 0.29–0.87 sides, a handful of
    stations (this once built a set cover of every cell against every cell: 15 GB)."""
    import resource

    plan = make_plan({'sample': 'thesis', 'half_angle_deg': 30.0, 'min_depth': 0.0})
    assert plan.coverage.coverage == 1.0 and plan.coverage.stations <= 10
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss < 4 * 1024 * 1024  # KiB: under 4 GB
