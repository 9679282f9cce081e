"""
rot-convert bag never passes off a partial output as complete; it reads ROS 1 bags.

Outputs are written under temporary names and renamed at the end: after an error found
part-way (an output-topic clash, a full disk, a failing plot) or Ctrl-C (a real SIGINT to a
child process) nothing is left under a final name, no temporary file is left either, and stderr
says where reading stopped. A ROS 1 bag written with rosbags' rosbag1 writer (not the rosbag2
writer the tool uses) is read, checked against scipy. Every run hashes the input before and
after (rot_convert.testing.bag_runs).
"""

import json
import os
from pathlib import Path
import signal
import stat
import subprocess
import sys
import time

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores
from rot_convert.bag import command
from rot_convert.bag.plot import PlotData
from rot_convert.testing import oracles
from rot_convert.testing.bag_runs import InputGuard, REPO, run
from rot_convert.testing.samples import random_quaternions, rng_of

START_NS = 1_700_000_000_000_000_000


def _imu(t, i, q, seq=None):
    zeros = np.zeros(9)
    vector = t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)
    header = {'stamp': t['builtin_interfaces/msg/Time'](sec=1000 + i, nanosec=999_999_999),
              'frame_id': 'imu_link'}
    if seq is not None:
        header['seq'] = seq
    return t['sensor_msgs/msg/Imu'](
        header=t['std_msgs/msg/Header'](**header),
        orientation=t['geometry_msgs/msg/Quaternion'](x=float(q[0]), y=float(q[1]),
                                                      z=float(q[2]), w=float(q[3])),
        orientation_covariance=zeros, angular_velocity=vector,
        angular_velocity_covariance=zeros, linear_acceleration=vector,
        linear_acceleration_covariance=zeros)


