"""Euler conventions: spellings, the 24-row table, and agreement with scipy and transforms3d."""

import itertools
import math

import numpy as np
import pytest
from rot_convert import CONVENTIONS, ConversionError, convert, parse_convention
from rot_convert.testing import oracles
from rot_convert.testing.samples import SEQUENCES, TF_SPELLINGS
from scipy.spatial.transform import Rotation


def test_all_spellings_listed():
    assert len(CONVENTIONS) == 50
    assert len(set(CONVENTIONS)) == 50
    assert len({parse_convention(c) for c in CONVENTIONS}) == 24
    for spelling in (*TF_SPELLINGS, *SEQUENCES, *(s.upper() for s in SEQUENCES), 'rpy', 'ypr'):
        assert spelling in CONVENTIONS


@pytest.mark.parametrize('seq', SEQUENCES)
def test_spellings_share_one_record(seq):
    assert parse_convention('s' + seq) is parse_convention(seq)
    assert parse_convention('r' + seq) is parse_convention(seq.upper())
    ext = parse_convention(seq)
    assert ext.extrinsic and not parse_convention(seq.upper()).extrinsic
    assert ext.proper == (seq[0] == seq[2])
    assert ext.name == 's' + seq and ext.scipy == seq


def test_aliases():
    assert parse_convention('rpy') is parse_convention('sxyz')
    assert parse_convention('ypr') is parse_convention('rzyx')
    assert parse_convention(None) is parse_convention('sxyz')
    assert parse_convention('') is parse_convention('sxyz')


def test_record_is_frozen():
    conv = parse_convention('sxyz')
    with pytest.raises(AttributeError):
        conv.i = 2


@pytest.mark.parametrize('bad', ['xYz', 'Xyz', 'SXYZ', 'sxyx ', 'abc', 'xxy', 'sxxy', 'q', 'rpY',
                                 'xyzx', '\u00e9xy', 'zyz\x00'])
def test_bad_spelling(bad):
    with pytest.raises(ConversionError, match='unknown Euler convention.*accepted: .*sxyz'):
        parse_convention(bad)


@pytest.mark.parametrize('bad', [1, 2.5, b'sxyz', ['sxyz'], {'a': 1}, object()])
def test_bad_spelling_type(bad):
    with pytest.raises(ConversionError, match='unknown Euler convention'):
        parse_convention(bad)


@pytest.mark.parametrize('spelling', TF_SPELLINGS)
def test_matches_transforms3d_and_scipy(spelling):
    rng = np.random.default_rng(sum(map(ord, spelling)))
    for angles in rng.uniform(-math.pi, math.pi, (20, 3)):
        ours = np.reshape(convert(list(angles), 'euler', 'matrix', from_convention=spelling),
                          (3, 3))
        t3d = oracles.transforms3d_euler_matrix(angles, spelling)
        sci = oracles.euler_matrix(angles, spelling)
        assert np.linalg.norm(ours - t3d) <= 1e-14
        assert np.linalg.norm(ours - sci) <= 1e-14


@pytest.mark.parametrize('seq', SEQUENCES)
def test_extrinsic_is_reversed_intrinsic(seq):
    rng = np.random.default_rng(7)
    a, b, c = rng.uniform(-3, 3, 3)
    ext = convert([a, b, c], 'euler', 'matrix', from_convention=seq)
    intr = convert([c, b, a], 'euler', 'matrix', from_convention=seq[::-1].upper())
    assert np.allclose(ext, intr, rtol=0, atol=1e-15)


@pytest.mark.parametrize('seq', SEQUENCES)
def test_definition_from_elementary_rotations(seq):
    # R = R_k(c) R_j(b) R_i(a) for extrinsic ijk, R_i(a) R_j(b) R_k(c) for intrinsic
    # (rotations.md section 1, written out in the oracles module).
    a, b, c = 0.3, -0.7, 1.9
    expected = oracles.euler_matrix_by_definition([a, b, c], 's' + seq)
    ours = np.reshape(convert([a, b, c], 'euler', 'matrix', from_convention=seq), (3, 3))
    assert np.linalg.norm(ours - expected) <= 1e-15
    intrinsic = oracles.euler_matrix_by_definition([a, b, c], 'r' + seq)
    ours = np.reshape(convert([a, b, c], 'euler', 'matrix', from_convention='r' + seq), (3, 3))
    assert np.linalg.norm(ours - intrinsic) <= 1e-15


def test_default_is_ros_rpy():
    roll, pitch, yaw = 0.1, 0.2, 0.3
    expected = (Rotation.from_euler('z', yaw) * Rotation.from_euler('y', pitch)
                * Rotation.from_euler('x', roll)).as_matrix()
    assert np.allclose(convert([roll, pitch, yaw], 'euler', 'matrix'), expected.ravel(),
                       atol=1e-15)
    assert convert([roll, pitch, yaw], 'euler', 'quaternion') == convert(
        [roll, pitch, yaw], 'euler', 'quaternion', from_convention='rpy')


EQUIVALENT = [pair for group in (('sxyz', 'xyz', 'rpy'), ('rzyx', 'ZYX', 'ypr'), ('szxz', 'zxz'))
              for pair in itertools.combinations(group, 2)]


@pytest.mark.parametrize('pair', EQUIVALENT)
def test_equivalent_spellings_give_equal_results(pair):
    first, second = pair
    q = [0.1, -0.4, 0.3, 0.8]
    assert convert(q, 'quaternion', 'euler', to_convention=first) == convert(
        q, 'quaternion', 'euler', to_convention=second)
