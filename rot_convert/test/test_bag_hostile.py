"""
rot-convert bag on hostile inputs and output paths: one table row per case, none a traceback.

Each row names a case, the exit code and words the one message on stderr must contain. Inputs:
MCAP files cut at several points, flipped bytes, empty files, metadata.yaml naming another
storage, ROS 1 and fake ROS 1 files, files and directories the user cannot read. Outputs: every
way an output can resolve into the input bag (the bag's own files, its directory, symlinks,
``..``, a trailing ``/``, hard links), missing and unwritable folders, directories where a file
is wanted, an existing --write target. Output paths are refused before the bag is opened: those
rows run with a bag reader that fails the test if it is used. Cases for a user who cannot read
or write run the command as ``nobody`` (the tests run as root, whom permissions do not stop).
Every run hashes the input before and after (rot_convert.testing.bag_runs).
"""

import math
import os
from pathlib import Path
import shutil
import stat
import tempfile

import numpy as np
import pytest
from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores
from rot_convert.bag import command
from rot_convert.testing.bag_runs import NOBODY, run, run_child

COUNT = 20000  # about 7 MB: seven 1 MiB chunks in rosbags' MCAP writer
START_NS = 1_700_000_000_000_000_000


def imu_messages(store, count):
    """Yield (receive ns, Imu) turning about z, 0.01 rad per message."""
    t = store.types
    zeros = np.zeros(9)
    vector = t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=9.81)
    for i in range(count):
        half = 0.005 * i
        header = {'stamp': t['builtin_interfaces/msg/Time'](sec=1000 + i // 100,
                                                            nanosec=(i % 100) * 10_000_000),
                  'frame_id': 'imu_link'}
        if 'seq' in t['std_msgs/msg/Header'].__dataclass_fields__:
            header['seq'] = i
        yield START_NS + i * 10_000_000, t['sensor_msgs/msg/Imu'](
            header=t['std_msgs/msg/Header'](**header),
            orientation=t['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=math.sin(half),
                                                          w=math.cos(half)),
            orientation_covariance=zeros, angular_velocity=vector,
            angular_velocity_covariance=zeros, linear_acceleration=vector,
            linear_acceleration_covariance=zeros)


def write_imu_bag(path, count=COUNT, storage=StoragePlugin.MCAP):
    store = get_typestore(Stores.ROS2_JAZZY)
    with Writer(path, version=9, storage_plugin=storage) as writer:
        connection = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        for receive_ns, msg in imu_messages(store, count):
            writer.write(connection, receive_ns, store.serialize_cdr(msg, 'sensor_msgs/msg/Imu'))
    return path


def write_ros1_bag(path, count=200):
    store = get_typestore(Stores.ROS1_NOETIC)
    with Writer1(path) as writer:
        connection = writer.add_connection('/imu', 'sensor_msgs/msg/Imu', typestore=store)
        for receive_ns, msg in imu_messages(store, count):
            writer.write(connection, receive_ns,
                         store.serialize_ros1(msg, 'sensor_msgs/msg/Imu'))
    return path


@pytest.fixture(scope='module')
def pristine(tmp_path_factory):
    """Return a rosbags-written MCAP bag of COUNT Imu messages, its intact CSV, a ROS 1 bag."""
    folder = tmp_path_factory.mktemp('pristine')
    bag = write_imu_bag(folder / 'rec')
    mcap = bag / 'rec.mcap'
    intact = folder / 'intact.csv'
    assert command.main([str(bag), '--csv', str(intact)]) == 0
    ros1 = write_ros1_bag(folder / 'old.bag')
    return {'bag': bag, 'mcap': mcap, 'data': mcap.read_bytes(),
            'rows': intact.read_text().splitlines(), 'ros1': ros1}


def _summary_start(data):
    """Return where the MCAP summary starts (from the footer), i.e. the end of the data."""
    return int.from_bytes(data[-37 + 9:-37 + 17], 'little')


def _flip(data, at, count=16):
    data = bytearray(data)
    for i in range(at, at + count):
        data[i] ^= 0xFF
    return bytes(data)


