"""
The live demo (`python -m rot_convert.demo`) as a real process: node child, publisher, printer.

The printed outputs are checked against the printed inputs with scipy, not with rot_convert.
"""

import os
import re
import signal
import sys
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

pytestmark = pytest.mark.ros

NUM = r'([+-]\d+\.\d+)'
VEC = r'\(%s, %s, %s\)' % (NUM, NUM, NUM)
LINE = re.compile(
    r'^#(\d+) +t= *[\d.]+s  in rpy=%s (deg|rad)  -> euler (\w+)=%s (?:deg|rad)  '
    r'q xyzw=\(%s, %s, %s, %s\)  rotvec=%s (?:deg|rad)$' % (VEC, VEC, NUM, NUM, NUM, NUM, VEC),
    re.MULTILINE)


def demo_cmd(*args):
    return [sys.executable, '-m', 'rot_convert.demo', *args]


def parsed(output):
    """Return (rows, rpy, units, conventions, euler, quaternion, rotvec) of the printed lines."""
    rows = LINE.findall(output)
    rpy = np.array([[float(v) for v in r[1:4]] for r in rows])
    euler = np.array([[float(v) for v in r[6:9]] for r in rows])
    quat = np.array([[float(v) for v in r[9:13]] for r in rows])
    rotvec = np.array([[float(v) for v in r[13:16]] for r in rows])
    units = {r[4] for r in rows}
    conventions = {r[5] for r in rows}
    return rows, rpy, units, conventions, euler, quat, rotvec


def test_demo_prints_converted_euler_lines_for_its_duration(start_process):
    demo = start_process(demo_cmd('--duration', '6', '--degrees'))
    code = demo.wait(timeout=60)
    output = demo.output()
    assert code == 0, output
    rows, rpy, units, conventions, euler, quat, rotvec = parsed(output)
    assert len(rows) >= 40, output  # 10 Hz for 6 s
    assert units == {'deg'} and conventions == {'sxyz'}
    # sxyz is roll, pitch, yaw: the node's Euler output must give back what went in.
    np.testing.assert_allclose(euler, rpy, atol=0.011)
    expected = Rotation.from_euler('xyz', rpy, degrees=True)
    q = expected.as_quat()
    sign = np.where(np.sum(quat * q, axis=1) < 0, -1.0, 1.0)[:, None]  # q and -q are one rotation
    np.testing.assert_allclose(quat, sign * q, atol=3e-4)  # inputs printed to 0.01 deg
    np.testing.assert_allclose(rotvec, expected.as_rotvec(degrees=True), atol=0.03)
    assert 'converter node stopped (exit code 0)' in output
    assert 'Traceback' not in output


def test_demo_with_an_intrinsic_convention_in_radians(start_process):
    demo = start_process(demo_cmd('--duration', '2', '--convention', 'rzyx'))
    code = demo.wait(timeout=60)
    output = demo.output()
    assert code == 0, output
    rows, rpy, units, conventions, euler, _, _ = parsed(output)
    assert len(rows) >= 10, output
    assert units == {'rad'} and conventions == {'rzyx'}
    # Intrinsic zyx (yaw, pitch, roll) is extrinsic xyz (roll, pitch, yaw) reversed.
    np.testing.assert_allclose(euler, rpy[:, ::-1], atol=2e-4)


def test_demo_stops_with_its_node_on_sigint(start_process):
    demo = start_process(demo_cmd())
    deadline = time.monotonic() + 40
    while time.monotonic() < deadline and len(LINE.findall(demo.output())) < 3:
        assert demo.proc.poll() is None, demo.output()
        time.sleep(0.2)
    output = demo.output()
    assert len(LINE.findall(output)) >= 3, output
    node_pid = int(re.search(r'started the converter node \(pid (\d+)\)', output).group(1))
    code, seconds = demo.stop(signal.SIGINT)
    output = demo.output()
    assert code == 0, output
    assert seconds < 5
    assert 'converter node stopped (exit code 0)' in output
    assert 'Traceback' not in output
    with pytest.raises(ProcessLookupError):
        os.kill(node_pid, 0)


def test_demo_rejects_a_bad_convention_without_starting_the_node(start_process):
    demo = start_process(demo_cmd('--convention', 'xyZ', '--duration', '1'))
    assert demo.wait(timeout=30) == 2
    output = demo.output()
    assert "unknown Euler convention 'xyZ'" in output
    assert 'started the converter node' not in output
