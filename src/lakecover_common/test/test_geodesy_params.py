"""ENU frame and parameter tables."""

import math

import pytest

from lakecover_common.errors import LakecoverError
from lakecover_common.geodesy import Datum, EnuFrame
from lakecover_common.params import ParamSpec, load_ros_params, validate


def test_enu_origin_and_north_offset():
    frame = EnuFrame(Datum(34.05, -81.2))
    e, n, u = frame.to_enu(-81.2, 34.05)
    assert abs(e) < 1e-6 and abs(n) < 1e-6 and abs(u) < 1e-6
    # 0.001° of latitude at 34.05° N: meridian arc M = a(1-e²)/(1-e² sin²φ)^1.5 per radian.
    a, e2 = 6378137.0, 6.69437999014e-3
    phi = math.radians(34.05)
    m = a * (1 - e2) / (1 - e2 * math.sin(phi) ** 2) ** 1.5
    e, n, _ = frame.to_enu(-81.2, 34.051)
    assert abs(e) < 1e-3 and n == pytest.approx(m * math.radians(0.001), abs=0.01)


def test_enu_round_trip():
    frame = EnuFrame(Datum(34.05, -81.2))
    lon, lat, h = frame.to_geodetic(120.0, -75.0, 0.0)
    e, n, _ = frame.to_enu(lon, lat, h)
    assert e == pytest.approx(120.0, abs=1e-6) and n == pytest.approx(-75.0, abs=1e-6)


SPECS = (
    ParamSpec('angle', 10.0, 'deg', low=0.0, high=89.0, open_low=True, open_high=True),
    ParamSpec('method', 'a', 'm', choices=('a', 'b')),
    ParamSpec('count', 0, 'n', low=0),
    ParamSpec('flag', False, 'f'),
)


def test_validate_defaults_and_errors():
    assert validate(SPECS, {'angle': 5}) == {'angle': 5.0, 'method': 'a', 'count': 0, 'flag': False}
    for bad, text in [
        ({'angle': 0.0}, 'angle must be > 0'),
        ({'angle': 89.0}, 'angle must be < 89'),
        ({'method': 'c'}, 'one of a, b'),
        ({'count': 1.5}, 'integer'),
        ({'flag': 1}, 'true or false'),
        ({'nope': 1}, 'unknown parameter'),
    ]:
        with pytest.raises(LakecoverError, match=text):
            validate(SPECS, bad)


def test_ros_params_file(tmp_path):
    f = tmp_path / 'p.yaml'
    f.write_text('/**:\n  ros__parameters:\n    count: 1\nnode:\n  ros__parameters:\n    angle: 3.0\n')
    assert load_ros_params(f, 'node') == {'count': 1, 'angle': 3.0}
    with pytest.raises(LakecoverError, match='no section'):
        f.write_text('other:\n  ros__parameters: {}\n')
        load_ros_params(f, 'node')


def test_numeric_choices_such_as_a_sign():
    spec = ParamSpec('sign', 1.0, 'a sign', low=-1.0, high=1.0, choices=(1.0, -1.0))
    assert validate([spec], {'sign': -1})['sign'] == -1.0
    with pytest.raises(LakecoverError, match=r'sign must be one of 1.0, -1.0, got 0.5'):
        validate([spec], {'sign': 0.5})


def test_nan_only_where_it_is_the_default_and_infinity_never():
    speed = ParamSpec('speed', 1.5, 'boat speed (m/s)', low=0.0, open_low=True)
    spacing = ParamSpec('spacing', 0.0, 'path spacing (m)', low=0.0)  # no upper bound: inf used to pass
    start = ParamSpec('start_x', math.nan, 'start x; NaN = none')
    for spec, value in [(speed, math.nan), (spacing, math.inf), (spacing, math.nan), (start, -math.inf)]:
        with pytest.raises(LakecoverError, match=rf'^{spec.name} must be a finite number, got {value}$'):
            spec.check(value)
    assert math.isnan(start.check(math.nan)) and start.check(-3) == -3.0


def test_integers_too_large_for_their_type_are_one_line():
    speed = ParamSpec('speed', 1.5, 'boat speed (m/s)', low=0.0, open_low=True)
    rounds = ParamSpec('rounds', 4, 'rounds')
    with pytest.raises(LakecoverError, match=r'^speed must be a finite number, got an integer beyond any float$'):
        speed.check(10**400)  # YAML reads it as an int; float() of it raised OverflowError
    with pytest.raises(LakecoverError, match=r'^rounds must be a 64-bit integer, got one beyond it$'):
        rounds.check(2**63)
    assert rounds.check(-(2**63)) == -(2**63) and rounds.check(2**63 - 1) == 2**63 - 1
    assert speed.check(10**300) == 1e300


@pytest.mark.parametrize(
    ('body', 'message'),
    [
        (b'n:\n  ros__parameters: 5\n', r'ros__parameters of n must be a mapping of names to values$'),
        (b'n:\n  ros__parameters:\n    rounds: 1' + b'0' * 5000 + b'\n', r'cannot read parameters file .*4300 digits'),
        (bytes(range(128, 256)), r'is not a ROS 2 parameters file \(not UTF-8 text\)$'),
    ],
)
def test_a_parameters_file_yaml_cannot_give_values_of_is_one_error(tmp_path, body, message):
    path = tmp_path / 'params.yaml'
    path.write_bytes(body)
    with pytest.raises(LakecoverError, match=message):
        load_ros_params(path, 'n')
