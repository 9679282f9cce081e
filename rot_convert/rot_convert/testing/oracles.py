"""
Independent oracles: scipy, transforms3d, transformations and docs/rotations.md's definitions.

scipy's ``Rotation``, transforms3d, Gohlke's ``transformations``, and the definitions of
docs/rotations.md written with numpy.

Nothing here calls rot_convert, so a value computed here can be an expected value (only
:func:`reference_euler` reads rot_convert's data: a parsed convention and the exact-lock
thresholds). scipy, transforms3d and transformations are imported on first use, not when this
module is imported (the ROS-free suite and the benchmark import it without all of them). Convention
spellings are mapped to scipy's by their own rule below, not by rot_convert's table.
"""

import importlib
import math

import numpy as np

from rot_convert.testing.samples import is_proper

#: Aliases of the transforms3d spelling.
_ALIASES = {'rpy': 'sxyz', 'ypr': 'rzyx', '': 'sxyz', None: 'sxyz'}


def scipy():
    """Return scipy.spatial.transform.Rotation (imported on first use)."""
    return importlib.import_module('scipy.spatial.transform').Rotation


def transforms3d():
    """Return the transforms3d package with its euler and quaternions modules loaded."""
    module = importlib.import_module('transforms3d')
    importlib.import_module('transforms3d.euler')
    importlib.import_module('transforms3d.quaternions')
    return module


def transformations():
    """Return Christoph Gohlke's transformations module (the C-accelerated PyPI package)."""
    return importlib.import_module('transformations')


def random_rotations(count, seed):
    """Return `count` seeded random rotations (uniform) as one scipy Rotation."""
    from rot_convert.testing.samples import random_quaternions

    return scipy().from_quat(random_quaternions(count, seed))


def tf_spelling(spelling):
    """
    Return the transforms3d spelling (``sxyz``, ``rzyx``) of any accepted spelling.

    ``xyz`` (lower case, scipy) is extrinsic, ``XYZ`` intrinsic; ``rpy`` = ``sxyz``,
    ``ypr`` = ``rzyx``; None or '' is the default ``sxyz``.
    """
    spelling = _ALIASES.get(spelling, spelling)
    if len(spelling) == 4:
        return spelling
    return ('s' + spelling) if spelling.islower() else ('r' + spelling.lower())


def scipy_sequence(spelling):
    """Return scipy's sequence for a convention: lower case extrinsic, upper case intrinsic."""
    tf = tf_spelling(spelling)
    return tf[1:] if tf[0] == 's' else tf[1:].upper()


def elementary(axis, angle):
    """Return the matrix of a rotation by `angle` (rad) about axis 'x', 'y' or 'z'."""
    c, s = math.cos(angle), math.sin(angle)
    return {'x': np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]]),
            'y': np.array([[c, 0, s], [0, 1.0, 0], [-s, 0, c]]),
            'z': np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])}[axis]


def skew(v):
    """Return the 3x3 skew-symmetric cross-product matrix of v."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rotation_of(rep, values, convention=None, degrees=False):
    """
    Return the scipy Rotation of values in representation `rep` (one row, or (N, k) rows).

    rodrigues uses q = (g, 1) / sqrt(1 + |g|^2) and axis_angle the normalised axis times the
    angle (rotations.md sections 4 and 5); the rest go to scipy's constructor of that name.
    """
    rotation = scipy()
    v = np.asarray(values, dtype=float)
    single = v.ndim == 1
    v = np.atleast_2d(v)
    if rep == 'quaternion':
        out = rotation.from_quat(v)
    elif rep == 'matrix':
        out = rotation.from_matrix(v.reshape(-1, 3, 3))
    elif rep == 'euler':
        out = rotation.from_euler(scipy_sequence(convention), v, degrees=degrees)
    elif rep == 'rotation_vector':
        out = rotation.from_rotvec(v, degrees=degrees)
    elif rep == 'mrp':
        out = rotation.from_mrp(v)
    elif rep == 'axis_angle':
        angle = np.radians(v[:, 3]) if degrees else v[:, 3]
        axis = v[:, :3] / np.linalg.norm(v[:, :3], axis=1, keepdims=True)
        out = rotation.from_rotvec(axis * angle[:, None])
    elif rep == 'rodrigues':
        out = rotation.from_quat(np.hstack([v, np.ones((len(v), 1))]))
    else:
        raise ValueError('unknown representation %r' % (rep,))
    return out[0] if single else out


def matrix_of(rep, values, convention=None, degrees=False):
    """Return the 3x3 matrix (or (N, 3, 3) matrices) of values in `rep`, by scipy."""
    return rotation_of(rep, values, convention, degrees).as_matrix()


def values_of(rep, rot, convention=None, degrees=False):
    """
    Return values in representation `rep` describing the scipy Rotation `rot` (one or more).

    The axis of a zero rotation is (1, 0, 0); a Gibbs vector is xyz / w.
    """
    single = rot.single
    if rep == 'quaternion':
        out = rot.as_quat()
    elif rep == 'matrix':
        out = rot.as_matrix().reshape(-1, 9)
    elif rep == 'euler':
        out = rot.as_euler(scipy_sequence(convention), degrees=degrees)
    elif rep == 'rotation_vector':
        out = rot.as_rotvec(degrees=degrees)
    elif rep == 'mrp':
        out = rot.as_mrp()
    elif rep == 'axis_angle':
        v = np.atleast_2d(rot.as_rotvec())
        angle = np.linalg.norm(v, axis=1)
        axis = np.where(angle[:, None] > 0, v / np.where(angle > 0, angle, 1.0)[:, None],
                        [1.0, 0.0, 0.0])
        out = np.hstack([axis, (np.degrees(angle) if degrees else angle)[:, None]])
    elif rep == 'rodrigues':
        q = np.atleast_2d(rot.as_quat())
        out = q[:, :3] / q[:, 3:]
    else:
        raise ValueError('unknown representation %r' % (rep,))
    out = np.atleast_2d(out)
    return out[0] if single else out


def euler_matrix(angles, spelling, degrees=False):
    """Return the matrix of Euler angles in a convention, by scipy."""
    return scipy().from_euler(scipy_sequence(spelling), angles, degrees=degrees).as_matrix()


def euler_matrix_by_definition(angles, spelling):
    """
    Return the matrix of Euler angles (rad) from elementary rotations, rotations.md section 1.

    Extrinsic ijk: R = R_k(c) R_j(b) R_i(a); intrinsic ijk: R = R_i(a) R_j(b) R_k(c).
    """
    tf = tf_spelling(spelling)
    a, b, c = angles
    i, j, k = tf[1:]
    if tf[0] == 's':
        return elementary(k, c) @ elementary(j, b) @ elementary(i, a)
    return elementary(i, a) @ elementary(j, b) @ elementary(k, c)


def transforms3d_euler_matrix(angles, spelling):
    """Return transforms3d's euler2mat of Euler angles (rad) in a convention."""
    return transforms3d().euler.euler2mat(*angles, axes=tf_spelling(spelling))


