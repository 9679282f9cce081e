"""
rot-convert bag --write keeps what was recorded: definitions, hashes, compression, storage.

Inputs come from other writers (foreign_bags.py: the mcap writer, mcap_ros2, a Humble-schema
sqlite3 file) with ROS 2 Humble definitions, whose sensor_msgs/Range lacks Jazzy's ``variance``.
The output is read back with rosbags and with the MCAP project's reader and mcap_ros2's decoder,
which decode from the schema text stored in the file.
"""

from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Reader, StoragePlugin, Writer
from rosbags.rosbag2.enums import CompressionFormat, CompressionMode
from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from rot_convert.testing import foreign_bags
from rot_convert.testing.bag_runs import run  # every run hashes its input
import yaml

pytest.importorskip('mcap_ros2')  # no rosdep key: `pip install mcap-ros2-support`

CHANGED_IN_JAZZY = ('/range', '/battery', '/fix')


def connections_of(path):
    """Return {topic: rosbags connection} of a bag, and its reader's storage details."""
    reader = Reader(path)
    reader.open()
    try:
        return {c.topic: c for c in reader.connections}
    finally:
        reader.close()


def metadata(path):
    return yaml.safe_load((Path(path) / 'metadata.yaml').read_text())[
        'rosbag2_bagfile_information']


def mcap_files(path):
    return sorted(Path(path).glob('*.mcap'))


@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_humble_bag_keeps_its_definitions_and_no_hash(tmp_path, storage, capsys):
    records = foreign_bags.humble_sensor_records()
    bag = foreign_bags.write_humble_bag(tmp_path / 'humble', records, storage)
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag], capsys)
    assert code == 0, err
    before, after = connections_of(bag), connections_of(out_bag)
    for topic, recorded in before.items():
        copy = after[topic]
        assert (copy.msgtype, copy.msgdef.data, copy.digest) == (
            recorded.msgtype, recorded.msgdef.data, recorded.digest)
    assert all(after[t].digest == '' for t in before)
    if storage == 'mcap':  # Humble's MCAP plugin stores the definition, comments and all
        assert after['/range'].msgdef.data == foreign_bags.definition('sensor_msgs/msg/Range')
        assert foreign_bags.COMMENT in after['/range'].msgdef.data
        assert 'variance' not in after['/range'].msgdef.data
    else:  # Humble's sqlite3 stores none: the output has none either, not Jazzy's
        assert {after[t].msgdef.data for t in before} == {''}
    # Output topics get the Jazzy definitions and hashes, as before.
    assert after['/imu/euler'].digest.startswith('RIHS01_')
    assert 'Vector3 vector' in after['/imu/euler'].msgdef.data
    info = metadata(out_bag)
    assert info['storage_identifier'] == storage
    hashes = {t['topic_metadata']['name']: t['topic_metadata']['type_description_hash']
              for t in info['topics_with_message_count']}
    assert all(hashes[t] == '' for t in before)
    # Decoded with Humble's types (its own), every copied message reads back as written: from
    # the stored definitions where there are some, else from rosbags' Humble type store (not
    # AnyReader: it takes a default type store only for bags with no definition at all).
    store = get_typestore(Stores.EMPTY if storage == 'mcap' else Stores.ROS2_HUMBLE)
    if storage == 'mcap':
        for topic in CHANGED_IN_JAZZY:
            store.register(get_types_from_msg(after[topic].msgdef.data, after[topic].msgtype))
    decoded = {}
    with Reader(out_bag) as reader:
        for connection, _, raw in reader.messages(
                [c for c in reader.connections if c.topic in CHANGED_IN_JAZZY]):
            decoded.setdefault(connection.topic, []).append(
                store.deserialize_cdr(raw, connection.msgtype))
    assert [m.range for m in decoded['/range']] == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert not hasattr(decoded['/range'][0], 'variance')
    assert [m.altitude for m in decoded['/fix']] == [520.0 + i for i in range(5)]
    assert decoded['/fix'][0].status.service == 1
    assert decoded['/battery'][0].serial_number == 'B-42'
    assert decoded['/battery'][0].location == 'slot 1'


def test_mcap_output_decodes_with_its_own_schemas_in_mcap_ros2(tmp_path, capsys):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    bag = foreign_bags.write_humble_bag(tmp_path / 'humble', foreign_bags.humble_sensor_records(),
                                        'mcap', compression='zstd')
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag, '--degrees'], capsys)
    assert code == 0, err
    (data_file,) = mcap_files(out_bag)
    decoded = {}
    with data_file.open('rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()], validate_crcs=True)
        schemas = {s.name: s for s in reader.get_summary().schemas.values()}
        for _, channel, _, message in reader.iter_decoded_messages():
            decoded.setdefault(channel.topic, []).append(message)
    assert schemas['sensor_msgs/msg/Range'].data.decode() == foreign_bags.definition(
        'sensor_msgs/msg/Range')
    assert [m.range for m in decoded['/range']] == [1.0, 2.0, 3.0, 4.0, 5.0]
    assert not hasattr(decoded['/range'][0], 'variance')
    assert decoded['/battery'][2].cell_voltage == pytest.approx([4.0, 4.0, 4.0])
    assert decoded['/fix'][4].altitude == 524.0
    yaw = [m.vector.z for m in decoded['/imu/euler']]
    assert yaw == pytest.approx([11.459155902616464 * i for i in range(5)], abs=1e-9)


@pytest.mark.parametrize('compression', ['zstd', 'lz4'])
def test_mcap_chunk_compression_is_kept(tmp_path, compression, capsys):
    from mcap.reader import make_reader

    records = foreign_bags.humble_sensor_records(count=400)
    bag = foreign_bags.write_humble_bag(tmp_path / 'in', records, 'mcap', compression)
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag, '--outputs', 'euler'], capsys)
    assert code == 0, err
    (data_file,) = mcap_files(out_bag)
    with data_file.open('rb') as stream:
        summary = make_reader(stream).get_summary()
    kinds = {chunk.compression for chunk in summary.chunk_indexes}
    assert kinds == {compression}
    # Compressed as much as the input: the copy, plus one small topic, stays comparable.
    raw = sum(len(r[3]) for r in records)
    size_in = sum(f.stat().st_size for f in mcap_files(bag))
    size_out = data_file.stat().st_size
    assert size_out < 0.6 * raw
    assert size_out < 2.0 * size_in