# (name, how to make the input from the pristine MCAP bytes, expected exit, words in stderr,
#  rows: 'all', 'some' (a proper prefix), 'none' (no table)).
INPUTS = [
    ('cut at 99 %', lambda d: d[:len(d) * 99 // 100], 3,
     ['is damaged', 'a record runs past the end of the file', 'mcap recover'], 'some'),
    ('cut at 50 %', lambda d: d[:len(d) // 2], 3,
     ['is damaged', 'Reading stopped there', 'ros2 bag reindex'], 'some'),
    ('cut at 5 % (inside the first chunk)', lambda d: d[:len(d) // 20], 2,
     ['nothing readable before the damage', 'mcap recover'], 'none'),
    ('cut inside the header', lambda d: d[:12], 2, ['nothing readable'], 'none'),
    ('summary and footer missing', lambda d: d[:_summary_start(d)], 3,
     ['is damaged', 'summary is cut short'], 'all'),
    ('footer magic flipped', lambda d: _flip(d, len(d) - 8, 8), 3,
     ['is damaged', 'summary or index does not read'], 'all'),
    ('summary flipped', lambda d: _flip(d, _summary_start(d) + 9, 64), 3,
     ['is damaged'], 'all'),
    ('chunk bytes flipped at 50 %', lambda d: _flip(d, len(d) // 2, 4000), 3,
     ['is damaged', 'Reading stopped there'], 'some'),
    ('start magic flipped', lambda d: _flip(d, 0, 8), 2,
     ['cannot read the bag', 'not a rosbag2 recording'], 'none'),
    ('empty file', lambda d: b'', 2, ['empty'], 'none'),
]


@pytest.mark.parametrize('layout', ['directory', 'bare file'])
@pytest.mark.parametrize('name, make, code, words, rows', INPUTS, ids=[r[0] for r in INPUTS])
def test_damaged_mcap(pristine, tmp_path, capsys, layout, name, make, code, words, rows):
    bag = tmp_path / 'rec'
    bag.mkdir()
    shutil.copy(pristine['bag'] / 'metadata.yaml', bag)
    (bag / 'rec.mcap').write_bytes(make(pristine['data']))
    target = bag if layout == 'directory' else bag / 'rec.mcap'
    table = tmp_path / 'out.csv'
    got, out, err = run([target, '--csv', table], capsys)
    assert (got, name) == (code, name), err
    assert 'Traceback' not in err and out == ''
    assert err.startswith('rot-convert bag: ') and err.endswith('\n')
    for word in words:
        if word == 'ros2 bag reindex' and layout != 'directory':
            word = 'mcap recover'  # a bare file has no metadata.yaml to rebuild
        assert word in err, (name, err)
    if rows == 'none':
        assert not table.exists()
        assert sorted(os.listdir(tmp_path)) == ['rec']  # no temporary file left either
        return
    lines = table.read_text().splitlines()
    if rows == 'all':
        assert lines == pristine['rows']
    else:
        assert 1 < len(lines) < len(pristine['rows'])
        assert lines == pristine['rows'][:len(lines)]  # whole rows, in order, up to the damage


def _metadata(pristine, tmp_path, edit):
    bag = tmp_path / 'rec'
    shutil.copytree(pristine['bag'], bag)
    path = bag / 'metadata.yaml'
    path.write_text(edit(path.read_text()))
    return bag


OTHER_INPUTS = [
    ('metadata names sqlite3 for an MCAP file',
     lambda p, t: _metadata(p, t, lambda m: m.replace('storage_identifier: mcap',
                                                      'storage_identifier: sqlite3')),
     2, ['cannot read the bag']),
    ('metadata names an unknown storage',
     lambda p, t: _metadata(p, t, lambda m: m.replace('storage_identifier: mcap',
                                                      'storage_identifier: rosbag_v2')),
     2, ['cannot read the bag', 'rosbag_v2']),
    ('metadata.yaml is not YAML', lambda p, t: _metadata(p, t, lambda m: '{[: not yaml'),
     2, ['cannot read the bag']),
    ('metadata names a missing file',
     lambda p, t: _metadata(p, t, lambda m: m.replace('- rec.mcap', '- gone.mcap')),
     2, ['cannot read the bag', 'missing']),
    ('directory without metadata.yaml (a recording not closed)',
     lambda p, t: (_metadata(p, t, lambda m: m) / 'metadata.yaml').unlink() or t / 'rec',
     3, ['has no metadata.yaml', 'ros2 bag reindex']),
    ('empty directory', lambda p, t: (t / 'empty').mkdir() or t / 'empty',
     2, ['no metadata.yaml']),
    ('not a bag at all', lambda p, t: (t / 'notes.txt').write_text('hi') and t / 'notes.txt',
     2, ['not a rosbag2 recording', 'ROS 1']),
    ('missing path', lambda p, t: t / 'nothing', 2, ['no such file or directory']),
    ('a .bag that is not ROS 1', lambda p, t: (t / 'x.bag').write_bytes(b'x' * 100) and
     t / 'x.bag', 2, ['cannot read the ROS 1 bag', 'rosbag reindex']),
    ('an empty .mcap', lambda p, t: (t / 'x.mcap').write_bytes(b'') or t / 'x.mcap',
     2, ['is empty']),
    ('a ROS 1 bag cut in half', lambda p, t: _cut(p['ros1'], t / 'cut.bag', 0.5),
     2, ['cannot read the ROS 1 bag']),
]


def _cut(source, path, fraction):
    data = source.read_bytes()
    path.write_bytes(data[:int(len(data) * fraction)])
    return path


@pytest.mark.parametrize('name, make, code, words', OTHER_INPUTS,
                         ids=[r[0] for r in OTHER_INPUTS])
def test_other_hostile_inputs(pristine, tmp_path, capsys, name, make, code, words):
    target = make(pristine, tmp_path)
    table = tmp_path / 'out.csv'
    got, out, err = run([target, '--csv', table], capsys)
    assert got == code, err
    assert 'Traceback' not in err and out == ''
    for word in words:
        assert word in err, (name, err)
    if code == 2:
        assert not table.exists()
    else:
        assert table.read_text().splitlines() == pristine['rows']


# Output paths: (name, argument list built from (bag directory, bare mcap, scratch folder),
# words). Every one is exit 2 before the bag is opened.
def _link(link, target):
    os.symlink(target, link)
    return link


def _hard(link, target):
    os.link(target, link)
    return link


OUTPUTS = [
    ('--csv onto the bare input', lambda b, m, s: [m, '--csv', m], 'is the input bag'),
    ('--json onto the bare input', lambda b, m, s: [m, '--json', m], 'is the input bag'),
    ('--csv onto the bare input with a trailing /', lambda b, m, s: [m, '--csv', f'{m}/'],
     'is the input bag'),
    ('--csv onto the bare input through ..', lambda b, m, s: [
        m, '--csv', s / '..' / 'rec' / 'rec.mcap'], 'is the input bag'),
    ('--csv onto metadata.yaml', lambda b, m, s: [b, '--csv', b / 'metadata.yaml'],
     'inside the input bag'),
    ('--csv onto the .mcap of a bag directory', lambda b, m, s: [b, '--csv', m],
     'inside the input bag'),
    ('--json into the bag directory', lambda b, m, s: [b, '--json', b / 'rows.jsonl'],
     'inside the input bag'),
    ('--csv onto the bag directory', lambda b, m, s: [b, '--csv', b], 'is the input bag'),
    ('--csv onto the bag directory with a trailing /', lambda b, m, s: [b, '--csv', f'{b}/'],
     'is the input bag'),
    ('--csv through a symlink to the .mcap', lambda b, m, s: [
        b, '--csv', _link(s / 'link.csv', m)], 'inside the input bag'),
    ('--csv into a symlinked bag directory', lambda b, m, s: [
        b, '--csv', _link(s / 'alias', b) / 'x.csv'], 'inside the input bag'),
    ('--csv through .. into the bag', lambda b, m, s: [
        b, '--csv', s / 'sub' / '..' / '..' / 'rec' / 'metadata.yaml'], 'inside the input bag'),
    ('--csv onto a hard link of the .mcap', lambda b, m, s: [
        m, '--csv', _hard(s / 'hard.csv', m)], 'hard link'),
    ('--plot into the bag directory', lambda b, m, s: [b, '--plot', b / 'x.png'],
     'inside the input bag'),
    ('--write into the bag directory', lambda b, m, s: [b, '--write', b / 'converted'],
     'inside the input bag'),
    ('--write onto the bag', lambda b, m, s: [b, '--write', b], 'is the input bag'),
    ('--write onto a symlink to the bag', lambda b, m, s: [
        b, '--write', _link(s / 'alias', b)], 'is the input bag'),
    ('--write onto an existing folder', lambda b, m, s: [b, '--write', s], 'exists already'),
    ('--csv into a missing folder', lambda b, m, s: [b, '--csv', s / 'missing' / 'x.csv'],
     'no such folder'),
    ('--plot into a missing folder', lambda b, m, s: [b, '--plot', s / 'missing' / 'x.png'],
     'no such folder'),
    ('--write into a missing folder', lambda b, m, s: [b, '--write', s / 'missing' / 'out'],
     'no such folder'),
    ('--csv onto a directory', lambda b, m, s: [b, '--csv', s], 'is a directory'),
    ('--plot onto an existing directory', lambda b, m, s: [
        b, '--plot', (s / 'dir.png').mkdir() or s / 'dir.png'], 'is a directory'),
    ('--csv onto a folder name with a trailing /', lambda b, m, s: [b, '--csv', f'{s}/new/'],
     'a file name is needed'),
    ('--plot not png or svg', lambda b, m, s: [b, '--plot', s / 'x.jpg'], '.png or .svg'),
    ('--csv and --plot onto one path', lambda b, m, s: [
        b, '--csv', s / 'x.png', '--plot', s / 'x.png'], 'name the same path'),
    ('--plot inside the --write bag', lambda b, m, s: [
        b, '--write', s / 'out', '--plot', s / 'out' / 'x.png'], 'no such folder'),
]


class _NoReading:
    """Stands in for the bag reader: an output check that comes too late fails the test."""

    def __init__(self, path):
        raise AssertionError(f'{path} was opened before the outputs were checked')


@pytest.mark.parametrize('name, make, words', OUTPUTS, ids=[r[0] for r in OUTPUTS])
def test_output_paths_refused_before_reading(pristine, tmp_path, capsys, monkeypatch, name,
                                             make, words):
    bag = tmp_path / 'rec'
    shutil.copytree(pristine['bag'], bag)
    scratch = tmp_path / 'scratch'
    (scratch / 'sub').mkdir(parents=True)
    args = make(bag, bag / 'rec.mcap', scratch)
    before = sorted(str(p) for p in tmp_path.rglob('*'))
    monkeypatch.setattr(command, 'Bag', _NoReading)
    code, out, err = run(args, capsys)
    assert code == 2, (name, err)
    assert words in err, (name, err)
    assert err.count('\n') == 1 and 'Traceback' not in err and out == ''
    assert sorted(str(p) for p in tmp_path.rglob('*')) == before  # nothing written


@pytest.fixture()
def shared(tmp_path_factory, pristine):
    """Yield a folder everyone can enter (pytest's are root's only), with a copy of the bag."""
    folder = Path(tempfile.mkdtemp(prefix='rot_convert_nobody_'))
    try:
        os.chmod(folder, 0o755)
        bag = folder / 'rec'
        shutil.copytree(pristine['bag'], bag)
        for path in (bag, *bag.iterdir()):
            os.chmod(path, 0o755 if path.is_dir() else 0o644)
        out = folder / 'out'
        out.mkdir()
        os.chmod(out, 0o777)
        readonly = folder / 'readonly'
        readonly.mkdir()
        os.chmod(readonly, 0o555)
        yield folder
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def _locked_file(folder):
    bag = folder / 'locked'
    shutil.copytree(folder / 'rec', bag)
    os.chmod(bag / 'rec.mcap', 0)
    return [bag, '--csv', folder / 'out' / 'x.csv']


def _locked_dir(folder):
    bag = folder / 'locked'
    shutil.copytree(folder / 'rec', bag)
    os.chmod(bag, 0)
    return [bag, '--csv', folder / 'out' / 'x.csv']


def _readonly_target(folder):
    target = folder / 'out' / 'kept.csv'
    target.write_text('keep me\n')
    os.chmod(target, 0o444)
    return [folder / 'rec', '--csv', target]


# (name, arguments in the shared folder, exit, words): run as nobody.
AS_NOBODY = [
    ('the .mcap is unreadable', _locked_file, 2, 'Permission denied'),
    ('the bag directory is unreadable', _locked_dir, 2, 'Permission denied'),
    ('--csv into a folder without write permission',
     lambda f: [f / 'rec', '--csv', f / 'readonly' / 'x.csv'], 2, 'is not writable'),
    ('--plot into a folder without write permission',
     lambda f: [f / 'rec', '--plot', f / 'readonly' / 'x.png'], 2, 'is not writable'),
    ('--write into a folder without write permission',
     lambda f: [f / 'rec', '--write', f / 'readonly' / 'converted'], 2, 'is not writable'),
    ('--csv onto a read-only file', _readonly_target, 2, 'exists and is not writable'),
    ('a readable bag, a writable folder', lambda f: [f / 'rec', '--csv', f / 'out' / 'x.csv'],
     0, ''),
]


@pytest.mark.parametrize('name, make, code, words', AS_NOBODY, ids=[r[0] for r in AS_NOBODY])
def test_permissions_as_an_unprivileged_user(shared, pristine, name, make, code, words):
    if os.geteuid() != 0:
        pytest.skip('needs root to run the command as nobody (and to set up the files)')
    args = make(shared)
    before = {p: p.stat().st_mode for p in shared.rglob('*') if not p.is_symlink()} if (
        code) else None
    done = run_child(args, user=NOBODY, cwd=shared)
    assert done.returncode == code, (name, done.stderr)
    assert 'Traceback' not in done.stderr and words in done.stderr, (name, done.stderr)
    if code:
        assert done.stderr.count('\n') == 1
        assert {p: p.stat().st_mode for p in shared.rglob('*')
                if not p.is_symlink()} == before  # nothing written, nothing changed
    else:
        table = shared / 'out' / 'x.csv'
        assert table.read_text().splitlines() == pristine['rows']
        assert table.stat().st_uid == NOBODY
        assert stat.S_IMODE(table.stat().st_mode) == 0o644 & ~_umask()
        assert sorted(os.listdir(shared / 'out')) == ['x.csv']


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask
