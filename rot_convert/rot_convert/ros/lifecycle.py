"""
Start, run and stop a node process cleanly, however many SIGINT/SIGTERM arrive and whenever.

A terminal's Ctrl-C under ``ros2 launch`` delivers two SIGINTs: the terminal's, then the one
launch forwards. Python's default SIGINT handler raises KeyboardInterrupt at whatever line runs,
for example inside ``destroy_node()`` during clean-up, which ends the process with a traceback
and exit code -2. So :func:`run`:

1. installs its own SIGINT/SIGTERM handlers first, before rclpy is imported; they only record
   the signal (:class:`StopSignals`), never raise;
2. calls ``rclpy.init``, whose handlers chain to those: the first signal shuts the context down
   and wakes the executor, so the spin ends;
3. from clean-up on, ignores both signals (``SIG_IGN`` also survives interpreter finalisation,
   which would otherwise restore the default handlers and let a late signal kill the process).

The exit code is 0 for every signal-initiated stop, 2 when the node cannot start.

This module imports only the standard library at import time, so the handlers are in place
before the slow imports (rclpy, the node) begin.

"""

import signal
import sys

#: The signals that stop the node.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StartupError(RuntimeError):
    """The node cannot start with the given parameters; the message says why."""


class StopSignals:
    """SIGINT and SIGTERM handlers that record a stop request and never raise."""

    def __init__(self):
        self.received = []
        self._installed = False

    @property
    def requested(self):
        """Return whether a stop signal arrived."""
        return bool(self.received)

    def install(self):
        """Install the recording handlers (before ``rclpy.init``, so that rclpy chains to them)."""
        if not self._installed:
            for signum in STOP_SIGNALS:
                signal.signal(signum, self._record)
            self._installed = True
        return self

    def _record(self, signum, frame):
        self.received.append(signum)

    @staticmethod
    def ignore():
        """Ignore further stop signals: the process is stopping anyway."""
        for signum in STOP_SIGNALS:
            signal.signal(signum, signal.SIG_IGN)


#: The process's stop signals (one per process: signal handlers are process-wide).
STOP = StopSignals()


def converter():
    """
    Run the converter node (the ``converter`` executable and ``python -m rot_convert``).

    The handlers go in before the node's slow imports (rclpy, numpy, the message types), so that
    even a signal during those is a clean stop.

    """
    STOP.install()
    from rot_convert.ros.node import main

    return main()


def managed_converter():
    """
    Run the managed (lifecycle) converter node (the ``managed_converter`` executable).

    As :func:`converter`: the stop handlers first, the node's modules after them.

    """
    STOP.install()
    from rot_convert.ros.managed import main

    return main()


def run(make_node, *, args=None, executor=None, name='node', after_start=None):
    """
    Run the node `make_node()` builds until SIGINT or SIGTERM; return the exit code.

    `executor` is passed to :func:`rot_convert.ros.executors.make_executor`; `name` names the
    logger of start-up failures; ``after_start(node, argv)`` runs once the node exists (argv:
    the arguments rclpy was initialised with). Exit codes: 0 on a clean stop (any number of
    signals at any moment), 2 when the node cannot start (:class:`StartupError`, an unknown
    executor); any other exception while no stop was requested is a bug and propagates.

    """
    stop = STOP.install()
    import rclpy  # after the handlers: a signal during these slow imports is a clean stop
    from rclpy.executors import ExternalShutdownException
    import rclpy.signals

    from rot_convert.ros import executors

    argv = sys.argv if args is None else args
    rclpy.init(args=argv)
    context = rclpy.get_default_context()
    spinner = node = None
    code = 0
    try:
        if not stop.requested:
            spinner = executors.make_executor(executor, context)
            node = make_node()
            if after_start is not None:
                after_start(node, argv)
            spinner.add_node(node)
        if not stop.requested:
            executors.spin(spinner, context)
    except (StartupError, executors.UnknownExecutorError) as exc:
        if not stop.requested:
            rclpy.logging.get_logger(name).fatal(str(exc))
            code = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if context.ok() and not stop.requested:
            raise
        # A signal shut the context down while rclpy was between its own checks (during
        # set-up, or building the executor's wait set: "RCLError: failed to initialize wait
        # set: the given context is not valid"): still a clean stop.
    finally:
        StopSignals.ignore()
        # rclpy handles signals in a thread of its own; stop it before tearing anything down, or
        # a late signal races the clean-up (seen: the EventsExecutor aborting with "Destroying
        # callback manager with callbacks remaining").
        rclpy.signals.uninstall_signal_handlers()
        _clean_up(spinner, node)
        rclpy.try_shutdown()
    return code


def _clean_up(spinner, node):
    """
    Shut the executor down first, then destroy the node.

    The order matters for rclpy's EventsExecutor: ``remove_node`` only schedules the release of
    the node's entities for its next spin, and ``shutdown`` releases them at once, which needs
    them alive. Destroying the node before that left callbacks registered in the executor, and
    its destructor then aborted the process ("Destroying callback manager with callbacks
    remaining", exit -6; seen 1 in 16 repeated-signal stops on a loaded machine).
    """
    if spinner is not None:
        spinner.shutdown(timeout_sec=5.0)
    if node is not None:
        node.destroy_node()
