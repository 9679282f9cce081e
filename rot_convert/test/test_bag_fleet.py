"""
rot-convert bag at fleet scale: info, several bags, Parquet, time windows, positions, TUM.

The recordings come from other writers than the tool's own: mcap_ros2 (foreign_bags.py) and
rosbags' ROS 1 writer; every run hashes every input bag before and after it. Oracles: the values
the fixtures were made from, the tool's own CSV output for the same bag (for Parquet, whose
writer is another path), pandas and DuckDB reading the Parquet files back.
"""

import csv
import io
import json
import math
import os
import sys

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.typesys import get_typestore, Stores
from rot_convert.bag import command, convert_bag
from rot_convert.bag.info import describe, header_frames
from rot_convert.bag.many import bag_name, expand
from rot_convert.bag.window import TimeBound
from rot_convert.testing import foreign_bags
from rot_convert.testing.bag_runs import InputGuard, run

pytest.importorskip('mcap_ros2')  # no rosdep key: `pip install mcap-ros2-support`

START_NS = foreign_bags.START_NS
STEPS = 40
STEP_NS = 20_000_000


def trajectory(i):
    """Return the fixture's (x, y, z) position at step ``i``: the oracle of --with-position."""
    return (0.5 * i, -0.25 * i, 0.125)


def _pose_records(count=STEPS):
    """Return /odom (Odometry) and /pose (PoseStamped) messages along :func:`trajectory`."""
    out = []
    zero = {'x': 0.0, 'y': 0.0, 'z': 0.0}
    for i in range(count):
        ns = START_NS + i * STEP_NS
        sec, nanosec = divmod(1_700_000_000 * 10**9 + i * STEP_NS, 10**9)
        x, y, z = trajectory(i)
        half = 0.05 * i / 2.0
        quaternion = {'x': 0.0, 'y': 0.0, 'z': math.sin(half), 'w': math.cos(half)}
        pose = {'position': {'x': x, 'y': y, 'z': z}, 'orientation': quaternion}
        header = {'stamp': {'sec': sec, 'nanosec': nanosec}, 'frame_id': 'odom'}
        out.append(('/odom', 'nav_msgs/msg/Odometry', ns, {
            'header': header, 'child_frame_id': 'base_link',
            'pose': {'pose': pose, 'covariance': [0.0] * 36},
            'twist': {'twist': {'linear': zero, 'angular': zero}, 'covariance': [0.0] * 36}}))
        stamped = {'header': header, 'pose': pose}
        out.append(('/robot1/pose', 'geometry_msgs/msg/PoseStamped', ns + 1, stamped))
    return out


def write_ros1_imu(path, count=30):
    """Write a ROS 1 bag of Imu messages in frame imu_link (rosbags' rosbag1 writer)."""
    store = get_typestore(Stores.ROS1_NOETIC)
    t = store.types
    with Writer1(path) as writer:
        connection = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        vector = t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0)
        for i in range(count):
            ns = START_NS + i * STEP_NS
            msg = t['sensor_msgs/msg/Imu'](
                header=t['std_msgs/msg/Header'](
                    seq=i, stamp=t['builtin_interfaces/msg/Time'](sec=ns // 10**9,
                                                                  nanosec=ns % 10**9),
                    frame_id='imu_link'),
                orientation=t['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0),
                orientation_covariance=np.zeros(9), angular_velocity=vector,
                angular_velocity_covariance=np.zeros(9), linear_acceleration=vector,
                linear_acceleration_covariance=np.zeros(9))
            writer.write(connection, ns, store.serialize_ros1(msg, 'sensor_msgs/msg/Imu'))
    return path


@pytest.fixture(scope='module')
def bags(tmp_path_factory):
    """Return a folder of bags: nav2 /tf (MCAP), poses (MCAP) and a ROS 1 Imu bag."""
    folder = tmp_path_factory.mktemp('fleet')
    fleet = folder / 'fleet'
    fleet.mkdir()
    nav2 = foreign_bags.write_mcap_ros2(fleet / 'nav2.mcap', foreign_bags.nav2_run(STEPS))
    poses = foreign_bags.write_mcap_ros2(fleet / 'poses.mcap', _pose_records())
    ros1 = write_ros1_imu(fleet / 'old.bag')
    return {'folder': folder, 'fleet': fleet, 'nav2': nav2, 'poses': poses, 'ros1': ros1}


def rows_of(text):
    return list(csv.DictReader(io.StringIO(text)))


# --- info -----------------------------------------------------------------------------------

def test_info_lists_fields_counts_spans_and_tf_pairs(bags, capsys):
    code, out, err = run(['info', bags['nav2']], capsys)
    assert code == 0, err
    assert 'transforms[].transform.rotation' in out and 'pose.pose.orientation' in out
    # The fixture: odom->base_link, map->odom, base_link->wheel_left_link at every step,
    # base_link->wheel_right_link at every second one; /tf_static two transforms once.
    assert f'odom->base_link ({STEPS})' in out and f'map->odom ({STEPS})' in out
    assert f'base_link->wheel_right_link ({STEPS // 2})' in out
    assert 'base_link->laser (1)' in out
    code, out, err = run(['info', bags['nav2'], '--json'], capsys)
    assert code == 0, err
    facts = json.loads(out)
    topics = {t['topic']: t for t in facts['topics']}
    assert topics['/tf']['messages'] == STEPS and topics['/odom']['messages'] == STEPS
    assert topics['/odom']['frames'] == [
        {'frame_id': 'odom', 'child_frame_id': 'base_link', 'count': STEPS}]
    assert topics['/tf']['first_receive_ns'] == START_NS + 1_001
    assert topics['/tf']['last_receive_ns'] == START_NS + 1_001 + (STEPS - 1) * STEP_NS
    assert facts['first_receive_ns'] == START_NS  # /tf_static


def test_info_reads_frames_from_ros1_and_cdr_headers(bags):
    facts = describe(bags['ros1'])
    assert facts['storage'] == 'ros1'
    (imu,) = facts['topics']
    assert imu['frames'] == [{'frame_id': 'imu_link', 'count': 30}]
    poses = {t['topic']: t for t in describe(bags['poses'])['topics']}
    assert poses['/robot1/pose']['frames'] == [{'frame_id': 'odom', 'count': STEPS}]
    # The raw reading against rosbags' deserialiser, on both byte layouts, odd lengths too.
    for frame, child in (('', 'b'), ('odom', 'base_link'), ('a' * 7, 'c' * 5)):
        for store_name, ros1 in ((Stores.ROS2_JAZZY, False), (Stores.ROS1_NOETIC, True)):
            store = get_typestore(store_name)
            t = store.types
            header = t['std_msgs/msg/Header'](
                stamp=t['builtin_interfaces/msg/Time'](sec=1, nanosec=2), frame_id=frame,
                **({'seq': 3} if ros1 else {}))
            pose = t['geometry_msgs/msg/TransformStamped'](
                header=header, child_frame_id=child, transform=t['geometry_msgs/msg/Transform'](
                    translation=t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=0.0),
                    rotation=t['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=0.0, w=1.0)))
            kind = 'geometry_msgs/msg/TransformStamped'
            raw = store.serialize_ros1(pose, kind) if ros1 else store.serialize_cdr(pose, kind)
            assert header_frames(bytes(raw), ros1, True) == (frame, child)


def test_info_names_a_file_that_is_not_a_bag_and_shows_the_others(bags, capsys):
    broken = bags['folder'] / 'broken.mcap'
    broken.write_bytes(b'not a bag')
    code, out, err = run(['info', bags['poses'], broken], capsys)
    assert code == 2 and 'broken.mcap' in err and '/robot1/pose' in out


# --- several bags ---------------------------------------------------------------------------

def test_folder_of_bags_one_output_each_and_a_bad_bag_named(bags, tmp_path, capsys):
    fleet = tmp_path / 'fleet'
    fleet.mkdir()
    for name in ('nav2.mcap', 'poses.mcap', 'old.bag'):
        os.link(bags['fleet'] / name, fleet / name)
    (fleet / 'zbroken.mcap').write_bytes(b'\x89MCAP0\r\n' + b'\0' * 64)
    guards = [InputGuard(p) for p in sorted(fleet.iterdir())]
    assert expand([str(fleet)]) == [str(p) for p in sorted(fleet.iterdir())]
    out_dir = tmp_path / 'out'
    code = command.main([str(fleet), '--csv', str(out_dir), '--parquet', str(out_dir),
                         '--jobs', '2'])
    err = capsys.readouterr().err
    for guard in guards:
        guard.check()
    assert code == command.EXIT_SOME_FAILED == 4
    assert 'zbroken.mcap' in err and '3 of 4 bags converted' in err
    assert sorted(p.name for p in out_dir.iterdir()) == [
        'nav2.csv', 'nav2.parquet', 'old.csv', 'old.parquet', 'poses.csv', 'poses.parquet']
    # Each bag's CSV is the one-bag command's CSV, byte for byte.
    for name in ('nav2.mcap', 'poses.mcap', 'old.bag'):
        one = tmp_path / f'one-{name}.csv'
        assert command.main([str(fleet / name), '--csv', str(one)]) == 0
        assert (out_dir / f'{bag_name(name)}.csv').read_bytes() == one.read_bytes()
    capsys.readouterr()


def test_several_bags_need_an_output_directory_outside_every_bag(bags, tmp_path, capsys):
    two = [bags['nav2'], bags['poses']]
    code, _, err = run([*two, '--csv', '-'], capsys)
    assert code == 2 and 'output directory' in err
    code, _, err = run([*two, '--plot', tmp_path / 'p.png'], capsys)
    assert code == 2 and '--plot takes one bag' in err
    rosbag2 = bags['folder'] / 'rec'
    if not rosbag2.exists():
        from rot_convert.bag.demo import write_demo
        write_demo(rosbag2)
    guard = InputGuard(rosbag2)
    code = command.main([str(rosbag2), str(bags['poses']), '--csv', str(rosbag2 / 'out')])
    err = capsys.readouterr().err
    guard.check()
    assert code == 2 and 'inside the input bag' in err and not (rosbag2 / 'out').exists()
    twin = tmp_path / 'other'
    twin.mkdir()
    os.link(bags['poses'], twin / 'poses.mcap')
    code, _, err = run([bags['poses'], twin / 'poses.mcap', '--csv', tmp_path / 'o'], capsys)
    assert code == 2 and 'same outputs poses.*' in err


# --- Parquet --------------------------------------------------------------------------------

def test_parquet_typed_columns_read_back_by_pandas_and_duckdb(bags, tmp_path, capsys):
    pd = pytest.importorskip('pandas')
    duckdb = pytest.importorskip('duckdb')
    pa = pytest.importorskip('pyarrow')
    target = tmp_path / 'nav2.parquet'
    code, out, err = run([bags['nav2'], '--degrees', '--parquet', target, '--csv',
                          tmp_path / 'nav2.csv'], capsys)
    assert code == 0, err
    expected = rows_of((tmp_path / 'nav2.csv').read_text())
    import pyarrow.parquet as pq
    schema = pq.read_schema(target)
    text = pa.dictionary(pa.int32(), pa.string())
    for name in ('bag', 'topic', 'frame_id', 'child_frame_id', 'field', 'problem'):
        assert schema.field(name).type == text, name
    assert schema.field('receive_time_ns').type == pa.int64()
    assert schema.field('stamp_ns').type == pa.int64()
    assert schema.field('yaw_deg').type == pa.float64()
    assert schema.field('gimbal_lock').type == pa.bool_()
    frame = pd.read_parquet(target)
    assert len(frame) == len(expected)
    for (_, row), want in zip(frame.iterrows(), expected, strict=True):
        assert row['receive_time_ns'] == int(want['receive_time_ns'])
        assert row['stamp_ns'] == int(want['stamp_ns'])
        assert row['child_frame_id'] == (want['child_frame_id'] or None)
        assert row['yaw_deg'] == float(want['yaw_deg'])  # CSV is repr: exact
        assert bool(row['gimbal_lock']) == (want['gimbal_lock'] == 'true')
    counts = duckdb.sql(
        'SELECT frame_id, child_frame_id, count(*) AS n, max(receive_time_ns) AS last '
        f"FROM read_parquet('{target}') WHERE topic = '/tf' GROUP BY ALL ORDER BY ALL").fetchall()
    oracle = {}
    for want in expected:
        if want['topic'] == '/tf':
            key = (want['frame_id'], want['child_frame_id'])
            n, last = oracle.get(key, (0, 0))
            oracle[key] = (n + 1, max(last, int(want['receive_time_ns'])))
    assert counts == [(*key, *oracle[key]) for key in sorted(oracle)]


def test_parquet_problem_rows_are_null_values(tmp_path, capsys):
    pytest.importorskip('pyarrow')
    zero = {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 0.0}
    records = [('/q', 'geometry_msgs/msg/Quaternion', START_NS + i, (
        zero if i == 1 else {'x': 0.0, 'y': 0.0, 'z': 0.0, 'w': 1.0})) for i in range(3)]
    bag = foreign_bags.write_mcap_ros2(tmp_path / 'q.mcap', records)
    table = convert_bag(bag)
    assert table.column('problem').to_pylist() == [None, 'zero quaternion', None]
    assert table.column('roll_rad').to_pylist() == [0.0, None, 0.0]
    assert table.column('gimbal_lock').to_pylist() == [False, None, False]
    assert table.column('stamp_ns').to_pylist() == [None, None, None]


def test_missing_pyarrow_is_exit_2_naming_pip(bags, tmp_path, monkeypatch, capsys):
    for name in [m for m in sys.modules if m == 'pyarrow' or m.startswith('pyarrow.')]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, 'pyarrow', None)  # import pyarrow raises ImportError
    code, out, err = run([bags['poses'], '--parquet', tmp_path / 'p.parquet'], capsys)
    assert code == 2 and 'pip install pyarrow' in err
    assert not list(tmp_path.iterdir())
    code, out, err = run([bags['poses'], '--csv', tmp_path / 'p.csv'], capsys)  # no pyarrow
    assert code == 0 and (tmp_path / 'p.csv').exists()


# --- time windows and topic globs -----------------------------------------------------------

def test_time_bounds_parse_to_exact_nanoseconds():
    assert TimeBound('1700000000.123456789').resolve(None) == 1_700_000_000_123_456_789
    assert TimeBound('2023-11-14T22:13:20.5Z').resolve(None) == 1_700_000_000_500_000_000
    assert TimeBound('2023-11-14T23:13:20.000000001+01:00').resolve(None) == (
        1_700_000_000_000_000_001)
    assert TimeBound('2023-11-14T22:13:20').resolve(None) == 1_700_000_000 * 10**9  # UTC
    assert TimeBound('+10s').resolve(5) == 10 * 10**9 + 5
    assert TimeBound('+250ms').resolve(0) == 250_000_000
    assert TimeBound('+1.5min').resolve(0) == 90 * 10**9
    with pytest.raises(ValueError, match='epoch seconds'):
        TimeBound('yesterday')


def test_start_end_and_topic_globs_select_rows(bags, capsys):
    code, out, _ = run([bags['poses']], capsys)
    every = rows_of(out)
    low, high = START_NS + 10 * STEP_NS, START_NS + 20 * STEP_NS  # both bounds included
    window = [r for r in every if low <= int(r['receive_time_ns']) <= high]
    for start, end in ((f'{low / 1e9!r}', f'{high / 1e9!r}'),
                       ('+0.2s', '+400ms'),
                       ('2023-11-14T22:13:20.2Z', '2023-11-14T22:13:20.4Z')):
        if start.startswith('1'):  # the float text of an integer ns may round: exact text
            start = f'{low // 10**9}.{low % 10**9:09d}'
            end = f'{high // 10**9}.{high % 10**9:09d}'
        code, out, err = run([bags['poses'], '--start', start, '--end', end], capsys)
        assert code == 0, err
        assert rows_of(out) == window, (start, end)
    code, out, err = run([bags['poses'], '--topic', '/robot*/pose'], capsys)
    assert code == 0, err
    assert {r['topic'] for r in rows_of(out)} == {'/robot1/pose'}
    code, out, err = run([bags['poses'], '--topic', '/nothing*'], capsys)
    assert code == 2 and 'matches no topic' in err and '/odom' in err
    with pytest.raises(SystemExit) as stop:  # argparse: exit 2 and its usage line
        command.main([str(bags['poses']), '--start', 'soon'])
    assert stop.value.code == 2 and 'epoch seconds' in capsys.readouterr().err


# --- positions and TUM ----------------------------------------------------------------------

def test_with_position_beside_poses_odometry_and_transforms(bags, capsys):
    code, out, err = run([bags['poses'], '--with-position'], capsys)
    assert code == 0, err
    rows = rows_of(out)
    assert len(rows) == 2 * STEPS
    for row in rows:
        i = (int(row['receive_time_ns']) - START_NS) // STEP_NS
        assert (float(row['x_m']), float(row['y_m']), float(row['z_m'])) == trajectory(i)
    code, out, err = run([bags['nav2'], '--topic', '/tf', '--with-position'], capsys)
    assert code == 0, err
    assert {(r['x_m'], r['y_m'], r['z_m']) for r in rows_of(out)} == {('0.1', '0.0', '0.0')}
    code, out, err = run([bags['ros1'], '--with-position'], capsys)
    assert code == 0 and {r['x_m'] for r in rows_of(out)} == {'nan'}  # an Imu has none
    code, out, err = run([bags['poses'], '--with-position', '--json'], capsys)
    assert code == 2 and '--with-position applies to' in err


def test_tum_one_trajectory_in_evo_format(bags, tmp_path, capsys):
    target = tmp_path / 'odom.tum'
    code, out, err = run([bags['poses'], '--topic', '/odom', '--tum', target], capsys)
    assert code == 0, err
    lines = target.read_text().splitlines()
    assert len(lines) == STEPS
    for i, line in enumerate(lines):
        t, x, y, z, qx, qy, qz, qw = line.split(' ')
        ns = 1_700_000_000 * 10**9 + i * STEP_NS
        assert t == f'{ns // 10**9}.{ns % 10**9:09d}'  # the header stamp, 9 decimals
        assert (float(x), float(y), float(z)) == trajectory(i)
        half = 0.05 * i / 2.0
        assert np.allclose([float(v) for v in (qx, qy, qz, qw)],
                           [0.0, 0.0, math.sin(half), math.cos(half)], atol=1e-15)
    code, out, err = run([bags['poses'], '--tum', tmp_path / 'two.tum'], capsys)
    assert code == 2 and 'two series' in err and '/robot1/pose' in err
    assert not (tmp_path / 'two.tum').exists()
    code, out, err = run([bags['nav2'], '--topic', '/tf', '--frames', 'odom:base_link',
                          '--tum', '-'], capsys)
    assert code == 0, err
    assert len(out.splitlines()) == STEPS


# --- the library call -----------------------------------------------------------------------

def test_convert_bag_equals_the_parquet_the_command_writes(bags, tmp_path, capsys):
    pytest.importorskip('pyarrow')
    import pyarrow.parquet as pq
    target = tmp_path / 'poses.parquet'
    code, out, err = run([bags['poses'], '--with-position', '--continuous', '--degrees',
                          '--start', '+0.1s', '--parquet', target], capsys)
    assert code == 0, err
    table = convert_bag(bags['poses'], with_position=True, continuous=True, degrees=True,
                        start='+0.1s')
    assert table.to_pylist() == pq.read_table(target).to_pylist()
    assert table.num_rows == 2 * (STEPS - 5)
    from rot_convert.bag.source import BagError
    with pytest.raises(BagError, match='is not in'):
        convert_bag(bags['poses'], topics=['/absent'])


class _Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self):
        return True


def test_progress_under_a_terminal_counts_bags_and_messages(bags, tmp_path):
    from rot_convert.bag.many import run_many
    args = command._parser().parse_args([str(bags['nav2']), str(bags['poses']), '--csv',
                                         str(tmp_path / 'out'), '--jobs', '1'])
    err = _Terminal()
    guards = [InputGuard(bags['nav2']), InputGuard(bags['poses'])]
    two = [str(bags['nav2']), str(bags['poses'])]
    assert run_many(args, two, err, command.convert_one, command._interrupt) == 0
    for guard in guards:
        guard.check()
    text = err.getvalue()
    messages = 1 + 2 * STEPS + 2 * STEPS  # nav2: /tf_static, /odom, /tf; poses: two topics
    assert '1/2 bags' in text and '2/2 bags' in text and 'msg/s' in text
    assert f'2 of 2 bags converted ({messages:,} messages' in text
    quiet = _Terminal()
    args.quiet = True
    assert run_many(args, two, quiet, command.convert_one, command._interrupt) == 0
    assert 'bags,' not in quiet.getvalue() and '2 of 2 bags converted' in quiet.getvalue()


def test_several_bags_with_a_bad_option_fail_once_before_any_bag(bags, tmp_path, capsys):
    two = [bags['nav2'], bags['poses']]
    code, _, err = run([*two, '--to', 'quaternion', '--to-convention', 'rzyx', '--csv',
                        tmp_path / 'out'], capsys)
    assert code == 2 and err.count('--to-convention') == 1 and not (tmp_path / 'out').exists()
    code, _, err = run([*two, '--with-position', '--json', tmp_path / 'out'], capsys)
    assert code == 2 and '--with-position applies to' in err and not (tmp_path / 'out').exists()
