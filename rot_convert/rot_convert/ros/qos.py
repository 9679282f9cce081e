"""
QoS of the converter node's topics, and the per-topic overrides a user may set.

Subscriptions are best effort (they match any publisher; sensor drivers often publish best
effort), publishers reliable (they match any subscriber), both volatile, keep last 10. Each
``~/in/*`` and ``~/out/*`` topic's reliability, durability, history and depth can be overridden
at start-up with rclpy's ``qos_overrides.<resolved topic>.{subscription,publisher}.<policy>``
parameters.

"""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions, QoSPolicyKind

#: Depth of every topic's queue (history KEEP_LAST).
QUEUE_DEPTH = 10

#: Policies a user may override per topic (rclpy's defaults plus durability).
OVERRIDE_POLICIES = (QoSPolicyKind.HISTORY, QoSPolicyKind.DEPTH,
                     QoSPolicyKind.RELIABILITY, QoSPolicyKind.DURABILITY)

#: What the override parameters accept, for error messages.
OVERRIDE_VALUES = ('reliability reliable|best_effort, durability volatile|transient_local, '
                   'history keep_last|keep_all, depth a non-negative integer')


def subscription_qos():
    """
    Return a new default subscription profile: best effort, volatile, keep last 10.

    A new object per entity: rclpy applies QoS overrides by mutating the profile it is given.

    """
    return QoSProfile(depth=QUEUE_DEPTH, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.VOLATILE)


def publisher_qos():
    """Return a new default publisher profile: reliable, volatile, keep last 10."""
    return QoSProfile(depth=QUEUE_DEPTH, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.VOLATILE)


def overriding_options():
    """Return the QoS overriding options of every ``~/in/*`` and ``~/out/*`` topic."""
    return QoSOverridingOptions(OVERRIDE_POLICIES)
