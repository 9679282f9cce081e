"""
The executor that runs the node, and how it is spun; shared with bench/relay.py.

``make_executor(name)`` builds one of :data:`EXECUTORS`; ``spin(executor)`` runs it until its
context shuts down (SIGINT/SIGTERM through rclpy's handlers, or ``rclpy.shutdown()``).

- ``'events'`` (the default): rclpy's experimental ``EventsExecutor``, the faster of the two
  in the side-by-side speed benchmark (the figures: docs/speed.md, "EventsExecutor").
- ``'single'``: rclpy's ``SingleThreadedExecutor``.

The environment variable ``ROT_CONVERT_EXECUTOR`` chooses when no name is given, for the node
and for ``rot-convert echo`` alike (case and surrounding spaces do not matter; an unknown name
is refused, exit 2).

"""

import os

import rclpy
from rclpy.executors import Executor, SingleThreadedExecutor
from rclpy.task import Future

#: Executor names: the values of ROT_CONVERT_EXECUTOR.
EXECUTORS = ('single', 'events')

#: The executor used when neither an argument nor ROT_CONVERT_EXECUTOR names one.
DEFAULT = 'events'

#: Environment variable naming the executor.
ENVIRONMENT = 'ROT_CONVERT_EXECUTOR'

#: Seconds per slice of an EventsExecutor spin (see :func:`spin`).
SLICE = 1.0


class UnknownExecutorError(ValueError):
    """The executor name is not one of EXECUTORS; the message lists them."""


def executor_name(name=None):
    """Return the executor name to use: `name`, else ROT_CONVERT_EXECUTOR, else DEFAULT."""
    if name is None:
        name = os.environ.get(ENVIRONMENT, '').strip().lower() or DEFAULT
    if name not in EXECUTORS:
        raise UnknownExecutorError(
            f'unknown executor {name!r} ({ENVIRONMENT}); accepted: {", ".join(EXECUTORS)}')
    return name


def make_executor(name=None, context=None):
    """
    Return a new executor: a name of EXECUTORS (None: :func:`executor_name`) or a factory.

    A callable `name` (an executor class or factory) is called without arguments. Build it after
    ``rclpy.init``: the EventsExecutor binds the context it finds.

    """
    if callable(name):
        return name()
    if executor_name(name) == 'single':
        return SingleThreadedExecutor(context=context)
    from rclpy.experimental import EventsExecutor  # experimental: imported only when chosen

    return EventsExecutor(context=context)


def spin(executor, context=None):
    """
    Spin `executor` until its context shuts down.

    `context` is the context of an EventsExecutor (default: rclpy's default context).

    rclpy's experimental EventsExecutor (rclpy 7.1 here) never runs a callback in ``spin()`` or
    in ``spin_until_future_complete()`` without a timeout; with a timeout it works, and the
    dispatch stays in C++ between slices (it is woken at once when the context shuts down). So
    it is spun in bounded slices of a future that never completes; rclpy's Python executors
    with their own ``spin()``.

    """
    if isinstance(executor, Executor):  # rclpy's Python executors
        executor.spin()
        return
    context = context or rclpy.get_default_context()
    never = Future()
    while context.ok():
        executor.spin_until_future_complete(never, timeout_sec=SLICE)
