"""convert(): hand-derived values, scipy oracles for every representation pair, batches."""

import doctest
import importlib
import itertools
import math
import pkgutil
import re
import sys
import types

import numpy as np
import pytest

import rot_convert
from rot_convert import convert, REPRESENTATIONS
from rot_convert.testing import oracles, samples
from rot_convert.testing.asserts import (
    assert_in_range,
    assert_rows_match_single,
    assert_same_rotation,
)

SQRT_HALF = math.sqrt(0.5)
OUT_COUNT = samples.VALUE_COUNT
EULER_SAMPLE = ['sxyz', 'rzyx', 'szxz', 'ryxy', 'XZY', 'zyz']

# The scipy oracle warns when it meets a lock; the tests check those cases by matrices.
pytestmark = pytest.mark.filterwarnings('ignore:Gimbal lock detected:UserWarning')


def hard_rotations():
    """Near 180 deg, near identity, and half/quarter turns about axes (samples' hard set)."""
    return list(oracles.scipy().from_quat(samples.hard_quaternions()))


# ---------------------------------------------------------------------------------------------
# Hand-derived values (rotations.md), independent of the code under test.

@pytest.mark.parametrize('theta', [0.3, -1.2, 2.5, 1e-9])
def test_rz_hand_values(theta):
    q = [0.0, 0.0, math.sin(theta / 2), math.cos(theta / 2)]
    assert convert(q, 'quaternion', 'rodrigues') == pytest.approx(
        [0.0, 0.0, math.tan(theta / 2)], rel=1e-15, abs=1e-300)
    assert convert(q, 'quaternion', 'mrp') == pytest.approx(
        [0.0, 0.0, math.tan(theta / 4)], rel=1e-15, abs=1e-300)
    assert convert(q, 'quaternion', 'rotation_vector') == pytest.approx(
        [0.0, 0.0, theta], rel=1e-15, abs=1e-300)
    c, s = math.cos(theta), math.sin(theta)
    assert convert(q, 'quaternion', 'matrix') == pytest.approx(
        [c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0], rel=1e-15, abs=1e-16)
    assert convert([0.0, 0.0, math.tan(theta / 2)], 'rodrigues', 'rotation_vector') == \
        pytest.approx([0.0, 0.0, theta], rel=1e-15, abs=1e-300)
    sign = 1.0 if theta > 0 else -1.0
    assert convert(q, 'quaternion', 'axis_angle') == pytest.approx(
        [0.0, 0.0, sign, abs(theta)], rel=1e-15, abs=1e-300)
    assert convert([0.0, 0.0, theta], 'euler', 'quaternion', from_convention='sxyz') == \
        pytest.approx(q, rel=1e-15, abs=1e-300)


def test_quarter_turn_about_z():
    assert convert([0.0, 0.0, 90.0], 'euler', 'quaternion', degrees=True) == pytest.approx(
        [0.0, 0.0, SQRT_HALF, SQRT_HALF], abs=2.3e-16)
    assert convert([0.0, 0.0, math.pi / 2], 'rotation_vector', 'matrix') == pytest.approx(
        convert([0.0, 0.0, 1.0, math.pi / 2], 'axis_angle', 'matrix'), abs=1e-16)
    m = convert([0.0, 0.0, SQRT_HALF, SQRT_HALF], 'quaternion', 'matrix')
    assert m == pytest.approx([0, -1, 0, 1, 0, 0, 0, 0, 1], abs=1e-15)
    assert convert([0, -1, 0, 1, 0, 0, 0, 0, 1], 'matrix', 'euler') == pytest.approx(
        [0.0, 0.0, math.pi / 2], abs=1e-15)
    assert convert([0.0, 0.0, 90.0], 'rotation_vector', 'axis_angle', degrees=True) == \
        pytest.approx([0.0, 0.0, 1.0, 90.0], abs=1e-13)


