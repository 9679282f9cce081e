"""
convert_bag mapped over bags by an existing engine: a local dask.distributed cluster.

Two worker processes convert six small bags from another writer (mcap_ros2); the tables they
return equal, row for row, those of the same calls in this process. The cluster is bounded in
time (start-up and gather timeouts) and closed at the end.
"""

import os

import pytest
from rot_convert.bag import convert_bag
from rot_convert.testing import foreign_bags
from rot_convert.testing.bag_runs import InputGuard

pytest.importorskip('mcap_ros2')  # no rosdep key: `pip install mcap-ros2-support`
pytest.importorskip('pyarrow')
distributed = pytest.importorskip('distributed')  # no rosdep key: `pip install distributed`


def test_local_cluster_of_two_processes_equals_one_process(tmp_path):
    paths = []
    for n in range(6):
        records = foreign_bags.nav2_run(10 + 5 * n)
        paths.append(str(foreign_bags.write_mcap_ros2(tmp_path / f'run{n}.mcap', records)))
    guards = [InputGuard(p) for p in paths]
    options = {'degrees': True, 'continuous': True, 'with_position': True}
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, timeout=60) as cluster, \
            distributed.Client(cluster, timeout=60) as client:
        workers = client.run(os.getpid)  # {address: pid}: two processes, not this one
        assert len(set(workers.values())) == 2 and os.getpid() not in workers.values()
        futures = client.map(convert_bag, paths, **options)
        distributed.wait(futures, timeout=120)
        ran_on = {address for places in client.who_has(futures).values() for address in places}
        assert ran_on <= set(workers)
        tables = client.gather(futures)
    assert len(tables) == len(paths)
    for path, table in zip(paths, tables, strict=True):
        here = convert_bag(path, **options)
        assert table.schema == here.schema
        assert table.num_rows == here.num_rows > 0
        assert table.to_pylist() == here.to_pylist()
        assert set(table.column('bag').to_pylist()) == {path}
    for guard in guards:
        guard.check()
