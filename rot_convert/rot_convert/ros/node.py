"""
The rot_convert converter node: rotation topics in, every other representation out, a service.

Data flows one way: message -> tuple (:mod:`~rot_convert.ros.messages`, with the field checks)
-> core (``to_quaternion`` once per message, ``from_quaternion`` once per enabled output) ->
tuple -> message; with the ``continuous`` parameter, the outputs of each input topic go through
its own :class:`~rot_convert.ros.plan.Stream`. The node does no rotation math of its own. The
other concerns live in their modules: the topic table (:mod:`~rot_convert.ros.topics`), QoS
(:mod:`~rot_convert.ros.qos`), parameters and their validation
(:mod:`~rot_convert.ros.parameters`), the conversion plan (:mod:`~rot_convert.ros.plan`),
``/diagnostics`` (:mod:`~rot_convert.ros.diagnostics`), the service
(:mod:`~rot_convert.ros.service`), executors (:mod:`~rot_convert.ros.executors`) and the
process's start and clean stop (:mod:`~rot_convert.ros.lifecycle`).

Nothing a message contains raises out of a callback: a bad message is counted, its reason kept
for ``/diagnostics``, and reported by a throttled warning on a per-topic child logger that costs
nothing while suppressed (:mod:`~rot_convert.ros.throttle`).

"""

import sys

from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import SetParametersResult
from rclpy.exceptions import ParameterException
from rclpy.node import Node

from rot_convert import ConversionError
from rot_convert.ros import qos, remaps
from rot_convert.ros.diagnostics import InputStats, OutputStats, PERIOD, Reporter
from rot_convert.ros.lifecycle import run, StartupError
from rot_convert.ros.messages import MessageError, QUATERNION_NORM_TOLERANCE
from rot_convert.ros.parameters import (
    check_change,
    DEFAULTS,
    PARAMETERS,
    RUNTIME,
    Settings,
    SettingsError,
    startup_reason,
)
from rot_convert.ros.plan import Output, Plan
from rot_convert.ros.service import answer
from rot_convert.ros.throttle import Throttle
from rot_convert.ros.topics import DIAGNOSTICS, INPUT, OUTPUT, SERVICE
from rot_convert_interfaces.srv import ConvertRotation

NODE_NAME = 'rot_convert'

