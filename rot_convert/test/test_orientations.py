"""The message layer (finder, reader, series) on hand-written type tables (no ROS packages)."""

import doctest
import math
from types import SimpleNamespace

import pytest

from rot_convert.orientations import fields, reader, series
from rot_convert.orientations.fields import Field, FieldPath, quaternion_paths, QUATERNION_TYPE
from rot_convert.orientations.reader import NO_ORIENTATION, reader_for, Record
from rot_convert.orientations.series import SeriesState

TYPES = {
    'geometry_msgs/msg/Pose': [Field('position', 'geometry_msgs/msg/Point', False),
                               Field('orientation', QUATERNION_TYPE, False)],
    'geometry_msgs/msg/Point': [Field('x', None, False)],
    QUATERNION_TYPE: [Field(n, None, False) for n in 'xyzw'],
    'my/msg/Rig': [Field('header', 'std_msgs/msg/Header', False),
                   Field('base', 'geometry_msgs/msg/Pose', False),
                   Field('links', 'geometry_msgs/msg/Pose', True),
                   Field('gain', None, True)],
    'my/msg/Imu': [Field('header', 'std_msgs/msg/Header', False),
                   Field('orientation', QUATERNION_TYPE, False),
                   Field('orientation_covariance', None, True)],
    'std_msgs/msg/Header': [Field('stamp', 'builtin_interfaces/msg/Time', False),
                            Field('frame_id', None, False)],
    'builtin_interfaces/msg/Time': [Field('sec', None, False), Field('nanosec', None, False)],
}


def q(x, y, z, w):
    return SimpleNamespace(x=x, y=y, z=z, w=w)


def header(sec, nanosec, frame_id):
    return SimpleNamespace(stamp=SimpleNamespace(sec=sec, nanosec=nanosec), frame_id=frame_id)


@pytest.mark.parametrize('module', [fields, reader, series])
def test_doctests(module):
    assert doctest.testmod(module).failed == 0


def test_paths_depth_first_through_sequences():
    paths = quaternion_paths('my/Rig', TYPES.__getitem__)
    assert [str(p) for p in paths] == ['base.orientation', 'links[].orientation']
    assert quaternion_paths('geometry_msgs/Point', TYPES.__getitem__) == ()
    assert quaternion_paths(QUATERNION_TYPE, TYPES.__getitem__) == (FieldPath(()),)


def test_records_label_every_element_with_the_message_header():
    msg = SimpleNamespace(header=header(7, 5, 'rig'),
                          base=SimpleNamespace(orientation=q(0, 0, 0, 1)),
                          links=[SimpleNamespace(orientation=q(1, 0, 0, 0)),
                                 SimpleNamespace(orientation=q(0, 1, 0, 0))])
    base, links = (reader_for('my/msg/Rig', p, TYPES.__getitem__)
                   for p in quaternion_paths('my/msg/Rig', TYPES.__getitem__))
    assert base.simple and not links.simple
    stamp = 7_000_000_005  # 7 s + 5 ns, by hand
    assert base.records(msg) == [
        Record('base.orientation', (0.0, 0.0, 0.0, 1.0), stamp, 'rig', None, None)]
    assert links.records(msg) == [
        Record('links[0].orientation', (1.0, 0.0, 0.0, 0.0), stamp, 'rig', None, None),
        Record('links[1].orientation', (0.0, 1.0, 0.0, 0.0), stamp, 'rig', None, None)]
    assert all(type(v) is float for v in base.records(msg)[0].quaternion)
    msg.links = []
    assert links.records(msg) == []


def test_problems_have_one_wording():
    (path,) = quaternion_paths('my/msg/Imu', TYPES.__getitem__)
    imu_reader = reader_for('my/msg/Imu', path, TYPES.__getitem__)
    imu = SimpleNamespace(header=header(1, 0, 'imu'), orientation=q(0, 0, 0, 1),
                          orientation_covariance=[-1.0] + [0.0] * 8)

    def problem():
        (record,) = imu_reader.records(imu)
        return record.problem

    assert problem() == NO_ORIENTATION == (
        'no orientation (orientation_covariance[0] = -1, REP 145)')
    imu.orientation_covariance = [0.0] * 9
    assert problem() is None
    imu.orientation = q(0, 0, 0, 0)
    assert problem() == 'zero quaternion'
    imu.orientation = q(math.nan, 0, 0, 1)
    assert problem() == 'non-finite quaternion component'
    imu.orientation = q(0, 0, math.inf, 1)
    assert problem() == 'non-finite quaternion component'


class _Counter:
    """A stand-in state: counts its resets."""

    def __init__(self):
        self.resets = 0

    def reset(self):
        self.resets += 1


def test_series_restart_when_their_own_stamp_goes_back():
    state = SeriesState(lambda key: _Counter())
    a, b = ('/t', 'a', None, 'f'), ('/t', 'b', None, 'f')
    first = state.follow(a, 10)
    assert state.follow(b, 5) is not first  # another frame: its own series, no restart of a
    assert state.follow(a, 10) is first and first.resets == 0  # equal stamps continue
    assert state.follow(a, 9) is first and first.resets == 1  # one nanosecond back: restart
    assert state.follow(a, None) is first and first.resets == 1  # no stamp: no restart
    assert state.follow(b, 6).resets == 0


def test_series_are_bounded_when_asked():
    state = SeriesState(lambda key: _Counter(), limit=2)
    first = state.follow(('/t', 'a', None, 'f'), 1)
    state.follow(('/t', 'b', None, 'f'), 1)
    state.follow(('/t', 'c', None, 'f'), 1)
    assert len(state) == 2
    assert state.follow(('/t', 'a', None, 'f'), 0) is not first  # forgotten: a new one
    unbounded = SeriesState(lambda key: _Counter(), limit=None)
    for i in range(10):
        unbounded.follow(('/t', str(i), None, 'f'), 1)
    assert len(unbounded) == 10


def test_too_deep_is_refused():
    deep = {f'a/msg/T{i}': [Field('next', f'a/msg/T{i + 1}', False)] for i in range(40)}
    with pytest.raises(ValueError, match='deeper'):
        quaternion_paths('a/msg/T0', deep.__getitem__)