def test_identity_everywhere():
    ident = [0.0, 0.0, 0.0, 1.0]
    assert convert(ident, 'quaternion', 'axis_angle') == [1.0, 0.0, 0.0, 0.0]
    assert convert(ident, 'quaternion', 'rotation_vector') == [0.0, 0.0, 0.0]
    assert convert(ident, 'quaternion', 'mrp') == [0.0, 0.0, 0.0]
    assert convert(ident, 'quaternion', 'rodrigues') == [0.0, 0.0, 0.0]
    assert convert(ident, 'quaternion', 'euler') == [0.0, 0.0, 0.0]
    assert convert(ident, 'quaternion', 'matrix') == [1.0, 0, 0, 0, 1.0, 0, 0, 0, 1.0]
    assert convert([1.0, 0.0, 0.0, 0.0], 'axis_angle', 'quaternion') == ident
    assert convert([0.0, 1.0, 0.0, 12.0 * math.pi], 'axis_angle', 'quaternion') == \
        pytest.approx(ident, abs=1e-14)


def test_quaternion_canonical_sign():
    assert convert([0.0, 0.0, 0.6, -0.8], 'quaternion', 'quaternion') == pytest.approx(
        [0.0, 0.0, -0.6, 0.8])
    assert convert([-1.0, 0.0, 0.0, 0.0], 'quaternion', 'quaternion') == [1.0, 0.0, 0.0, 0.0]
    assert convert([0.0, -3.0, 4.0, 0.0], 'quaternion', 'quaternion') == pytest.approx(
        [0.0, 0.6, -0.8, 0.0])
    assert convert([-0.0, -0.0, -2.0, -0.0], 'quaternion', 'quaternion') == [0.0, 0.0, 1.0, 0.0]
    out = convert([-0.0, -0.0, 2.0, -0.0], 'quaternion', 'quaternion')
    assert [math.copysign(1.0, v) for v in out] == [1.0, 1.0, 1.0, 1.0]
    assert convert([0.0, 0.0, 0.0, 7.0], 'quaternion', 'quaternion') == [0.0, 0.0, 0.0, 1.0]


def test_half_turns():
    # 180 deg about x: q = (1, 0, 0, 0); rotvec has norm pi; axis angle pi; mrp unit.
    q = [1.0, 0.0, 0.0, 0.0]
    assert convert(q, 'quaternion', 'rotation_vector') == pytest.approx([math.pi, 0, 0])
    assert convert(q, 'quaternion', 'axis_angle') == pytest.approx([1, 0, 0, math.pi])
    assert convert(q, 'quaternion', 'mrp') == [1.0, 0.0, 0.0]
    assert convert(q, 'quaternion', 'matrix') == [1.0, 0, 0, 0, -1.0, 0, 0, 0, -1.0]
    assert convert([1, 0, 0, 0, -1, 0, 0, 0, -1.0], 'matrix', 'quaternion') == q
    assert convert([-1.0, 0, 0, 0, -1.0, 0, 0, 0, 1.0], 'matrix', 'quaternion') == [0, 0, 1.0, 0]
    assert convert(q, 'quaternion', 'euler') == pytest.approx([math.pi, 0.0, 0.0])


def test_shadow_mrp_input():
    # p and -p / |p|^2 are the same rotation.
    p = [0.3, -0.2, 0.4]
    n2 = sum(v * v for v in p)
    shadow = [-v / n2 for v in p]
    assert convert(shadow, 'mrp', 'quaternion') == pytest.approx(
        convert(p, 'mrp', 'quaternion'), abs=1e-15)
    # |p| -> infinity means theta -> 2 pi: the identity.
    assert convert([1e200, 0.0, 0.0], 'mrp', 'quaternion') == pytest.approx([0.0, 0, 0, 1.0])


def test_gibbs_just_short_of_half_turn():
    # 1e-9 rad short of 180 deg: w = sin(5e-10), |g| = cot(5e-10) ~ 2e9, exact and finite.
    angle = math.pi - 1e-9
    q = [math.sin(angle / 2), 0.0, 0.0, math.cos(angle / 2)]
    g = convert(q, 'quaternion', 'rodrigues')
    assert g[0] == pytest.approx(math.tan(angle / 2), rel=1e-6)
    assert g[0] == pytest.approx(q[0] / q[3], rel=1e-15)
    back = convert(g, 'rodrigues', 'quaternion')
    assert back == pytest.approx(q, abs=1e-16)


