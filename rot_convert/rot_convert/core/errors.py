"""
The single exception type raised by the rotation core, and how errors show values.

Every invalid input to the core raises :class:`ConversionError`; no other exception type escapes
a public function of :mod:`rot_convert`.

"""


class ConversionError(ValueError):
    """
    Raised for every invalid input; the message names the problem.

    It subclasses :class:`ValueError`, so callers that already catch ``ValueError`` keep working.

    """


def describe(obj, limit=60):
    """
    Return a short repr of obj for error messages (never raises).

    >>> describe('false')
    "'false'"

    """
    try:
        text = repr(obj)
    except Exception:  # noqa: BLE001 - a hostile __repr__ must not escape
        text = '<%s>' % type(obj).__name__
    if len(text) > limit:
        text = text[:limit] + '...'
    return text
