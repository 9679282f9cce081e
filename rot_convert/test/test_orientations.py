"""The orientation finder on hand-written type tables (no ROS message packages needed)."""

import doctest
import math
from types import SimpleNamespace

import pytest

from rot_convert import orientations
from rot_convert.orientations import (
    Field,
    FieldPath,
    orientation_problem,
    quaternion_paths,
    QUATERNION_TYPE,
    read_quaternions,
)

TYPES = {
    'geometry_msgs/msg/Pose': [Field('position', 'geometry_msgs/msg/Point', False),
                               Field('orientation', QUATERNION_TYPE, False)],
    'geometry_msgs/msg/Point': [Field('x', None, False)],
    QUATERNION_TYPE: [Field(n, None, False) for n in 'xyzw'],
    'my/msg/Rig': [Field('header', 'std_msgs/msg/Header', False),
                   Field('base', 'geometry_msgs/msg/Pose', False),
                   Field('links', 'geometry_msgs/msg/Pose', True),
                   Field('gain', None, True)],
    'std_msgs/msg/Header': [Field('frame_id', None, False)],
}


def q(x, y, z, w):
    return SimpleNamespace(x=x, y=y, z=z, w=w)


def test_doctests():
    assert doctest.testmod(orientations).failed == 0


def test_paths_depth_first_through_sequences():
    paths = quaternion_paths('my/Rig', TYPES.__getitem__)
    assert [str(p) for p in paths] == ['base.orientation', 'links[].orientation']
    assert quaternion_paths('geometry_msgs/Point', TYPES.__getitem__) == ()
    assert quaternion_paths(QUATERNION_TYPE, TYPES.__getitem__) == (FieldPath(()),)


def test_read_labels_every_element():
    msg = SimpleNamespace(base=SimpleNamespace(orientation=q(0, 0, 0, 1)),
                          links=[SimpleNamespace(orientation=q(1, 0, 0, 0)),
                                 SimpleNamespace(orientation=q(0, 1, 0, 0))])
    base, links = quaternion_paths('my/msg/Rig', TYPES.__getitem__)
    assert read_quaternions(msg, base) == [('base.orientation', (0.0, 0.0, 0.0, 1.0))]
    assert read_quaternions(msg, links) == [('links[0].orientation', (1.0, 0.0, 0.0, 0.0)),
                                            ('links[1].orientation', (0.0, 1.0, 0.0, 0.0))]
    msg.links = []
    assert read_quaternions(msg, links) == []


def test_problems_named():
    path = FieldPath((('orientation', False),))
    imu = SimpleNamespace(orientation=q(0, 0, 0, 1), orientation_covariance=[-1.0] + [0.0] * 8)
    assert 'REP 145' in orientation_problem(imu, path, (0.0, 0.0, 0.0, 1.0))
    imu.orientation_covariance = [0.0] * 9
    assert orientation_problem(imu, path, (0.0, 0.0, 0.0, 1.0)) is None
    assert orientation_problem(imu, path, (0.0, 0.0, 0.0, 0.0)) == 'zero quaternion'
    assert 'non-finite' in orientation_problem(imu, path, (math.nan, 0.0, 0.0, 1.0))


def test_too_deep_is_refused():
    deep = {f'a/msg/T{i}': [Field('next', f'a/msg/T{i + 1}', False)] for i in range(40)}
    with pytest.raises(ValueError, match='deeper'):
        quaternion_paths('a/msg/T0', deep.__getitem__)
