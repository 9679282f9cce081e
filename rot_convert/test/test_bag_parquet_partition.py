"""
``--parquet DIR --partition topic``: a Hive dataset, one file per topic and bag.

The dataset is read back with pyarrow's dataset reader, pandas and DuckDB (Hive partitioning)
and compared row for row with the single-file Parquet output of the same bags, which
test_bag_fleet.py checks against the CSV. The bags are written by mcap_ros2 and rosbags' ROS 1
writer, not by the readers the tool uses.
"""

import os
from pathlib import Path
from urllib.parse import unquote

import pytest
from rot_convert.bag.parquet import partition_name
from rot_convert.testing import foreign_bags
from rot_convert.testing.bag_runs import run

pytest.importorskip('mcap_ros2')  # no rosdep key: `pip install mcap-ros2-support`
pa = pytest.importorskip('pyarrow')
pq = pytest.importorskip('pyarrow.parquet')
ds = pytest.importorskip('pyarrow.dataset')

#: Sort key of a row: one bag, topic and receive time can hold several transforms.
KEY = ['bag', 'topic', 'receive_time_ns', 'frame_id', 'child_frame_id', 'field']


@pytest.fixture(scope='module')
def bags(tmp_path_factory):
    """Return a folder of bags: two nav2 runs (MCAP: /tf, /odom) and a Humble sqlite3 bag."""
    fleet = tmp_path_factory.mktemp('partition') / 'fleet'
    fleet.mkdir()
    foreign_bags.write_mcap_ros2(fleet / 'nav2.mcap', foreign_bags.nav2_run(60))
    foreign_bags.write_mcap_ros2(fleet / 'short.mcap', foreign_bags.nav2_run(25))
    foreign_bags.write_humble_bag(fleet / 'sensors', foreign_bags.humble_sensor_records(30))
    return fleet


def rows(table):
    """Return the rows of ``table`` as plain tuples in KEY order, columns by name, sorted."""
    table = table.select(sorted(table.column_names))
    names = table.column_names
    order = [names.index(k) for k in KEY]
    out = [tuple(row[n] for n in names) for row in table.to_pylist()]
    return sorted(out, key=lambda r: tuple('' if r[i] is None else r[i] for i in order))


def single_file_rows(paths):
    """Return the rows of single-file Parquet outputs, topic as a plain string."""
    tables = [pq.read_table(p) for p in paths]
    table = pa.concat_tables([t.cast(plain_schema(t.schema)) for t in tables])
    return rows(table)


def plain_schema(schema):
    """Return ``schema`` with dictionary columns as plain strings (to compare readers)."""
    return pa.schema([pa.field(f.name, f.type.value_type if pa.types.is_dictionary(f.type)
                               else f.type) for f in schema])


def dataset_rows(folder):
    """Return the rows of a dataset read by pyarrow.dataset with Hive partitioning."""
    table = ds.dataset(folder, format='parquet', partitioning='hive').to_table()
    return rows(table.cast(plain_schema(table.schema)))


def parts(folder):
    """Return {directory: sorted file names} of a dataset, hidden entries included."""
    return {d: sorted(os.listdir(Path(folder) / d)) for d in sorted(os.listdir(folder))}


def test_partition_names_round_trip_through_pyarrow_and_duckdb(tmp_path):
    duckdb = pytest.importorskip('duckdb')
    names = ['/imu/data', '/tf', '/robot_1/odom', '/a b/c=d%2F', '/ü/~x.y-z', 'relative']
    for number, topic in enumerate(names):
        folder = tmp_path / 'ds' / partition_name(topic)
        assert unquote(partition_name(topic)[len('topic='):]) == topic
        assert '/' not in partition_name(topic) and partition_name(topic) not in ('.', '..')
        folder.mkdir(parents=True)
        pq.write_table(pa.table({'n': [number]}), folder / 'x.parquet')
    table = ds.dataset(tmp_path / 'ds', format='parquet', partitioning='hive').to_table()
    assert sorted(zip(table['n'].to_pylist(), table['topic'].to_pylist(), strict=True)) == list(
        enumerate(names))
    found = duckdb.sql(f"SELECT n, topic FROM read_parquet('{tmp_path}/ds/*/*.parquet', "
                       'hive_partitioning = true) ORDER BY n').fetchall()
    assert found == list(enumerate(names))


def test_one_bag_dataset_equals_its_single_file_row_for_row(bags, tmp_path, capsys):
    pd = pytest.importorskip('pandas')
    duckdb = pytest.importorskip('duckdb')
    folder = tmp_path / 'ds'
    single = tmp_path / 'nav2.parquet'
    code, _, err = run([bags / 'nav2.mcap', '--degrees', '--with-position', '--parquet', folder,
                        '--partition', 'topic'], capsys)
    assert code == 0, err
    code, _, err = run([bags / 'nav2.mcap', '--degrees', '--with-position', '--parquet',
                        single], capsys)
    assert code == 0, err
    expected = single_file_rows([single])
    topics = sorted(set(pq.read_table(single, columns=['topic'])['topic'].to_pylist()))
    assert len(topics) >= 3  # /odom, /tf, /tf_static
    assert sorted(os.listdir(tmp_path)) == ['ds', 'nav2.parquet']  # no temporary folder left
    assert parts(folder) == {partition_name(t): ['nav2.parquet'] for t in topics}
    file_schema = pq.read_schema(folder / partition_name('/tf') / 'nav2.parquet')
    assert 'topic' not in file_schema.names  # held by the directory names
    assert file_schema.field('frame_id').type == pa.dictionary(pa.int32(), pa.string())
    assert dataset_rows(folder) == expected

    frame = pd.read_parquet(folder)  # pandas: hive partitioning by default for a directory
    assert sorted(frame['topic'].astype(str).unique()) == topics
    table = pa.Table.from_pandas(frame, preserve_index=False)
    assert rows(table.cast(plain_schema(table.schema))) == expected

    relation = duckdb.sql(f"SELECT * FROM read_parquet('{folder}/*/*.parquet', "
                          'hive_partitioning = true)')
    table = relation.to_arrow_table()
    assert rows(table.cast(plain_schema(table.schema))) == expected


