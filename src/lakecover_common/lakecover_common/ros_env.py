"""Find the interface packages PyPI lacks (can_msgs, radar_msgs, tf2_msgs) in a venv with the ROS 2 wheels.

``scripts/build_ros_interfaces.sh`` builds them from :func:`lakecover_common.types.built_interface_definitions`
into ``<venv>/ros-interfaces``. Their libraries find each other by RPATH, so a process needs only
their site-packages on its Python path (no LD_LIBRARY_PATH), even when added after it started.
Where ROS 2 itself provides the packages, nothing is added.
"""

from __future__ import annotations

import importlib.util
import os
import sys
from collections.abc import Mapping
from pathlib import Path

from lakecover_common.errors import LakecoverError
from lakecover_common.types import built_interface_definitions

BUILD_SCRIPT = 'scripts/build_ros_interfaces.sh'
PACKAGES: tuple[str, ...] = tuple(sorted({name.split('/', 1)[0] for name in built_interface_definitions()}))


def interfaces_prefix() -> Path:
    """The install prefix the build script writes: ``ros-interfaces`` inside this interpreter's venv."""
    return Path(sys.prefix) / 'ros-interfaces'


def interfaces_site_packages(prefix: Path | None = None) -> Path:
    """The prefix's Python folder (``lib/pythonX.Y/site-packages``, as ament_cmake_python installs)."""
    version = f'python{sys.version_info.major}.{sys.version_info.minor}'
    return (prefix or interfaces_prefix()) / 'lib' / version / 'site-packages'


def _built(prefix: Path) -> bool:
    site = interfaces_site_packages(prefix)
    return (prefix / 'stamp').is_file() and all((site / name / 'msg').is_dir() for name in PACKAGES)


def _provided_elsewhere() -> bool:
    return all(importlib.util.find_spec(name) is not None for name in PACKAGES)


def ros_interfaces_env(environ: Mapping[str, str] | None = None) -> dict[str, str]:
    """The variables a child process needs to import :data:`PACKAGES`, prepended to ``environ``'s.

    Returns only the changed variables (PYTHONPATH, AMENT_PREFIX_PATH); empty where the packages
    are importable without the built prefix (a ROS 2 install). Raises :class:`LakecoverError`
    naming :data:`BUILD_SCRIPT` when they are neither built nor installed.
    """
    environ = os.environ if environ is None else environ
    prefix = interfaces_prefix()
    if not _built(prefix):
        if _provided_elsewhere():
            return {}
        raise LakecoverError(f'{", ".join(PACKAGES)} not found: run `bash {BUILD_SCRIPT}` (builds them into {prefix})')

    def prepend(name: str, *paths: Path) -> str:
        first = [str(path) for path in paths]
        rest = [part for part in environ.get(name, '').split(os.pathsep) if part and part not in first]
        return os.pathsep.join([*first, *rest])

    return {
        'PYTHONPATH': prepend('PYTHONPATH', interfaces_site_packages(prefix)),
        'AMENT_PREFIX_PATH': prepend('AMENT_PREFIX_PATH', prefix, Path(sys.prefix)),
    }


def use_ros_interfaces() -> None:
    """Make :data:`PACKAGES` importable here and in child processes (``sys.path`` and ``os.environ``)."""
    additions = ros_interfaces_env()
    os.environ.update(additions)
    if additions:
        site = str(interfaces_site_packages())
        if site not in sys.path:
            sys.path.insert(0, site)
        importlib.invalidate_caches()
