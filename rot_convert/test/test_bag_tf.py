"""
rot-convert bag on TF: series keyed by frame pair, child_frame_id, --frames, --write per transform.

The recordings come from another writer than the tool's own: mcap_ros2 (foreign_bags.py), with a
nav2-like /tf whose transforms change places between messages. Oracles: the yaw the fixture was
made from, and /odom carrying the same motion.
"""

import csv
import io
import json
import re

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rot_convert.bag import command
from rot_convert.bag.blocks import FrameSelection, Row
from rot_convert.bag.outbag import frame_token
from rot_convert.testing import foreign_bags
from rot_convert.testing.bag_runs import InputGuard, run  # every run hashes its input

pytest.importorskip('mcap_ros2')  # no rosdep key: `pip install mcap-ros2-support`

#: A valid absolute ROS 2 topic name: tokens of letters, digits, _ not starting with a digit.
TOPIC_NAME = re.compile(r'^(/[A-Za-z_][A-Za-z0-9_]*)+$')
STEPS = 200


def rows_of(text):
    return list(csv.DictReader(io.StringIO(text)))


def stamp(row):
    """Return a row's header stamp as integer ns (from stamp_ns, or the exact stamp_s text)."""
    if 'stamp_ns' in row:
        return int(row['stamp_ns'])
    whole, _, frac = row['stamp_s'].partition('.')
    return int(whole) * 1_000_000_000 + int(frac.ljust(9, '0'))


@pytest.fixture(scope='module')
def nav2_bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('nav2') / 'run.mcap'
    return foreign_bags.write_mcap_ros2(path, foreign_bags.nav2_run(STEPS), compression='lz4')


def test_odom_yaw_from_tf_equals_odom_with_continuous(nav2_bag, capsys):
    code, out, err = run([nav2_bag, '--topic', '/tf', '/odom', '--degrees', '--continuous'],
                         capsys)
    assert code == 0, err
    rows = rows_of(out)
    odom = {stamp(r): float(r['yaw_deg']) for r in rows if r['topic'] == '/odom'}
    from_tf = {stamp(r): float(r['yaw_deg']) for r in rows if r['topic'] == '/tf' and
               (r['frame_id'], r['child_frame_id']) == ('odom', 'base_link')}
    # transforms[0] really is a different transform from message to message.
    firsts = {(r['frame_id'], r['child_frame_id']) for r in rows
              if r['topic'] == '/tf' and r['field'] == 'transforms[0].transform.rotation'}
    assert len(firsts) == 4
    assert len(odom) == len(from_tf) == STEPS and set(odom) == set(from_tf)
    for t, yaw in odom.items():
        assert abs(from_tf[t] - yaw) <= 1e-9
    # The motion, from the fixture's own yaw: more than one full turn, no jump at +-180.
    want = np.degrees([foreign_bags.nav2_yaw(i) for i in range(STEPS)])
    got = np.array([odom[t] for t in sorted(odom)])
    assert want.min() < -360.0
    assert np.allclose(got, want, atol=1e-9)
    # Each transform is one series: map -> odom continues smoothly although it moves around.
    drift = [float(r['yaw_deg']) for r in rows if r['topic'] == '/tf' and
             r['child_frame_id'] == 'odom']
    assert np.allclose(drift, np.degrees(0.001 * np.arange(STEPS)), atol=1e-9)


def test_child_frame_id_column_and_json_key(nav2_bag, tmp_path, capsys):
    code, out, _ = run([nav2_bag, '--precision', '3'], capsys)
    assert code == 0
    header = out.splitlines()[0].split(',')
    assert header[header.index('frame_id') + 1] == 'child_frame_id'
    rows = rows_of(out)
    assert {(r['frame_id'], r['child_frame_id']) for r in rows if r['topic'] == '/tf_static'} \
        == {('base_link', 'laser'), ('base_link', 'imu_link')}
    assert {r['child_frame_id'] for r in rows if r['topic'] == '/odom'} == {'base_link'}
    code, out, _ = run([nav2_bag, '--json', '--topic', '/tf'], capsys)
    assert code == 0
    records = [json.loads(line) for line in out.splitlines()]
    keys = list(records[0])
    assert keys[keys.index('frame_id') + 1] == 'child_frame_id'
    assert {r['child_frame_id'] for r in records} == {
        'base_link', 'odom', 'wheel_left_link', 'wheel_right_link'}
    # A type without child frame: empty in CSV, null in JSON.
    bag = foreign_bags.write_humble_bag(tmp_path / 'humble', foreign_bags.humble_sensor_records(),
                                        'mcap')
    code, out, _ = run([bag], capsys)
    assert code == 0
    assert {r['child_frame_id'] for r in rows_of(out)} == {''}
    code, out, _ = run([bag, '--json'], capsys)
    assert {json.loads(line)['child_frame_id'] for line in out.splitlines()} == {None}


