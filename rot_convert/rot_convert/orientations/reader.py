"""
The reader: the orientations of one message as records, with one wording for each problem.

A :class:`Reader` is built once per (message type, orientation path) by :func:`reader_for`
from the finder's field lists (:mod:`rot_convert.orientations.fields`), so one reader serves
rclpy messages and rosbags' deserialised objects alike: both are read by attribute, with the
same names. Each orientation in a message is one :class:`Record`:

- ``label``: the field path with indices (``poses[2].orientation``);
- ``quaternion``: (x, y, z, w), the core's order, plain floats;
- ``stamp_ns``: the stamp of the nearest ``std_msgs/Header`` above the quaternion (the
  message's own, or an element's, as in ``tf2_msgs/msg/TFMessage.transforms[]``), integer
  nanoseconds since the epoch (``sec * 10**9 + nanosec``), None without a header;
- ``frame_id``: that header's frame_id, ``''`` without one;
- ``child_frame_id``: the one beside that header (a transform: ``TransformStamped``,
  ``nav_msgs/Odometry``), None for other types;
- ``problem``: why the quaternion is no orientation (:data:`NO_ORIENTATION`,
  :data:`NON_FINITE`, :data:`ZERO`), or None.

The getters of a path without a sequence (:attr:`Reader.simple`) are ``operator.attrgetter``
objects built once, which the node calls on its per-message path.
"""

from dataclasses import dataclass
import math
from operator import attrgetter
from typing import NamedTuple

from rot_convert.orientations.fields import HEADER_TYPE, normalise_type

#: Nanoseconds per second.
NS = 1_000_000_000
#: A quaternion with a NaN or infinite component.
NON_FINITE = 'non-finite quaternion component'
#: A quaternion (0, 0, 0, 0).
ZERO = 'zero quaternion'
#: REP 145: ``orientation_covariance[0] == -1`` beside the field (sensor_msgs/Imu) means the
#: message carries no orientation.
NO_ORIENTATION = 'no orientation (orientation_covariance[0] = -1, REP 145)'


class Record(NamedTuple):
    """One orientation read from a message (see the module docstring)."""

    label: str
    quaternion: tuple
    stamp_ns: int | None
    frame_id: str
    child_frame_id: str | None
    problem: str | None


def quaternion_problem(quaternion):
    """
    Return :data:`NON_FINITE`, :data:`ZERO` or None for an (x, y, z, w) of floats.

    >>> quaternion_problem((0.0, 0.0, 0.0, 0.0))
    'zero quaternion'
    >>> quaternion_problem((float('nan'), 0.0, 0.0, 1.0))
    'non-finite quaternion component'
    """
    if not all(math.isfinite(v) for v in quaternion):
        return NON_FINITE
    if not any(quaternion):
        return ZERO
    return None


def says_no_orientation(covariance):
    """Return whether an ``orientation_covariance`` says "no orientation" (REP 145: [0] = -1)."""
    return len(covariance) > 0 and covariance[0] == -1


def stamp_ns(header):
    """Return a std_msgs/Header's stamp as integer nanoseconds since the epoch."""
    stamp = header.stamp
    return stamp.sec * NS + stamp.nanosec


def stamp_text(ns):
    """
    Return integer nanoseconds as ``sec.nanosec`` text, nine digits after the point.

    >>> stamp_text(1700000000000000123)
    '1700000000.000000123'
    """
    sec, nanosec = divmod(ns, NS)
    return f'{sec}.{nanosec:09d}'


