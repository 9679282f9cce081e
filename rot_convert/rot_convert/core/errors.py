"""
The single exception type raised by the rotation core.

Every invalid input to the core raises :class:`ConversionError`; no other exception type escapes
:func:`rot_convert.convert`.
"""


class ConversionError(ValueError):
    """
    Raised for every invalid input; the message names the problem.

    It subclasses :class:`ValueError`, so callers that already catch ``ValueError`` keep working.

    """