def test_frames_option_selects_transforms(nav2_bag, capsys):
    code, out, err = run([nav2_bag, '--frames', 'odom:base_link', 'base_link:wheel_*'], capsys)
    assert code == 0, err
    pairs = {(r['topic'], r['frame_id'], r['child_frame_id']) for r in rows_of(out)}
    assert pairs == {('/tf', 'odom', 'base_link'), ('/odom', 'odom', 'base_link'),
                     ('/tf', 'base_link', 'wheel_left_link'),
                     ('/tf', 'base_link', 'wheel_right_link')}
    assert err == ''
    code, out, err = run([nav2_bag, '--topic', '/tf', '--frames', 'odom:base_link',
                          'earth:map'], capsys)
    assert code == 0
    assert len(rows_of(out)) == STEPS
    assert '--frames earth:map matched no transform' in err and 'map:odom' in err
    guard = InputGuard(nav2_bag)
    for bad in ('odom', 'odom:', ':base_link', 'a:b:c'):
        with pytest.raises(SystemExit) as stop:
            command.main([str(nav2_bag), '--frames', bad])
        assert stop.value.code == 2
    guard.check()
    assert 'expected PARENT:CHILD' in capsys.readouterr().err


def test_frame_selection_globs_and_rows_without_child():
    frames = FrameSelection(['map:*', '[ab]*:tool?'])
    assert frames.selects('map', 'odom') and frames.selects('b_arm', 'tool1')
    assert not frames.selects('odom', 'map') and not frames.selects('a', 'tool')
    assert not frames.selects('MAP', 'odom')  # frame names are case-sensitive
    assert frames.unmatched() == []
    assert FrameSelection(['x:y']).unmatched() == ['x:y']


def test_series_key_ignores_the_index_of_transforms_only():
    tf_a = Row('/tf', 1, 2, 3, 'odom', 'base_link', 'transforms[0].transform.rotation')
    tf_b = tf_a._replace(field='transforms[3].transform.rotation', receive_ns=9)
    assert tf_a.series == tf_b.series == (
        '/tf', 'odom', 'base_link', 'transforms[].transform.rotation')
    pose_0 = Row('/targets', 1, None, None, 'map', None, 'poses[0].orientation')
    pose_1 = pose_0._replace(field='poses[1].orientation')
    assert pose_0.series != pose_1.series
    assert tf_a.stamp_ns == 2_000_000_003 and pose_0.stamp_ns is None


def test_write_gives_one_topic_per_transform(nav2_bag, tmp_path, capsys):
    out_bag = tmp_path / 'out'
    code, _, err = run([nav2_bag, '--write', out_bag, '--degrees', '--continuous'], capsys)
    assert code == 0, err
    with AnyReader([out_bag]) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        yaw = [reader.deserialize(raw, c.msgtype).vector.z for c, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == '/tf/odom/base_link/euler'])]
        odom = [reader.deserialize(raw, c.msgtype).vector.z for c, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == '/odom/euler'])]
    assert not [t for t in counts if 'transforms' in t]
    for pair in ('odom/base_link', 'map/odom', 'base_link/wheel_left_link'):
        for output in ('quaternion', 'euler', 'rodrigues', 'rotation_vector'):
            assert counts[f'/tf/{pair}/{output}'] == STEPS
    assert counts['/tf/base_link/wheel_right_link/euler'] == STEPS // 2
    assert counts['/tf_static/base_link/laser/euler'] == 1
    assert '/tf_static/base_link/laser/rodrigues' not in counts  # 180 degrees: none
    assert counts['/odom/euler'] == STEPS
    assert all(TOPIC_NAME.match(t) for t in counts)
    want = np.degrees([foreign_bags.nav2_yaw(i) for i in range(STEPS)])
    assert np.allclose(yaw, want, atol=1e-9) and np.allclose(odom, want, atol=1e-9)


