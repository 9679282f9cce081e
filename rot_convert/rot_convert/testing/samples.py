"""
Seeded sample rotations for tests and benchmarks: random ones, and hard sets on purpose.

Everything here is written from the definitions (docs/rotations.md), never from rot_convert's
code, and needs only numpy; the facts about each representation (value count, identity, which
values are angles) are read from its record in :mod:`rot_convert.core.representations`. Every
random draw takes a seed, so a failure names its data. Arrays are float64; quaternions are x, y,
z, w and canonical (w >= 0).

Hard sets, after transforms3d's ``tests/samples.py``: rotations near and at gimbal lock for every
convention, tiny angles, and angles near 180 degrees.
"""

from collections.abc import Mapping, Sequence
import math

import numpy as np

from rot_convert.core import representations


class _ByName(Mapping):
    """A read-only {representation name: fact} view of the registry, live (registrations too)."""

    def __init__(self, fact):
        self._fact = fact

    def __getitem__(self, name):
        if name not in representations.names():
            raise KeyError(name)
        return self._fact(representations.get(name))

    def __iter__(self):
        return iter(representations.names())

    def __len__(self):
        return len(representations.names())


class _Angular(Sequence):
    """The names of the representations with angle values, live (see ANGULAR)."""

    def _names(self):
        return tuple(record.name for record in representations.records() if record.angles)

    def __getitem__(self, index):
        return self._names()[index]

    def __len__(self):
        return len(self._names())


#: Values per rotation, per representation (the input and output layout of every one).
VALUE_COUNT = _ByName(lambda record: record.count)
#: The identity rotation in every representation.
IDENTITY = _ByName(lambda record: record.identity)
#: Representations whose values carry an angle in degrees when ``degrees=True`` (all but the
#: angle-free quaternion, matrix, rodrigues and mrp).
ANGULAR = _Angular()


def angle_groups(rep):
    """
    Return (start, stop, angular) of each run of columns sharing one unit in a row of ``rep``.

    An axis-angle row is a unitless axis (0, 3) and an angle (3, 4); an Euler row is one run of
    angles.
    """
    angles = representations.get(rep).angles
    groups = []
    for col in range(VALUE_COUNT[rep]):
        angular = col in angles
        if groups and groups[-1][2] == angular:
            groups[-1][1] = col + 1
        else:
            groups.append([col, col + 1, angular])
    return tuple(tuple(group) for group in groups)


#: The 12 axis sequences: six Tait-Bryan, then six proper Euler.
SEQUENCES = ('xyz', 'xzy', 'yxz', 'yzx', 'zxy', 'zyx',
             'xyx', 'xzx', 'yxy', 'yzy', 'zxz', 'zyz')
#: The 24 conventions in transforms3d's spelling (s = static/extrinsic, r = rotating/intrinsic).
TF_SPELLINGS = tuple(p + s for s in SEQUENCES for p in 'sr')
#: Distances (rad) from gimbal lock of the near-lock sets.
LOCK_DISTANCES = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)
#: Angles (rad) of the near-180-degree set.
NEAR_HALF_TURN = (math.pi, math.pi - 1e-12, math.pi - 1e-9, math.pi - 1e-6)

#: Floats that break careless code: signed zeros, subnormals, the largest finite, +-pi, NaN, inf.
EDGE_FLOATS = (0.0, -0.0, 1.0, -1.0, 0.5, math.pi, -math.pi, math.pi / 2, 2 * math.pi, 180.0,
               90.0, 1e308, -1e308, 1.7976931348623157e308, 5e-324, -5e-324,
               2.2250738585072014e-308, 1e-160, 1e160, 1e-16, math.nan, math.inf, -math.inf)


def is_proper(spelling):
    """Return whether a convention spelling is proper Euler (first and last axis equal)."""
    seq = spelling[-3:].lower()
    return seq[0] == seq[2]


def spelling_seed(spelling, offset=0):
    """Return a seed derived from a convention spelling, so each convention gets its own draw."""
    return sum(map(ord, spelling)) + offset


def rng_of(seed):
    """Return a numpy Generator from a seed (an existing Generator is returned as it is)."""
    return seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)


