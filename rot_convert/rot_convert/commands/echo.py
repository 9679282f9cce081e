"""
rot-convert echo: print the orientations of a live ROS topic in the form you think in.

Usage::

    rot-convert echo TOPIC [--to REPR] [--to-convention C] [--degrees | --output-degrees]
                     [--once | --count N] [--json] [--field PATH] [--timeout S]
                     [--precision N] [--rate HZ] [--from euler|rodrigues|rotation_vector]
                     [--from-convention C] [--input-degrees] [--continuous]

also installed as ``ros2 run rot_convert echo TOPIC ...``. REPR defaults to euler in ``sxyz``
(roll, pitch, yaw), radians unless ``--output-degrees`` (or ``--degrees``).

- Units: ``--output-degrees`` prints angles in degrees; ``--input-degrees`` reads a ``--from
  euler`` / ``--from rotation_vector`` vector as degrees (REP 103 topics are radians, the
  default); ``--degrees`` is short for both, what it always meant. An orientation read from a
  quaternion has no unit, so ``--input-degrees`` without such a ``--from`` is refused.

- The topic's type comes from the ROS graph (waited for up to ``--timeout`` seconds). Every
  geometry_msgs/msg/Quaternion in the message is an orientation (found and read by
  :mod:`rot_convert.orientations`, recursively and through arrays); Vector3 / Vector3Stamped
  topics are read only with ``--from``, since a vector alone does not say what it is.
- The subscription's QoS matches the publishers, as ``ros2 topic echo`` does: best effort if
  any publisher is best effort, transient local if all of them are.
- Text output: one line per orientation, ``STAMP FRAME_ID FIELD VALUES`` (STAMP and FRAME_ID
  when the message has a header), then ``GIMBAL-LOCK`` at gimbal lock of the output convention;
  or ``-- REASON`` instead of VALUES (REP 145 "no orientation", NaN, zero quaternion). A summary
  of what is printed goes to stderr first. ``--json``: one object per message.
- ``--continuous``: each series' values are continuous with that series' previous output
  (:class:`rot_convert.ContinuityState`: no yaw wrap at +-180 degrees, no quaternion sign flips,
  smooth through gimbal lock), so they may leave their principal ranges. A series is (topic,
  frame_id, child_frame_id, field), as in the node and the bag tool
  (:mod:`rot_convert.orientations.series`): a new frame starts a new series, and a series
  restarts when its stamp goes backwards (a bag restarted, a sensor reset).
  Messages skipped by ``--rate`` still go through the state, so a fast turn stays continuous.
- Output is flushed line by line when stdout is a terminal; to a pipe or file it is buffered and
  flushed every 0.2 s and at exit, so a 1 kHz topic is printed whole.

Exit codes: 0 on SIGINT/SIGTERM (any number of them, at any moment) and after ``--once`` /
``--count``; 2 with a message on stderr for a bad option, a topic that does not appear within
the timeout, a type without orientation, or a message package that cannot be imported; 141 when
the reader of stdout goes away (``| head``). numpy (the core, through ``rot_convert.X`` on first
use), rclpy and the message types are imported only after :func:`main` installed the signal
handlers, so no Ctrl-C from then on ends in a traceback (docs/cli.md names the interpreter's own
start-up, the window left before that).

"""

import argparse
import json
import math
import os
import re
import sys
import time

import rot_convert  # the core (numpy) loads on first use, after main() installed the handlers
from rot_convert.commands import toolkit
from rot_convert.orientations.fields import (
    HEADER_TYPE,
    message_class,
    normalise_type,
    quaternion_paths,
    rclpy_fields_of,
)
from rot_convert.orientations.reader import NS, reader_for, stamp_ns, stamp_text
from rot_convert.orientations.series import MAX_SERIES, series_key, SeriesState
from rot_convert.request import check_request, convert_units, RequestError
from rot_convert.startup import StopFlag

PROG = 'rot-convert echo'
#: Seconds to wait for the topic to appear in the graph.
DEFAULT_TIMEOUT = 5.0
#: Subscription depth: room for bursts of a 1 kHz topic while stdout is busy.
QUEUE_DEPTH = 100
#: Seconds between flushes of buffered (non-terminal) output, and the spin slice.
FLUSH_PERIOD = 0.2
#: Seconds between graph polls while waiting for the topic.
POLL_PERIOD = 0.05

