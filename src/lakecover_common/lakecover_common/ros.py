"""rclpy glue shared by the nodes: parameter declaration from tables, QoS, the main loop.

Imports rclpy, so only the ``node`` modules import this (never a core or a CLI).
"""

from __future__ import annotations

import copy
import math
import re
import signal
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import rclpy
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
    qos_profile_sensor_data,
)
from rclpy.qos_overriding_options import QoSOverridingOptions

from lakecover_common.errors import LakecoverError
from lakecover_common.params import ParamSpec

LATCHED_QOS = QoSProfile(
    history=HistoryPolicy.KEEP_LAST,
    depth=1,
    reliability=ReliabilityPolicy.RELIABLE,
    durability=DurabilityPolicy.TRANSIENT_LOCAL,
)
SENSOR_QOS = qos_profile_sensor_data
DEFAULT_QOS = 10
TF_QOS = 100  # as tf2_ros's broadcaster


def _descriptor(spec: ParamSpec) -> ParameterDescriptor:
    text = spec.description
    if spec.choices:
        text += f' (one of: {", ".join(map(str, spec.choices))})'
    desc = ParameterDescriptor(name=spec.name, description=text)
    bounded = spec.low is not None and spec.high is not None
    if type(spec.default) is float and bounded:
        desc.floating_point_range = [
            FloatingPointRange(from_value=float(spec.low), to_value=float(spec.high), step=0.0)
        ]
    elif type(spec.default) is int and bounded and all(math.isfinite(v) for v in (spec.low, spec.high)):
        desc.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high), step=1)]
    if spec.low is not None or spec.high is not None:
        lo = '' if spec.low is None else f'{"(" if spec.open_low else "["}{spec.low}'
        hi = '' if spec.high is None else f'{spec.high}{")" if spec.open_high else "]"}'
        desc.additional_constraints = f'range {lo or "(-inf"}, {hi or "inf)"}'
    return desc


def declare(node: Node, specs: Sequence[ParamSpec]) -> dict[str, Any]:
    """Declare every parameter with its descriptor; return the checked values.

    A start-up value outside the descriptor's range or of the wrong type is a LakecoverError
    (one line: :func:`spin` logs it and exits with 2).

    Also installs an on-set callback that rejects values the table does not allow, so
    ``ros2 param set`` gets the same one-line reason the CLI prints.
    """
    by_name = {s.name: s for s in specs}
    for spec in specs:
        try:
            node.declare_parameter(spec.name, spec.default, _descriptor(spec))
        except (InvalidParameterValueException, InvalidParameterTypeException) as exc:
            raise LakecoverError(f'parameter {spec.name}: {exc}') from None

    def on_set(params: list[Any]) -> SetParametersResult:
        for p in params:
            spec = by_name.get(p.name)
            if spec is None:
                continue
            try:
                spec.check(p.value)
            except LakecoverError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)
    return {s.name: s.check(node.get_parameter(s.name).value) for s in specs}


def fixed_after_start(node: Node, what: str) -> None:
    """Refuse every parameter change from now on, with the reason "restart the <what> to change
    its parameters": for nodes that open a device or a bag with their parameters at start-up.

    Call it after the node's publishers and subscriptions are made: rclpy declares their
    ``qos_overrides`` parameters through the same on-set callbacks, so a refusal installed
    earlier makes start-up fail."""
    reason = f'restart the {what} to change its parameters'
    node.add_on_set_parameters_callback(lambda _params: SetParametersResult(successful=False, reason=reason))


def current(node: Node, specs: Sequence[ParamSpec]) -> dict[str, Any]:
    """The node's current values of the table's parameters."""
    return {s.name: node.get_parameter(s.name).value for s in specs}


DEPTH_LIMIT = 2**31 - 1  # the DDS history depth is an int32


