"""
The node process's start and stop, as real processes: repeated signals, and the remap check.

A terminal's Ctrl-C under ``ros2 launch`` gives the node two SIGINTs (the terminal's, then the one
launch forwards); supervisors add SIGTERM. However many arrive, and whenever, the node must exit
0 without a traceback. Processes run a few at a time to keep the wall time near 20 s.
"""

import os
import signal
import sys
import threading
import time

import pytest

INT, TERM = signal.SIGINT, signal.SIGTERM

#: Seconds between consecutive signals of one pattern (0: back to back).
SPACINGS = (0.0, 0.02, 0.1, 0.3)

#: Signal patterns sent once the node is up and spinning.
PATTERNS = ((INT, INT), (INT, INT, INT), (INT, TERM), (TERM, INT, INT))

#: Nodes started at once.
BATCH = 4

#: Bound of every wait for a node's start-up or exit, in seconds.
TIMEOUT = 30.0


def _node_cmd(index, *ros_args):
    return [sys.executable, '-m', 'rot_convert', '--ros-args', '-r', f'__node:=sig{index}',
            '-p', 'outputs:=[euler]', *ros_args]


def _wait(predicate, timeout=TIMEOUT, period=0.02):
    deadline = time.monotonic() + timeout
    while not predicate():
        if time.monotonic() > deadline:
            return False
        time.sleep(period)
    return True


def _rclpy_loaded(child):
    """Return whether the child has imported rclpy (after it installed its signal handlers)."""
    try:
        with open(f'/proc/{child.proc.pid}/maps') as f:
            return '_rclpy_pybind11' in f.read()
    except OSError:
        return child.proc.poll() is not None


def _send(child, pattern, spacing):
    for i, sig in enumerate(pattern):
        if i:
            time.sleep(spacing)
        if child.proc.poll() is None:
            child.proc.send_signal(sig)


def _run_batches(start_process, cases, ready):
    """Start each case's node, wait `ready(child)`, send its signals; return failures."""
    failures = []
    for first in range(0, len(cases), BATCH):
        batch = cases[first:first + BATCH]
        children = [start_process(_node_cmd(first + i)) for i in range(len(batch))]
        for child in children:
            assert _wait(lambda c=child: ready(c)), child.output()
        threads = [threading.Thread(target=_send, args=(child, pattern, spacing))
                   for child, (pattern, spacing, _) in zip(children, batch, strict=True)]
        for (_, _, delay), thread in zip(batch, threads, strict=True):
            time.sleep(delay)
            thread.start()
        for thread in threads:
            thread.join(TIMEOUT)
        for child, (pattern, spacing, delay) in zip(children, batch, strict=True):
            code = child.wait(TIMEOUT)
            output = child.output()
            names = '+'.join(signal.Signals(s).name for s in pattern)
            if code != 0 or 'Traceback' in output:
                failures.append(f'{names} at {spacing:g} s spacing, {delay:g} s after ready: '
                                f'exit {code}\n{output[-2000:]}')
    return failures


def test_repeated_signals_while_spinning_stop_cleanly(start_process):
    def ready(child):
        return 'converting' in child.output() or child.proc.poll() is not None

    cases = [(pattern, spacing, 0.0) for pattern in PATTERNS for spacing in SPACINGS]
    failures = _run_batches(start_process, cases, ready)
    assert not failures, f'{len(failures)} of {len(cases)} stops not clean:\n' + '\n'.join(
        failures)


def test_signals_during_start_up_stop_cleanly(start_process):
    # From the moment rclpy is being imported (the handlers are in place just before): the
    # signals land in rclpy's import, rclpy.init, the node's set-up or the first spin.
    cases = [((INT, INT), 0.1, delay) for delay in (0.0, 0.05, 0.2, 0.5)]
    cases += [((TERM, INT), 0.05, delay) for delay in (0.0, 0.1, 0.3, 0.8)]
    failures = _run_batches(start_process, cases, _rclpy_loaded)
    assert not failures, f'{len(failures)} of {len(cases)} stops not clean:\n' + '\n'.join(
        failures)


def test_a_remap_rule_that_matches_nothing_is_named_at_start_up(start_process):
    home = os.path.expanduser('~')
    if home in ('', '~', '/'):
        pytest.skip('no home directory to stand for a shell-expanded ~')
    expanded = f'{home}/in/imu:=/imu/data'  # what bash makes of an unquoted ~/in/imu:=/imu/data
    child = start_process(_node_cmd(
        99, '-r', expanded, '-r', '~/in/quaternion:=/q', '-r', 'other_node:~/in/pose:=/p'))
    assert _wait(lambda: 'converting' in child.output() or child.proc.poll() is not None), \
        child.output()
    assert _wait(lambda: 'other_node' in child.output(), 10.0), child.output()
    lines = [line for line in child.output().splitlines() if 'remap rule' in line]
    assert len(lines) == 2, lines
    assert f"remap rule '{expanded}' does nothing" in lines[0]
    assert f'{home}/in/imu is not a topic or service of this node' in lines[0]
    assert "quote the rule, -r '~/in/imu:=/imu/data'" in lines[0]
    assert "remap rule 'other_node:~/in/pose:=/p' does nothing" in lines[1]
    assert "it is for node 'other_node', this node is 'sig99'" in lines[1]
    assert '[WARN]' in lines[0] and '[WARN]' in lines[1]
    code, _ = child.stop(INT)
    assert code == 0, child.output()
