"""
Start-up signal safety: a Ctrl-C or SIGTERM at any moment of a tool's start is a clean stop.

Every executable (the node, ``rot-convert``, ``echo``, ``bag``) starts the same way:

1. Its console script imports the entry point directly (:data:`SCRIPT_TEMPLATE`, which setup.py
   gives setuptools' script writer): setuptools' own template first imports importlib.metadata
   and looks the entry point up, 35 to 85 ms on a loaded machine in which a Ctrl-C ends in a
   traceback.
2. ``import rot_convert`` imports only the standard library: the package's public names load
   the core (and numpy) on first use (PEP 562, rot_convert/__init__.py).
3. The entry point installs a :class:`StopFlag` before it imports anything slow (the node, the
   core, rclpy, the message types). The flag only records the signal; the command's loop (or
   rclpy, whose handlers chain to it) ends at its next check.
4. From clean-up on both signals are ignored (:meth:`StopFlag.ignore`; ``SIG_IGN`` also survives
   interpreter finalisation, which would otherwise restore the default handlers): under ``ros2
   launch`` Ctrl-C delivers SIGINT twice.

This module imports only the standard library and nothing of rot_convert (the window before the
flag is in place stays short). test_early_signals.py and test_core_lazy_import.py hold it to
this.

"""

import signal

#: The signals that stop a tool.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)

#: The console scripts that ``setup.py install`` / ``develop`` (colcon) write to lib/rot_convert:
#: the entry point imported directly, as pip's scripts do (no importlib.metadata look-up).
SCRIPT_TEMPLATE = """\
# -*- coding: utf-8 -*-
# rot_convert console script: imports its entry point directly (no importlib.metadata look-up).
import sys

from {module} import {function}

if __name__ == '__main__':
    sys.exit({function}())
"""


class StopFlag:
    """
    SIGINT/SIGTERM handlers that only record that a stop was asked for (safe at any moment).

    :meth:`install` (once per flag; later calls do nothing) keeps the handlers it replaced;
    :meth:`restore` puts them back for callers in the same process, unless a stop was asked for.
    """

    def __init__(self):
        self.received = []
        self._previous = None

    @property
    def requested(self):
        """Return whether a stop signal arrived."""
        return bool(self.received)

    def __call__(self, signum, frame):
        """Record the stop; the command's main loop ends at its next check."""
        self.received.append(signum)

    def install(self):
        """Make this the handler of both stop signals (once); return the flag."""
        if self._previous is None:
            self._previous = {signum: signal.signal(signum, self) for signum in STOP_SIGNALS}
        return self

    def restore(self):
        """
        Put back the handlers :meth:`install` replaced, unless a stop was asked for.

        After a stop request the process is ending: further signals are then ignored instead
        (Ctrl-C under ``ros2 launch`` sends a second SIGINT, which the default handler would
        turn into a traceback or a death by signal just before the clean exit).
        """
        previous, self._previous = self._previous, None
        if self.requested:
            self.ignore()
        elif previous is not None:
            for signum, handler in previous.items():
                signal.signal(signum, handler)

    @staticmethod
    def ignore():
        """Ignore further stop signals: the process is stopping anyway."""
        for signum in STOP_SIGNALS:
            signal.signal(signum, signal.SIG_IGN)


#: The node process's stop flag (one per process: signal handlers are process-wide).
STOP = StopFlag()
