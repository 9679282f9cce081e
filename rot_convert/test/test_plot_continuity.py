"""
scripts/plot_continuity.py, which draws docs/continuity.png for the README (issue #15).

Not among the ROS-free files of the Python 3.12 environment: that one has no matplotlib.

"""

import pathlib
import runpy
import struct
import subprocess
import sys

import numpy as np
from rot_convert import continuous, convert

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / 'scripts' / 'plot_continuity.py'


def test_plot_script_writes_the_readme_figure(tmp_path):
    target = tmp_path / 'continuity.png'
    done = subprocess.run([sys.executable, str(SCRIPT), '--output', str(target)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    data = target.read_bytes()
    assert data[:8] == b'\x89PNG\r\n\x1a\n'
    width, height = struct.unpack('>II', data[16:24])  # IHDR: 9 x 7 inches at 100 dpi
    assert (width, height) == (900, 700)


def test_plot_script_trace_is_drawn_as_it_is():
    functions = runpy.run_path(str(SCRIPT))
    _, smooth, quats = functions['trace']()
    plain = convert(quats, 'quaternion', 'euler', degrees=True)
    drawn = continuous(plain, 'euler', degrees=True)
    np.testing.assert_allclose(drawn, smooth, rtol=0, atol=1e-9)  # the blue curves: the trace
    assert np.abs(np.diff(plain[:, 2])).max() > 300.0  # the red curve does jump