def overridable_subscription(
    node: Node, msg_class: Any, topic: str, callback: Callable[[Any], None], qos: QoSProfile, **kwargs: Any
) -> Any:
    """A subscription whose history, depth and reliability the standard read-only parameters
    ``qos_overrides./<topic>.subscription.<policy>`` may override at start-up (reliable fixes,
    say, from a driver or a replay that offers them). ``qos`` itself is left as it is (rclpy
    writes the overrides into the profile it is given); a bad override is a LakecoverError."""
    return _overridable(
        node,
        topic,
        'subscription',
        lambda options: node.create_subscription(
            msg_class, topic, callback, copy.copy(qos), qos_overriding_options=options, **kwargs
        ),
    )


def overridable_publisher(node: Node, msg_class: Any, topic: str, qos: QoSProfile, **kwargs: Any) -> Any:
    """A publisher whose history, depth and reliability ``qos_overrides./<topic>.publisher.<policy>``
    may override at start-up, as overridable_subscription's: a sensor stream sent best effort
    by default can be offered reliable to a reader that needs every message."""
    return _overridable(
        node,
        topic,
        'publisher',
        lambda options: node.create_publisher(
            msg_class, topic, copy.copy(qos), qos_overriding_options=options, **kwargs
        ),
    )


def _overridable(node: Node, topic: str, entity: str, create: Callable[[QoSOverridingOptions], Any]) -> Any:
    """``create(options)`` with the default overridable policies, its errors made one LakecoverError
    naming the ``qos_overrides./<topic>.<entity>`` parameter."""
    prefix = f'qos_overrides.{node.resolve_topic_name(topic)}.{entity}'

    def check(got: QoSProfile) -> SetParametersResult:  # rcl refuses these with no reason, or a traceback
        for policy, kind in (('reliability', ReliabilityPolicy), ('history', HistoryPolicy)):
            if getattr(got, policy) == kind.UNKNOWN:
                names = ', '.join(m.lower() for m in kind.__members__ if m != 'UNKNOWN')
                raise LakecoverError(f'{prefix}.{policy} must be one of {names}, got unknown')
        least = 1 if got.history == HistoryPolicy.KEEP_LAST else 0
        if not least <= got.depth <= DEPTH_LIMIT:
            raise LakecoverError(f'{prefix}.depth must be in [{least}, {DEPTH_LIMIT}], got {got.depth}')
        return SetParametersResult(successful=True)

    try:
        return create(QoSOverridingOptions.with_default_policies(callback=check))
    except (InvalidParameterTypeException, InvalidParameterValueException) as exc:
        raise LakecoverError(f'{prefix}: {exc}') from None
    except RuntimeError as exc:  # rclpy's word for an override that names no policy value
        if 'QoS override' not in str(exc):
            raise
        raise LakecoverError(f'{prefix}: {exc}') from None


def optional_publisher(node: Node, backend: Any, msgtype: str, topic: str, qos: Any) -> Any:
    """An overridable publisher (overridable_publisher), or None with a warning when the interface
    package is not installed: for the outputs a node can run without (its main job needs only
    the standard messages)."""
    try:
        cls = backend.msg_class(msgtype)
    except LakecoverError as exc:
        node.get_logger().warning(f'{exc}: {topic} is not published')
        return None
    return overridable_publisher(node, cls, topic.lstrip('/'), qos)


@contextmanager
def unless_shut_down(node: Node) -> Iterator[None]:
    """Wrap publishing from a device thread: once rclpy's SIGINT/SIGTERM handler has shut the
    context down, a publish fails before the node gets to stop the thread; that failure is
    dropped (the node is on its way out), any other error is raised as usual."""
    try:
        yield
    except Exception:
        if node.context.ok():
            raise


def _shutting_down(within: float = 1.0) -> bool:
    """Whether rclpy's context goes down within ``within`` s: its SIGINT/SIGTERM handler wakes
    the executor first and shuts the context down just after, so an error raised in between
    is a shutdown, not a fault."""
    end = time.monotonic() + within
    while rclpy.ok():
        if time.monotonic() > end:
            return False
        time.sleep(0.01)
    return True


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
GRACE = 2.0  # s a callback still running after the first stop signal gets before it is interrupted