def test_many_bags_one_dataset_equals_the_files_per_bag(bags, tmp_path, capsys):
    duckdb = pytest.importorskip('duckdb')
    folder = tmp_path / 'ds'
    per_bag = tmp_path / 'files'
    code, _, err = run([bags, '--parquet', folder, '--partition', 'topic', '--jobs', '2'],
                       capsys)
    assert code == 0, err
    assert '3 of 3 bags converted' in err
    code, _, err = run([bags, '--parquet', per_bag, '--jobs', '1'], capsys)
    assert code == 0, err
    expected = single_file_rows(sorted(per_bag.glob('*.parquet')))
    assert dataset_rows(folder) == expected
    layout = parts(folder)
    assert layout == {partition_name('/imu'): ['sensors.parquet']} | {
        partition_name(t): ['nav2.parquet', 'short.parquet'] for t in ('/odom', '/tf',
                                                                       '/tf_static')}
    assert sorted(os.listdir(tmp_path)) == ['ds', 'files']
    counts = duckdb.sql(f"SELECT bag, topic, count(*) FROM read_parquet('{folder}/*/*.parquet',"
                        ' hive_partitioning = true) GROUP BY ALL ORDER BY ALL').fetchall()
    oracle = {}
    for row in pq.read_table(per_bag, columns=['bag', 'topic']).to_pylist():
        key = (row['bag'], row['topic'])
        oracle[key] = oracle.get(key, 0) + 1
    assert counts == [(*key, oracle[key]) for key in sorted(oracle)]


def test_a_rerun_replaces_that_bags_files_and_keeps_the_others(bags, tmp_path, capsys):
    folder = tmp_path / 'ds'
    code, _, err = run([bags / 'nav2.mcap', bags / 'sensors', '--parquet', folder,
                        '--partition', 'topic', '--jobs', '1'], capsys)
    assert code == 0, err
    before = {d: {f: (folder / d / f).read_bytes() for f in names}
              for d, names in parts(folder).items()}
    code, _, err = run([bags / 'nav2.mcap', '--topic', '/tf', '--degrees', '--parquet', folder,
                        '--partition', 'topic'], capsys)
    assert code == 0, err
    after = parts(folder)
    for directory, names in before.items():
        for name in names:
            if name != 'nav2.parquet':  # the other bags' files are untouched
                assert (folder / directory / name).read_bytes() == names[name]
    assert [d for d, names in after.items() if 'nav2.parquet' in names] == [
        partition_name('/tf')]
    assert sorted(after) == [partition_name('/imu'), partition_name('/tf')]  # /odom and
    # /tf_static held only nav2's files of the first run: those are deleted, and the folders
    table = pq.read_table(folder / partition_name('/tf') / 'nav2.parquet')
    assert 'yaw_deg' in table.column_names  # the new run's columns
    assert sorted(os.listdir(tmp_path)) == ['ds']


def test_an_interrupted_bag_leaves_nothing_in_the_dataset(bags, tmp_path, capsys,
                                                          monkeypatch):
    from rot_convert.bag import parquet
    folder = tmp_path / 'ds'
    folder.mkdir()
    (folder / 'README').write_text('kept')
    written = []
    real_flush = parquet.ParquetDataset._flush

    def flush_then_stop(self):
        real_flush(self)
        written.extend(p for p in self.folder.rglob('*.parquet'))
        raise KeyboardInterrupt  # as Ctrl-C, once a file is being written

    monkeypatch.setattr(parquet.ParquetDataset, '_flush', flush_then_stop)
    code, _, err = run([bags / 'nav2.mcap', '--parquet', folder, '--partition', 'topic'],
                       capsys)
    assert code == 130, err
    assert written  # files were open in the temporary folder when it stopped
    assert 'no output file was written' in err
    assert sorted(os.listdir(tmp_path)) == ['ds']
    assert os.listdir(folder) == ['README']  # nothing of the bag, the rest kept


@pytest.mark.parametrize('case', ['no parquet', 'a file', 'inside the bag', 'stdout'])
def test_refused_datasets_are_exit_2_before_reading(bags, tmp_path, capsys, case):
    from rot_convert.bag.demo import write_demo
    bag = write_demo(tmp_path / 'demo')
    (tmp_path / 'plain').write_text('not a directory')
    args = {'no parquet': ['--partition', 'topic', '--csv', tmp_path / 'o.csv'],
            'a file': ['--parquet', tmp_path / 'plain', '--partition', 'topic'],
            'inside the bag': ['--parquet', bag / 'ds', '--partition', 'topic'],
            'stdout': ['--parquet', '-', '--partition', 'topic']}[case]
    code, out, err = run([bag, *args], capsys)
    assert code == 2, err
    assert err.count('\n') == 1 and 'Traceback' not in err
    message = {'no parquet': '--partition needs --parquet DIR',
               'a file': 'is not a directory', 'inside the bag': 'inside the input bag',
               'stdout': '--partition needs --parquet DIR'}[case]
    assert message in err
    assert sorted(os.listdir(tmp_path)) == ['demo', 'plain']