# ---------------------------------------------------------------------------------------------
# Every representation pair against the oracle.

PAIRS = list(itertools.product(REPRESENTATIONS, REPRESENTATIONS))


def conventions_for(rep_from, rep_to, index):
    cin = EULER_SAMPLE[index % len(EULER_SAMPLE)] if rep_from == 'euler' else None
    cout = EULER_SAMPLE[(index + 2) % len(EULER_SAMPLE)] if rep_to == 'euler' else None
    return cin, cout


@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('rep_from,rep_to', PAIRS)
def test_pair_random_against_oracle(rep_from, rep_to, degrees):
    rots = oracles.random_rotations(40, PAIRS.index((rep_from, rep_to)))
    for index, rot in enumerate(rots):
        cin, cout = conventions_for(rep_from, rep_to, index)
        values = oracles.values_of(rep_from, rot, cin, degrees)
        out = convert(list(values), rep_from, rep_to, from_convention=cin, to_convention=cout,
                      degrees=degrees)
        assert isinstance(out, list) and len(out) == OUT_COUNT[rep_to]
        assert all(type(v) is float for v in out)
        assert_in_range(rep_to, out, cout, degrees)
        got = oracles.matrix_of(rep_to, out, cout, degrees)
        assert np.linalg.norm(got - rot.as_matrix()) <= 1e-12, (values, out)


@pytest.mark.parametrize('rep_from,rep_to', PAIRS)
def test_pair_hard_set_against_oracle(rep_from, rep_to):
    for index, rot in enumerate(hard_rotations()):
        cin, cout = conventions_for(rep_from, rep_to, index)
        if rep_from == 'rodrigues' and abs(rot.as_quat()[3]) < 1e-12:
            continue
        values = oracles.values_of(rep_from, rot, cin)
        if rep_from == 'euler':
            # scipy snaps near gimbal lock; the truth is the rotation these angles describe.
            rot = oracles.rotation_of('euler', values, cin)
        w = abs(rot.as_quat()[3])
        if rep_to == 'rodrigues' and w < rot_convert.GIBBS_180_TOLERANCE:
            with pytest.raises(rot_convert.ConversionError, match='180'):
                convert(list(values), rep_from, rep_to, from_convention=cin)
            continue
        out = convert(list(values), rep_from, rep_to, from_convention=cin, to_convention=cout)
        assert_in_range(rep_to, out, cout)
        got = oracles.matrix_of(rep_to, out, cout)
        assert np.linalg.norm(got - rot.as_matrix()) <= 1e-12, (values, out)


@pytest.mark.parametrize('degrees', [False, True])
def test_outputs_match_scipy_directly(degrees):
    rots = oracles.random_rotations(200, 5)
    q = rots.as_quat(canonical=True)
    assert np.abs(convert(q, 'quaternion', 'quaternion') - q).max() <= 4e-16
    assert np.abs(convert(q, 'quaternion', 'matrix')
                  - rots.as_matrix().reshape(-1, 9)).max() <= 1e-15
    assert np.abs(convert(q, 'quaternion', 'rotation_vector', degrees=degrees)
                  - rots.as_rotvec(degrees=degrees)).max() <= (1e-13 if degrees else 4e-15)
    assert np.abs(convert(q, 'quaternion', 'mrp') - rots.as_mrp()).max() <= 1e-15
    m = rots.as_matrix().reshape(-1, 9)
    assert np.abs(convert(m, 'matrix', 'quaternion') - q).max() <= 1e-15


# ---------------------------------------------------------------------------------------------
# Batches: row i agrees with converting row i alone, within the stated bound (asserts module:
# 4 ulp of the row's largest component). Not bit for bit: the array path's arctan2, arctan and
# hypot are numpy's, which on AVX-512 CPUs differ from libm's by one ulp on some arguments.

