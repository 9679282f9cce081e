"""
The registry of representations: one frozen :class:`Representation` record per representation.

A record says everything the rest of rot_convert needs to know about a representation: its
name, its value names (and so how many values one rotation has), the layout text ``rot-convert
--list`` shows, which values are angles (in radians, or degrees with ``degrees=True``), whether it
takes an Euler convention, how :mod:`rot_convert.core.continuity` continues it, its identity
rotation, and its hooks: the module holding ``to_unit_quaternion``, ``from_unit_quaternion``
(one rotation) and ``to_unit_quaternion_rows``, ``from_unit_quaternion_rows`` ((N, k) arrays),
see :mod:`rot_convert.core`. Every table of representation facts (the hub's routes, the
continuity kinds, the testing samples, the bag's value names, the command line's layouts) is
derived from here.

:func:`register` adds a record (for example in a test; the seven of :data:`BUILT_IN` are
registered at import) and :func:`unregister` removes it again; the hub forgets its cached routes
on either. Asking for an unknown name raises ConversionError naming the accepted ones. This module
needs only the standard library (the hooks module is imported on first use).

"""

from dataclasses import dataclass
import importlib

from rot_convert.core.errors import ConversionError, describe

#: The hook functions every representation's module defines (see :mod:`rot_convert.core`).
HOOKS = ('to_unit_quaternion', 'from_unit_quaternion', 'to_unit_quaternion_rows',
         'from_unit_quaternion_rows')
#: How :mod:`rot_convert.core.continuity` continues a representation (None: it cannot).
CONTINUITY_KINDS = ('sign', 'euler', 'rotation_vector', 'axis_angle', 'mrp', 'unique')
#: ROS names of the angles of the two conventions ROS uses (REP 103), for value names.
ROS_ANGLES = {'sxyz': ('roll', 'pitch', 'yaw'), 'rzyx': ('yaw', 'pitch', 'roll')}


@dataclass(frozen=True)
class Representation:
    """
    What one representation is (see the module docstring).

    ``names`` are the value names in order (an Euler record's are placeholders: its names come
    from the convention, see :func:`value_names`); ``angles`` the indices of the values that are
    angles; ``continuity`` one of :data:`CONTINUITY_KINDS` or None; ``hooks`` the hooks module,
    as a module or its dotted name; ``note`` a short description for output summaries.
    """

    name: str
    names: tuple
    layout: str
    identity: tuple
    hooks: object
    angles: tuple = ()
    convention: bool = False
    continuity: str = None
    note: str = ''

    @property
    def count(self):
        """Return the number of values of one rotation."""
        return len(self.names)

    @property
    def degrees(self):
        """Return whether ``degrees=True`` changes any of its values (it has angles)."""
        return bool(self.angles)


#: The seven representations of rot_convert, in the order of the docs tables.
BUILT_IN = (
    Representation(
        'quaternion', ('x', 'y', 'z', 'w'),
        'x y z w (scalar last, normalised; output canonical, w >= 0)',
        (0.0, 0.0, 0.0, 1.0), 'rot_convert.core.quaternion', continuity='sign',
        note='x y z w, w >= 0'),
    Representation(
        'matrix', tuple(f'r{i}{j}' for i in range(3) for j in range(3)),
        'r00 r01 r02 r10 r11 r12 r20 r21 r22 (row-major, orthonormal, det +1)',
        (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0), 'rot_convert.core.matrix',
        continuity='unique'),
    Representation(
        'euler', ('a', 'b', 'c'),
        'a b c (the three angles of the convention, in its order; rad or --degrees)',
        (0.0, 0.0, 0.0), 'rot_convert.core.euler', angles=(0, 1, 2), convention=True,
        continuity='euler'),
    Representation(
        'rodrigues', ('gx', 'gy', 'gz'),
        'gx gy gz (Gibbs vector, axis * tan(angle / 2); none for 180 degrees)',
        (0.0, 0.0, 0.0), 'rot_convert.core.rodrigues', continuity='unique'),
    Representation(
        'rotation_vector', ('vx', 'vy', 'vz'), 'vx vy vz (axis * angle; rad or --degrees)',
        (0.0, 0.0, 0.0), 'rot_convert.core.rotation_vector', angles=(0, 1, 2),
        continuity='rotation_vector'),
    Representation(
        'mrp', ('px', 'py', 'pz'),
        'px py pz (modified Rodrigues parameters, axis * tan(angle / 4))',
        (0.0, 0.0, 0.0), 'rot_convert.core.mrp', continuity='mrp'),
    Representation(
        'axis_angle', ('ax', 'ay', 'az', 'angle'),
        'ax ay az angle (unit axis, angle in [0, pi]; rad or --degrees)',
        (1.0, 0.0, 0.0, 0.0), 'rot_convert.core.axis_angle', angles=(3,),
        continuity='axis_angle'),
)

_RECORDS = {}
_MODULES = {}  # name -> the imported hooks module, checked
_LISTENERS = []