@dataclass
class Reader:
    """
    Reads one orientation field path of one message type: :meth:`records` or :meth:`items`.

    ``header_steps`` and ``child_steps``: per level of the path (the message, then each field
    below it), whether the type there has a ``std_msgs/Header`` ``header``, and whether it also
    has a ``child_frame_id`` beside it. For a path without a sequence (:attr:`simple`),
    ``quaternion``, ``header``, ``child`` and ``covariance`` are getters of the message (None
    where there is no such field; ``covariance`` is the ``<field>_covariance`` beside the
    quaternion, as in sensor_msgs/Imu).
    """

    path: object
    label: str
    header_steps: tuple
    child_steps: tuple = ()
    covariance: object = None
    quaternion: object = None
    header: object = None
    child: object = None

    @property
    def simple(self):
        """Return whether the path has no sequence (one orientation per message)."""
        return not any(sequence for _, sequence in self.path.steps)

    def items(self, msg):
        """
        Return ``[(label, quaternion, header or None, child_frame_id or None, problem), ...]``.

        The message's own objects, unconverted, one item per orientation (none for an empty
        sequence): ``header`` is the nearest header above the quaternion, ``problem``
        :data:`NO_ORIENTATION` or None (values are not checked here: see :meth:`records`).
        """
        if self.simple:
            problem = None
            if self.covariance is not None and says_no_orientation(self.covariance(msg)):
                problem = NO_ORIENTATION
            header = self.header(msg) if self.header is not None else None
            child = self.child(msg) if self.child is not None else None
            return [(self.label, self.quaternion(msg), header, child, problem)]
        flags = zip(self.header_steps, self.child_steps, strict=True)
        root_header, root_child = next(flags)
        items = [('', msg, msg.header if root_header else None,
                  msg.child_frame_id if root_child else None)]
        for (name, sequence), (has_header, has_child) in zip(self.path.steps, flags,
                                                             strict=True):
            deeper = []
            for label, obj, header, child in items:
                value = getattr(obj, name)
                prefix = f'{label}.{name}' if label else name
                elements = enumerate(value) if sequence else [(None, value)]
                for i, element in elements:
                    deeper.append((prefix if i is None else f'{prefix}[{i}]', element,
                                   element.header if has_header else header,
                                   element.child_frame_id if has_child else (
                                       None if has_header else child)))
            items = deeper
        return [(label, q, header, child, None) for label, q, header, child in items]

    def records(self, msg):
        """Return the :class:`Record` of every orientation in ``msg`` (see the module)."""
        found = []
        for label, q, header, child, problem in self.items(msg):
            quaternion = (float(q.x), float(q.y), float(q.z), float(q.w))
            if header is None:
                stamp, frame_id = None, ''
            else:
                stamp, frame_id = stamp_ns(header), str(header.frame_id)
            found.append(Record(label, quaternion, stamp, frame_id,
                                None if child is None else str(child),
                                problem or quaternion_problem(quaternion)))
        return found


def reader_for(type_name, path, fields_of):
    """
    Return the :class:`Reader` of ``path`` (a FieldPath) in ``type_name``.

    ``fields_of`` is the finder's ``fields_of(type_name)``: :func:`~rot_convert.orientations.
    fields.rclpy_fields_of` for rclpy messages, the bag's typestore adapter for rosbags'.
    """
    has_header = []
    has_child = []
    name = normalise_type(type_name)
    types = [name]
    for step, _ in path.steps:
        fields = {f.name: f for f in fields_of(name)}
        header = 'header' in fields and fields['header'].type_name == HEADER_TYPE
        has_header.append(header)
        child = fields.get('child_frame_id')
        has_child.append(header and child is not None and child.type_name is None and
                         not child.sequence)
        name = fields[step].type_name
        types.append(name)
    # The quaternion itself has no header; keep one flag per level below the root.
    has_header.append(False)
    has_child.append(False)
    reader = Reader(path, str(path), tuple(has_header), tuple(has_child))
    if reader.simple:
        dotted = '.'.join(step for step, _ in path.steps)
        reader.quaternion = attrgetter(dotted) if dotted else (lambda msg: msg)
        # The nearest header above the quaternion, and the child_frame_id beside it.
        levels = [i for i, flag in enumerate(has_header) if flag]
        if levels:
            prefix = [step for step, _ in path.steps[:levels[-1]]]
            reader.header = attrgetter('.'.join([*prefix, 'header']))
            if has_child[levels[-1]]:
                reader.child = attrgetter('.'.join([*prefix, 'child_frame_id']))
        if path.steps:
            last = path.steps[-1][0]
            if f'{last}_covariance' in {f.name for f in fields_of(types[-2])}:
                parent = [step for step, _ in path.steps[:-1]]
                reader.covariance = attrgetter('.'.join([*parent, f'{last}_covariance']))
    return reader