def random_unit_vectors(count, seed):
    """Return (count, 3) unit vectors, uniform on the sphere."""
    v = rng_of(seed).normal(size=(count, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def random_quaternions(count, seed):
    """Return (count, 4) unit quaternions x, y, z, w, uniform over rotations, w >= 0."""
    q = rng_of(seed).normal(size=(count, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 3] < 0] *= -1.0
    return q


def quaternions_from_axis_angle(axes, angles):
    """Return rows (axis sin(angle/2), cos(angle/2)) of unit axes and angles (rad)."""
    axes = np.asarray(axes, dtype=float).reshape(-1, 3)
    angles = np.asarray(angles, dtype=float).reshape(-1, 1)
    return np.hstack([axes * np.sin(angles / 2), np.cos(angles / 2)])


def lock_angles(spelling):
    """Return the middle angles (rad) at which a convention is in gimbal lock."""
    return (0.0, math.pi) if is_proper(spelling) else (math.pi / 2, -math.pi / 2)


def middle_range(spelling, degrees=False):
    """Return the closed range of the middle angle: [0, pi] proper, [-pi/2, pi/2] Tait-Bryan."""
    half = 180.0 if degrees else math.pi
    return (0.0, half) if is_proper(spelling) else (-half / 2, half / 2)


def principal_euler(spelling, count, seed):
    """Return (count, 3) random angle triples (rad) in the convention's principal range."""
    rng = rng_of(seed)
    low, high = middle_range(spelling)
    a = rng.uniform(-math.pi, math.pi, count)
    b = rng.uniform(low, high, count)
    c = rng.uniform(-math.pi, math.pi, count)
    return np.stack([a, b, c], axis=1)


def near_lock_euler(spelling, distances=LOCK_DISTANCES, per_distance=4, seed=0, sides=(-1, 1)):
    """
    Return angle triples (rad) whose middle angle is `distances` from each lock, in range.

    Returns (rows, distance of each row). The first and third angles are random in (-pi, pi).
    """
    rng = rng_of(seed)
    low, high = middle_range(spelling)
    rows, dist = [], []
    for lock in lock_angles(spelling):
        for d in distances:
            for side in sides:
                b = lock + side * d
                if not low <= b <= high:
                    continue
                for a, c in rng.uniform(-math.pi, math.pi, (per_distance, 2)):
                    rows.append([a, b, c])
                    dist.append(d)
    return np.array(rows), np.array(dist)


def near_lock_quaternions(spelling, distances, per, rng):
    """
    Return float64 quaternions of Euler triples (a, lock +- d, c), for each lock and distance d.

    ``spelling`` is a TF spelling (``sxyz``, ``rzxz``, ...); a and c are random in (-pi, pi),
    ``per`` rows for each lock, distance and side. The quaternions are composed in long double
    from the three elementary rotations and rounded to float64 once, so that a distance as small
    as 1e-17 rad still shows (in float64 the lock angle itself is off by 6e-17).
    """
    ld = np.longdouble
    pi_ld = np.arctan(ld(1)) * 4
    locks = [ld(0), pi_ld] if is_proper(spelling) else [pi_ld / 2, -pi_ld / 2]

    def elementary(axis, t):
        q = np.zeros((len(t), 4), dtype=ld)
        q[:, 'xyz'.index(axis)] = np.sin(t / 2)
        q[:, 3] = np.cos(t / 2)
        return q

    def mul(a, b):
        ax, ay, az, aw = a.T
        bx, by, bz, bw = b.T
        return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                         aw * by - ax * bz + ay * bw + az * bx,
                         aw * bz + ax * by - ay * bx + az * bw,
                         aw * bw - ax * bx - ay * by - az * bz], axis=1)

    out = []
    for lock in locks:
        for d in distances:
            for sign in (-1, 1):
                a = rng.uniform(-math.pi, math.pi, per).astype(ld)
                c = rng.uniform(-math.pi, math.pi, per).astype(ld)
                b = np.full(per, lock + sign * ld(d))
                qs = [elementary(axis, t) for axis, t in zip(spelling[1:], (a, b, c), strict=True)]
                if spelling[0] == 's':  # static axes: the first rotation is applied first
                    q = mul(mul(qs[2], qs[1]), qs[0])
                else:
                    q = mul(mul(qs[0], qs[1]), qs[2])
                out.append(q.astype(float))
    return np.vstack(out)


def lock_rows(spelling, distances=(0.0,) + LOCK_DISTANCES, first=0.4, third=-1.1):
    """Return angle triples (rad) at and near each lock, in range, with fixed outer angles."""
    low, high = middle_range(spelling)
    rows = []
    for lock in lock_angles(spelling):
        for d in distances:
            b = lock + d if lock + d <= high else lock - d
            assert low <= b <= high
            rows.append([first, b, third])
    return np.array(rows)


def hard_quaternions(seed=99):
    """
    Return the unit quaternions of the hard set.

    Half turns and near half turns, tiny angles, quarter turns and the identity, about random
    axes and the +-coordinate axes.
    """
    axes = np.vstack([random_unit_vectors(4, seed), np.eye(3), -np.eye(3)])
    angles = NEAR_HALF_TURN + (1e-9, 1e-12, 1e-300, math.pi / 2, 0.0)
    rows = [quaternions_from_axis_angle(axis, angle)[0] for axis in axes for angle in angles]
    return np.array(rows)


def near_half_turn_quaternions(count_per_angle=5, seed=0, angles=NEAR_HALF_TURN):
    """Return unit quaternions of rotations by `angles` (near 180 degrees) about random axes."""
    axes = random_unit_vectors(count_per_angle * len(angles), seed)
    return quaternions_from_axis_angle(axes, np.repeat(angles, count_per_angle))
