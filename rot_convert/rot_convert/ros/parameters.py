"""
The converter node's parameters: one record per parameter, and their validation.

:data:`PARAMETERS` is the source of the parameter reference: the descriptors that ``ros2 param
describe`` shows are built from it, and README, docs/node.md and config/converter.yaml are
checked against it. Validation lives here too, so that start-up (``-p`` / ``--params-file``)
and run-time changes (``ros2 param set``) give the same reasons.

The node holds exactly one :class:`Settings` at a time and replaces it as a whole when a
parameter changes, so each message is converted with one consistent set of values.

"""

from dataclasses import dataclass

from rcl_interfaces.msg import ParameterDescriptor, ParameterType

from rot_convert import CONVENTIONS, ConversionError, parse_convention
from rot_convert.ros.topics import INPUT_NAMES, OUTPUT_NAMES

_RESTART = ' Read-only: a change needs a restart of the node.'


def accepted_conventions():
    """Return the accepted euler_convention spellings as one comma-separated string."""
    return ', '.join(CONVENTIONS)


@dataclass(frozen=True, slots=True)
class Parameter:
    """
    One parameter of the node.

    Attributes
    ----------
    name : str
        The parameter name.
    kind : int
        Its ``rcl_interfaces.msg.ParameterType``.
    default : object
        The default value.
    read_only : bool
        Only settable at start-up.
    description : str
        What it does (the descriptor's description).
    accepted : str
        The values it accepts, in words (the descriptor's additional_constraints and every
        error message about it).

    """

    name: str
    kind: int
    default: object
    read_only: bool
    description: str
    accepted: str

    @property
    def type_name(self):
        """Return the type as the docs name it: ``string``, ``bool`` or ``string[]``."""
        return _TYPE_NAMES[self.kind]

    def descriptor(self):
        """Return a new ParameterDescriptor of this parameter."""
        return ParameterDescriptor(
            description=self.description + (_RESTART if self.read_only else ''),
            type=self.kind, read_only=self.read_only, additional_constraints=self.accepted)


_TYPE_NAMES = {ParameterType.PARAMETER_STRING: 'string',
               ParameterType.PARAMETER_BOOL: 'bool',
               ParameterType.PARAMETER_STRING_ARRAY: 'string[]'}

#: The node's parameters, in the order of the docs table.
PARAMETERS = (
    Parameter(
        'euler_convention', ParameterType.PARAMETER_STRING, 'sxyz', False,
        'Euler convention of ~/in/euler, ~/out/euler and of service requests that leave their '
        'convention empty; angles are in the order the convention names them. sxyz (default) '
        'is ROS roll, pitch, yaw (REP 103).',
        f'one of: {accepted_conventions()}'),
    Parameter(
        'input_degrees', ParameterType.PARAMETER_BOOL, False, False,
        'Angles of ~/in/euler and ~/in/rotation_vector in degrees instead of radians (REP 103: '
        'radians).',
        'true or false'),
    Parameter(
        'output_degrees', ParameterType.PARAMETER_BOOL, False, False,
        'Angles of ~/out/euler and ~/out/rotation_vector in degrees instead of radians.',
        'true or false'),
    Parameter(
        'continuous', ParameterType.PARAMETER_BOOL, False, False,
        'Make ~/out/quaternion, ~/out/euler and ~/out/rotation_vector of each input topic '
        'continuous with the previous output of the same input topic (no sign flips, no jumps '
        'at 180 degrees or at gimbal lock; values may leave their principal ranges). Per input '
        'topic and frame (frame_id, child_frame_id): a new frame starts afresh, a frame '
        'restarts when its stamp goes backwards, and all restart on any change of '
        'euler_convention, input_degrees, output_degrees or continuous.',
        'true or false'),
    Parameter(
        'inputs', ParameterType.PARAMETER_STRING_ARRAY, list(INPUT_NAMES), True,
        'Input topics ~/in/<name> to subscribe to.',
        f'a list of names from: {", ".join(INPUT_NAMES)}'),
    Parameter(
        'outputs', ParameterType.PARAMETER_STRING_ARRAY, list(OUTPUT_NAMES), True,
        'Output topics ~/out/<name> to publish on.',
        f'a list of names from: {", ".join(OUTPUT_NAMES)}'),
)

#: Name -> Parameter.
PARAMETER = {p.name: p for p in PARAMETERS}

#: Parameter defaults.
DEFAULTS = {p.name: p.default for p in PARAMETERS}

#: Parameters that only take effect at start-up (declared read_only).
READ_ONLY = tuple(p.name for p in PARAMETERS if p.read_only)

#: Parameters a run-time change of which rebuilds the conversion plan.
RUNTIME = tuple(p.name for p in PARAMETERS if not p.read_only)

#: Retired parameter -> why, and what to set instead. Each is still declared (no type, no
#: default), so that giving it at start-up stops the node with this reason (exit 2) and setting
#: it at run time is refused with it: rclpy would otherwise ignore an undeclared start-up value
#: without a word, and the old meaning must never change silently.
RETIRED = {
    'degrees': 'no longer exists: it set the input and the output angle units together; set '
               'input_degrees and output_degrees instead (both true is what degrees:=true did)',
}


