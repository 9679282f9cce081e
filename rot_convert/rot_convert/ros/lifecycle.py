"""
Start, run and stop a node process cleanly, however many SIGINT/SIGTERM arrive and whenever.

A terminal's Ctrl-C under ``ros2 launch`` delivers two SIGINTs: the terminal's, then the one
launch forwards. Python's default SIGINT handler raises KeyboardInterrupt at whatever line runs,
for example inside ``destroy_node()`` during clean-up, which ends the process with a traceback
and exit code -2. So :func:`run`:

1. installs its own SIGINT/SIGTERM handlers first, before rclpy is imported; they only record
   the signal (:class:`rot_convert.startup.StopFlag`), never raise;
2. calls ``rclpy.init``, whose handlers chain to those: the first signal shuts the context down
   and wakes the executor, so the spin ends;
3. from clean-up on, ignores both signals (``SIG_IGN`` also survives interpreter finalisation,
   which would otherwise restore the default handlers and let a late signal kill the process).

The exit code is 0 for every signal-initiated stop, 2 when the node cannot start.

The executables' entry points (:mod:`rot_convert.ros.entry_points`) install the same handlers
before they import the node, so that they are in place before the slow imports (rclpy, numpy,
the message types) begin. This module imports only the standard library at import time.

"""

import sys

from rot_convert.startup import STOP, StopFlag


class StartupError(RuntimeError):
    """The node cannot start with the given parameters; the message says why."""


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
        StopFlag.ignore()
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
