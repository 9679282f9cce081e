"""
Angle units: the one place that converts degrees to and from radians.

Degree inputs are first reduced modulo 360 with ``fmod``, which is exact in floating point, and
only then multiplied by :data:`D2R`. So every finite angle in degrees, up to 1.8e308, gives the
rotation it names to rounding error (4e-15), as radian inputs do (libm reduces radians
exactly). Angles of magnitude below 360 degrees are returned by the reduction unchanged.

"""

import math

import numpy as np

#: Radians per degree.
D2R = math.pi / 180.0
#: Degrees per radian.
R2D = 180.0 / math.pi

_fmod = math.fmod


def radians(angle):
    """
    Return one angle given in degrees in radians, reduced exactly modulo 360 degrees first.

    >>> radians(90.0) == math.pi / 2
    True
    >>> round(math.degrees(radians(1e308)), 9)  # 1e308 degrees = 296 degrees, modulo 360
    296.0

    """
    if -360.0 < angle < 360.0:
        return angle * D2R
    return _fmod(angle, 360.0) * D2R


def radians_rows(angles):
    """Return an array of angles in degrees in radians (reduced exactly, as :func:`radians`)."""
    return np.fmod(angles, 360.0) * D2R