class SettingsError(ValueError):
    """A parameter value the node does not accept; ``parameter`` names it."""

    def __init__(self, parameter, reason):
        super().__init__(f'parameter {parameter!r}: {reason}')
        self.parameter = parameter
        self.reason = reason


def check_convention(value):
    """
    Return the canonical name (e.g. 'sxyz') of an euler_convention value.

    Raises SettingsError naming the accepted spellings.

    """
    if not isinstance(value, str) or not value:
        raise SettingsError('euler_convention',
                            f'expected a non-empty string, got {value!r}; accepted: '
                            f'{accepted_conventions()}')
    try:
        return parse_convention(value).name
    except ConversionError as exc:
        raise SettingsError('euler_convention', str(exc)) from None


def check_bool(name, value):
    """Return the value of bool parameter `name` as a plain bool; SettingsError if not a bool."""
    if value is True or value is False:
        return value
    raise SettingsError(name, f'expected true or false, got {value!r}')


def check_names(parameter, value, accepted):
    """Return a tuple of topic names (duplicates dropped, order kept); SettingsError if bad."""
    if isinstance(value, str) or not all(isinstance(v, str) for v in value):
        raise SettingsError(parameter, f'expected a list of strings, got {value!r}; accepted: '
                                       f'{", ".join(accepted)}')
    unknown = [v for v in value if v not in accepted]
    if unknown:
        raise SettingsError(parameter, f'unknown name(s) {", ".join(map(repr, unknown))}; '
                                       f'accepted: {", ".join(accepted)}')
    return tuple(dict.fromkeys(value))


def check_change(name, value):
    """
    Validate a run-time change of parameter `name`; SettingsError with the reason if refused.

    Parameters the node does not own (``qos_overrides.*``, ``use_sim_time``) pass; rclpy guards
    its own read-only ones.

    """
    if name == 'euler_convention':
        check_convention(value)
    elif name in ('input_degrees', 'output_degrees', 'continuous'):
        check_bool(name, value)
    elif name in RETIRED:
        raise SettingsError(name, RETIRED[name])
    elif name in READ_ONLY:
        raise SettingsError(name, 'read-only: restart the node to change it')


def check_retired(values):
    """Raise SettingsError if a retired parameter was given (`values`: name -> value or None)."""
    for name, reason in RETIRED.items():
        if values.get(name) is not None:
            raise SettingsError(name, reason)


def retired_descriptor(name):
    """Return the ParameterDescriptor of retired parameter `name` (any type, says why)."""
    return ParameterDescriptor(description=f'Retired: {name} {RETIRED[name]}.',
                               dynamic_typing=True, additional_constraints='do not set')


def startup_reason(name, exc):
    """Return the message of a start-up value rclpy refused for parameter `name` (e.g. type)."""
    detail = exc.args[0] if exc.args else exc
    return (f'invalid start-up parameter {name!r} ({detail}); accepted: '
            f'{PARAMETER[name].accepted}')


@dataclass(frozen=True, slots=True)
class Settings:
    """
    One consistent set of the node's parameters, validated.

    Attributes
    ----------
    euler_convention : str
        Canonical name of the Euler convention (``'sxyz'``, ``'rzyx'``, ...), as the core
        accepts it without further parsing.
    input_degrees, output_degrees : bool
        Euler angles and rotation-vector magnitudes of the input topics, and of the output
        topics, in degrees (False: radians, REP 103).
    inputs, outputs : tuple of str
        Enabled topic names.
    continuous : bool
        Quaternion, Euler and rotation-vector outputs continuous per input topic
        (:class:`rot_convert.ros.plan.Stream`).

    """

    euler_convention: str
    input_degrees: bool
    output_degrees: bool
    inputs: tuple
    outputs: tuple
    continuous: bool = False

    def units(self):
        """Return the units in words, as the node logs them: 'input radians, output degrees'."""
        return (f'input {"degrees" if self.input_degrees else "radians"}, '
                f'output {"degrees" if self.output_degrees else "radians"}')

    @classmethod
    def from_values(cls, values):
        """Build settings from a mapping of parameter name -> value (``continuous`` optional)."""
        return cls(
            euler_convention=check_convention(values['euler_convention']),
            input_degrees=check_bool('input_degrees', values['input_degrees']),
            output_degrees=check_bool('output_degrees', values['output_degrees']),
            inputs=check_names('inputs', values['inputs'], INPUT_NAMES),
            outputs=check_names('outputs', values['outputs'], OUTPUT_NAMES),
            continuous=check_bool('continuous', values.get('continuous', False)),
        )

    def values(self):
        """Return the settings as a parameter name -> value dict."""
        return {'euler_convention': self.euler_convention,
                'input_degrees': self.input_degrees, 'output_degrees': self.output_degrees,
                'continuous': self.continuous, 'inputs': list(self.inputs),
                'outputs': list(self.outputs)}
