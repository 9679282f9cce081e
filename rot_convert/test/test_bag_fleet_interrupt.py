"""
Ctrl-C during ``rot-convert bag A B C D --parquet DIR --jobs 2`` (and 1), in a child process.

The child runs in a session of its own and SIGINT goes to its whole process group, as a
terminal's Ctrl-C does (the pool's workers get it too), or to the parent alone (``kill -INT``).
Checked: exit 130; no bag starts after the signal (the outputs under final names are those of
the bags finished before it, each complete); no ``.partial`` file or folder is left; the input
bags hash the same; and no process of the child's session (workers, the resource tracker)
outlives it. Every wait is bounded. Also: a run in process (as the tests make) converts with
the garbage collector tuned (collector.collect_less) and leaves it as it found it.
"""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest
from rot_convert.testing import foreign_bags
from rot_convert.testing.bag_runs import InputGuard, REPO

pytest.importorskip('mcap')  # no rosdep key: `pip install mcap`
pq = pytest.importorskip('pyarrow.parquet')

#: Messages per bag: several seconds of converting each, so that Ctrl-C lands mid-bag.
MESSAGES = 100_000
BAGS = ('a', 'b', 'c', 'd')
#: Bound of every wait, seconds.
TIMEOUT = 120


@pytest.fixture(scope='module')
def fleet(tmp_path_factory):
    """Return a folder of four Imu bags: one MCAP file (the mcap writer) under four names."""
    folder = tmp_path_factory.mktemp('interrupt')
    _, msgtype, _, raw = next(r for r in foreign_bags.humble_sensor_records(1) if r[0] == '/imu')
    source = foreign_bags.write_mcap(folder / 'imu.mcap', [
        ('/imu', msgtype, foreign_bags.START_NS + i * 5_000_000, raw) for i in range(MESSAGES)])
    fleet = folder / 'fleet'
    fleet.mkdir()
    for name in BAGS:
        os.link(source, fleet / f'{name}.mcap')
    return fleet


def session_processes(session):
    """Return the pids of the live processes of ``session`` (from /proc)."""
    found = []
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            fields = Path(f'/proc/{entry}/stat').read_text().rsplit(')', 1)[1].split()
        except OSError:
            continue  # gone meanwhile
        if int(fields[3]) == session and fields[0] != 'Z':  # fields: state, ppid, pgrp, sid
            found.append(int(entry))
    return found


def wait_for(condition, what):
    deadline = time.monotonic() + TIMEOUT
    while not condition():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        time.sleep(0.05)


@pytest.mark.parametrize('jobs, to', [(2, 'group'), (2, 'parent'), (1, 'group')])
def test_ctrl_c_stops_every_bag_and_leaves_no_partial_output(fleet, tmp_path, jobs, to):
    out = tmp_path / 'out'
    guard = InputGuard(fleet)
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(
        p for p in (str(REPO / 'rot_convert'), env.get('PYTHONPATH')) if p)
    child = subprocess.Popen(
        [sys.executable, '-m', 'rot_convert.cli', 'bag',
         *(str(fleet / f'{name}.mcap') for name in BAGS), '--parquet', str(out),
         '--jobs', str(jobs)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
        cwd=tmp_path, start_new_session=True)
    try:
        def converting():
            assert child.poll() is None, f'the child ended early: {child.communicate()}'
            return out.is_dir() and any('.partial-' in n for n in os.listdir(out))

        wait_for(converting, 'a worker writing its output')
        if jobs > 1:
            assert [p for p in session_processes(child.pid) if p != child.pid]  # the workers
        time.sleep(0.3)
        finished = sorted(n for n in os.listdir(out) if not n.startswith('.'))
        if to == 'group':
            os.killpg(child.pid, signal.SIGINT)  # Ctrl-C: the parent and every worker
        else:
            os.kill(child.pid, signal.SIGINT)
        _, err = child.communicate(timeout=TIMEOUT)
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
            child.wait(timeout=TIMEOUT)
    assert child.returncode == 130, err
    assert 'Traceback' not in err, err
    wait_for(lambda: not session_processes(child.pid), 'the workers to exit')
    guard.check()
    left = sorted(os.listdir(out))
    assert not [n for n in left if '.partial' in n], left
    assert not [n for n in os.listdir(tmp_path) if '.partial' in n]
    summary = err.strip().splitlines()[-1]
    assert 'interrupted, nothing written' in summary, err
    converted = int(summary.split('rot-convert bag: ')[1].split(' of ')[0])
    assert converted < len(BAGS)
    assert left == finished and len(left) == converted  # no bag started after Ctrl-C
    for name in left:
        assert pq.ParquetFile(out / name).metadata.num_rows == MESSAGES
        assert f'{Path(name).stem}.mcap' not in summary.split('interrupted')[1]
    stopped = summary.split('interrupted, nothing written: ')[1].split(';')[0].split(', ')
    assert sorted(stopped + [str(fleet / n.replace('.parquet', '.mcap')) for n in left]) == [
        str(fleet / f'{b}.mcap') for b in BAGS], err


def test_an_in_process_run_restores_the_garbage_collector(fleet, tmp_path, capsys,
                                                          monkeypatch):
    import gc
    from rot_convert.bag import collector, command
    from rot_convert.testing.bag_runs import run
    before = gc.get_threshold()
    seen = []
    real = command._main

    def spy(args):
        seen.append((gc.get_threshold(), gc.get_freeze_count() > 0))
        return real(args)

    monkeypatch.setattr(command, '_main', spy)
    code, _, err = run([fleet / 'a.mcap', '--parquet', tmp_path / 'a.parquet'], capsys)
    assert code == 0, err
    assert seen == [(collector.GC_THRESHOLD, True)]  # collecting less while converting
    assert gc.get_threshold() == before and gc.get_freeze_count() == 0
    assert pq.ParquetFile(tmp_path / 'a.parquet').metadata.num_rows == MESSAGES