#: Seconds between two warnings of one kind on one topic.
WARN_PERIOD = 1.0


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
        for parameter in PARAMETERS:
            try:
                values[parameter.name] = self.declare_parameter(
                    parameter.name, parameter.default, parameter.descriptor()).value
            except ParameterException as exc:
                raise StartupError(startup_reason(parameter.name, exc)) from None
        try:
            return Settings.from_values(values)
        except SettingsError as exc:
            raise StartupError(f'invalid start-up {exc}') from None

    def _setup(self, settings):
        logger = self.get_logger()
        self._service_logger = logger.get_child('convert')
        self._input_stats = {}
        self._input_warn = {}
        self._norm_warn = {}
        for name in settings.inputs:
            child = logger.get_child(f'in.{name}')
            self._input_stats[name] = InputStats(self.resolve_topic_name(INPUT[name].relative))
            self._input_warn[name] = Throttle(child, WARN_PERIOD)
            self._norm_warn[name] = Throttle(child, WARN_PERIOD)

        # Publishers first, subscriptions last: no message arrives before it can be answered.
        self._diagnostics = self.create_publisher(DiagnosticArray, DIAGNOSTICS, qos.QUEUE_DEPTH)
        outputs = []
        for name in settings.outputs:
            topic = OUTPUT[name]
            publisher = self._create('publisher', topic)
            resolved = publisher.topic_name
            outputs.append(Output(name, resolved, publisher, topic.msg_type(), topic.adapter,
                                  OutputStats(resolved),
                                  Throttle(logger.get_child(f'out.{name}'), WARN_PERIOD)))
        self._outputs = tuple(outputs)
        self._plan = Plan.build(settings, self._outputs)
        self._reporter = Reporter(self.get_name(), self.get_fully_qualified_name(),
                                  self._input_stats,
                                  {o.name: o.stats for o in self._outputs})
        self.create_service(ConvertRotation, SERVICE, self._on_convert)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._after_set_parameters)
        self._subscriptions_by_input = {
            name: self._create('subscription', INPUT[name], self.make_callback(name))
            for name in settings.inputs}
        self.create_timer(PERIOD, self._publish_diagnostics)
        logger.info(
            f'converting {", ".join(settings.inputs) or "no inputs"} -> '
            f'{", ".join(settings.outputs) or "no outputs"} '
            f'(euler_convention {settings.euler_convention}, degrees {settings.degrees}, '
            f'continuous {settings.continuous}); '
            f'service {self.resolve_service_name(SERVICE)}')

    def _create(self, kind, topic, callback=None):
        """Create the publisher or subscription of a Topic; StartupError on a bad QoS override."""
        try:
            if kind == 'publisher':
                return self.create_publisher(topic.msg_type, topic.relative, qos.publisher_qos(),
                                             qos_overriding_options=qos.overriding_options())
            return self.create_subscription(topic.msg_type, topic.relative, callback,
                                            qos.subscription_qos(),
                                            qos_overriding_options=qos.overriding_options())
        except (ParameterException, RuntimeError, ValueError) as exc:
            resolved = self.resolve_topic_name(topic.relative)
            raise StartupError(f'invalid QoS override for {kind} {resolved} ({exc}); accepted: '
                               f'{qos.OVERRIDE_VALUES}') from None

    def own_names(self):
        """Return the expanded, not remapped, names of the node's topics and services."""
        expand = self._expand
        settings = self._plan.settings
        names = {expand(INPUT[n].relative) for n in settings.inputs}
        names |= {expand(OUTPUT[n].relative) for n in settings.outputs}
        names |= {expand(SERVICE), DIAGNOSTICS, '/rosout'}  # /rosout: rcl's, not in publishers
        # rclpy's own entities (parameter services, /parameter_events), as resolved.
        names |= {p.topic_name for p in self.publishers}
        names |= {expand(s.srv_name) for s in self.services}
        return names

    def _expand(self, name):
        return self.resolve_topic_name(name, only_expand=True)

    def warn_unmatched_remaps(self, argv):
        """Warn once about each remap rule of `argv` that matches none of the node's names."""
        found = remaps.unmatched(remaps.rules(argv), self.get_name(), self.own_names(),
                                 self._expand)
        for rule, reason in found:
            self.get_logger().warning(f"remap rule '{rule.text}' does nothing: {reason}")
        return found

    # -- the hot path ---------------------------------------------------------------------------

    def make_callback(self, name):
        """Return the subscription callback of input `name` (a closure: no per-message lookups)."""
        extract = INPUT[name].adapter
        stats = self._input_stats[name]
        topic = stats.topic
        warn = self._input_warn[name]
        norm_warn = self._norm_warn[name]
        node = self

        def on_message(msg):
            stats.received += 1
            plan = node._plan  # one consistent parameter set for this whole message
            try:
                values, position, norm = extract(msg)
                q = plan.to_q[name](values)
            except (ConversionError, MessageError) as exc:
                stats.rejected += 1
                stats.last_rejection = exc
                warn.warning('%s: message rejected, nothing published: %s', topic, exc)
                return
            except Exception as exc:  # noqa: BLE001 - no message may crash the node
                stats.rejected += 1
                stats.last_rejection = exc
                warn.error('%s: message rejected, unexpected %r', topic, exc)
                return
            stats.converted += 1
            if norm is not None:
                norm_warn.warning('%s: quaternion norm %.6g is not 1 (tolerance %g); normalised',
                                  topic, norm, QUATERNION_NORM_TOLERANCE)
            header = msg.header
            loop = plan.streams[name].follow(header) if plan.continuous else plan.loop
            for from_q, write, out, publisher, output in loop:  # OutputRow fields
                try:
                    write(out, from_q(q), position)
                    out.header = header
                    publisher.publish(out)
                except ConversionError as exc:
                    output.stats.skipped += 1
                    output.stats.last_skip = exc
                    output.warn.warning('%s skipped for a message from %s: %s',
                                        output.topic, topic, exc)
                except Exception as exc:  # noqa: BLE001
                    output.stats.skipped += 1
                    output.stats.last_skip = exc
                    output.warn.error('%s skipped for a message from %s: unexpected %r',
                                      output.topic, topic, exc)

        return on_message

    # -- parameters -----------------------------------------------------------------------------

    def _on_set_parameters(self, parameters):
        """Validate a parameter change; reject it with a reason naming the accepted values."""
        for parameter in parameters:
            try:
                check_change(parameter.name, parameter.value)
            except SettingsError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _after_set_parameters(self, parameters):
        """Swap in a new plan built from the parameters as they now are."""
        if not any(p.name in RUNTIME for p in parameters):
            return
        try:
            settings = Settings.from_values(
                {name: self.get_parameter(name).value for name in DEFAULTS})
        except SettingsError as exc:  # cannot happen: validated before
            self.get_logger().error(f'parameters not applied: {exc}')
            return
        self._plan = Plan.build(settings, self._outputs)
        self.get_logger().info(f'euler_convention {settings.euler_convention}, '
                               f'degrees {settings.degrees}, continuous {settings.continuous}')

    @property
    def settings(self):
        """Return the settings in effect."""
        return self._plan.settings

    # -- the service and diagnostics ------------------------------------------------------------

    def _on_convert(self, request, response):
        """Answer ~/convert (see :mod:`rot_convert.ros.service`)."""
        return answer(request, response, self._plan.settings, self._service_logger)

    def diagnostics(self):
        """Return the DiagnosticArray the node publishes now."""
        return self._reporter.array(self._plan.settings, self.get_clock().now().to_msg())

    def _publish_diagnostics(self):
        self._diagnostics.publish(self.diagnostics())


def main(args=None, *, executor=None):
    """
    Run the converter node until SIGINT or SIGTERM; return the exit code.

    ``executor`` is 'events' (rclpy's experimental EventsExecutor, the default), 'single'
    (rclpy's SingleThreadedExecutor), an executor class or a factory; None reads the
    environment variable ROT_CONVERT_EXECUTOR (see :mod:`rot_convert.ros.executors` for the
    measured difference). Returns 0 on a clean stop, however many signals arrive, 2 when the
    node cannot start (the reason is logged). Signal handling: :mod:`rot_convert.ros.lifecycle`.

    """
    return run(ConverterNode, args=args, executor=executor, name=NODE_NAME,
               after_start=ConverterNode.warn_unmatched_remaps)


if __name__ == '__main__':
    sys.exit(main())
