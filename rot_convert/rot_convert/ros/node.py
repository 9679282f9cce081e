"""
The rot_convert converter node: rotation topics in, every other representation out, a service.

Topics are private (``~/in/<name>``, ``~/out/<name>``); see docs/node.md for the tables. Data flows
one way: message -> tuple (:mod:`rot_convert.ros.messages`) -> core (``to_quaternion`` once per
message, ``from_quaternion`` once per enabled output) -> tuple -> message. The node does no
rotation math of its own.

Design notes:

- The effective parameters live in one immutable :class:`Plan` (the validated
  :class:`~rot_convert.ros.settings.Settings` plus prebuilt conversion callables per input and
  output), replaced as a whole when a parameter changes; a message callback reads it once, so every
  message is converted with one consistent parameter set.
- Nothing a message contains can raise out of a callback: bad messages are counted and reported
  with a throttled warning on a per-topic child logger (so one noisy topic does not hide
  another); the hot path itself never logs.
- QoS: subscriptions best effort, publishers reliable, depth 10, each overridable per topic with
  ``qos_overrides.<topic>.{subscription,publisher}.{reliability,durability,history,depth}``.
"""

from dataclasses import dataclass
import math
import os
import sys
from types import MappingProxyType

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import ParameterDescriptor, ParameterType, SetParametersResult
import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import (
    DurabilityPolicy,
    HistoryPolicy,
    QoSProfile,
    ReliabilityPolicy,
)
from rclpy.qos_overriding_options import QoSOverridingOptions, QoSPolicyKind
from rclpy.task import Future

from rot_convert import ConversionError, convert, from_quaternion, is_gimbal_lock, to_quaternion
from rot_convert.ros.messages import (
    EXTRACTORS,
    INPUT_REPRESENTATIONS,
    INPUT_TYPES,
    OUTPUT_REPRESENTATIONS,
    OUTPUT_TYPES,
    WRITERS,
    MessageError,
    fill_quaternion,
)
from rot_convert.ros.settings import (
    DEFAULTS,
    INPUTS,
    OUTPUTS,
    READ_ONLY,
    Settings,
    SettingsError,
    accepted_conventions,
    check_convention,
    check_degrees,
)
from rot_convert_interfaces.srv import ConvertRotation

NODE_NAME = 'rot_convert'

#: Depth of every topic's queue (history KEEP_LAST).
QUEUE_DEPTH = 10

def subscription_qos():
    """
    Return a new default subscription profile: best effort, volatile, keep last 10.

    Best effort matches any publisher (sensor drivers often publish so). A new object per entity:
    rclpy applies QoS overrides by mutating the profile it is given.

    """
    return QoSProfile(depth=QUEUE_DEPTH, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)