@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('rep_from,rep_to', PAIRS)
def test_batch_equals_rows(rep_from, rep_to, degrees):
    rots = oracles.random_rotations(30, 100 + PAIRS.index((rep_from, rep_to)))
    rots = oracles.scipy().concatenate([rots] + [r for r in hard_rotations()
                                                 if abs(r.as_quat()[3]) > 1e-6])
    cin = 'rzxz' if rep_from == 'euler' else None
    cout = 'sxzy' if rep_to == 'euler' else None
    batch_in = oracles.values_of(rep_from, rots, cin, degrees)
    out = convert(batch_in, rep_from, rep_to, from_convention=cin, to_convention=cout,
                  degrees=degrees)
    assert isinstance(out, np.ndarray) and out.shape == (len(rots), OUT_COUNT[rep_to])
    rows = [convert(list(row), rep_from, rep_to, from_convention=cin, to_convention=cout,
                    degrees=degrees) for row in batch_in]
    assert_rows_match_single(out, rows, rep_to, degrees)


def test_batch_inputs_of_every_kind():
    q = [[0.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 1.0]]
    expected = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, math.pi / 2]])
    for values in (q, tuple(map(tuple, q)), np.array(q), [np.array(r) for r in q],
                   np.array(q, dtype=np.float32), np.array(q, dtype=int)):
        out = convert(values, 'quaternion', 'euler')
        assert isinstance(out, np.ndarray)
        assert np.allclose(out, expected, atol=1e-15)


def test_empty_batch():
    out = convert(np.zeros((0, 4)), 'quaternion', 'matrix')
    assert out.shape == (0, 9)


def test_single_inputs_of_every_kind():
    expected = convert([0.1, 0.2, 0.3, 0.9], 'quaternion', 'euler')
    for values in ((0.1, 0.2, 0.3, 0.9), np.array([0.1, 0.2, 0.3, 0.9]),
                   [np.float64(0.1), 0.2, 0.3, 0.9], [np.float32(0.1), 0.2, 0.3, 0.9]):
        out = convert(values, 'quaternion', 'euler')
        assert isinstance(out, list)
        assert all(type(v) is float for v in out)
        assert out == pytest.approx(expected, abs=1e-8)
    # Mixed numpy scalars anywhere: computed in double precision from the exact values.
    for values in ([0.1, np.float32(0.2), 0.3, 0.9], [0.1, 0.2, np.float64(0.3), np.float32(0.9)],
                   [1, 0, 0, 1], [0.25, True, 0, 1]):
        plain = [float(v) for v in values]
        for rep_to in ('euler', 'matrix', 'quaternion'):
            got = convert(values, 'quaternion', rep_to)
            assert got == convert(plain, 'quaternion', rep_to)
            assert all(type(v) is float for v in got)
        for rep_from, count in (('euler', 3), ('rotation_vector', 3), ('mrp', 3),
                                ('rodrigues', 3), ('axis_angle', 4)):
            got = convert(values[:count], rep_from, 'quaternion', degrees=True)
            assert got == convert(plain[:count], rep_from, 'quaternion', degrees=True)
            assert all(type(v) is float for v in got)
    out = convert([0, 0, 1, 1], 'quaternion', 'quaternion')
    assert all(type(v) is float for v in out)
    assert convert([0, 0, 0], 'euler', 'quaternion') == [0.0, 0.0, 0.0, 1.0]