def is_proper_convention(spelling):
    """Return whether any accepted spelling (aliases too) is a proper Euler convention."""
    return is_proper(tf_spelling(spelling))


def reference_euler(q, conv):
    """
    Return Euler angles [a, b, c] (radians) of a unit quaternion, plainly, for any convention.

    The readable form of the method of Bernardes and Viollet (2022) in the equations of
    :mod:`rot_convert.core.euler`'s docstring, with the same exact-lock rule (its thresholds
    ``LOCK_RATIO`` and ``LOCK_TAN`` are rot_convert's, data rather than code). ``conv`` is a
    parsed :class:`rot_convert.core.conventions.Convention` (its axes i, j, m, sign eps, proper
    and extrinsic). The fast, per-convention functions of
    :mod:`rot_convert.core.euler_generated` compute the same angles (tests compare them, to
    rounding).

    >>> from rot_convert.core.conventions import parse_convention
    >>> q = (0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5))  # 90 degrees about z
    >>> round(reference_euler(q, parse_convention('sxyz'))[2], 12)  # yaw
    1.570796326795

    """
    from rot_convert.core.euler_generated import LOCK_RATIO, LOCK_TAN

    x, y, z, w = q
    v = (x, y, z)
    i, j, m, eps = conv.i, conv.j, conv.m, conv.eps
    if conv.proper:
        # w = cos B cos(A + C), q_i = cos B sin(A + C), q_j = sin B cos(A - C),
        # eps q_m = sin B sin(A - C); half angles A, B, C of the intrinsic form.
        hp = math.hypot(w, v[i])  # |cos B|
        hm = math.hypot(v[j], v[m])  # |sin B|
        b = 2.0 * math.atan2(hm, hp)
        plus = math.atan2(v[i], w)  # A + C
        minus = math.atan2(eps * v[m], v[j])  # A - C
        locked_b = (0.0, math.pi)
        lock_m = hm <= LOCK_RATIO * hp
        lock_p = hp <= LOCK_RATIO * hm
    else:
        # With C' = eps C: w + q_j = (cos B + sin B) cos(A + C'),
        # q_i + eps q_k = (cos B + sin B) sin(A + C'), w - q_j = (cos B - sin B) cos(A - C'),
        # q_i - eps q_k = (cos B - sin B) sin(A - C').
        hp = math.hypot(w + v[j], v[i] + eps * v[m])  # cos B + sin B
        hm = math.hypot(w - v[j], v[i] - eps * v[m])  # cos B - sin B
        t = (hp - hm) / (hp + hm)  # tan B
        b = 2.0 * math.atan(t)
        plus = math.atan2(v[i] + eps * v[m], w + v[j])  # A + C'
        minus = math.atan2(v[i] - eps * v[m], w - v[j])  # A - C'
        locked_b = (0.5 * math.pi, -0.5 * math.pi)
        lock_m = t >= LOCK_TAN
        lock_p = t <= -LOCK_TAN
    # At an exact lock only one of A + C, A - C is defined: the third named angle is set to 0.
    sign = -1.0 if conv.extrinsic else 1.0
    if lock_m:
        minus, b = sign * plus, locked_b[0]
    elif lock_p:
        plus, b = sign * minus, locked_b[1]
    first = plus + minus
    third = plus - minus if conv.proper else eps * (plus - minus)
    if conv.extrinsic:
        first, third = third, first
    return [_wrap_pi(first), b, _wrap_pi(third)]


def _wrap_pi(angle):
    """Return an angle in (-pi, pi] (math.remainder is exact)."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped
