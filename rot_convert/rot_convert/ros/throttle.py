"""
Throttled warnings that cost nothing while they are suppressed.

rclpy's ``logger.warning(..., throttle_duration_sec=...)`` builds a CallerId through
``inspect`` on every call, suppressed or not: tens of microseconds per message, more than a
conversion. A :class:`Throttle` checks a monotonic clock first and builds the text only when it
will be printed (``text % args``); it counts what it suppressed and says so in the next line.

"""

from time import monotonic


class Throttle:
    """
    At most one line per `period` seconds on `logger` (an rclpy logger).

    One Throttle per topic and kind of message, so one noisy topic does not hide another.
    ``warning(text, *args)`` / ``error(text, *args)`` log ``text % args``; both return whether
    they printed.

    """

    __slots__ = ('_logger', '_period', '_next', '_suppressed')

    def __init__(self, logger, period):
        self._logger = logger
        self._period = period
        self._next = 0.0
        self._suppressed = 0

    def _text(self, now, text, args):
        self._next = now + self._period
        line = text % args if args else text
        if self._suppressed:
            line += f' ({self._suppressed} more since the last shown)'
            self._suppressed = 0
        return line

    def warning(self, text, *args):
        """Log ``text % args`` as a warning unless one was logged less than a period ago."""
        now = monotonic()
        if now < self._next:
            self._suppressed += 1
            return False
        self._logger.warning(self._text(now, text, args))
        return True

    def error(self, text, *args):
        """Log ``text % args`` as an error unless one was logged less than a period ago."""
        now = monotonic()
        if now < self._next:
            self._suppressed += 1
            return False
        self._logger.error(self._text(now, text, args))
        return True