@pytest.mark.parametrize('mode', [CompressionMode.FILE, CompressionMode.MESSAGE])
@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_rosbag2_compression_mode_is_kept(tmp_path, mode, storage, capsys):
    records = foreign_bags.humble_sensor_records(count=200)
    bag = tmp_path / 'in'
    plugin = StoragePlugin.SQLITE3 if storage == 'sqlite3' else StoragePlugin.MCAP
    store = foreign_bags.humble_store()
    writer = Writer(bag, version=9, storage_plugin=plugin)
    writer.set_compression(mode, CompressionFormat.ZSTD)
    with writer:
        connections = {}
        for topic, msgtype, receive_ns, data in records:
            if topic not in connections:
                connections[topic] = writer.add_connection(topic, msgtype, typestore=store)
            writer.write(connections[topic], receive_ns, data)
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag], capsys)
    assert code == 0, err
    info_in, info_out = metadata(bag), metadata(out_bag)
    for key in ('compression_mode', 'compression_format', 'storage_identifier'):
        assert info_out[key] == info_in[key]
    assert info_out['compression_mode'] == mode.name.lower()
    with AnyReader([bag]) as reader:
        want = [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()]
    with AnyReader([out_bag]) as reader:
        got = [(c.topic, t, bytes(raw)) for c, t, raw in reader.messages()
               if c.topic in {w[0] for w in want}]
        euler = [c for c in reader.connections if c.topic == '/imu/euler']
        assert sum(1 for _ in reader.messages(euler)) == 200
    assert got == want


def test_storage_follows_the_metadata_not_the_suffix(tmp_path, capsys):
    bag = foreign_bags.write_humble_bag(tmp_path / 'in', foreign_bags.humble_sensor_records(),
                                        'sqlite3', file_name='recording.bin')
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag], capsys)
    assert code == 0, err
    assert metadata(out_bag)['storage_identifier'] == 'sqlite3'
    assert [p.suffix for p in out_bag.iterdir() if p.name != 'metadata.yaml'] == ['.db3']


def test_bare_mcap_from_mcap_ros2_keeps_its_schemas(tmp_path, capsys):
    bag = foreign_bags.write_mcap_ros2(tmp_path / 'run.mcap', foreign_bags.nav2_run(20))
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag], capsys)
    assert code == 0, err
    after = connections_of(out_bag)
    for topic, msgtype in (('/tf', 'tf2_msgs/msg/TFMessage'), ('/odom', 'nav_msgs/msg/Odometry')):
        assert after[topic].msgdef.data == foreign_bags.definition(msgtype)
        assert after[topic].digest == ''
    assert metadata(out_bag)['storage_identifier'] == 'mcap'


@pytest.mark.parametrize('plugin', [StoragePlugin.SQLITE3, StoragePlugin.MCAP])
def test_recorded_definition_with_comments_and_hash_kept_exactly(tmp_path, plugin, capsys):
    jazzy = get_typestore(Stores.ROS2_JAZZY)
    msgdef, _ = jazzy.generate_msgdef('sensor_msgs/msg/Imu', ros_version=2)
    msgdef = '# IMU of the left arm, as recorded (a comment to keep)\n' + msgdef
    digest = jazzy.hash_rihs01('sensor_msgs/msg/Imu')
    records = [r for r in foreign_bags.humble_sensor_records() if r[0] == '/imu']
    bag = tmp_path / 'in'
    with Writer(bag, version=9, storage_plugin=plugin) as writer:
        imu = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', msgdef=msgdef, rihs01=digest)
        for _, _, receive_ns, data in records:
            writer.write(imu, receive_ns, data)
    out_bag = tmp_path / 'out'
    code, _, err = run([bag, '--write', out_bag], capsys)
    assert code == 0, err
    copy = connections_of(out_bag)['/imu']
    assert (copy.msgdef.data, copy.digest) == (msgdef, digest)
    with AnyReader([out_bag]) as reader:
        yaw = [reader.deserialize(raw, c.msgtype).vector.z for c, _, raw in reader.messages(
            [c for c in reader.connections if c.topic == '/imu/euler'])]
    assert yaw == pytest.approx([0.2 * i for i in range(5)], abs=1e-12)
