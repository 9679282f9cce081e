"""
The finder: where the orientations are in a ROS message type, for the node, echo and the bag tool.

A message type is walked through its field definitions, recursively and through arrays, and
every field of type ``geometry_msgs/msg/Quaternion`` is an orientation. The walk needs only a
function ``fields_of(type_name)`` that lists a type's fields, so the same finder serves rclpy's
generated classes (:func:`rclpy_fields_of`) and rosbags' typestore (which the bag tool adapts).

Type names are normalised to ``package/msg/Type`` (rclpy spells ``std_msgs/Header``, rosbags
``std_msgs/msg/Header``). Messages themselves are read by :mod:`rot_convert.orientations.reader`,
by attribute, which rclpy messages and rosbags' dataclasses share.

This module imports no rclpy; :func:`rclpy_fields_of` imports message packages on demand.
"""

from dataclasses import dataclass
import importlib
import re

#: The type whose fields are orientations.
QUATERNION_TYPE = 'geometry_msgs/msg/Quaternion'
#: The type of a ``header`` field that carries a stamp and a frame_id.
HEADER_TYPE = 'std_msgs/msg/Header'
#: Message nesting deeper than this is refused (ROS types cannot recurse; this is a guard).
MAX_DEPTH = 32

_SEQUENCE = re.compile(r'^sequence<\s*([^,>]+?)\s*(?:,\s*\d+\s*)?>$')
_ARRAY = re.compile(r'^(.+?)\[\s*(?:<=)?\s*\d*\s*\]$')


@dataclass(frozen=True)
class Field:
    """
    One field of a message type, as :func:`quaternion_paths` needs it.

    ``type_name`` is the normalised name of a message type, or None for primitive types (numbers,
    strings); ``sequence`` is true for arrays and sequences of any length.
    """

    name: str
    type_name: str | None
    sequence: bool


@dataclass(frozen=True)
class FieldPath:
    """
    The path from a message to one orientation: (field name, is-a-sequence) steps.

    ``str(path)`` is the path as users write it: ``pose.pose.orientation``,
    ``poses[].orientation`` for every element of a sequence.
    """

    steps: tuple[tuple[str, bool], ...]

    def __str__(self):
        return '.'.join(name + ('[]' if sequence else '') for name, sequence in self.steps)


def normalise_type(type_name):
    """
    Return ``package/msg/Type`` for ``package/Type`` or ``package/msg/Type``.

    >>> normalise_type('std_msgs/Header')
    'std_msgs/msg/Header'
    >>> normalise_type('geometry_msgs/msg/Quaternion')
    'geometry_msgs/msg/Quaternion'
    """
    parts = type_name.strip().split('/')
    if len(parts) == 2:
        return f'{parts[0]}/msg/{parts[1]}'
    return '/'.join(parts)


def quaternion_paths(type_name, fields_of):
    """
    Return every path from a message of ``type_name`` to a geometry_msgs/msg/Quaternion.

    Paths come depth first, in field order. ``fields_of(type_name)`` returns the
    :class:`Field` records of a normalised message type name. A message that is itself a
    Quaternion gives one empty path.

    >>> types = {'my/msg/Arm': [Field('base', 'geometry_msgs/msg/Pose', False),
    ...                         Field('links', 'geometry_msgs/msg/Pose', True)],
    ...          'geometry_msgs/msg/Pose': [Field('position', 'geometry_msgs/msg/Point', False),
    ...                                     Field('orientation', QUATERNION_TYPE, False)],
    ...          'geometry_msgs/msg/Point': [Field('x', None, False)]}
    >>> [str(p) for p in quaternion_paths('my/msg/Arm', types.__getitem__)]
    ['base.orientation', 'links[].orientation']
    """
    found = []

    def walk(name, steps):
        if len(steps) > MAX_DEPTH:
            raise ValueError(f'message type {type_name} nests deeper than {MAX_DEPTH} levels')
        if name == QUATERNION_TYPE:
            found.append(FieldPath(tuple(steps)))
            return
        for field in fields_of(name):
            if field.type_name is not None:
                walk(field.type_name, [*steps, (field.name, field.sequence)])

    walk(normalise_type(type_name), [])
    return tuple(found)


def _element_type(field_type):
    """Return (element type, is_sequence) of an rclpy field type string."""
    match = _SEQUENCE.match(field_type)
    if match:
        return match.group(1), True
    match = _ARRAY.match(field_type)
    if match:
        return match.group(1), True
    return field_type, False


def message_class(type_name):
    """
    Import and return the rclpy message class of ``package/msg/Type`` (or ``package/Type``).

    Raises ImportError naming the package to build or source when it cannot be imported, and
    ValueError for a malformed name.
    """
    parts = normalise_type(type_name).split('/')
    if len(parts) != 3 or not all(parts):
        raise ValueError(f'not a message type name: {type_name!r}')
    package, kind, name = parts
    try:
        module = importlib.import_module(f'{package}.{kind}')
    except ImportError as error:
        raise ImportError(
            f'cannot import {package}.{kind} for {type_name}: source the workspace that '
            f'builds {package!r} ({error})') from error
    try:
        return getattr(module, name)
    except AttributeError:
        raise ImportError(f'{package}.{kind} has no type {name!r}') from None


def rclpy_fields_of(type_name):
    """
    Return the :class:`Field` records of an rclpy message type, for :func:`quaternion_paths`.

    Primitive fields (numbers, strings, and arrays of them) have ``type_name`` None.
    """
    fields = []
    for name, field_type in message_class(type_name).get_fields_and_field_types().items():
        element, sequence = _element_type(field_type)
        nested = normalise_type(element) if '/' in element else None
        fields.append(Field(name, nested, sequence))
    return fields
