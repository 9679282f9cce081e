"""
rot-convert FROM TO --continuous (issue #15): standard input streams, continuous across blocks.

Most tests run ``rot_convert.cli.main`` in this process, with standard input replaced and the
block size made small so that block boundaries fall inside every series; one runs the real
process. Expected values are the smooth paths the inputs were made from (with scipy), and each
output line is checked against its input line with scipy's Rotation.

"""

import io
import json
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from rot_convert import cli
from rot_convert.commands import convert
from rot_convert.testing import samples
from rot_convert.testing.asserts import assert_same_rotation
from scipy.spatial.transform import Rotation

SOURCE = pathlib.Path(__file__).resolve().parents[1]


def run(monkeypatch, capsys, argv, lines, block=None):
    """Run rot-convert in this process with ``lines`` on stdin; return (code, stdout, stderr)."""
    monkeypatch.setattr(sys, 'stdin', io.StringIO(''.join(line + '\n' for line in lines)))
    if block is not None:
        monkeypatch.setattr(convert, 'BLOCK_LINES', block)
    code = cli.main(argv)
    out, err = capsys.readouterr()
    return code, out, err


def rows_of(values):
    return [' '.join(repr(float(v)) for v in row) for row in values]


def outputs(text):
    return np.array([json.loads(line)['output'] for line in text.splitlines()])


def ten_turn_quaternions():
    yaw = np.arange(3601.0)
    angles = np.column_stack([np.zeros_like(yaw), np.zeros_like(yaw), yaw])
    return yaw, Rotation.from_euler('xyz', angles, degrees=True).as_quat()


@pytest.mark.parametrize('block', [1, 7, None])
def test_yaw_keeps_growing_across_blocks(monkeypatch, capsys, block):
    yaw, quats = ten_turn_quaternions()
    code, out, err = run(monkeypatch, capsys, ['quaternion', 'euler', '--degrees',
                                               '--continuous', '--json'], rows_of(quats), block)
    assert (code, err) == (0, '')
    got = outputs(out)
    np.testing.assert_allclose(got[:, 2], yaw, rtol=0, atol=1e-9)
    np.testing.assert_allclose(got[:, :2], 0.0, rtol=0, atol=1e-9)
    assert_same_rotation('euler', got, Rotation.from_quat(quats), 'sxyz', degrees=True)


def test_without_continuous_the_yaw_wraps(monkeypatch, capsys):
    _, quats = ten_turn_quaternions()
    code, out, _ = run(monkeypatch, capsys, ['quaternion', 'euler', '--degrees', '--json'],
                       rows_of(quats[170:200]))
    assert code == 0
    assert outputs(out)[:, 2].min() < -170.0  # the jump --continuous removes


def test_text_output(monkeypatch, capsys):
    code, out, err = run(monkeypatch, capsys, ['euler', 'euler', '--degrees', '--continuous'],
                         ['0 0 170', '0, 0, -170', '# a comment', '', '0 0 -150'], block=2)
    assert (code, err) == (0, '')
    assert out.splitlines() == ['0.000000 0.000000 170.000000', '0.000000 0.000000 190.000000',
                                '0.000000 0.000000 210.000000']


def test_quaternion_signs(monkeypatch, capsys):
    half = np.linspace(0.1, 6.0, 300)
    axis = np.array([2.0, -1.0, 2.0]) / 3.0
    smooth = samples.quaternions_from_axis_angle(np.tile(axis, (300, 1)), 2.0 * half)
    flips = np.where(np.random.default_rng(5).random(len(smooth)) < 0.5, -1.0, 1.0)
    code, out, err = run(monkeypatch, capsys, ['quaternion', 'quaternion', '--continuous',
                                               '--json'], rows_of(smooth * flips[:, None]), 13)
    assert (code, err) == (0, '')
    np.testing.assert_allclose(outputs(out), smooth, rtol=0, atol=1e-15)


@pytest.mark.parametrize('convention, scipy_seq, middle', [('sxyz', 'xyz', 80.0),
                                                           ('rzxz', 'ZXZ', 170.0)])
def test_path_through_gimbal_lock(monkeypatch, capsys, convention, scipy_seq, middle):
    t = np.linspace(0.0, 1.0, 2001)
    smooth = np.column_stack([10.0 + 5.0 * t, middle + 20.0 * t, -20.0 + 3.0 * t])
    quats = Rotation.from_euler(scipy_seq, smooth, degrees=True).as_quat()
    code, out, err = run(monkeypatch, capsys, ['quaternion', 'euler', '--to-convention',
                                               convention, '--degrees', '--continuous',
                                               '--json'], rows_of(quats), block=333)
    assert (code, err) == (0, '')
    got = outputs(out)
    away = np.arange(2001) != 1000  # the exact-lock sample: within one step
    np.testing.assert_allclose(got[away], smooth[away], rtol=0, atol=1e-7)
    assert np.linalg.norm(got[1000] - smooth[1000]) <= np.linalg.norm(smooth[1] - smooth[0])
    assert_same_rotation('euler', got, Rotation.from_quat(quats), convention, degrees=True)


def test_keep_going_skips_a_bad_line_without_breaking_continuity(monkeypatch, capsys):
    lines = ['0 0 3', '0 0 -3', 'nonsense', '0 0 0 0', '0 0 -2.5']
    code, out, err = run(monkeypatch, capsys, ['rotation_vector', 'rotation_vector',
                                               '--continuous', '--keep-going'], lines, block=8)
    assert code == 2
    assert 'line 3' in err and 'line 4' in err
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    turn = 2.0 * math.pi
    np.testing.assert_allclose(got[:, 2], [3.0, turn - 3.0, turn - 2.5], rtol=0, atol=1e-6)


def test_one_rotation_on_the_command_line_is_as_without(monkeypatch, capsys):
    code, out, _ = run(monkeypatch, capsys, ['euler', 'euler', '--degrees', '--continuous',
                                             '0', '0', '-170'], [])
    assert code == 0
    assert out == '0.000000 0.000000 -170.000000\n'


def test_real_process_and_help():
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(p for p in (str(SOURCE), env.get('PYTHONPATH')) if p)
    done = subprocess.run([sys.executable, '-m', 'rot_convert.cli', 'axis_angle', 'axis_angle',
                           '--degrees', '--continuous'], input='0 0 1 170\n0 0 1 -170\n',
                          capture_output=True, text=True, env=env, timeout=60)
    assert (done.returncode, done.stderr) == (0, '')
    assert done.stdout.splitlines() == ['0.000000 0.000000 1.000000 170.000000',
                                        '0.000000 0.000000 1.000000 190.000000']
    helped = subprocess.run([sys.executable, '-m', 'rot_convert.cli', '--help'],
                            capture_output=True, text=True, env=env, timeout=60)
    assert '--continuous' in helped.stdout
