"""Multi-process ROS 2 graph tests: each node as its own OS process, checked from the test.

* :func:`isolate_graph` gives the test session its own ``ROS_DOMAIN_ID`` on localhost, so
  test runs side by side on one machine never see each other's nodes.
* :func:`install_space` is the colcon install the node executables come from: ``$LAKECOVER_INSTALL``
  if set, else the workspace is built once per test session into a temporary folder.
* :class:`NodeProcess` starts ``install/<package>/lib/<package>/<executable>`` with ``--ros-args``,
  collects its output, and on leaving the ``with`` stops it with SIGINT and checks that it
  exited with 0, printed no traceback and left nothing running.
* :class:`Probe` is an rclpy node in the test process (its own context and executor) that
  subscribes, publishes, sets another node's parameters and calls services.

Imports rclpy lazily (only :class:`Probe` needs it in the test process).
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Mapping
from functools import cache
from pathlib import Path
from typing import Any

from lakecover_common.errors import LakecoverError
from lakecover_common.testing import status_levels

WORKSPACE_MARKER = Path('src') / 'lakecover_common' / 'package.xml'
FAILURE_SIGNS = ('Traceback (most recent call last)', 'Fatal Python error', 'Segmentation fault')


def isolate_graph() -> None:
    """A ROS domain of this test session's own (unless one is set), discovery on localhost only."""
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.SystemRandom().randint(1, 100)))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('ROS_PYTHON_CHECK_FIELDS', '1')
    os.environ.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')


def workspace() -> Path:
    """The colcon workspace holding these sources: ``$LAKECOVER_WORKSPACE`` or found from the cwd."""
    if 'LAKECOVER_WORKSPACE' in os.environ:
        return Path(os.environ['LAKECOVER_WORKSPACE'])
    here = Path.cwd().resolve()
    for d in (here, *here.parents):
        if (d / WORKSPACE_MARKER).is_file():
            return d
    raise LakecoverError(f'no lakecover workspace (a folder with {WORKSPACE_MARKER}) above {here}')


