"""
The managed converter, on rclpy's lifecycle node: ``ros2 run rot_convert managed_converter``.

It has the converter's parameters, topics, service and ``/diagnostics`` (the code is
:class:`~rot_convert.ros.node.Converter`'s, shared with the plain node), created and released by
the lifecycle transitions that a lifecycle manager (nav2's, or ``ros2 lifecycle set``) requests
through ``~/change_state``:

- **unconfigured** (at start): only the parameters exist; they can be set and are checked as
  usual (a refused change is logged and counted).
- **configure**: reads the parameters (a bad value fails the transition with the reason logged,
  and the node stays unconfigured), then creates the publishers (lifecycle publishers), the
  ``~/convert`` service, the subscriptions and the ``/diagnostics`` timer.
- **activate**: starts converting (messages are converted and published).
- **deactivate**: stops converting; messages that arrive are dropped unconverted, nothing is
  published on ``~/out/*``. Everything else stays: the parameters and their run-time changes,
  the service (it keeps answering) and ``/diagnostics``. A new activate carries on.
- **cleanup**: releases every publisher, subscription, the service and the timer; back to
  unconfigured, with the parameters as they are (a new configure reads them again).
- **shutdown** (from any primary state): releases everything; the node is finalized. The process
  keeps running until SIGINT or SIGTERM, like any managed node; both stop it with exit code 0.

The per-message path is the plain node's callback behind one state check.

"""

import sys

from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.lifecycle.publisher import LifecyclePublisher

from rot_convert.ros.lifecycle import run, StartupError
from rot_convert.ros.node import Converter, NODE_NAME


class ManagedConverterNode(Converter, LifecycleNode):
    """The converter as a lifecycle (managed) node; see the module docstring for its states."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._active = False
        try:
            self._declare_parameters()
        except Exception:
            self.destroy_node()
            raise

    # -- the entities: lifecycle publishers, gated subscriptions --------------------------------

    def _create_output_publisher(self, msg_type, topic, qos_profile, **kwargs):
        """Create an output as a lifecycle publisher (it publishes only while active)."""
        return self.create_lifecycle_publisher(msg_type, topic, qos_profile, **kwargs)

    def _destroy_publisher(self, publisher):
        if isinstance(publisher, LifecyclePublisher):
            self.destroy_lifecycle_publisher(publisher)
        else:
            self.destroy_publisher(publisher)

    def _subscription_callback(self, name):
        """Return input `name`'s callback: the plain node's, only while active."""
        convert = self.make_callback(name)
        node = self

        def on_message(msg):
            if node._active:
                convert(msg)

        return on_message

    # -- the transitions ------------------------------------------------------------------------

    def on_configure(self, state):
        """Create the entities of the parameters as they are; FAILURE (logged) if one is bad."""
        try:
            self._create_entities(self._read_settings())
        except StartupError as exc:
            self.get_logger().error(f'configure refused: {exc}')
            return TransitionCallbackReturn.FAILURE
        return super().on_configure(state)

    def on_activate(self, state):
        """Enable the lifecycle publishers, then convert."""
        result = super().on_activate(state)
        self._active = result == TransitionCallbackReturn.SUCCESS
        if self._active:
            self.get_logger().info('active: converting')
        return result

    def on_deactivate(self, state):
        """Stop converting; keep the entities and the settings."""
        self._active = False
        self.get_logger().info('inactive: not converting (settings kept)')
        return super().on_deactivate(state)

    def on_cleanup(self, state):
        """Release every entity; the parameters stay."""
        return self._release(super().on_cleanup(state))

    def on_shutdown(self, state):
        """Release every entity before the node is finalized."""
        return self._release(super().on_shutdown(state))

    def on_error(self, state):
        """Release every entity after an error; back to unconfigured."""
        return self._release(super().on_error(state))

    def _release(self, result):
        self._active = False
        self._release_entities()
        return result

    @property
    def active(self):
        """Return whether the node converts (it is in the active state)."""
        return self._active


def main(args=None, *, executor=None):
    """Run the managed converter until SIGINT or SIGTERM; return the exit code (as the node's)."""
    return run(ManagedConverterNode, args=args, executor=executor, name=NODE_NAME)


if __name__ == '__main__':
    sys.exit(main())