def _imu_bag(path, quaternions, extra_topics=()):
    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        imu = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        others = [writer.add_connection(name, msgtype, typestore=store)
                  for name, msgtype in extra_topics]
        for i, q in enumerate(quaternions):
            writer.write(imu, START_NS + i * 1000,
                         store.serialize_cdr(_imu(store.types, i, q), 'sensor_msgs/msg/Imu'))
        for connection in others:
            msg = store.types['geometry_msgs/msg/Vector3Stamped'](
                header=store.types['std_msgs/msg/Header'](
                    stamp=store.types['builtin_interfaces/msg/Time'](sec=0, nanosec=0),
                    frame_id=''),
                vector=store.types['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0))
            writer.write(connection, START_NS + len(quaternions) * 1000,
                         store.serialize_cdr(msg, connection.msgtype))
    return path


@pytest.fixture(scope='module')
def samples():
    return random_quaternions(3000, rng_of(20))


@pytest.fixture(scope='module')
def imu_bag(tmp_path_factory, samples):
    return _imu_bag(tmp_path_factory.mktemp('imu') / 'rec', samples)


def _only(folder, *names):
    assert sorted(os.listdir(folder)) == sorted(names)


def test_success_leaves_only_the_final_names(imu_bag, tmp_path, capsys):
    out = tmp_path / 'out'
    out.mkdir()
    code, _, err = run([imu_bag, '--csv', out / 'a.csv', '--plot', out / 'a.svg', '--write',
                        out / 'converted'], capsys)
    assert code == 0, err
    _only(out, 'a.csv', 'a.svg', 'converted')
    _only(out / 'converted', 'metadata.yaml', 'converted.mcap')  # named as the bag, not temp
    assert stat.S_IMODE((out / 'a.csv').stat().st_mode) == 0o666 & ~_umask()
    code, _, err = run([imu_bag, '--json', out / 'a.csv'], capsys)  # replaces a file
    assert code == 0, err
    assert (out / 'a.csv').read_text().startswith('{"topic": "/imu", "receive_time_ns": ')
    _only(out, 'a.csv', 'a.svg', 'converted')


def test_output_topic_clash_found_part_way_leaves_nothing(tmp_path, samples, capsys):
    bag = _imu_bag(tmp_path / 'clash', samples[:100], [
        ('/imu/euler', 'geometry_msgs/msg/Vector3Stamped')])
    out = tmp_path / 'out'
    out.mkdir()
    code, stdout, err = run([bag, '--topic', '/imu', '--write', out / 'w', '--csv',
                             out / 'x.csv', '--plot', out / 'x.png'], capsys)
    assert code == 2, err
    assert 'output topic /imu/euler is already a topic of the input bag' in err
    assert 'reading stopped after message 101 of 101' in err
    assert 'no output file was written' in err and err.count('\n') == 1
    _only(out)


def test_write_error_part_way_is_exit_2_and_names_it(imu_bag, capsys):
    if not os.path.exists('/dev/full'):
        pytest.skip('no /dev/full on this system')
    code, _, err = run([imu_bag, '--csv', '/dev/full'], capsys)  # a device: written in place
    assert code == 2, err
    assert 'cannot write: No space left on device' in err and 'Traceback' not in err
    assert stat.S_ISCHR(os.stat('/dev/full').st_mode)
    code, _, err = run([imu_bag, '--csv', '/dev/null'], capsys)
    assert code == 0, err
    assert stat.S_ISCHR(os.stat('/dev/null').st_mode)  # never replaced by a file


def test_failing_plot_at_the_end_removes_the_finished_table(imu_bag, tmp_path, capsys,
                                                            monkeypatch):
    def failing_save(self, path, title):
        raise OSError(28, 'No space left on device')
    monkeypatch.setattr(PlotData, 'save', failing_save)
    code, _, err = run([imu_bag, '--csv', tmp_path / 'x.csv', '--plot', tmp_path / 'x.png',
                        '--write', tmp_path / 'w'], capsys)
    assert code == 2, err
    assert 'No space left on device' in err and 'no output file was written' in err
    _only(tmp_path)


def test_interrupt_part_way_in_process(imu_bag, tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(command, 'BLOCK_MESSAGES', 100)
    calls = []
    convert = command._Run.convert

    def interrupted(self, block, messages):
        calls.append(messages)
        if len(calls) == 5:
            raise KeyboardInterrupt
        convert(self, block, messages)
    monkeypatch.setattr(command._Run, 'convert', interrupted)
    code, _, err = run([imu_bag, '--csv', tmp_path / 'x.csv'], capsys)
    assert code == 130
    assert err == ('rot-convert bag: interrupted (Ctrl-C); reading stopped after message 500 of '
                   f'3000, /imu at receive_time_ns {START_NS + 499 * 1000}; 400 messages '
                   'converted; no output file was written (the partial ones were deleted)\n')
    _only(tmp_path)


def test_ctrl_c_in_a_child_leaves_nothing_and_says_where(tmp_path):
    """Two real SIGINTs while the CSV is written: exit 130, no file at all, stderr says where."""
    store = get_typestore(Stores.ROS2_JAZZY)
    bag = tmp_path / 'big'
    q = [0.0, 0.0, 0.0, 1.0]
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        raw = store.serialize_cdr(_imu(store.types, 0, q), 'sensor_msgs/msg/Imu')
        for i in range(400_000):
            writer.write(connection, START_NS + i * 1000, raw)
    out = tmp_path / 'out'
    out.mkdir()
    guard = InputGuard(bag)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(REPO / 'rot_convert'), os.environ.get('PYTHONPATH')) if p))
    child = subprocess.Popen([sys.executable, '-m', 'rot_convert.cli', 'bag', str(bag), '--csv',
                              str(out / 'x.csv')], stderr=subprocess.PIPE, text=True, env=env)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and child.poll() is None:
            partial = [p for p in out.iterdir() if '.partial-' in p.name]
            if partial and partial[0].stat().st_size > 100_000:
                break  # writing rows
            time.sleep(0.02)
        assert child.poll() is None, 'the child finished before it could be interrupted'
        child.send_signal(signal.SIGINT)
        time.sleep(0.001)
        child.send_signal(signal.SIGINT)  # as ros2 launch does: the clean-up must survive it
        err = child.communicate(timeout=60)[1]
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert child.returncode == 130, err
    assert err.startswith('rot-convert bag: interrupted (Ctrl-C); reading stopped after '
                          'message '), err
    assert 'of 400000, /imu at receive_time_ns ' in err
    assert 'no output file was written' in err and 'Traceback' not in err
    _only(out)
    guard.check()


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_ros1_bag_is_read(tmp_path, samples, capsys):
    """A ROS 1 bag (rosbags' rosbag1 writer, ROS 1 serialisation) matches scipy."""
    store = get_typestore(Stores.ROS1_NOETIC)
    bag = tmp_path / 'old.bag'
    t = store.types
    with Writer1(bag) as writer:
        imu = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        pose = writer.add_connection('/pose', 'geometry_msgs/msg/PoseStamped', typestore=store)
        for i in range(50):
            writer.write(imu, START_NS + 2 * i, store.serialize_ros1(
                _imu(t, i, samples[i], seq=i), 'sensor_msgs/msg/Imu'))
            msg = t['geometry_msgs/msg/PoseStamped'](
                header=t['std_msgs/msg/Header'](seq=i, stamp=t['builtin_interfaces/msg/Time'](
                    sec=5, nanosec=i), frame_id='map'),
                pose=t['geometry_msgs/msg/Pose'](
                    position=t['geometry_msgs/msg/Point'](x=1.0, y=2.0, z=3.0),
                    orientation=t['geometry_msgs/msg/Quaternion'](
                        x=float(samples[50 + i][0]), y=float(samples[50 + i][1]),
                        z=float(samples[50 + i][2]), w=float(samples[50 + i][3]))))
            writer.write(pose, START_NS + 2 * i + 1,
                         store.serialize_ros1(msg, 'geometry_msgs/msg/PoseStamped'))
    code, out, err = run([bag, '--degrees'], capsys)
    assert code == 0, err
    lines = out.splitlines()
    assert lines[0] == ('topic,receive_time_ns,stamp_ns,frame_id,child_frame_id,field,roll_deg,'
                        'pitch_deg,yaw_deg,gimbal_lock,problem')
    rows = [line.split(',') for line in lines[1:]]
    assert [r[0] for r in rows] == ['/imu', '/pose'] * 50
    assert [int(r[1]) for r in rows] == [START_NS + i for i in range(100)]
    assert [r[2] for r in rows[::2]] == [str((1000 + i) * 10**9 + 999_999_999)
                                         for i in range(50)]
    assert [r[2] for r in rows[1::2]] == [str(5 * 10**9 + i) for i in range(50)]
    assert {r[3] for r in rows[::2]} == {'imu_link'} and {r[3] for r in rows[1::2]} == {'map'}
    values = np.array([[float(v) for v in r[6:9]] for r in rows])
    for part, quaternions in ((values[::2], samples[:50]), (values[1::2], samples[50:100])):
        want = oracles.values_of('euler', oracles.rotation_of('quaternion', quaternions),
                                 'xyz', degrees=True)
        assert np.allclose(part, want, atol=1e-9)
    code, _, err = run([bag, '--write', tmp_path / 'w'], capsys)
    assert code == 2
    assert 'ROS 1 bag' in err and 'rosbags-convert' in err
    assert not (tmp_path / 'w').exists()


def test_times_are_integers_in_json(imu_bag, capsys):
    """JSON times are integers (a float would be ~240 ns off at today's epoch)."""
    code, out, _ = run([imu_bag, '--json'], capsys)
    assert code == 0
    first = json.loads(out.splitlines()[1])
    assert first['receive_time_ns'] == START_NS + 1000
    assert first['stamp_ns'] == 1001 * 10**9 + 999_999_999
    assert type(first['stamp_ns']) is int and type(first['receive_time_ns']) is int


def test_the_usage_text_documents_every_exit_code():
    text = command._parser().format_help()
    for code in command.EXIT_CODES:
        assert f'\n{code} ' in text or f'{code} done' in text, code
    assert Path(REPO / 'docs' / 'cli.md').read_text().count('| 3 |') == 1
