"""
What one conversion request may ask: the checks `rot-convert` and the ~/convert service share.

A request names an input and an output representation and, for Euler angles, their conventions.
:func:`check_request` refuses what does not make sense as a whole (an unknown representation, a
convention that is not accepted, a convention given for a representation that is not ``euler``)
with one reason, the same text on the command line (exit 2) and in the service's answer
(``success: false``). Everything about the values themselves (count, finiteness, orthonormality)
is the core's to refuse.

:func:`convert_units` converts with separate input and output units: the core's
:func:`rot_convert.convert` takes one ``degrees`` for both, so mixed units go through the
(unitless) quaternion.

This module imports only the standard library at import time (the core loads on first use).

"""

import rot_convert


class RequestError(ValueError):
    """
    A request that makes no sense as a whole; the message says why (see check_request).

    A ValueError, not the core's ConversionError: defining that subclass would load the core
    (numpy) when this module is imported, before the command-line tools set up their signals.
    """


def check_request(from_repr, to_repr, from_convention=None, to_convention=None):
    """
    Check the names of a conversion request; return (from convention, to convention).

    `from_convention` / `to_convention` are None (or '') for the caller's default (the command
    line's sxyz, the node's euler_convention); a given one is returned canonical (``'sxyz'``,
    ...), an absent one as None.
    Raises :class:`RequestError` naming what is wrong and what is accepted, e.g.
    ``to_convention (--to-convention) applies only when the output representation is euler,
    not matrix`` (the service's field and the command line's option, in one text).

    """
    for name in (from_repr, to_repr):
        if not isinstance(name, str) or name not in rot_convert.REPRESENTATIONS:
            raise RequestError('unknown representation %r; accepted: %s'
                               % (name, ', '.join(rot_convert.REPRESENTATIONS)))
    canonical = []
    for side, name, convention in (('from', from_repr, from_convention),
                                   ('to', to_repr, to_convention)):
        if convention is None or convention == '':
            canonical.append(None)
            continue
        try:
            parsed = rot_convert.parse_convention(convention)
        except rot_convert.ConversionError as exc:
            raise RequestError(str(exc)) from None
        if name != 'euler':
            raise RequestError('%s_convention (--%s-convention) applies only when the %s '
                               'representation is euler, not %s'
                               % (side, side, 'input' if side == 'from' else 'output', name))
        canonical.append(parsed.name)
    return tuple(canonical)


def convert_units(values, from_repr, to_repr, *, from_convention=None, to_convention=None,
                  input_degrees=False, output_degrees=False):
    """
    Convert like :func:`rot_convert.convert`, with the input's and the output's angle units apart.

    `input_degrees`: Euler angles, rotation-vector magnitude or axis-angle angle of `values` in
    degrees; `output_degrees`: those of the result. Equal units are one core call; different
    ones go through the canonical quaternion (two core calls, same result to rounding).
    Raises ConversionError like the core.

    """
    if input_degrees == output_degrees or from_repr == 'quaternion' or to_repr == 'quaternion':
        # A quaternion has no unit: the core's single flag is the other side's.
        degrees = output_degrees if from_repr == 'quaternion' else input_degrees
        return rot_convert.convert(values, from_repr, to_repr, from_convention=from_convention,
                                   to_convention=to_convention, degrees=degrees)
    q = rot_convert.convert(values, from_repr, 'quaternion', from_convention=from_convention,
                            degrees=input_degrees)
    return rot_convert.convert(q, 'quaternion', to_repr, to_convention=to_convention,
                               degrees=output_degrees)
