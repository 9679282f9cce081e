"""
``--with-position`` and ``--tum``: the position recorded beside an orientation.

An orientation that is the ``orientation`` of a ``geometry_msgs/Pose`` has the Pose's
``position`` beside it; the ``rotation`` of a ``geometry_msgs/Transform`` has its
``translation``. That covers poses (``PoseStamped``, ``PoseWithCovarianceStamped``,
``PoseArray``), odometry (``pose.pose``) and transforms (``TransformStamped``, every element of a
``tf2_msgs/TFMessage``). Other orientations (an Imu's) have no position: NaN.

Positions are in the message's units: metres in ``frame_id`` (REP 103).
"""

import re

import numpy as np

#: Column names of the position, in metres.
POSITION_NAMES = ('x_m', 'y_m', 'z_m')
#: The field beside an orientation that holds its position.
_BESIDE = {'orientation': 'position', 'rotation': 'translation'}
_STEP = re.compile(r'([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?')
_NAN = (float('nan'),) * 3


def position_getter(label):
    """
    Return ``get(msg) -> (x, y, z)`` for the orientation at field path ``label`` (with indices).

    ``label`` as the bag tool prints it: ``pose.pose.orientation``, ``transforms[2].transform
    .rotation``, or ``''`` (the message is the quaternion). The position is NaN where there is
    none.
    """
    parts = label.split('.') if label else []
    if not parts or parts[-1] not in _BESIDE:
        return lambda msg: _NAN
    steps = []
    for part in [*parts[:-1], _BESIDE[parts[-1]]]:
        match = _STEP.fullmatch(part)
        if match is None:
            return lambda msg: _NAN
        steps.append((match.group(1), None if match.group(2) is None else int(match.group(2))))

    def get(msg):
        obj = msg
        for name, index in steps:
            obj = getattr(obj, name, None)
            if obj is None:
                return _NAN
            if index is not None:
                obj = obj[index]
        x = getattr(obj, 'x', None)
        if x is None:
            return _NAN
        return (x, obj.y, obj.z)
    return get


class Positions:
    """The positions of a block's rows, flat (x, y, z per row), beside :class:`Block`."""

    def __init__(self):
        self.values = []
        self.getters = {}

    def add(self, msg, label):
        """Append the position beside the orientation ``label`` of ``msg``."""
        get = self.getters.get(label)
        if get is None:
            get = self.getters[label] = position_getter(label)
        self.values.extend(get(msg))

    def array(self):
        """Return the positions as an (N, 3) float array."""
        return np.array(self.values, dtype=float).reshape(-1, 3)

    def clear(self):
        """Forget every position (the getters are kept)."""
        self.values.clear()