def register(record):
    """Add a representation (ConversionError if its name is taken or the record is invalid)."""
    if not isinstance(record, Representation):
        raise ConversionError('register expects a Representation, got %s' % describe(record))
    if record.name in _RECORDS:
        raise ConversionError('representation %r is already registered' % record.name)
    if record.continuity not in CONTINUITY_KINDS + (None,):
        raise ConversionError('representation %r: unknown continuity kind %r; accepted: %s'
                              % (record.name, record.continuity, ', '.join(CONTINUITY_KINDS)))
    if len(record.identity) != record.count or not all(
            0 <= i < record.count for i in record.angles):
        raise ConversionError('representation %r: identity or angle slots do not fit its %d '
                              'values' % (record.name, record.count))
    _RECORDS[record.name] = record
    _changed()


def unregister(name):
    """Remove a registered representation (the hub forgets its routes)."""
    get(name)
    del _RECORDS[name]
    _MODULES.pop(name, None)
    _changed()


def on_change(callback):
    """Call ``callback()`` after every register() and unregister() (the hub's route cache)."""
    _LISTENERS.append(callback)


def _changed():
    for callback in _LISTENERS:
        callback()


def names():
    """Return the names of the registered representations, built-in ones first."""
    return tuple(_RECORDS)


def records():
    """Return the registered records, in the order of :func:`names`."""
    return tuple(_RECORDS.values())


def get(name):
    """Return the record of ``name``; ConversionError naming the accepted ones if unknown."""
    try:
        found = _RECORDS.get(name)
    except Exception:  # noqa: BLE001 - unhashable or hostile objects are unknown names
        found = None
    if found is None:
        raise ConversionError('unknown representation %s; accepted: %s'
                              % (describe(name), ', '.join(_RECORDS)))
    return found


def hooks(name):
    """Return the hooks module of ``name``, imported; ConversionError naming a missing hook."""
    module = _MODULES.get(name)
    if module is not None:
        return module
    record = get(name)
    module = record.hooks
    if isinstance(module, str):
        module = importlib.import_module(module)
    missing = [hook for hook in HOOKS if not callable(getattr(module, hook, None))]
    if missing:
        raise ConversionError('representation %r: its hooks module %s lacks %s'
                              % (name, getattr(module, '__name__', module), ', '.join(missing)))
    _MODULES[name] = module
    return module


def takes_convention(name):
    """Return whether ``name`` takes an Euler convention (only euler does)."""
    return get(name).convention


def takes_degrees(name):
    """Return whether ``degrees=True`` changes values of ``name`` (not for a quaternion)."""
    return get(name).degrees


def value_names(name, convention=None, degrees=False):
    """
    Return the names of ``name``'s values with units of its angles (``roll_deg``, ``angle_rad``).

    Euler angles are named roll/pitch/yaw for ``sxyz`` and ``rzyx``, otherwise after their
    position and axis (``a_z_rad``, ``b_x_rad``, ``c_z_rad`` for ``rzxz``); unitless values keep
    their plain names (``x``, ``r00``).

    >>> value_names('axis_angle', degrees=True)
    ('ax', 'ay', 'az', 'angle_deg')

    """
    from rot_convert.core.conventions import parse_convention

    record = get(name)
    unit = '_deg' if degrees else '_rad'
    base = record.names
    if record.convention:
        conv = parse_convention(convention)
        base = ROS_ANGLES.get(conv.name) or tuple(
            f'{pos}_{axis}' for pos, axis in zip(base, conv.name[1:], strict=True))
    return tuple(value + (unit if i in record.angles else '') for i, value in enumerate(base))


def layouts():
    """Return {name: layout text} of every registered representation (``rot-convert --list``)."""
    return {record.name: record.layout for record in _RECORDS.values()}


def describe_output(name, convention=None, degrees=False):
    """
    Return what the values of ``name`` are, for a summary line.

    >>> describe_output('euler', 'rzyx', degrees=True)
    'euler rzyx (about z y x, rotating axes) in degrees'
    >>> describe_output('axis_angle')
    'axis_angle (angle in radians)'

    """
    from rot_convert.core.conventions import parse_convention

    record = get(name)
    unit = 'degrees' if degrees else 'radians'
    if record.convention:
        conv = parse_convention(convention)
        if conv.name == 'sxyz':
            angles = ' '.join(ROS_ANGLES['sxyz'])
        else:
            frame = 'static' if conv.extrinsic else 'rotating'
            angles = f'about {" ".join(conv.name[1:])}, {frame} axes'
        return f'{name} {conv.name} ({angles}) in {unit}'
    if record.angles:
        what = ('norm' if len(record.angles) == record.count
                else ' '.join(record.names[i] for i in record.angles))
        return f'{name} ({what} in {unit})'
    if record.note:
        return f'{name} ({record.note})'
    return name


for _record in BUILT_IN:
    register(_record)
del _record
