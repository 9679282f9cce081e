"""
``--start`` and ``--end``: a window of the bag's receive times.

A bound is one of:

- epoch seconds, ``1700000000.25`` (decimals exact to the nanosecond);
- an ISO 8601 time, ``2023-11-14T22:13:20.25Z`` or with an offset (``+01:00``); without one it
  is UTC;
- relative to the bag's first message, ``+10s``, ``+1.5``, ``+2min``, ``+250ms`` (a leading ``+``).

Messages received at ``start <= t <= end`` are read (both bounds included).
"""

from datetime import datetime, UTC
from decimal import Decimal, InvalidOperation
import re

_NS = 1_000_000_000
_UNITS = {'': 1, 's': 1, 'ms': Decimal('0.001'), 'min': 60, 'h': 3600}
_RELATIVE = re.compile(r'\+\s*(\d+(?:\.\d*)?|\.\d+)\s*(s|ms|min|h)?')
_EPOCH = datetime(1970, 1, 1, tzinfo=UTC)


class TimeBound:
    """One parsed bound: ``relative`` (to the bag's start) or not, and ``ns``."""

    def __init__(self, text):
        self.text = text
        self.relative, self.ns = _parse(text.strip())

    def resolve(self, start_ns):
        """Return the bound in epoch ns, given the bag's first receive time (ns or None)."""
        if not self.relative:
            return self.ns
        return (start_ns or 0) + self.ns


def _seconds_ns(number):
    return int((number * _NS).to_integral_value())


def _parse(text):
    match = _RELATIVE.fullmatch(text)
    if match is not None:
        return True, _seconds_ns(Decimal(match.group(1)) * _UNITS[match.group(2) or ''])
    try:
        return False, _seconds_ns(Decimal(text))
    except InvalidOperation:
        pass
    iso = text[:-1] + '+00:00' if text.endswith(('Z', 'z')) else text
    fraction = re.search(r'\.(\d+)', iso)
    try:
        when = datetime.fromisoformat(re.sub(r'\.\d+', '', iso, count=1))
    except ValueError:
        raise ValueError(f'expected epoch seconds (1700000000.5), an ISO time '
                         f'(2023-11-14T22:13:20Z) or a time after the bag start (+10s), got '
                         f'{text!r}') from None
    if when.tzinfo is None:
        when = when.replace(tzinfo=UTC)
    whole = (when - _EPOCH) // _EPOCH.resolution  # microseconds, exact
    ns = int(whole) * 1000
    if fraction is not None:
        ns += int(fraction.group(1)[:9].ljust(9, '0'))
    return False, ns


def window(start, end, start_ns):
    """Return ``(start, stop)`` in ns for :meth:`Bag.messages` (stop excluded), or Nones."""
    low = None if start is None else start.resolve(start_ns)
    high = None if end is None else end.resolve(start_ns) + 1
    return low, high
