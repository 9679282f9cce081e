"""
The converter node's effective settings: one immutable record, validated as a whole.

The node holds exactly one :class:`Settings` at a time and replaces it as a whole when a parameter
changes, so each message is converted with one consistent set of values. Validation lives here so
that start-up (``-p`` / ``--params-file``) and run-time changes (``ros2 param set``) give the same
reasons. Nothing here imports rclpy.
"""

from dataclasses import dataclass

from rot_convert import CONVENTIONS, ConversionError, parse_convention

#: Input topic suffixes (``~/in/<name>``), in the order of the docs table.
INPUTS = ('pose', 'quaternion', 'euler', 'rodrigues', 'rotation_vector', 'imu', 'odom',
          'transform')

#: Output topic suffixes (``~/out/<name>``), in the order of the docs table.
OUTPUTS = ('quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose')

#: Parameter defaults.
DEFAULTS = {
    'euler_convention': 'sxyz',
    'degrees': False,
    'inputs': list(INPUTS),
    'outputs': list(OUTPUTS),
}

#: Parameters that only take effect at start-up (declared read_only).
READ_ONLY = ('inputs', 'outputs')


class SettingsError(ValueError):
    """A parameter value the node does not accept; ``parameter`` names it."""

    def __init__(self, parameter, reason):
        super().__init__(f'parameter {parameter!r}: {reason}')
        self.parameter = parameter
        self.reason = reason


def accepted_conventions():
    """Return the accepted euler_convention spellings as one comma-separated string."""
    return ', '.join(CONVENTIONS)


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


def check_degrees(value):
    """Return a degrees value as a plain bool; SettingsError if it is not a bool."""
    if value is True or value is False:
        return value
    raise SettingsError('degrees', f'expected true or false, got {value!r}')


def check_names(parameter, value, accepted):
    """Return a tuple of topic suffixes (duplicates dropped, order kept); SettingsError if bad."""
    if isinstance(value, str) or not all(isinstance(v, str) for v in value):
        raise SettingsError(parameter, f'expected a list of strings, got {value!r}; accepted: '
                                       f'{", ".join(accepted)}')
    unknown = [v for v in value if v not in accepted]
    if unknown:
        raise SettingsError(parameter, f'unknown name(s) {", ".join(map(repr, unknown))}; '
                                       f'accepted: {", ".join(accepted)}')
    return tuple(dict.fromkeys(value))


@dataclass(frozen=True, slots=True)
class Settings:
    """
    One consistent set of the node's parameters, validated.

    Attributes
    ----------
    euler_convention : str
        Canonical name of the Euler convention (``'sxyz'``, ``'rzyx'``, ...), as the core
        accepts it without further parsing.
    degrees : bool
        Euler angles and rotation-vector magnitudes in degrees (topics and service default).
    inputs, outputs : tuple of str
        Enabled topic suffixes.

    """

    euler_convention: str
    degrees: bool
    inputs: tuple
    outputs: tuple

    @classmethod
    def from_values(cls, values):
        """Build settings from a mapping of parameter name -> value; SettingsError if bad."""
        return cls(
            euler_convention=check_convention(values['euler_convention']),
            degrees=check_degrees(values['degrees']),
            inputs=check_names('inputs', values['inputs'], INPUTS),
            outputs=check_names('outputs', values['outputs'], OUTPUTS),
        )

    def values(self):
        """Return the settings as a parameter name -> value dict."""
        return {'euler_convention': self.euler_convention, 'degrees': self.degrees,
                'inputs': list(self.inputs), 'outputs': list(self.outputs)}
