"""
Validity checks of conversion results, shared by the reliability tests.

Each raises AssertionError with a message naming what is wrong. (Messages, processes and child
modes moved to rot_convert.testing: ros_messages, processes, children.)
"""

import math

import numpy as np

#: Relative slack allowed on the closed upper bounds of norms (pi, 1) and on unit lengths.
NORM_SLACK = 1e-12
UNIT_TOL = 1e-9


def _flat(values):
    return [float(v) for v in values]


def check_quaternion(q, what='quaternion'):
    """Assert q is a finite unit quaternion (x, y, z, w) with w >= 0."""
    q = _flat(q)
    assert len(q) == 4, '%s: %d values' % (what, len(q))
    assert all(math.isfinite(v) for v in q), '%s not finite: %r' % (what, q)
    n = math.sqrt(sum(v * v for v in q))
    assert abs(n - 1.0) < UNIT_TOL, '%s not unit (norm %r): %r' % (what, n, q)
    assert q[3] >= 0.0, '%s not canonical (w < 0): %r' % (what, q)


def check_matrix(m):
    m = np.asarray(_flat(m)).reshape(3, 3)
    assert np.isfinite(m).all(), 'matrix not finite: %r' % m
    err = np.abs(m @ m.T - np.eye(3)).max()
    assert err < UNIT_TOL, 'matrix not orthonormal (err %r): %r' % (err, m)
    det = np.linalg.det(m)
    assert abs(det - 1.0) < UNIT_TOL, 'matrix det %r' % det


def check_euler(angles, proper, degrees):
    a, b, c = _flat(angles)
    assert all(math.isfinite(v) for v in (a, b, c)), 'euler not finite: %r' % ((a, b, c),)
    half = 180.0 if degrees else math.pi
    assert -half < a <= half, 'first angle %r out of (-%r, %r]' % (a, half, half)
    assert -half < c <= half, 'third angle %r out of (-%r, %r]' % (c, half, half)
    if proper:
        assert 0.0 <= b <= half, 'proper middle angle %r out of [0, %r]' % (b, half)
    else:
        assert -half / 2 <= b <= half / 2, 'Tait-Bryan middle angle %r out of range' % b


def check_result(rep, values, proper=False, degrees=False):
    """Assert `values` is a finite, valid rotation in representation `rep`."""
    values = _flat(values)
    assert all(math.isfinite(v) for v in values), '%s not finite: %r' % (rep, values)
    half = 180.0 if degrees else math.pi
    if rep == 'quaternion':
        check_quaternion(values)
    elif rep == 'matrix':
        assert len(values) == 9, 'matrix: %d values' % len(values)
        check_matrix(values)
    elif rep == 'euler':
        assert len(values) == 3
        check_euler(values, proper, degrees)
    elif rep == 'rodrigues':
        assert len(values) == 3
    elif rep == 'rotation_vector':
        assert len(values) == 3
        n = math.hypot(*values)
        assert n <= half * (1 + NORM_SLACK), 'rotation vector norm %r > %r' % (n, half)
    elif rep == 'mrp':
        assert len(values) == 3
        n = math.hypot(*values)
        assert n <= 1.0 + NORM_SLACK, 'mrp norm %r > 1' % n
    elif rep == 'axis_angle':
        assert len(values) == 4
        n = math.hypot(*values[:3])
        assert abs(n - 1.0) < UNIT_TOL, 'axis not unit (norm %r)' % n
        assert 0.0 <= values[3] <= half, 'angle %r out of [0, %r]' % (values[3], half)
    else:
        raise AssertionError('unknown representation %r' % rep)


def quaternions_close(p, q, tol=1e-9):
    """Return whether p and q are the same rotation (q or -q) to `tol` per component."""
    p, q = _flat(p), _flat(q)
    d1 = max(abs(a - b) for a, b in zip(p, q, strict=True))
    d2 = max(abs(a + b) for a, b in zip(p, q, strict=True))
    return min(d1, d2) <= tol
