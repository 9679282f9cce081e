"""
The conversion plan: what the node does with a message, given one :class:`Settings`.

A plan is immutable and replaced as a whole when a parameter changes; a message callback reads
it once, so every message is converted with one consistent parameter set. All callables close
over the settings, so nothing is parsed per message.

With ``continuous`` set, each input topic has its own :class:`Stream`: a series state
(:mod:`rot_convert.orientations.series`, as echo and the bag tool have) that gives each series
of the topic (frame_id, child_frame_id) its own output rows, in which the quaternion, Euler and
rotation-vector conversions go through one :class:`rot_convert.ContinuityState` each. A new
plan (any change of ``euler_convention``, ``input_degrees``, ``output_degrees`` or
``continuous``) starts every stream afresh.
``~/out/rodrigues`` is unique for a rotation, and ``~/out/pose`` keeps the canonical orientation
(w >= 0): a pose is compared, displayed and composed by its consumers, for which q and -q are the
same pose.

"""

from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

from rot_convert import ContinuityState, ConversionError, to_quaternion
from rot_convert.core import representations
from rot_convert.core.conversion import from_canonical_quaternion
from rot_convert.orientations import topics as data
from rot_convert.orientations.reader import stamp_ns
from rot_convert.orientations.series import MAX_SERIES, SeriesState
from rot_convert.ros.messages import input_reader
from rot_convert.ros.topics import INPUT, OUTPUT


class Output(NamedTuple):
    """One enabled output topic, fixed for the node's lifetime."""

    name: str
    topic: str  # the resolved name, e.g. /robot1/rot_convert/out/euler
    publisher: object
    message: object  # the reused output message
    write: object
    stats: object  # diagnostics.OutputStats
    warn: object  # throttle.Throttle of this output's skip warnings


class OutputRow(NamedTuple):
    """An output as a plan converts to it: ``write(message, from_q(q), position)``."""

    from_q: object
    write: object
    message: object
    publisher: object
    output: Output


def _identity(q):
    return q


def to_q(representation, convention, degrees):
    """Return ``values -> canonical unit quaternion`` of an input representation."""
    if representation == 'euler':
        return lambda values: to_quaternion(values, 'euler', convention=convention,
                                            degrees=degrees)
    if representation == 'rotation_vector':
        return lambda values: to_quaternion(values, 'rotation_vector', degrees=degrees)
    return lambda values: to_quaternion(values, representation)


def from_q(representation, convention, degrees):
    """
    Return ``canonical unit quaternion -> values`` of an output representation.

    Its argument is always what :func:`to_q`'s function returned (to_quaternion's canonical
    unit quaternion), so it goes to the core's from_canonical_quaternion, which skips the
    input check and normalisation that from_quaternion would repeat for every output.
    """
    if representation == 'quaternion':
        return _identity  # to_quaternion already returns the canonical unit quaternion
    if representation == 'euler':
        return lambda q: from_canonical_quaternion(q, 'euler', convention=convention,
                                                   degrees=degrees)
    if representation == 'rotation_vector':
        return lambda q: from_canonical_quaternion(q, 'rotation_vector', degrees=degrees)
    return lambda q: from_canonical_quaternion(q, representation)


def continued(convert, state):
    """
    Return ``q -> values``: ``convert(q)`` made continuous by `state`, as a list of floats.

    A row the state cannot continue (ConversionError: values beyond 2^40) resets it, so the
    output is skipped for that message and the next one starts afresh.

    """
    step = state.step
    reset = state.reset

    def convert_continued(q):
        try:
            return step(convert(q)).tolist()  # a 1-D row: the state's pure-math path
        except ConversionError:
            reset()
            raise

    return convert_continued


class _Rows:
    """The output rows of one series of an input topic, with their continuity states."""

    __slots__ = ('states', 'loop')

    def __init__(self, rows, settings):
        conv, deg = settings.euler_convention, settings.output_degrees
        self.states = {}
        loop = []
        for row in rows:
            name = row.output.name
            if name in data.CONTINUOUS_OUTPUTS:
                representation = OUTPUT[name].representation
                state = ContinuityState(
                    representation,
                    convention=conv if representations.takes_convention(representation) else None,
                    degrees=deg and representations.takes_degrees(representation))
                self.states[name] = state
                row = row._replace(from_q=continued(row.from_q, state))
            loop.append(tuple(row))
        self.loop = tuple(loop)

    def reset(self):
        for state in self.states.values():
            state.reset()


class Stream:
    """
    The continuous outputs of one input topic: a series state of output rows.

    A series is (input, frame_id, child_frame_id, field) (:mod:`rot_convert.orientations.series`,
    as in echo and the bag tool): each frame of the topic (each frame pair of a transform or
    odometry input) has its own states, which restart when its stamp goes backwards (a bag
    restarted, a sensor re-initialised).

    """

    __slots__ = ('name', 'field', 'child', 'series')

    def __init__(self, name, rows, settings, field='', child=None):
        """Keep the rows (OutputRow) of input `name`; ``child`` reads a child_frame_id."""
        self.name = name
        self.field = field
        self.child = child
        self.series = SeriesState(lambda key: _Rows(rows, settings), limit=MAX_SERIES)

    def follow(self, msg):
        """Return the output rows of `msg`'s series, started afresh if its stamp went back."""
        header = msg.header
        child = self.child
        key = (self.name, header.frame_id, None if child is None else child(msg), self.field)
        return self.series.follow(key, stamp_ns(header)).loop

    def reset(self):
        """Forget every previous output: the next message gives canonical values."""
        self.series.reset()


@dataclass(frozen=True, slots=True)
class Plan:
    """
    The immutable conversion plan built from one Settings.

    ``to_q[input name]`` maps the input's values to the canonical unit quaternion; ``outputs``
    is a tuple of :class:`OutputRow`, one per enabled output, in table order. ``loop`` holds the
    same rows as plain tuples for the message callback: CPython unpacks only exact tuples on its
    fast path (what a NamedTuple row would cost: docs/speed.md, "Figures behind the code").

    ``continuous`` is the setting; when it is true, ``streams[input name]`` is that input's
    :class:`Stream`, whose rows the callback uses instead of ``loop`` (empty otherwise). The
    streams' states are the one part of a plan that changes while it is in use.

    """

    settings: object
    to_q: MappingProxyType
    outputs: tuple
    loop: tuple
    continuous: bool
    streams: MappingProxyType

    @classmethod
    def build(cls, settings, outputs=()):
        """Build the plan of `settings` for the given :class:`Output` records."""
        conv = settings.euler_convention
        deg_in, deg_out = settings.input_degrees, settings.output_degrees
        inputs = {name: to_q(INPUT[name].representation, conv, deg_in)
                  for name in settings.inputs}
        rows = tuple(
            OutputRow(from_q(OUTPUT[o.name].representation, conv, deg_out), o.write, o.message,
                      o.publisher, o)
            for o in outputs)
        streams = {name: _stream(name, rows, settings)
                   for name in inputs} if settings.continuous else {}
        return cls(settings, MappingProxyType(inputs), rows, tuple(map(tuple, rows)),
                   settings.continuous, MappingProxyType(streams))


def _stream(name, rows, settings):
    """Return the :class:`Stream` of input `name`, keyed by its field and child_frame_id."""
    topic = INPUT[name]
    if topic.representation != 'quaternion':
        return Stream(name, rows, settings, field=data.INPUT[name].vector)
    reader = input_reader(topic.type_name)
    return Stream(name, rows, settings, field=reader.label, child=reader.child)