def test_non_unit_quaternion_is_normalised():
    out = convert([0.0, 0.0, 3.0, 4.0], 'quaternion', 'quaternion')
    assert out == pytest.approx([0.0, 0.0, 0.6, 0.8], abs=1e-16)
    tiny = convert([0.0, 0.0, 3e-320, 4e-320], 'quaternion', 'quaternion')
    assert tiny == pytest.approx([0.0, 0.0, 0.6, 0.8], abs=1e-3)
    assert abs(math.hypot(*tiny) - 1.0) < 1e-15
    huge = convert([0.0, 0.0, 1.5e308, 1.5e308], 'quaternion', 'quaternion')
    assert huge == pytest.approx([0.0, 0.0, math.sqrt(0.5), math.sqrt(0.5)], abs=2.3e-16)
    batch = convert([[0.0, 0.0, 1.5e308, 1.5e308], [0, 0, 3e-320, 4e-320], [0, 0, 3, 4]],
                    'quaternion', 'quaternion')
    assert np.allclose(np.linalg.norm(batch, axis=1), 1.0, atol=1e-15)


def test_to_and_from_quaternion():
    q = rot_convert.to_quaternion([0.1, 0.2, 0.3], 'euler', convention='rzyx')
    assert isinstance(q, tuple) and len(q) == 4
    assert all(type(v) is float for v in q)
    assert list(q) == convert([0.1, 0.2, 0.3], 'euler', 'quaternion', from_convention='rzyx')
    e = rot_convert.from_quaternion(q, 'euler', convention='rzyx')
    assert e == pytest.approx([0.1, 0.2, 0.3], abs=1e-15)
    assert rot_convert.from_quaternion(q, 'euler', convention='rzyx', degrees=True) == \
        pytest.approx([math.degrees(v) for v in (0.1, 0.2, 0.3)], abs=1e-13)
    assert rot_convert.to_quaternion(np.array([0.0, 0.0, 0.0, 2.0]), 'quaternion') == \
        (0.0, 0.0, 0.0, 1.0)
    assert rot_convert.from_quaternion([0.0, 0.0, 0.0, 1.0], 'axis_angle') == [1.0, 0, 0, 0]


@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_from_quaternion_gives_what_convert_gives(rep):
    # Inputs of any norm, also a few ulp from 1, give exactly what convert() gives for one
    # rotation, as plain floats.
    q = samples.random_quaternions(300, 31)
    scales = [1.0, 1.0 + 2.0 ** -52, 1.0 - 2.0 ** -52, 1.0 + 2.0 ** -51, 1.0 - 2.0 ** -50, 3.0,
              1e-200, 1e200]
    conventions = ('rzxz', 'sxyz') if rep == 'euler' else (None,)
    for convention, degrees in itertools.product(conventions, (False, True)):
        for n, row in enumerate(q.tolist()):
            unit = rot_convert.to_quaternion(row, 'quaternion')
            rot_convert.to_quaternion([0.0, 0.0, 0.0, 1.0], 'quaternion')  # unit is not the last
            for values in (unit, list(unit), tuple(v * scales[n % len(scales)] for v in row)):
                got = rot_convert.from_quaternion(values, rep, convention=convention,
                                                  degrees=degrees)
                assert got == convert(list(values), 'quaternion', rep, to_convention=convention,
                                      degrees=degrees)
                assert all(v.__class__ is float for v in got)


@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_from_quaternion_of_to_quaternion(rep):
    # The node's call: from_quaternion(to_quaternion(...)), where the tuple just returned is used
    # as it is. The right rotation, in range, plain floats; a later call is not confused by it.
    angles = samples.principal_euler('rzyx', 300, 32)
    conventions = ('rzxz', 'sxyz') if rep == 'euler' else (None,)
    for convention, degrees in itertools.product(conventions, (False, True)):
        outs = []
        for row in angles.tolist():
            q = rot_convert.to_quaternion(row, 'euler', convention='rzyx')
            got = rot_convert.from_quaternion(q, rep, convention=convention, degrees=degrees)
            assert got == rot_convert.from_quaternion(q, rep, convention=convention,
                                                      degrees=degrees)
            assert all(v.__class__ is float for v in got)
            outs.append(got)
        assert_in_range(rep, outs, convention, degrees)
        assert_same_rotation(rep, outs, oracles.rotation_of('euler', angles, 'rzyx'), convention,
                             degrees, tol=4e-15)
    with pytest.raises(rot_convert.ConversionError, match='zero quaternion'):
        rot_convert.from_quaternion((0.0, 0.0, 0.0, 0.0), rep)