def test_frame_names_become_unique_valid_topics(tmp_path, capsys):
    frames = [('a/b', 'c'), ('a_b', 'c'), ('/a/b/', 'c'), ('2d map', 'tool-1.tip'), ('', 'x')]
    messages = []
    for i in range(3):
        transforms = [foreign_bags._transform(100 + i, 0, parent, child,
                                              foreign_bags._yaw_quaternion(0.1 * k))
                      for k, (parent, child) in enumerate(frames)]
        messages.append(('/tf', 'tf2_msgs/msg/TFMessage', foreign_bags.START_NS + i,
                         {'transforms': transforms[i:] + transforms[:i]}))
    bag = foreign_bags.write_mcap_ros2(tmp_path / 'frames.mcap', messages)
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag, '--outputs', 'euler'], capsys)
    assert code == 0, err
    with AnyReader([out_bag]) as reader:
        euler = {c.topic: sorted(reader.deserialize(raw, c.msgtype).vector.z for _, _, raw in
                                 reader.messages([c]))
                 for c in reader.connections if c.topic.endswith('/euler')}
    assert len(euler) == len(frames)  # one topic per frame pair, none shared
    assert all(TOPIC_NAME.match(t) for t in euler)
    assert set(euler) == {'/tf/a_b/c/euler', '/tf/a_b/c_2/euler', '/tf/a_b/c_3/euler',
                          '/tf/_2d_map/tool_1_tip/euler', '/tf/_/x/euler'}
    # Each topic holds one transform's values (yaw 0.1 k), three messages each.
    assert sorted(round(v[0], 9) for v in euler.values()) == [
        round(0.1 * k, 9) for k in range(len(frames))]
    assert all(len(v) == 3 and max(v) - min(v) < 1e-12 for v in euler.values())


def test_frame_token_rule():
    assert frame_token('base_link') == 'base_link'
    assert frame_token('/robot1/base_link') == 'robot1_base_link'
    assert frame_token('3d') == '_3d'
    assert frame_token('') == frame_token('/') == '_'
    assert frame_token('läser') == 'l_ser'


def _boxes_overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def test_plot_panel_per_topic_distinct_colours_legend_clear_of_title():
    from matplotlib import colors
    from rot_convert.bag.plot import PlotData

    plot = PlotData(['roll_deg', 'pitch_deg', 'yaw_deg'])
    meta, values = [], []
    for i in range(50):
        for k in range(14):  # 14 transforms: more than tab10's colours, more legend entries
            meta.append(Row('/tf', i * 1000, i, 0, 'base', f'link{k}',
                            f'transforms[{(i + k) % 14}].transform.rotation'))
            values.append([0.0, 0.0, float(k + i)])
        meta.append(Row('/odom', i * 1000, i, 0, 'odom', 'base_link', 'pose.pose.orientation'))
        values.append([0.0, 0.0, float(-i)])
    plot.add(meta, np.array(values), np.zeros(len(meta), bool))
    figure = plot.draw('a rather long title of a bag: euler sxyz, continuous ' * 2)
    try:
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        axes = figure.axes
        assert len(axes) == 2 * 3  # one panel (row of 3 subplots) per topic
        title = figure._suptitle.get_window_extent(renderer)
        legends = [ax.get_legend() for ax in axes if ax.get_legend() is not None]
        assert len(legends) == 2
        for legend in legends:
            assert not _boxes_overlap(legend.get_window_extent(renderer), title)
        tf_lines = axes[2].get_lines()
        assert len(tf_lines) == 14  # one line per transform, not per array index
        assert len({colors.to_hex(line.get_color()) for line in tf_lines}) == 14
        for line, k in zip(tf_lines, range(14), strict=True):  # each line is one transform
            assert np.allclose(line.get_ydata(), k + np.arange(50))
    finally:
        from matplotlib import pyplot
        pyplot.close(figure)


def test_plot_memory_bounded_and_extremes_kept():
    from rot_convert.bag import plot as plot_module

    plot = plot_module.PlotData(['x', 'y', 'z', 'w'])
    rng = np.random.default_rng(20)
    count, block = 1_000_000, 8192
    spike_at = 654_321
    low = high = None
    for start in range(0, count, block):
        n = min(block, count - start)
        values = rng.normal(size=(n, 4))
        if start <= spike_at < start + n:
            values[spike_at - start] = [50.0, -50.0, 40.0, -40.0]
        values[rng.random(n) < 0.001] = np.nan  # invalid rows
        low = np.fmin(low, np.nanmin(values, axis=0)) if low is not None else np.nanmin(
            values, axis=0)
        high = np.fmax(high, np.nanmax(values, axis=0)) if high is not None else np.nanmax(
            values, axis=0)
        meta = [Row('/imu', (start + i) * 1_000_000, None, None, 'imu', None, 'orientation')
                for i in range(n)]
        plot.add(meta, values, None)
    (series,) = plot.series.values()
    t, v = series.points()
    assert len(t) <= plot_module.MAX_POINTS + 2 * plot_module.MAX_POINTS // 4
    assert np.array_equal(np.nanmin(v, axis=0), low)
    assert np.array_equal(np.nanmax(v, axis=0), high)
    spike = np.flatnonzero(v[:, 0] == 50.0)
    assert len(spike) == 1 and t[spike[0], 0] == pytest.approx(spike_at * 1e-3)
    assert np.all(np.diff(t, axis=0) >= 0)  # still in time order, every column