#: Vector types readable with --from, and the field that holds the vector ('' = the message).
VECTOR_TYPES = {
    'geometry_msgs/msg/Vector3': '',
    'geometry_msgs/msg/Vector3Stamped': 'vector',
}
#: What a vector on a Vector3(Stamped) topic may be.
VECTOR_REPRESENTATIONS = ('euler', 'rodrigues', 'rotation_vector')

#: How an empty frame_id is printed in text output.
EMPTY_FRAME_ID = "''"

_INDEX = re.compile(r'\[\d+\]')


class EchoError(Exception):
    """A reason to stop with exit code 2; the text is printed as it is."""


def _parser():
    parser = argparse.ArgumentParser(
        prog=PROG,
        description='Print the orientations of a live ROS topic (any message type with a '
                    'geometry_msgs/Quaternion, or a Vector3 topic with --from).',
        epilog='exit codes: 0 stopped (Ctrl-C, SIGTERM, --once, --count); 2 bad option, topic '
               'not found, no orientation, message package not importable; 141 stdout closed.')
    parser.add_argument('topic', metavar='TOPIC', help='the topic to echo (e.g. /imu/data)')
    parser.add_argument('--to', metavar='REPR', default='euler',
                        choices=rot_convert.REPRESENTATIONS,
                        help='output representation (default euler; see rot-convert --list)')
    parser.add_argument('--to-convention', metavar='C', default=None,
                        help='Euler convention of the output (default sxyz: roll, pitch, yaw)')
    parser.add_argument('--degrees', action='store_true',
                        help='short for --input-degrees --output-degrees (the input part only '
                             'applies with --from euler or rotation_vector)')
    parser.add_argument('--output-degrees', action='store_true',
                        help='print angles in degrees (default radians)')
    parser.add_argument('--input-degrees', action='store_true',
                        help='with --from euler or rotation_vector: the vector is in degrees '
                             '(default radians, REP 103)')
    count = parser.add_mutually_exclusive_group()
    count.add_argument('--once', action='store_const', const=1, dest='count',
                       help='print one message, then exit 0')
    count.add_argument('--count', metavar='N', type=_positive_int, default=None,
                       help='print N messages, then exit 0')
    parser.add_argument('--json', action='store_true',
                        help='one JSON object per message (full precision unless --precision)')
    parser.add_argument('--field', metavar='PATH', default=None,
                        help='only this orientation, e.g. pose.pose.orientation, '
                             'poses[].orientation or poses[2].orientation')
    parser.add_argument('--timeout', metavar='S', type=_non_negative_float,
                        default=DEFAULT_TIMEOUT,
                        help='seconds to wait for the topic to appear (default %(default)s)')
    parser.add_argument('--precision', metavar='N', type=toolkit.precision, default=None,
                        help='decimals (0-17; default %d for text, full precision for --json)'
                             % toolkit.DEFAULT_PRECISION)
    parser.add_argument('--rate', metavar='HZ', type=_positive_float, default=None,
                        help='print at most HZ messages per second (the others are skipped)')
    parser.add_argument('--from', metavar='REPR', dest='from_repr', default=None,
                        choices=VECTOR_REPRESENTATIONS,
                        help='Vector3/Vector3Stamped topics: what the vector is (%s)'
                             % ', '.join(VECTOR_REPRESENTATIONS))
    parser.add_argument('--from-convention', metavar='C', default=None,
                        help='Euler convention of the vector with --from euler (default sxyz)')
    parser.add_argument('--continuous', action='store_true',
                        help='each field continuous with its previous output (yaw past 180 '
                             'degrees, no quaternion sign flips, smooth through gimbal lock), '
                             'per frame_id; restarts when the stamp goes backwards')
    return parser


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected a positive integer, got {text!r}') from None
    if value < 1:
        raise argparse.ArgumentTypeError(f'expected a positive integer, got {value}')
    return value


def _float_where(text, ok, what):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected {what}, got {text!r}') from None
    if not (math.isfinite(value) and ok(value)):
        raise argparse.ArgumentTypeError(f'expected {what}, got {text!r}')
    return value


def _positive_float(text):
    return _float_where(text, lambda v: v > 0, 'a positive number')


def _non_negative_float(text):
    return _float_where(text, lambda v: v >= 0, 'a number >= 0')


