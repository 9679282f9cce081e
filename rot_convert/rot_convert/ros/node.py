"""
The rot_convert converter node: rotation topics in, every other representation out, a service.

Data flows one way: message -> tuple (:mod:`~rot_convert.ros.messages`, with the field checks) ->
core (``to_quaternion`` once per message, ``from_canonical_quaternion`` once per enabled output) ->
tuple -> message; with the ``continuous`` parameter, the outputs of each input topic go through its
own :class:`~rot_convert.ros.plan.Stream`. The node does no rotation math of its own. The other
concerns live in their modules: the topic table (:mod:`~rot_convert.ros.topics`), QoS
(:mod:`~rot_convert.ros.qos`), parameters and their validation
(:mod:`~rot_convert.ros.parameters`), the conversion plan (:mod:`~rot_convert.ros.plan`),
``/diagnostics`` (:mod:`~rot_convert.ros.diagnostics`), the service
(:mod:`~rot_convert.ros.service`), executors (:mod:`~rot_convert.ros.executors`) and the process's
start and clean stop (:mod:`~rot_convert.ros.lifecycle`).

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
from rot_convert.ros.diagnostics import InputStats, OutputStats, PERIOD, RefusalStats, Reporter
from rot_convert.ros.lifecycle import run, StartupError
from rot_convert.ros.messages import (
    MessageError, QUATERNION_NORM_TOLERANCE, quaternion_rejection)
from rot_convert.ros.parameters import (
    check_change,
    check_retired,
    DEFAULTS,
    PARAMETERS,
    RETIRED,
    retired_descriptor,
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


class Converter:
    """
    The converter's behaviour, shared by ConverterNode and the managed (lifecycle) variant.

    Mixed into an rclpy Node class: parameters (declared once, validated by
    :mod:`~rot_convert.ros.parameters`), the entities of one set of settings (publishers,
    service, subscriptions, the diagnostics timer; :meth:`_create_entities` /
    :meth:`_release_entities`), the message callbacks, the service and ``/diagnostics``.

    """

    def _subscription_callback(self, name):
        """Return the callback of input `name`'s subscription (the managed variant gates it)."""
        return self.make_callback(name)

    def _create_output_publisher(self, msg_type, topic, qos_profile, **kwargs):
        """Create an output publisher (the managed variant makes lifecycle publishers)."""
        return self.create_publisher(msg_type, topic, qos_profile, **kwargs)

    def _destroy_publisher(self, publisher):
        self.destroy_publisher(publisher)

    # -- start-up -------------------------------------------------------------------------------

    def _declare_parameters(self):
        """Declare the parameters with descriptors (and the retired ones, to name them)."""
        self._plan = None
        self._refusals = RefusalStats()
        self._entities = []
        for name in RETIRED:
            self.declare_parameter(name, None, retired_descriptor(name))
        for parameter in PARAMETERS:
            try:
                self.declare_parameter(parameter.name, parameter.default, parameter.descriptor())
            except ParameterException as exc:
                raise StartupError(startup_reason(parameter.name, exc)) from None
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._after_set_parameters)

    def _read_settings(self):
        """Return the validated settings of the parameters as they are now, or StartupError."""
        try:
            check_retired({name: self.get_parameter(name).value for name in RETIRED})
            return Settings.from_values(
                {name: self.get_parameter(name).value for name in DEFAULTS})
        except SettingsError as exc:
            raise StartupError(f'invalid start-up {exc}') from None

    def _create_entities(self, settings):
        """Create everything `settings` asks for; StartupError (nothing left behind) if bad."""
        try:
            self._create_all(settings)
        except Exception:
            self._release_entities()
            raise

    def _create_all(self, settings):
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
        keep = self._entities.append

        # Publishers first, subscriptions last: no message arrives before it can be answered.
        self._diagnostics = self.create_publisher(DiagnosticArray, DIAGNOSTICS, qos.QUEUE_DEPTH)
        keep(self._diagnostics)
        outputs = []
        for name in settings.outputs:
            topic = OUTPUT[name]
            publisher = self._create('publisher', topic)
            keep(publisher)
            resolved = publisher.topic_name
            outputs.append(Output(name, resolved, publisher, topic.msg_type(), topic.adapter,
                                  OutputStats(resolved),
                                  Throttle(logger.get_child(f'out.{name}'), WARN_PERIOD)))
        self._outputs = tuple(outputs)
        self._plan = Plan.build(settings, self._outputs)
        self._reporter = Reporter(self.get_name(), self.get_fully_qualified_name(),
                                  self._input_stats,
                                  {o.name: o.stats for o in self._outputs}, self._refusals)
        keep(self.create_service(ConvertRotation, SERVICE, self._on_convert))
        for name in settings.inputs:
            keep(self._create('subscription', INPUT[name], self._subscription_callback(name)))
        keep(self.create_timer(PERIOD, self._publish_diagnostics))
        logger.info(
            f'converting {", ".join(settings.inputs) or "no inputs"} -> '
            f'{", ".join(settings.outputs) or "no outputs"} '
            f'(euler_convention {settings.euler_convention}, {settings.units()}, '
            f'continuous {settings.continuous}); '
            f'service {self.resolve_service_name(SERVICE)}')

    def _release_entities(self):
        """Destroy every entity :meth:`_create_entities` made (newest first); forget the plan."""
        entities, self._entities = self._entities, []
        for entity in reversed(entities):
            kind = type(entity).__name__.lower()
            if 'timer' in kind:
                self.destroy_timer(entity)
            elif 'service' in kind:
                self.destroy_service(entity)
            elif 'subscription' in kind:
                self.destroy_subscription(entity)
            else:
                self._destroy_publisher(entity)
        self._plan = None

    def _create(self, kind, topic, callback=None):
        """Create the publisher or subscription of a Topic; StartupError on a bad QoS override."""
        try:
            if kind == 'publisher':
                return self._create_output_publisher(
                    topic.msg_type, topic.relative, qos.publisher_qos(),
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
        quaternion_in = INPUT[name].representation == 'quaternion'
        node = self

        def on_message(msg):
            stats.received += 1
            plan = node._plan  # one consistent parameter set for this whole message
            try:
                values, position, norm = extract(msg)
                q = plan.to_q[name](values)
            except (ConversionError, MessageError) as exc:
                if quaternion_in and exc.__class__ is ConversionError:
                    exc = quaternion_rejection(extract, msg, exc)  # the reader's words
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
            loop = plan.streams[name].follow(msg) if plan.continuous else plan.loop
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

    def set_parameters(self, parameter_list):
        """Set parameters as rclpy does; log and count each change refused (with its reason)."""
        results = super().set_parameters(parameter_list)
        for parameter, result in zip(parameter_list, results, strict=True):
            if not result.successful:
                self._refused([parameter], result.reason)
        return results

    def set_parameters_atomically(self, parameter_list):
        """Set parameters as rclpy does (``ros2 param set`` comes here); log and count refusals."""
        try:
            result = super().set_parameters_atomically(parameter_list)
        except ParameterException as exc:  # e.g. not declared: the parameter service answers it
            self._refused(parameter_list, str(exc))
            raise
        if not result.successful:
            self._refused(parameter_list, result.reason)
        return result

    def _refused(self, parameters, reason):
        """Warn about a refused parameter change and count it for /diagnostics."""
        names = ', '.join(p.name for p in parameters)
        text = f'{names} = {", ".join(repr(p.value) for p in parameters)}: {reason}'
        self._refusals.count(text)
        self.get_logger().warning(f'parameter change refused, {text}')

    def _after_set_parameters(self, parameters):
        """Swap in a new plan built from the parameters as they now are."""
        if self._plan is None or not any(p.name in RUNTIME for p in parameters):
            return
        try:
            settings = Settings.from_values(
                {name: self.get_parameter(name).value for name in DEFAULTS})
        except SettingsError as exc:  # cannot happen: validated before
            self.get_logger().error(f'parameters not applied: {exc}')
            return
        self._plan = Plan.build(settings, self._outputs)
        self.get_logger().info(f'euler_convention {settings.euler_convention}, '
                               f'{settings.units()}, continuous {settings.continuous}')

    @property
    def settings(self):
        """Return the settings in effect (None while the managed variant is not configured)."""
        return None if self._plan is None else self._plan.settings

    # -- the service and diagnostics ------------------------------------------------------------

    def _on_convert(self, request, response):
        """Answer ~/convert (see :mod:`rot_convert.ros.service`)."""
        return answer(request, response, self._plan.settings, self._service_logger)

    def diagnostics(self):
        """Return the DiagnosticArray the node publishes now."""
        return self._reporter.array(self._plan.settings, self.get_clock().now().to_msg())

    def _publish_diagnostics(self):
        self._diagnostics.publish(self.diagnostics())


class ConverterNode(Converter, Node):
    """Converts rotations between representations on topics and through the ~/convert service."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        try:
            self._declare_parameters()
            self._create_entities(self._read_settings())
        except Exception:
            self.destroy_node()
            raise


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