@cache
def install_space() -> Path:
    """The colcon install to run nodes from, built once per session unless ``$LAKECOVER_INSTALL`` names one."""
    if 'LAKECOVER_INSTALL' in os.environ:
        return Path(os.environ['LAKECOVER_INSTALL'])
    ws = workspace()
    base = Path(tempfile.mkdtemp(prefix='lakecover-colcon-'))
    cmd = [
        sys.executable, '-m', 'colcon', '--log-base', str(base / 'log'), 'build',
        '--base-paths', str(ws / 'src'), '--build-base', str(base / 'build'), '--install-base', str(base / 'install'),
    ]  # fmt: skip
    # built by the interpreter's own packages: a PYTHONPATH overlay (e.g. other numpy versions to
    # test with) is for the nodes, not for colcon and setuptools
    env = {k: v for k, v in os.environ.items() if k != 'PYTHONPATH'}
    done = subprocess.run(cmd, cwd=base, env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise LakecoverError(f'colcon build failed:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}')
    return base / 'install'


def node_environment(install: Path, extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """This process's environment, updated with ``extra``, with the install's packages first on
    the Python and ament paths."""
    env = {**os.environ, **(extra or {})}
    site = f'python{sys.version_info.major}.{sys.version_info.minor}'
    pkgs = sorted(p for p in install.iterdir() if (p / 'share').is_dir())
    paths = [str(p / 'lib' / site / 'site-packages') for p in pkgs]
    env['PYTHONPATH'] = os.pathsep.join([*paths, *filter(None, [env.get('PYTHONPATH')])])
    env['AMENT_PREFIX_PATH'] = os.pathsep.join([*map(str, pkgs), *filter(None, [env.get('AMENT_PREFIX_PATH')])])
    env['PYTHONUNBUFFERED'] = '1'
    env['RCUTILS_LOGGING_BUFFERED_STREAM'] = '0'  # log lines reach the test as they are written
    return env


def _ros_value(value: object) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):
        return f"'{value}'" if value == '' or value.lower() in ('true', 'false') else value
    return repr(value)


class NodeProcess:
    """An installed node executable running as its own process; see the module docstring."""

    def __init__(
        self,
        package: str,
        executable: str,
        *,
        params: Mapping[str, object] | None = None,
        params_file: str | os.PathLike[str] | None = None,
        remap: Mapping[str, str] | None = None,
        env: Mapping[str, str] | None = None,
    ) -> None:
        self.executable = install_space() / package / 'lib' / package / executable
        if not self.executable.is_file():
            raise LakecoverError(f'{self.executable} is not installed')
        ros_args = ['--ros-args']
        if params_file is not None:
            ros_args += ['--params-file', str(params_file)]
        for name, value in (params or {}).items():
            ros_args += ['-p', f'{name}:={_ros_value(value)}']
        for old, new in (remap or {}).items():
            ros_args += ['-r', f'{old}:={new}']
        self.argv = [str(self.executable), *ros_args]
        self.env = node_environment(install_space(), env)
        self._chunks: list[str] = []
        self._proc: subprocess.Popen[str] | None = None
        self._pump: threading.Thread | None = None
        self.returncode: int | None = None

    def start(self) -> NodeProcess:
        self._proc = subprocess.Popen(
            self.argv,
            env=self.env,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            text=True,
            start_new_session=True,  # its own process group: nothing it starts outlives it unseen
        )
        self._pump = threading.Thread(target=self._read, args=(self._proc,), daemon=True)
        self._pump.start()
        return self

    def _read(self, proc: subprocess.Popen[str]) -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            self._chunks.append(line)

    @property
    def output(self) -> str:
        """Everything the process printed so far (stdout and stderr)."""
        return ''.join(self._chunks)

    @property
    def running(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    @property
    def pid(self) -> int:
        assert self._proc is not None, 'not started'
        return self._proc.pid

    def wait_for_output(self, text: str, timeout: float = 20.0) -> bool:
        """Whether ``text`` appears in the output within ``timeout`` s."""
        end = time.monotonic() + timeout
        while text not in self.output and time.monotonic() < end and self.running:
            time.sleep(0.05)
        return text in self.output

    def wait(self, timeout: float = 15.0) -> int | None:
        """Wait up to ``timeout`` s for the process to exit by itself; its exit code (None if running)."""
        assert self._proc is not None, 'not started'
        try:
            self._proc.wait(timeout)
        except subprocess.TimeoutExpired:
            return None
        if self._pump is not None:
            self._pump.join(5)
        self.returncode = self._proc.returncode
        return self.returncode

    def stop(self, sig: int = signal.SIGINT, timeout: float = 15.0) -> int:
        """Send ``sig``, wait for the exit (killing the group after ``timeout`` s); the exit code."""
        assert self._proc is not None, 'not started'
        if self._proc.poll() is None:
            self._proc.send_signal(sig)
            try:
                self._proc.wait(timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self._proc.pid, signal.SIGKILL)
                self._proc.wait(5)
        if self._pump is not None:
            self._pump.join(5)
        self.returncode = self._proc.returncode
        return self.returncode

    def leftovers(self) -> bool:
        """Whether any process of the node's group is still alive after it exited."""
        assert self._proc is not None, 'not started'
        try:
            os.killpg(self._proc.pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        os.killpg(self._proc.pid, signal.SIGKILL)
        return True

    def check_clean_exit(self, code: int = 0) -> None:
        """Raise AssertionError unless the process exited with ``code``, printed no traceback and left nothing."""
        tail = self.output[-4000:]
        assert self.returncode == code, f'{self.executable.name} exited with {self.returncode}:\n{tail}'
        bad = [s for s in FAILURE_SIGNS if s in self.output]
        assert not bad, f'{self.executable.name} printed {bad}:\n{tail}'
        assert not self.leftovers(), f'{self.executable.name} left processes running'

    def __enter__(self) -> NodeProcess:
        return self.start()

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        already = self.returncode is not None
        self.stop()
        if exc_type is None and not already:
            self.check_clean_exit()


class Probe:
    """An rclpy node in the test process, with its own context and executor."""

    def __init__(self, name: str = 'probe') -> None:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        self._rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._param_clients: dict[str, Any] = {}

    def subscribe(self, topic: str, msg_class: Any, qos: Any) -> list[Any]:
        """A list the messages on ``topic`` are appended to as they arrive (while spinning)."""
        got: list[Any] = []
        self.node.create_subscription(msg_class, topic, got.append, qos)
        return got

    def publisher(self, topic: str, msg_class: Any, qos: Any) -> Any:
        return self.node.create_publisher(msg_class, topic, qos)

    def spin_until(self, condition: Callable[[], object], timeout: float = 20.0) -> bool:
        """Spin until ``condition`` holds or ``timeout`` s pass; whether it held."""
        end = time.monotonic() + timeout
        while not condition() and time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)
        return bool(condition())

    def spin_for(self, seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.05)

    def _wait(self, future: Any, timeout: float, what: str) -> Any:
        if not self.spin_until(future.done, timeout):
            raise AssertionError(f'{what}: no answer within {timeout} s')
        return future.result()

    def set_parameters(self, node_name: str, values: Mapping[str, object], timeout: float = 10.0) -> list[Any]:
        """Set parameters of another node through its parameter service; one SetParametersResult each."""
        from rclpy.parameter import Parameter
        from rclpy.parameter_client import AsyncParameterClient

        if node_name not in self._param_clients:  # kept: they go with the probe's node
            self._param_clients[node_name] = AsyncParameterClient(self.node, node_name)
        client = self._param_clients[node_name]
        if not client.wait_for_services(timeout):
            raise AssertionError(f'no parameter services of {node_name} within {timeout} s')
        future = client.set_parameters([Parameter(k, value=v) for k, v in values.items()])
        return list(self._wait(future, timeout, f'setting parameters of {node_name}').results)

    def call(self, srv_class: Any, service: str, request: Any, timeout: float = 10.0) -> Any:
        """Call a service and return its response."""
        client = self.node.create_client(srv_class, service)
        try:
            end = time.monotonic() + timeout
            while not client.service_is_ready() and time.monotonic() < end:
                self.executor.spin_once(timeout_sec=0.05)
            if not client.service_is_ready():
                raise AssertionError(f'service {service} not available within {timeout} s')
            return self._wait(client.call_async(request), timeout, f'calling {service}')
        finally:
            self.node.destroy_client(client)

    def close(self) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        self._rclpy.try_shutdown(context=self.context)

    def __enter__(self) -> Probe:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def check_unplug_and_replug(
    probe: Probe, node: NodeProcess, device: Any, received: list[Any], diagnostics: list[Any], name: str
) -> None:
    """A driver's device (with ``plug()``/``unplug()``) vanishes: its diagnostics (status names
    starting with ``name``) turn ERROR and the node stays up; it comes back at the same path and
    ``received`` grows again."""
    device.unplug()
    diagnostics.clear()
    error = b'\x02'
    assert probe.spin_until(lambda: error in status_levels(diagnostics, name)), f'loss not reported:\n{node.output}'
    assert node.running, node.output
    device.plug()
    n = len(received)
    assert probe.spin_until(lambda: len(received) >= n + 5), f'data did not resume:\n{node.output}'