@pytest.mark.parametrize('values', [
    (0, 0, 0, 1), (False, False, False, True), (np.float64(0.0), 0.0, 0.0, 1.0),
    [0.0, 0.0, 0.0, 1.0], np.array([0.0, 0.0, 0.0, 1.0]), (0.0, 0.0, 0.0, np.float64(1.0))])
@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_from_quaternion_of_other_numbers_gives_plain_floats(values, rep):
    got = rot_convert.from_quaternion(values, rep)
    assert all(v.__class__ is float for v in got)
    assert got == convert([0.0, 0.0, 0.0, 1.0], 'quaternion', rep)


@pytest.mark.parametrize('values', [
    (0.0, 0.0, 0.0, 0.0), (0.0, 0.0, math.nan, 1.0), (math.inf, 0.0, 0.0, 1.0), (0.0, 0.0, 1.0),
    (1.0, 0.0, 0.0, 0.0, 0.0), ('0', 0.0, 0.0, 1.0), (1.0, 0.0, 0.0, '1')])
@pytest.mark.parametrize('rep', REPRESENTATIONS)
def test_from_quaternion_refuses_what_convert_refuses(values, rep):
    with pytest.raises(rot_convert.ConversionError) as caught:
        rot_convert.from_quaternion(values, rep)
    with pytest.raises(rot_convert.ConversionError) as expected:
        convert(values, 'quaternion', rep)
    assert str(caught.value) == str(expected.value)


def test_convention_for_other_representations():
    q = [0.0, 0.0, 0.0, 1.0]
    assert convert(q, 'quaternion', 'matrix', from_convention='rzyx', to_convention='') == \
        convert(q, 'quaternion', 'matrix')
    with pytest.raises(rot_convert.ConversionError, match='unknown Euler convention'):
        convert(q, 'quaternion', 'matrix', to_convention='bogus')


# ---------------------------------------------------------------------------------------------
# Issue 17.2: plain-float lists take the one fast path; 17.6: the docstring examples run.

def test_plain_float_lists_take_the_fast_path(monkeypatch):
    conversion = sys.modules[convert.__module__]
    calls = []
    careful = conversion._convert_careful

    def spy(*args):
        calls.append(args[1:3])
        return careful(*args)

    monkeypatch.setattr(conversion, '_convert_careful', spy)
    for rep_from in REPRESENTATIONS:
        values = [float(v) for v in np.reshape(convert([0.1, 0.2, 0.3, 0.9], 'quaternion',
                                                       rep_from), -1)]
        for rep_to in REPRESENTATIONS:
            for container in (list, tuple):
                convert(container(values), rep_from, rep_to, to_convention='rzxz')
    assert calls == []
    # Anything else takes the careful path, and gives the same result.
    exact = convert([0.0, 0.0, 1.0, 1.0], 'quaternion', 'euler')
    assert convert([0, 0, 1, 1], 'quaternion', 'euler') == exact
    convert(np.array([0.0, 0.0, 1.0, 1.0]), 'quaternion', 'euler')
    convert([[0.0, 0.0, 1.0, 1.0]], 'quaternion', 'euler')
    assert calls == [('quaternion', 'euler')] * 3


def _spy_record(seen):
    """Return a throwaway 3-value representation whose one-rotation hooks record their input."""
    from rot_convert.core import representations, rotation_vector

    hooks = types.ModuleType('spy_hooks')

    def to_unit_quaternion(values, conv, degrees):
        seen.append(values)
        return rotation_vector.to_unit_quaternion(values, conv, degrees)

    def from_unit_quaternion(q, conv, degrees):
        seen.append(q)
        return rotation_vector.from_unit_quaternion(q, conv, degrees)

    hooks.to_unit_quaternion, hooks.from_unit_quaternion = to_unit_quaternion, from_unit_quaternion
    hooks.to_unit_quaternion_rows = rotation_vector.to_unit_quaternion_rows
    hooks.from_unit_quaternion_rows = rotation_vector.from_unit_quaternion_rows
    return representations.Representation('spy', ('sx', 'sy', 'sz'), 'sx sy sz (a spy)',
                                          (0.0, 0.0, 0.0), hooks)


