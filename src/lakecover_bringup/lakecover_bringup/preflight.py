"""``lakecover-preflight``: GO or NO-GO before a survey, from the live graph or a recorded bag.

    lakecover-preflight [--params-file config/jetyak.yaml] [--duration S]   # listen to the live graph
    lakecover-preflight --bag DIR [--params-file FILE]                       # judge a recorded bag

Prints one line per check (PASS, FAIL or SKIP, and why), then GO or NO-GO. Exit code 0 on GO,
1 on NO-GO, 2 on bad input, so a script can refuse to start the survey. Limits come from the
``lakecover_preflight`` section of the parameters file, the GPS error model (``uere``) from its
``wit_gps_driver`` section.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from lakecover_bringup.core import preflight as pf
from lakecover_bringup.messages import TOPICS, observe
from lakecover_common import cli
from lakecover_common.bag import read_bag
from lakecover_common.errors import LakecoverError
from lakecover_common.params import load_ros_params, validate
from wit_gps_driver.core.pipeline import PARAMS as GPS_PARAMS

PROG = 'lakecover-preflight'

NODE_NAME = 'lakecover_preflight'
EXIT_NO_GO = 1


def installed_config() -> Path | None:
    """The jetyak.yaml installed with this package (colcon's share via the ament index, else pip's)."""
    share = Path(sys.prefix) / 'share' / 'lakecover_bringup'
    try:
        from ament_index_python.packages import get_package_share_directory

        share = Path(get_package_share_directory('lakecover_bringup'))
    except (ImportError, LookupError, OSError):  # not a ROS environment, or not installed by colcon
        pass
    path = share / 'config' / 'jetyak.yaml'
    return path if path.is_file() else None


def settings(params_file: Path | None) -> tuple[dict[str, Any], float]:
    """The checked preflight options and the GPS driver's UERE (m) from a parameters file
    (sections it lacks keep their defaults)."""
    if params_file is None:
        return pf.options({}), validate(GPS_PARAMS, {})['uere']
    try:
        data = yaml.safe_load(params_file.read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise LakecoverError(f'cannot read parameters file {params_file}: {exc}') from exc
    if not isinstance(data, dict):
        raise LakecoverError(f'{params_file} is not a ROS 2 parameters file')

    def section(node: str) -> dict[str, Any]:
        return load_ros_params(params_file, node) if node in data or '/' + node in data else {}

    return pf.options(section(NODE_NAME)), validate(GPS_PARAMS, section('wit_gps_driver'))['uere']


def observe_bag(path: Path, uere: float) -> pf.Observations:
    """Observations of every preflight topic in a rosbag2 bag (receive times as the clock)."""
    obs = pf.Observations()
    for m in read_bag(path, TOPICS):
        observe(obs, m.topic, m.msg, m.stamp, uere)
    return obs


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0].split(': ', 1)[1])
    ap.add_argument('--bag', type=Path, metavar='DIR', help='judge a recorded rosbag2 bag instead of the live graph')
    ap.add_argument(
        '--params-file',
        type=Path,
        metavar='FILE',
        default=installed_config(),
        help='ROS 2 parameters file with a lakecover_preflight section (default: the installed jetyak.yaml)',
    )
    ap.add_argument('--duration', type=float, metavar='S', help='seconds to listen to the live graph')
    args = ap.parse_args(argv)
    opts, uere = settings(args.params_file)
    if args.duration is not None:
        opts = pf.options({**opts, 'duration': args.duration})
    if args.bag is not None:
        obs = observe_bag(args.bag, uere)
    else:
        from lakecover_bringup.live import listen

        obs = listen(opts['duration'], uere)
    checks = pf.run_checks(obs, opts)
    print(pf.report(checks))
    return 0 if pf.verdict(checks) == 'GO' else EXIT_NO_GO


def main(argv: Sequence[str] | None = None) -> None:
    sys.exit(cli.run(_main, argv, prog=PROG))


if __name__ == '__main__':
    main()