def _check_options(args):
    """Validate conventions against representations before anything touches ROS."""
    # The same check as rot-convert's and the ~/convert service's (it names what is accepted).
    try:
        check_request(args.from_repr or 'quaternion', args.to, args.from_convention,
                      args.to_convention)
    except RequestError as error:
        raise EchoError(str(error)) from None
    if args.input_degrees and args.from_repr not in ('euler', 'rotation_vector'):
        raise EchoError('--input-degrees applies only with --from euler or --from '
                        'rotation_vector (a quaternion or Gibbs vector has no unit)')
    toolkit.resolve_degrees(args)


def output_description(args):
    """Return what the values are, for the summary on stderr (e.g. 'euler sxyz ... degrees')."""
    from rot_convert.core import representations

    return representations.describe_output(args.to, args.to_convention, args.output_degrees)


# -- Where the values are in a message --------------------------------------------------------

class QuaternionReader:
    """
    Read the orientations at some quaternion paths of a message, with the shared readers.

    Each item is ``(label, (x, y, z, w), problem or None, series)``: ``series`` is the item's
    series key (:func:`rot_convert.orientations.series.series_key`) and stamp, for
    ``--continuous``.
    """

    from_repr = 'quaternion'

    def __init__(self, topic, readers, label=None):
        self.topic = topic
        self.readers = readers  # rot_convert.orientations.reader.Reader, one per path
        self.label = label  # one element of a sequence (--field poses[2].orientation), or None

    def __call__(self, msg):
        """
        Return the items of one message (see the class).

        Empty sequences (a PoseArray without poses) give one item with the problem 'empty'.
        """
        items = []
        for reader in self.readers:
            for record in reader.records(msg):
                if self.label is None or record.label == self.label:
                    key = series_key(self.topic, record.frame_id, record.child_frame_id,
                                     record.label)
                    items.append((record.label, record.quaternion, record.problem,
                                  (key, record.stamp_ns)))
        if not items:
            label = self.label or ', '.join(reader.label for reader in self.readers)
            items.append((label, None, 'empty in this message', None))
        return items


class VectorReader:
    """Read the vector of a Vector3 or Vector3Stamped message: [(label, xyz, problem, series)]."""

    def __init__(self, topic, field, from_repr):
        self.topic = topic
        self.field = field
        self.from_repr = from_repr

    def __call__(self, msg):
        """Return [(label, (x, y, z), problem or None, series)] of one message."""
        v = getattr(msg, self.field) if self.field else msg
        xyz = (float(v.x), float(v.y), float(v.z))
        problem = None if all(math.isfinite(c) for c in xyz) else 'non-finite vector component'
        header = getattr(msg, 'header', None) if self.field else None
        if header is None:
            frame_id, stamp = '', None
        else:
            frame_id, stamp = str(header.frame_id), stamp_ns(header)
        return [(self.field, xyz, problem,
                 (series_key(self.topic, frame_id, None, self.field), stamp))]


def select_paths(paths, field):
    """
    Return (paths, label) for ``--field``: PATH, PATH without ``[]``, or one indexed element.

    Raises EchoError naming the fields there are when ``field`` matches none.
    """
    if field is None:
        return paths, None
    wanted = _INDEX.sub('[]', field.strip())
    for path in paths:
        text = str(path)
        if wanted in (text, text.replace('[]', '')):
            label = field.strip() if wanted != field.strip() else None
            return (path,), label
    raise EchoError(f'no field {field!r} with an orientation; fields: '
                    + ', '.join(str(p) for p in paths))


# -- Formatting ----------------------------------------------------------------------------------