def publisher_qos():
    """Return a new default publisher profile: reliable (matches any subscriber), volatile."""
    return QoSProfile(depth=QUEUE_DEPTH, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


#: Policies a user may override per topic (rclpy's defaults plus durability).
QOS_OVERRIDE_POLICIES = (QoSPolicyKind.HISTORY, QoSPolicyKind.DEPTH,
                         QoSPolicyKind.RELIABILITY, QoSPolicyKind.DURABILITY)

#: Seconds between two warnings of one kind on one topic.
WARN_PERIOD = 1.0

#: Seconds between two /diagnostics reports.
DIAGNOSTICS_PERIOD = 1.0

#: A quaternion input whose norm is off 1 by more than this gets a warning (tf2 does the same).
QUATERNION_NORM_TOLERANCE = 1e-3

#: Executors main() can run the node with: the value of ROT_CONVERT_EXECUTOR or main(executor=).
EXECUTORS = ('single', 'events')

_isfinite = math.isfinite
_hypot = math.hypot


class StartupError(RuntimeError):
    """The node cannot start with the given parameters; the message says why."""


def _descriptor(description, param_type, *, read_only=False, constraints=''):
    return ParameterDescriptor(description=description, type=param_type, read_only=read_only,
                               additional_constraints=constraints)


def _parameter_descriptors():
    inputs, outputs = ', '.join(INPUTS), ', '.join(OUTPUTS)
    restart = ' Read-only: a change needs a restart of the node.'
    return {
        'euler_convention': _descriptor(
            'Euler convention of ~/in/euler, ~/out/euler and of service requests that leave '
            'their convention empty; angles are in the order the convention names them. '
            'sxyz (default) is ROS roll, pitch, yaw (REP 103).',
            ParameterType.PARAMETER_STRING,
            constraints=f'one of: {accepted_conventions()}'),
        'degrees': _descriptor(
            'Angles of ~/in/euler, ~/out/euler, ~/in/rotation_vector and ~/out/rotation_vector '
            'in degrees instead of radians.',
            ParameterType.PARAMETER_BOOL),
        'inputs': _descriptor(
            'Input topics ~/in/<name> to subscribe to.' + restart,
            ParameterType.PARAMETER_STRING_ARRAY, read_only=True,
            constraints=f'names from: {inputs}'),
        'outputs': _descriptor(
            'Output topics ~/out/<name> to publish on.' + restart,
            ParameterType.PARAMETER_STRING_ARRAY, read_only=True,
            constraints=f'names from: {outputs}'),
    }


def _identity(q):
    return q


@dataclass(frozen=True, slots=True)
class Plan:
    """
    The immutable conversion plan built from one :class:`Settings`.

    ``to_q[input]`` maps the input's values to the canonical unit quaternion; ``outputs`` is a
    tuple of ``(name, publisher, message, from_q, write, counts)`` rows, ``from_q`` mapping the
    quaternion to the output's values. All callables close over the settings, so nothing is
    parsed per message. A parameter change builds a new plan and swaps it in as a whole.

    """

    settings: Settings
    to_q: dict
    outputs: tuple

    @classmethod
    def build(cls, settings, outputs):
        """Build the plan; `outputs` rows are (name, publisher, msg, write, counts)."""
        conv, deg = settings.euler_convention, settings.degrees
        to_q = {name: _to_q(INPUT_REPRESENTATIONS[name], conv, deg) for name in settings.inputs}
        rows = tuple(
            (name, publisher, msg, _from_q(OUTPUT_REPRESENTATIONS[name], conv, deg), write, counts)
            for name, publisher, msg, write, counts in outputs)
        return cls(settings, MappingProxyType(to_q), rows)


def _to_q(rep, conv, deg):
    if rep == 'euler':
        return lambda values: to_quaternion(values, 'euler', convention=conv, degrees=deg)
    if rep == 'rotation_vector':
        return lambda values: to_quaternion(values, 'rotation_vector', degrees=deg)
    return lambda values: to_quaternion(values, rep)


def _from_q(rep, conv, deg):
    if rep == 'quaternion':
        return _identity  # to_quaternion already returns the canonical unit quaternion
    if rep == 'euler':
        return lambda q: from_quaternion(q, 'euler', convention=conv, degrees=deg)
    if rep == 'rotation_vector':
        return lambda q: from_quaternion(q, 'rotation_vector', degrees=deg)
    return lambda q: from_quaternion(q, rep)


class ConverterNode(Node):
    """Converts rotations between representations on topics and through the ~/convert service."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        try:
            settings = self._declare_parameters()
            self._setup(settings)
        except Exception:
            self.destroy_node()
            raise

    # -- start-up -------------------------------------------------------------------------------

    def _declare_parameters(self):
        """Declare the parameters with descriptors; return validated settings or StartupError."""
        values = {}
        for name, descriptor in _parameter_descriptors().items():
            try:
                values[name] = self.declare_parameter(name, DEFAULTS[name], descriptor).value
            except ParameterException as exc:
                raise StartupError(self._startup_reason(name, exc)) from None
        try:
            return Settings.from_values(values)
        except SettingsError as exc:
            raise StartupError(f'invalid start-up {exc}') from None

    @staticmethod
    def _startup_reason(name, exc):
        accepted = {
            'euler_convention': f'a string, one of: {accepted_conventions()}',
            'degrees': 'true or false',
            'inputs': f'a list of names from: {", ".join(INPUTS)}',
            'outputs': f'a list of names from: {", ".join(OUTPUTS)}',
        }[name]
        detail = exc.args[0] if exc.args else exc
        return f'invalid start-up parameter {name!r} ({detail}); accepted: {accepted}'

    def _setup(self, settings):
        logger = self.get_logger()
        self._input_counts = {name: [0, 0, 0] for name in settings.inputs}  # recv, conv, rej
        self._output_counts = {name: [0, 0] for name in settings.outputs}  # published, skipped
        self._reported = (0, 0)
        self._input_loggers = {n: logger.get_child(f'in.{n}') for n in settings.inputs}
        self._output_loggers = {n: logger.get_child(f'out.{n}') for n in settings.outputs}
        self._service_logger = logger.get_child('convert')

        # Publishers first, subscriptions last: no message arrives before it can be answered.
        self._diagnostics = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        outputs = []
        for name in settings.outputs:
            publisher = self._create('publisher', OUTPUT_TYPES[name], f'~/out/{name}')
            outputs.append((name, publisher, OUTPUT_TYPES[name](), WRITERS[name],
                            self._output_counts[name]))
        self._output_rows = tuple(outputs)
        self._plan = Plan.build(settings, self._output_rows)
        self.create_service(ConvertRotation, '~/convert', self._on_convert)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._after_set_parameters)
        self._subscriptions_by_input = {}
        for name in settings.inputs:
            self._subscriptions_by_input[name] = self._create(
                'subscription', INPUT_TYPES[name], f'~/in/{name}', self._make_callback(name))
        self.create_timer(DIAGNOSTICS_PERIOD, self._publish_diagnostics)
        logger.info(
            f'converting {", ".join(settings.inputs) or "no inputs"} -> '
            f'{", ".join(settings.outputs) or "no outputs"} '
            f'(euler_convention {settings.euler_convention}, degrees {settings.degrees}); '
            f'service {self.resolve_service_name("~/convert")}')

    def _create(self, kind, msg_type, topic, callback=None):
        """Create a publisher or subscription with overridable QoS; StartupError on bad QoS."""
        options = QoSOverridingOptions(QOS_OVERRIDE_POLICIES)
        try:
            if kind == 'publisher':
                return self.create_publisher(msg_type, topic, publisher_qos(),
                                             qos_overriding_options=options)
            return self.create_subscription(msg_type, topic, callback, subscription_qos(),
                                            qos_overriding_options=options)
        except (ParameterException, RuntimeError, ValueError) as exc:
            resolved = self.resolve_topic_name(topic)
            raise StartupError(
                f'invalid QoS override for {kind} {resolved} ({exc}); accepted: reliability '
                'reliable|best_effort, durability volatile|transient_local, history '
                'keep_last|keep_all, depth a non-negative integer') from None

    # -- the hot path ---------------------------------------------------------------------------

    def _make_callback(self, name):
        """Build the subscription callback of input `name` (closure: no per-message lookups)."""
        extract = EXTRACTORS[name]
        counts = self._input_counts[name]
        logger = self._input_loggers[name]
        topic = self.resolve_topic_name(f'~/in/{name}')
        check_norm = INPUT_REPRESENTATIONS[name] == 'quaternion'
        output_loggers = self._output_loggers
        node = self

        def on_message(msg):
            counts[0] += 1
            plan = node._plan  # one consistent parameter set for this whole message
            try:
                values, position = extract(msg)
                q = plan.to_q[name](values)
                if position is not None and not (
                        _isfinite(position[0]) and _isfinite(position[1])
                        and _isfinite(position[2])):
                    raise MessageError(f'position is not finite: {position}')
            except (ConversionError, MessageError) as exc:
                counts[2] += 1
                logger.warning(f'{topic}: message rejected, nothing published: {exc}',
                               throttle_duration_sec=WARN_PERIOD)
                return
            except Exception as exc:  # noqa: BLE001 - no message may crash the node
                counts[2] += 1
                logger.error(f'{topic}: message rejected, unexpected {exc!r}',
                             throttle_duration_sec=WARN_PERIOD)
                return
            counts[1] += 1
            if check_norm and abs(_hypot(*values) - 1.0) > QUATERNION_NORM_TOLERANCE:
                logger.warning(f'{topic}: quaternion norm {_hypot(*values):.6g} is not 1 '
                               f'(tolerance {QUATERNION_NORM_TOLERANCE:g}); normalised',
                               throttle_duration_sec=WARN_PERIOD)
            header = msg.header
            for out_name, publisher, out, from_q, write, out_counts in plan.outputs:
                try:
                    write(out, from_q(q), position)
                    out.header = header
                    publisher.publish(out)
                except ConversionError as exc:
                    out_counts[1] += 1
                    output_loggers[out_name].warning(
                        f'~/out/{out_name} skipped for a message from {topic}: {exc}',
                        throttle_duration_sec=WARN_PERIOD)
                    continue
                except Exception as exc:  # noqa: BLE001
                    out_counts[1] += 1
                    output_loggers[out_name].error(
                        f'~/out/{out_name} skipped for a message from {topic}: unexpected '
                        f'{exc!r}', throttle_duration_sec=WARN_PERIOD)
                    continue
                out_counts[0] += 1

        return on_message

    # -- parameters -----------------------------------------------------------------------------

    def _on_set_parameters(self, parameters):
        """Validate a parameter change; reject it with a reason naming the accepted values."""
        for parameter in parameters:
            try:
                if parameter.name == 'euler_convention':
                    check_convention(parameter.value)
                elif parameter.name == 'degrees':
                    check_degrees(parameter.value)
                elif parameter.name in READ_ONLY:
                    return SetParametersResult(
                        successful=False,
                        reason=f'parameter {parameter.name!r} is read-only: restart the node '
                               'to change it')
            except SettingsError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _after_set_parameters(self, parameters):
        """Swap in a new plan built from the parameters as they now are."""
        if not any(p.name in ('euler_convention', 'degrees') for p in parameters):
            return
        try:
            settings = Settings.from_values(
                {name: self.get_parameter(name).value for name in DEFAULTS})
        except SettingsError as exc:  # cannot happen: validated before
            self.get_logger().error(f'parameters not applied: {exc}')
            return
        self._plan = Plan.build(settings, self._output_rows)
        self.get_logger().info(f'euler_convention {settings.euler_convention}, '
                               f'degrees {settings.degrees}')

    @property
    def settings(self):
        """Return the settings in effect."""
        return self._plan.settings

    # -- the service ----------------------------------------------------------------------------

    def _on_convert(self, request, response):
        """Answer ~/convert: a thin wrapper over the core; never raises."""
        settings = self._plan.settings
        try:
            values = list(request.values)
            from_repr = request.from_representation
            to_repr = request.to_representation
            from_conv = request.from_convention or settings.euler_convention
            to_conv = request.to_convention or settings.euler_convention
            degrees = bool(request.degrees)
            out = convert(values, from_repr, to_repr, from_convention=from_conv,
                          to_convention=to_conv, degrees=degrees)
            q = to_quaternion(values, from_repr, convention=from_conv, degrees=degrees)
            lock = to_repr == 'euler' and bool(is_gimbal_lock(out, to_conv, degrees=degrees))
        except ConversionError as exc:
            response.success = False
            response.message = str(exc)
            return response
        except Exception as exc:  # noqa: BLE001 - the service must keep serving
            self._service_logger.error(f'unexpected error converting {request}: {exc!r}')
            response.success = False
            response.message = f'internal error: {exc!r}'
            return response
        response.values = [float(v) for v in out]
        fill_quaternion(response.quaternion, q)
        response.gimbal_lock = lock
        response.success = True
        if lock:
            response.message = (
                f'gimbal lock: the middle angle of {to_conv} is at its lock, so only the sum or '
                'difference of the first and third angles is determined')
        return response

    # -- diagnostics ----------------------------------------------------------------------------

    def _publish_diagnostics(self):
        values = []
        rejected = skipped = 0
        for name, (received, converted, rej) in self._input_counts.items():
            values += [KeyValue(key=f'in/{name} received', value=str(received)),
                       KeyValue(key=f'in/{name} converted', value=str(converted)),
                       KeyValue(key=f'in/{name} rejected', value=str(rej))]
            rejected += rej
        for name, (published, skip) in self._output_counts.items():
            values += [KeyValue(key=f'out/{name} published', value=str(published)),
                       KeyValue(key=f'out/{name} skipped', value=str(skip))]
            skipped += skip
        settings = self._plan.settings
        values += [KeyValue(key='euler_convention', value=settings.euler_convention),
                   KeyValue(key='degrees', value=str(settings.degrees).lower())]
        new_rejected = rejected - self._reported[0]
        new_skipped = skipped - self._reported[1]
        self._reported = (rejected, skipped)
        if new_rejected or new_skipped:
            level = DiagnosticStatus.WARN
            message = (f'{new_rejected} message(s) rejected, {new_skipped} output(s) skipped '
                       f'in the last {DIAGNOSTICS_PERIOD:g} s')
        else:
            level, message = DiagnosticStatus.OK, 'converting'
        status = DiagnosticStatus(level=level, name=f'{self.get_name()}: converter',
                                  hardware_id=self.get_fully_qualified_name(), message=message,
                                  values=values)
        array = DiagnosticArray(status=[status])
        array.header.stamp = self.get_clock().now().to_msg()
        self._diagnostics.publish(array)


def _spin_in_slices(executor, context):
    """
    Spin `executor` until `context` shuts down, in bounded slices.

    rclpy's experimental EventsExecutor (rclpy 7.1 here) never runs a callback in ``spin()`` or
    in ``spin_until_future_complete()`` without a timeout; with a timeout it works, and the
    dispatch stays in C++ between slices.

    """
    never = Future()
    while context.ok():
        executor.spin_until_future_complete(never, timeout_sec=1.0)


def _make_executor(executor, context):
    """
    Return (executor, spin) for a name in EXECUTORS, an executor class or a factory.

    ``spin()`` runs the executor until the context shuts down.

    """
    if executor is None:
        executor = os.environ.get('ROT_CONVERT_EXECUTOR', '') or 'events'
    if callable(executor):
        instance = executor()
        return instance, instance.spin
    if executor == 'single':
        instance = SingleThreadedExecutor(context=context)
        return instance, instance.spin
    if executor == 'events':
        from rclpy.experimental import EventsExecutor
        instance = EventsExecutor(context=context)
        return instance, lambda: _spin_in_slices(instance, context)
    raise StartupError(f'unknown executor {executor!r} (ROT_CONVERT_EXECUTOR); accepted: '
                       f'{", ".join(EXECUTORS)}')


def main(args=None, *, executor=None):
    """
    Run the converter node until SIGINT or SIGTERM.

    ``executor`` is 'events' (rclpy's experimental EventsExecutor, the default: in the speed
    benchmark it has a third of the default executor's latency and 1.75x its loss-free rate),
    'single' (rclpy's SingleThreadedExecutor), an executor class or a factory; None reads the
    environment variable ROT_CONVERT_EXECUTOR. Returns the exit code: 0 on a clean stop, 2 when
    the node cannot start (the reason is logged).

    """
    rclpy.init(args=args)
    context = rclpy.get_default_context()
    node = None
    spinner = None
    try:
        spinner, spin = _make_executor(executor, context)
        node = ConverterNode()
        spinner.add_node(node)
        spin()
    except StartupError as exc:
        rclpy.logging.get_logger(NODE_NAME).fatal(str(exc))
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if context.ok():
            raise
        # SIGINT/SIGTERM shut the context down while rclpy was between its own checks (during
        # set-up, or building the executor's wait set: "RCLError: failed to initialize wait
        # set: the given context is not valid"): still a clean stop.
    finally:
        if spinner is not None:
            spinner.shutdown(timeout_sec=0.5)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
