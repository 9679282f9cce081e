"""
Soak (issue 7): ~/in/pose at 1 kHz, reliable, for 10 s (default suite) or 60 s (-m slow).

A publisher process holds the rate; a counter process counts ~/out/pose by frame id; this process
samples the node's CPU and memory with psutil. Passes when every message published came out once
(nothing lost, no duplicates, all finite unit quaternions) and RSS grew by less than 50 MB. The
figures are printed, and written as JSON to $ROT_CONVERT_SOAK_REPORT when it is set.
"""

import datetime
import json
import os
import time

from diagnostic_msgs.msg import DiagnosticArray
import psutil
import pytest

from rot_convert.testing import ros_messages as rm
from rot_convert.testing.children import child_command

pytestmark = pytest.mark.ros

RATE = float(os.environ.get('ROT_CONVERT_SOAK_RATE', 1000.0))
MEMORY_GROWTH_LIMIT = 50 * 1024 * 1024


def _node_counts(diagnostics):
    """(received, converted, published on out/pose) from the node's last /diagnostics report."""
    for array in reversed(diagnostics):
        for status in array.status:
            if status.name.startswith('rot_convert'):
                kv = {v.key: v.value for v in status.values}
                return (int(kv.get('in/pose received', -1)), int(kv.get('in/pose converted', -1)),
                        int(kv.get('out/pose published', -1)))
    return None


def _soak(ros, start_node, start_process, seconds, rate=RATE):
    node = start_node(*rm.node_args_reliable(inputs=('pose',)))
    diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
    proc = psutil.Process(node.proc.pid)
    count = int(rate * seconds)
    counter = start_process(child_command('count', {
        'topic': f'{rm.NODE}/out/pose', 'expect': count, 'idle': 10.0,
        'timeout': seconds + 60.0}))
    assert counter.wait_output('READY', 30.0), counter.output() + node.output()
    proc.cpu_percent(None)
    rss_start = proc.memory_info().rss
    cpu_start = proc.cpu_times()
    pub = start_process(child_command('publish', {
        'topics': ['pose'], 'kind': 'good', 'count': count, 'rate': rate, 'prefix': 'soak',
        'depth': 10000,
        'duration': seconds * 3 + 10, 'linger': 3.0}))
    assert pub.wait_output('READY', 30.0), pub.output()
    samples = []
    t0 = time.monotonic()
    deadline = t0 + seconds * 3 + 60
    while time.monotonic() < deadline and counter.proc.poll() is None:
        ros.spin_for(0.5)
        try:
            samples.append((time.monotonic() - t0, proc.cpu_percent(None),
                            proc.memory_info().rss, _node_counts(diagnostics)))
        except psutil.NoSuchProcess:
            break
    done_at = time.monotonic() - t0  # when the counter had everything (or gave up), +- 0.5 s
    assert counter.wait(30.0) == 0, counter.output()
    assert pub.wait(30.0) == 0, pub.output()
    cpu_end = proc.cpu_times()
    rss_end = proc.memory_info().rss
    published = pub.result()
    counted = counter.result()
    assert node.proc.poll() is None, node.output()
    busy = [c for t, c, _, _ in samples if t <= published['elapsed']]
    report = {
        'date': datetime.datetime.now().astimezone().isoformat(timespec='seconds'),
        'seconds': seconds, 'rate_asked': rate, 'rate_held': round(published['rate'], 1),
        'published': published['published'], 'received': counted['received'],
        'unique': counted['unique'], 'duplicates': counted['duplicates'],
        'nonfinite': counted['nonfinite'], 'nonunit': counted['nonunit'],
        'node_cpu_seconds': round((cpu_end.user + cpu_end.system)
                                  - (cpu_start.user + cpu_start.system), 2),
        'node_cpu_percent_mean': round(sum(busy) / len(busy), 1) if busy else None,
        'node_cpu_percent_max': round(max(busy), 1) if busy else None,
        'node_rss_start_mb': round(rss_start / 2 ** 20, 1),
        'node_rss_end_mb': round(rss_end / 2 ** 20, 1),
        'node_rss_max_mb': round(max([rss_end] + [m for _, _, m, _ in samples]) / 2 ** 20, 1),
        'cpus': psutil.cpu_count(),
        'node_counts_last': _node_counts(diagnostics),
        # Seconds the last output came after the last input (the node's backlog), +- 0.5 s.
        'lag_after_last_input_s': round(done_at - published['elapsed'], 1),
        'node_counts_every_5s': [(round(t), c) for t, _, _, c in samples[::10]],
    }
    print('\nsoak: ' + json.dumps(report))
    path = os.environ.get('ROT_CONVERT_SOAK_REPORT')
    if path:
        with open(path, 'a') as f:
            f.write(json.dumps(report) + '\n')
    node_code, _ = node.stop()
    assert published['published'] == count, published
    assert counted['unique'] == count, f'{count - counted["unique"]} of {count} lost'
    assert counted['duplicates'] == 0 and counted['nonfinite'] == 0 and counted['nonunit'] == 0
    assert rss_end - rss_start < MEMORY_GROWTH_LIMIT, report
    assert node_code == 0, node.output()[-2000:]


def test_soak_10_seconds_at_1khz(ros, start_node, start_process):
    _soak(ros, start_node, start_process, 10.0)


@pytest.mark.slow
def test_soak_60_seconds_at_1khz(ros, start_node, start_process):
    _soak(ros, start_node, start_process, float(os.environ.get('ROT_CONVERT_SOAK_SECONDS', 60)))