class Formatter:
    """Turn one message's items into text lines or one JSON object, converting on the way."""

    def __init__(self, args, topic):
        self.args = args
        self.topic = topic
        self.to_convention = (rot_convert.parse_convention(args.to_convention).name
                              if args.to == 'euler' else None)
        self.from_convention = args.from_convention
        self.fmt = toolkit.text_format(args.precision)
        #: ``--continuous``: one ContinuityState per series (rot_convert.orientations.series).
        self.continuity = SeriesState(self._new_state, limit=MAX_SERIES) \
            if args.continuous else None

    def _new_state(self, key):
        return rot_convert.ContinuityState(self.args.to, convention=self.to_convention,
                                           degrees=self.args.output_degrees)

    def convert_items(self, items, from_repr):
        """
        Return [(label, values or None, problem or None, gimbal lock or None)].

        ``items`` are a reader's (:class:`QuaternionReader`, :class:`VectorReader`); with
        ``--continuous``, each item's values continue its series' previous output.
        """
        args = self.args
        continuity = self.continuity
        rows = []
        for label, values, problem, series in items:
            result = lock = None
            if problem is None:
                try:
                    result = convert_units(list(values), from_repr, args.to,
                                           from_convention=self.from_convention,
                                           to_convention=self.to_convention,
                                           input_degrees=args.input_degrees,
                                           output_degrees=args.output_degrees)
                except rot_convert.ConversionError as error:
                    problem = str(error)
                else:
                    if continuity is not None:
                        result = continuity.follow(*series).step(result).tolist()
                    if self.to_convention is not None:
                        lock = rot_convert.is_gimbal_lock(result, self.to_convention,
                                                          degrees=args.output_degrees)
            rows.append((label, result, problem, lock))
        return rows

    def text(self, header, rows):
        """Return the text lines of one message (each ending in a newline)."""
        prefix = ''
        if header is not None:
            stamp, frame_id = header
            prefix = f'{stamp_text(stamp)} {frame_id or EMPTY_FRAME_ID} '
        lines = []
        fmt = self.fmt
        for label, result, problem, lock in rows:
            head = f'{prefix}{label} ' if label else prefix
            if result is None:
                lines.append(f'{head}-- {problem}\n')
            else:
                body = toolkit.format_values(result, fmt)
                lines.append(f'{head}{body}  GIMBAL-LOCK\n' if lock else f'{head}{body}\n')
        return ''.join(lines)

    def json(self, header, rows):
        """Return one JSON object (a line) for one message."""
        args = self.args
        record = {'topic': self.topic}
        if header is not None:
            sec, nanosec = divmod(header[0], NS)
            record['stamp'] = sec + nanosec * 1e-9  # float seconds
            record['frame_id'] = header[1]
        record['to'] = args.to
        if self.to_convention is not None:
            record['to_convention'] = self.to_convention
        record['degrees'] = args.output_degrees  # the unit of 'values'
        if args.from_repr in ('euler', 'rotation_vector') \
                and args.input_degrees != args.output_degrees:
            record['input_degrees'] = args.input_degrees
        if self.continuity is not None:
            record['continuous'] = True
        orientations = []
        for label, result, problem, lock in rows:
            item = {'field': label}
            if result is None:
                item['values'] = None
                item['problem'] = problem
            else:
                item['values'] = toolkit.json_values(result, args.precision)
                if lock is not None:
                    item['gimbal_lock'] = bool(lock)
            orientations.append(item)
        record['orientations'] = orientations
        return json.dumps(record) + '\n'


def read_header(msg):
    """Return (stamp as integer ns, frame_id) of ``msg.header``."""
    header = msg.header
    return stamp_ns(header), str(header.frame_id)


# -- The graph ----------------------------------------------------------------------------------

def _describe_paths(type_name):
    """Return the quaternion paths of a type, or an ImportError/ValueError describing why not."""
    try:
        return quaternion_paths(type_name, rclpy_fields_of)
    except (ImportError, ValueError) as error:
        return error


def orientation_topics(names_and_types):
    """Return text lines naming the topics of the graph whose types carry an orientation."""
    rows = []
    for name, types in sorted(names_and_types):
        for type_name in types:
            found = _describe_paths(type_name)
            if isinstance(found, Exception):
                rows.append((name, type_name, f'cannot check: {found}'))
            elif found:
                rows.append((name, type_name, ', '.join(str(p) or '(the message)'
                                                        for p in found)))
            elif normalise_type(type_name) in VECTOR_TYPES:
                rows.append((name, type_name, 'with --from'))
    if not rows:
        return []
    name_width = max(len(row[0]) for row in rows)
    type_width = max(len(row[1]) for row in rows)
    return [f'  {name:<{name_width}}  {type_name:<{type_width}}  {fields}'
            for name, type_name, fields in rows]


def _topics_hint(node):
    lines = orientation_topics(node.get_topic_names_and_types())
    if not lines:
        domain = os.environ.get('ROS_DOMAIN_ID', '0')
        return (f'no topic with an orientation is visible (ROS_DOMAIN_ID={domain}, '
                f'ROS_AUTOMATIC_DISCOVERY_RANGE='
                f'{os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE", "default")}; discovery can '
                'take a few seconds: a longer --timeout may help)')
    return 'topics with an orientation:\n' + '\n'.join(lines)