def test_hooks_see_only_plain_finite_floats():
    # Issue 21.5: the hub's guard is the one check of one rotation; a hook is given plain
    # finite floats of its count, or is not called at all (ConversionError, clean()'s words).
    from rot_convert.core import representations

    seen = []
    representations.register(_spy_record(seen))
    try:
        plain = [0.1, 0.2, 0.3]
        makers = (list, tuple, np.array, iter, lambda v: [np.float64(v[0])] + v[1:],
                  lambda v: (v[0], np.float32(v[1]), v[2]))
        for make in makers:
            expected = convert(plain, 'rotation_vector', 'euler')
            assert convert(make(plain), 'spy', 'euler') == pytest.approx(expected, abs=1e-7)
            assert rot_convert.to_quaternion(make(plain), 'spy') == \
                pytest.approx(rot_convert.to_quaternion(plain, 'rotation_vector'), abs=1e-7)
        assert convert([0, 1, True], 'spy', 'euler') == \
            convert([0.0, 1.0, 1.0], 'rotation_vector', 'euler')
        for q in ([0.0, 0.0, 0.6, 0.8], (0, 0, 0, 1), np.array([0.0, 0.0, 0.6, 0.8])):
            assert rot_convert.from_quaternion(q, 'spy') == \
                rot_convert.from_quaternion(q, 'rotation_vector')
        for values, message in (((0.1, math.nan, 0.3), 'spy value 1 is not finite: nan'),
                                ([math.inf, 0.0, 0.0], 'spy value 0 is not finite: inf'),
                                ((0.1, 0.2), 'spy expects 3 values, got 2'),
                                (('0.1', 0.2, 0.3), "spy value 0 is not a real number: '0.1'")):
            with pytest.raises(rot_convert.ConversionError, match='^%s$' % re.escape(message)):
                convert(values, 'spy', 'quaternion')
    finally:
        representations.unregister('spy')
    assert len(seen) == 2 * 6 + 1 + 3  # every good call above reached a hook once
    for values in seen:
        assert values.__class__ in (list, tuple) and len(values) in (3, 4), values
        assert all(v.__class__ is float and math.isfinite(v) for v in values), values


@pytest.mark.parametrize('rep', REPRESENTATIONS)
@pytest.mark.parametrize('bad', [math.nan, math.inf, -math.inf])
def test_non_finite_quaternions_are_refused_on_every_route(rep, bad):
    # Quaternion input is left to quaternion.to_unit_quaternion's own check (REFUSES_NON_FINITE),
    # also on the fused route to Euler, where a nan w once became 0.0 in canonical().
    conventions = ('sxyz', 'rzxz', 'szyx') if rep == 'euler' else (None,)
    for index, convention in itertools.product(range(4), conventions):
        q = [0.1, -0.2, 0.3, -0.5]
        q[index] = bad
        message = '^quaternion value %d is not finite: %r$' % (index, bad)
        with pytest.raises(rot_convert.ConversionError, match=message):
            convert(q, 'quaternion', rep, to_convention=convention)
        with pytest.raises(rot_convert.ConversionError, match=message):
            rot_convert.from_quaternion(tuple(q), rep, convention=convention)


CORE_MODULES = sorted(info.name for info in pkgutil.iter_modules(rot_convert.core.__path__))


@pytest.mark.parametrize('name', CORE_MODULES)
def test_docstring_examples(name):
    module = importlib.import_module('rot_convert.core.' + name)
    failed, _ = doctest.testmod(module, optionflags=doctest.ELLIPSIS)
    assert failed == 0


def test_every_public_function_has_an_example():
    for name in rot_convert.__all__:
        obj = getattr(rot_convert, name)
        if callable(obj) and not isinstance(obj, type):
            assert '>>> ' in (obj.__doc__ or ''), name
