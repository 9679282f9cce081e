"""
The conversion plan: what the node does with a message, given one :class:`Settings`.

A plan is immutable and replaced as a whole when a parameter changes; a message callback reads
it once, so every message is converted with one consistent parameter set. All callables close
over the settings, so nothing is parsed per message.

"""

from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

from rot_convert import from_quaternion, to_quaternion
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
    """Return ``canonical unit quaternion -> values`` of an output representation."""
    if representation == 'quaternion':
        return _identity  # to_quaternion already returns the canonical unit quaternion
    if representation == 'euler':
        return lambda q: from_quaternion(q, 'euler', convention=convention, degrees=degrees)
    if representation == 'rotation_vector':
        return lambda q: from_quaternion(q, 'rotation_vector', degrees=degrees)
    return lambda q: from_quaternion(q, representation)


@dataclass(frozen=True, slots=True)
class Plan:
    """
    The immutable conversion plan built from one Settings.

    ``to_q[input name]`` maps the input's values to the canonical unit quaternion; ``outputs``
    is a tuple of :class:`OutputRow`, one per enabled output, in table order. ``loop`` holds the
    same rows as plain tuples for the message callback: CPython unpacks only exact tuples on its
    fast path, and a NamedTuple row costs about 0.1 us more per output and message.

    """

    settings: object
    to_q: MappingProxyType
    outputs: tuple
    loop: tuple

    @classmethod
    def build(cls, settings, outputs=()):
        """Build the plan of `settings` for the given :class:`Output` records."""
        conv, deg = settings.euler_convention, settings.degrees
        inputs = {name: to_q(INPUT[name].representation, conv, deg) for name in settings.inputs}
        rows = tuple(
            OutputRow(from_q(OUTPUT[o.name].representation, conv, deg), o.write, o.message,
                      o.publisher, o)
            for o in outputs)
        return cls(settings, MappingProxyType(inputs), rows, tuple(map(tuple, rows)))