def wait_for_topic(node, topic, timeout, stop):
    """
    Wait until ``topic`` has a publisher, up to ``timeout`` s; return (types, publisher infos).

    ``types`` is empty if the topic never appeared (or a stop was asked for); a topic that has
    only subscriptions comes back with an empty infos list after the timeout.
    """
    deadline = time.monotonic() + timeout
    while True:
        types = dict(node.get_topic_names_and_types()).get(topic, [])
        infos = node.get_publishers_info_by_topic(topic) if types else []
        if infos or stop.requested or time.monotonic() >= deadline:
            return types, infos
        time.sleep(POLL_PERIOD)


def matching_qos(infos):
    """
    Return (QoSProfile, description) that matches the publishers ``infos``.

    Best effort if any publisher is best effort, else reliable; transient local if every
    publisher is, else volatile. With no publisher known: best effort, volatile (matches any).
    """
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    profiles = [info.qos_profile for info in infos]
    best_effort = not profiles or any(
        p.reliability == ReliabilityPolicy.BEST_EFFORT for p in profiles)
    latched = bool(profiles) and all(
        p.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in profiles)
    qos = QoSProfile(
        depth=QUEUE_DEPTH, history=HistoryPolicy.KEEP_LAST,
        reliability=ReliabilityPolicy.BEST_EFFORT if best_effort else ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
    text = ('best effort' if best_effort else 'reliable') + (
        ', transient local' if latched else ', volatile')
    return qos, text


def plan_reader(topic, type_name, args):
    """Return (reader, has_header) for a topic's type; EchoError when it has no orientation."""
    normalised = normalise_type(type_name)
    try:
        fields = rclpy_fields_of(normalised)
    except ImportError as error:
        raise EchoError(f'{topic} has type {type_name}, whose message package cannot be '
                        f'imported: {error}') from None
    except ValueError as error:
        raise EchoError(f'{topic} has type {type_name}: {error}') from None
    has_header = any(f.name == 'header' and f.type_name == HEADER_TYPE for f in fields)
    if normalised in VECTOR_TYPES:
        if args.from_repr is None:
            raise EchoError(f'{topic} has type {type_name}: a vector alone does not say what '
                            f'it is; give --from {"|".join(VECTOR_REPRESENTATIONS)} '
                            '(and --from-convention for euler)')
        if args.field not in (None, VECTOR_TYPES[normalised]):
            raise EchoError(f'{topic} has type {type_name}: --field does not apply')
        return VectorReader(topic, VECTOR_TYPES[normalised], args.from_repr), has_header
    if args.from_repr is not None:
        raise EchoError(f'--from applies to Vector3 and Vector3Stamped topics; {topic} has '
                        f'type {type_name}')
    paths = quaternion_paths(normalised, rclpy_fields_of)
    if not paths:
        raise EchoError(f'{topic} has type {type_name}, which has no orientation (no '
                        'geometry_msgs/msg/Quaternion field)')
    paths, label = select_paths(paths, args.field)
    readers = [reader_for(normalised, path, rclpy_fields_of) for path in paths]
    return QuaternionReader(topic, readers, label), has_header


# -- Running ------------------------------------------------------------------------------------

class Echo:
    """The subscription callback: read, convert, format, write, count."""

    def __init__(self, args, topic, reader, has_header, out):
        self.reader = reader
        self.has_header = has_header
        self.formatter = Formatter(args, topic)
        self.as_json = args.json
        self.out = out
        self.tty = out.isatty()
        self.remaining = args.count
        self.min_interval = 1.0 / args.rate if args.rate else 0.0
        self.next_due = -math.inf
        self.done = False
        self.broken_pipe = False

    def __call__(self, msg):
        """Handle one message: print its lines unless stopped or skipped by --rate."""
        if self.done:
            return
        skip = False
        if self.min_interval:
            now = time.monotonic()
            if now < self.next_due:
                skip = True
                if self.formatter.continuity is None:
                    return
            else:
                # On a schedule, so that messages a little early are not all skipped; after a
                # gap the schedule restarts from now.
                late = now - self.next_due > self.min_interval
                self.next_due = (now if late else self.next_due) + self.min_interval
        header = read_header(msg) if self.has_header else None
        rows = self.formatter.convert_items(self.reader(msg), self.reader.from_repr)
        if skip:
            return  # converted only to keep --continuous continuous through skipped messages
        text = (self.formatter.json(header, rows) if self.as_json
                else self.formatter.text(header, rows))
        try:
            self.out.write(text)
            if self.tty:
                self.out.flush()
        except BrokenPipeError:
            self.broken_pipe = self.done = True
            return
        if self.remaining is not None:
            self.remaining -= 1
            if self.remaining <= 0:
                self.done = True

    def flush(self):
        """Flush buffered output; note a reader that went away."""
        if self.broken_pipe:
            return
        try:
            self.out.flush()
        except BrokenPipeError:
            self.broken_pipe = self.done = True


def _run(args, ros_args, stop, out, err):
    """Echo until a stop; return the exit code. rclpy is imported here, after the handlers."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    from rclpy.task import Future

    from rot_convert.ros import executors

    if stop.requested:
        return toolkit.EXIT_OK
    try:
        executor_name = executors.executor_name()  # ROT_CONVERT_EXECUTOR, as for the node
    except executors.UnknownExecutorError as error:
        raise EchoError(str(error)) from None
    context = rclpy.Context()
    rclpy.init(args=ros_args, context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = executor = None
    try:
        node = rclpy.create_node(f'rot_convert_echo_{os.getpid()}', context=context,
                                 start_parameter_services=False)
        topic = node.resolve_topic_name(args.topic)
        types, infos = wait_for_topic(node, topic, args.timeout, stop)
        if stop.requested:
            return toolkit.EXIT_OK
        if not types:
            raise EchoError(f'topic {topic} did not appear within {args.timeout:g} s; '
                            + _topics_hint(node))
        if len(types) > 1:
            raise EchoError(f'{topic} has several types ({", ".join(types)}); echo one of them '
                            'by its own topic')
        reader, has_header = plan_reader(topic, types[0], args)
        qos, qos_text = matching_qos(infos)
        echo = Echo(args, topic, reader, has_header, out)
        node.create_subscription(message_class(types[0]), topic, echo, qos)
        publishers = f'{len(infos)} publisher{"s" if len(infos) != 1 else ""}' if infos \
            else 'no publisher yet'
        err.write(f'{PROG}: {topic} [{normalise_type(types[0])}], {publishers}, QoS '
                  f'{qos_text}; printing {output_description(args)}\n')
        err.flush()
        executor = executors.make_executor(executor_name, context)
        executor.add_node(node)
        # In slices, to flush between them; a future that never completes, because rclpy's
        # EventsExecutor runs callbacks only in spin_until_future_complete with a timeout.
        never = Future()
        while not (stop.requested or echo.done):
            executor.spin_until_future_complete(never, timeout_sec=FLUSH_PERIOD)
            echo.flush()
        echo.flush()
        return toolkit.EXIT_BROKEN_PIPE if echo.broken_pipe else toolkit.EXIT_OK
    finally:
        if executor is not None:
            executor.shutdown(timeout_sec=0.5)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def main(argv=None, stop=None):
    """
    Run ``rot-convert echo``; return the exit code (0 stopped, 2 error, 141 stdout closed).

    ``stop``: a :class:`rot_convert.startup.StopFlag` a caller installed already (the
    ``rot-convert`` command does, before importing this module, and restores it), or None: this
    function installs one and restores the handlers before it returns.
    """
    own_stop = stop is None
    stop = StopFlag().install() if own_stop else stop
    out, err = sys.stdout, sys.stderr
    try:
        return toolkit.guarded(lambda: _main(argv, stop, out, err), out)
    finally:
        toolkit.flush_or_silence(out)
        if own_stop:
            stop.restore()


def _main(argv, stop, out, err):
    argv = sys.argv[1:] if argv is None else list(argv)
    ros_args = argv[argv.index('--ros-args'):] if '--ros-args' in argv else []
    own = argv[:len(argv) - len(ros_args)]
    args = _parser().parse_args(own)
    try:
        _check_options(args)
        return _run(args, [PROG, *ros_args], stop, out, err)
    except (EchoError, rot_convert.ConversionError) as error:
        err.write(f'{PROG}: {error}\n')
        return toolkit.EXIT_BAD_INPUT


if __name__ == '__main__':
    sys.exit(main())