class _Interrupt:
    """Python's side of SIGINT and SIGTERM in a node's process, installed before ``rclpy.init``.

    rclpy's own handler (which chains to this one) wakes the executor and shuts the context
    down, so a spinning executor stops where rclpy checks for it. Python's default handler
    would also raise KeyboardInterrupt wherever the main thread happens to be: in a callback
    half done, or inside rclpy itself (a Task cut off in its ``__init__`` prints a traceback
    from its ``__del__``). So:

    - while the node is being made, a stop signal raises KeyboardInterrupt (nothing to finish);
    - while it spins, the first is left to rclpy; a callback that blocks the main thread for
      :data:`GRACE` s after it, or a second signal, gets a KeyboardInterrupt;
    - once the node is being destroyed, signals are only noted: a bag is closed, a state file
      written, to the end (a stuck teardown is what SIGKILL is for).
    """

    def __init__(self) -> None:
        self._phase = 'making'
        self._first = threading.Event()
        self._closed = threading.Event()
        self._lock = threading.Lock()  # the watchdog's signal is sent only while the phase is 'spinning'
        self._previous: dict[int, Any] = {}

    def install(self) -> None:
        """Become the Python handler of both signals (only the main thread may set handlers)."""
        if threading.current_thread() is threading.main_thread():
            self._previous = {sig: signal.signal(sig, self) for sig in STOP_SIGNALS}

    def spinning(self) -> None:
        self._phase = 'spinning'
        threading.Thread(target=self._watch, name='stop-grace', daemon=True).start()

    def closing(self) -> None:
        with self._lock:
            self._phase = 'closing'
        self._closed.set()
        self._first.set()  # the watchdog ends

    def restore(self) -> None:
        for sig, previous in self._previous.items():
            if previous is not None:
                signal.signal(sig, previous)

    def _watch(self) -> None:
        self._first.wait()
        if not self._closed.wait(GRACE):
            with self._lock:
                if self._phase == 'spinning':  # a second SIGINT, to the main thread: it wakes a blocking call too
                    signal.pthread_kill(threading.main_thread().ident, signal.SIGINT)

    def __call__(self, signum: int, frame: object) -> None:
        if self._phase == 'closing':
            return
        if self._phase == 'spinning' and not self._first.is_set():
            self._first.set()
            return
        raise KeyboardInterrupt


def spin(make_node: Callable[[], Node], name: str, args: list[str] | None = None, *, threads: int = 1) -> int:
    """Initialise rclpy, spin the node, shut down cleanly; the process exit code.

    0 after Ctrl-C, SIGTERM or an external shutdown (see :class:`_Interrupt` for when a signal
    stops what); 2 with one logged line when the node cannot start (bad ``--ros-args``, an
    invalid parameter, a missing interface package). The node is destroyed, and with it its
    threads stopped, before rclpy shuts down. With ``threads`` > 1 a multi-threaded executor
    runs callbacks of different callback groups side by side (a long service call does not
    hold up the subscriptions).
    """
    interrupt = _Interrupt()
    interrupt.install()
    node = None
    code = 0
    try:
        try:
            rclpy.init(args=args)
        except RuntimeError as exc:  # RCLError: --ros-args that rcl cannot parse, a params file it cannot read
            rclpy.logging.get_logger(name).fatal(re.sub(r', at \S+:\d+', '', str(exc).splitlines()[0]))
            return 2
        node = make_node()
        interrupt.spinning()
        try:
            if threads > 1:
                from rclpy.executors import MultiThreadedExecutor

                rclpy.spin(node, executor=MultiThreadedExecutor(num_threads=threads))
            else:
                rclpy.spin(node)
        finally:  # here, inside the try: the watchdog's signal, sent just before, is caught below
            interrupt.closing()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except RuntimeError:  # rclpy's RCLError and taking a message fail while a signal shuts it down
        if not _shutting_down():
            raise
    except LakecoverError as exc:
        rclpy.logging.get_logger(name).fatal(str(exc))
        code = 2
    finally:
        interrupt.closing()
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        interrupt.restore()
    return code
