"""
The rot-convert command line, run as a real process (`python -m rot_convert.cli`).

Expected values come from hand derivations (90 degrees about z and the like) or from scipy's
Rotation, never from rot_convert itself.
"""

import json
import math
import shutil
import subprocess
import sys

import numpy as np
import pytest
from rot_convert.testing.asserts import assert_rows_match_single
from rot_convert.testing.processes import process_env
from rot_convert.testing.samples import random_quaternions
from scipy.spatial.transform import Rotation

S = math.sqrt(0.5)  # sin 45 deg = cos 45 deg
TIMEOUT = 60


def run(*args, stdin=''):
    """Run rot-convert with args; return (exit code, stdout, stderr)."""
    done = subprocess.run([sys.executable, '-m', 'rot_convert.cli', *args], input=stdin,
                          capture_output=True, text=True, env=process_env(), timeout=TIMEOUT)
    return done.returncode, done.stdout, done.stderr


def numbers(text):
    """Rows of floats from rot-convert's text output."""
    return [[float(v) for v in line.split()] for line in text.splitlines()]


def ok(*args, stdin=''):
    """Run rot-convert, require success and a quiet stderr; return the output rows."""
    code, out, err = run(*args, stdin=stdin)
    assert code == 0, err
    assert err == ''
    return numbers(out)


# Hand-derived: 90 degrees about z is q = (0, 0, sin 45, cos 45), R = [[0, -1, 0], [1, 0, 0],
# [0, 0, 1]], rotation vector (0, 0, pi/2), Gibbs (0, 0, tan 45) = (0, 0, 1), MRP (0, 0, tan 22.5)
# and in every z-first or z-last Tait-Bryan convention yaw = 90, the other angles 0.
@pytest.mark.parametrize('args, expected', [
    (['quaternion', 'euler', '0', '0', str(S), str(S), '--to-convention', 'rzyx', '--degrees'],
     [90, 0, 0]),
    (['quaternion', 'euler', '0', '0', str(S), str(S), '--degrees'], [0, 0, 90]),
    (['quaternion', 'matrix', '0', '0', str(S), str(S)], [0, -1, 0, 1, 0, 0, 0, 0, 1]),
    (['rotation_vector', 'quaternion', '0', '0', str(math.pi / 2)], [0, 0, S, S]),
    (['axis_angle', 'rodrigues', '0', '0', '2', '90', '--degrees'], [0, 0, 1]),
    (['matrix', 'mrp', '0', '-1', '0', '1', '0', '0', '0', '0', '1'],
     [0, 0, math.tan(math.pi / 8)]),
    (['euler', 'rotation_vector', '0', '0', '90', '--degrees'], [0, 0, 90]),
    (['euler', 'axis_angle', '0', '0', str(math.pi / 2), '--from-convention', 'ZYX'],
     [1, 0, 0, math.pi / 2]),
    (['mrp', 'quaternion', '0', '0', '0'], [0, 0, 0, 1]),
])
def test_hand_derived_values(args, expected):
    [row] = ok(*args, '--precision', '9')
    assert row == pytest.approx(expected, abs=2e-9)


@pytest.mark.parametrize('ours, scipy_seq', [
    ('sxyz', 'xyz'), ('rzyx', 'ZYX'), ('rxyz', 'XYZ'), ('szxz', 'zxz'), ('rzyz', 'ZYZ'),
    ('ypr', 'ZYX'), ('rpy', 'xyz'), ('YXY', 'YXY'),
])
def test_quaternion_to_euler_matches_scipy(ours, scipy_seq):
    quats = random_quaternions(20, seed=len(ours) * 7 + ord(ours[0]))
    stdin = ''.join(' '.join(map(repr, q.tolist())) + '\n' for q in quats)
    got = ok_json('quaternion', 'euler', '--to-convention', ours, stdin=stdin)
    expected = Rotation.from_quat(quats).as_euler(scipy_seq)
    # Random rotations are far from gimbal lock, so the angles themselves must agree; the
    # matrices are compared too, independent of angle ranges.
    np.testing.assert_allclose(got, expected, atol=1e-9)
    np.testing.assert_allclose(Rotation.from_euler(scipy_seq, got).as_matrix(),
                               Rotation.from_quat(quats).as_matrix(), atol=1e-12)


def numbers_json(text):
    return [json.loads(line)['output'] for line in text.splitlines()]


def ok_json(*args, stdin=''):
    code, out, err = run(*args, '--json', stdin=stdin)
    assert code == 0, err
    return np.array(numbers_json(out))


@pytest.mark.parametrize('to_repr, scipy_of', [
    ('matrix', lambda r: r.as_matrix().reshape(-1, 9)),
    ('rotation_vector', lambda r: r.as_rotvec()),
    ('mrp', lambda r: r.as_mrp()),
    ('quaternion', lambda r: r.as_quat(canonical=True)),
])
def test_quaternion_batch_matches_scipy(to_repr, scipy_of):
    quats = random_quaternions(50, seed=3)
    stdin = ''.join(','.join(map(repr, q.tolist())) + '\n' for q in quats)
    got = ok_json('quaternion', to_repr, stdin=stdin)
    np.testing.assert_allclose(got, scipy_of(Rotation.from_quat(quats)), atol=1e-12)


def test_rotation_vector_degrees_to_matrix_matches_scipy():
    rotvec = [10.0, -20.0, 30.0]
    got = ok_json('rotation_vector', 'matrix', *map(str, rotvec), '--degrees')
    expected = Rotation.from_rotvec(rotvec, degrees=True).as_matrix().reshape(1, 9)
    np.testing.assert_allclose(got, expected, atol=1e-12)


def test_euler_in_one_convention_to_another_matches_scipy():
    angles = [0.3, -0.4, 1.1]
    got = ok_json('euler', 'euler', *map(str, angles), '--from-convention', 'szyx',
                  '--to-convention', 'XYZ')
    expected = Rotation.from_euler('zyx', angles).as_euler('XYZ')
    np.testing.assert_allclose(got, [expected], atol=1e-12)


def test_degrees_flag_changes_units_in_and_out():
    [rad] = ok('euler', 'euler', '0.5', '0', '0', '--to-convention', 'rzyx')
    [deg] = ok('euler', 'euler', '30', '0', '0', '--to-convention', 'rzyx', '--degrees')
    assert rad == pytest.approx([0, 0, 0.5], abs=1e-6)
    assert deg == pytest.approx([0, 0, 30], abs=1e-6)


def test_negative_values_need_no_double_dash():
    expected = Rotation.from_euler('xyz', [-1.2, 0, -1e-3]).as_quat(canonical=True)
    for args in (['-1.2', '0', '-1e-3'], ['--', '-1.2', '0', '-1e-3'], ['-1.2,0,-.001'],
                 ['-1.2', '-0', '-1E-3']):
        [row] = ok('--precision', '12', 'euler', 'quaternion', *args)
        assert row == pytest.approx(expected, abs=1e-12), args


def test_options_may_come_before_between_or_after_values():
    [a] = ok('--degrees', 'euler', 'quaternion', '90', '0', '0')
    [b] = ok('euler', 'quaternion', '90', '--degrees', '0', '0')
    [c] = ok('euler', 'quaternion', '90', '0', '0', '--degrees')
    assert a == b == c == pytest.approx([S, 0, 0, S], abs=1e-6)


def test_text_output_default_precision_and_no_negative_zero():
    code, out, err = run('quaternion', 'euler', '0', '0', str(S), str(S), '--degrees')
    assert (code, err) == (0, '')
    assert out == '0.000000 0.000000 90.000000\n'
    code, out, _ = run('euler', 'quaternion', '-1e-12', '0', '0')
    assert out == '0.000000 0.000000 0.000000 1.000000\n'  # not -0.000000


def test_precision_sets_the_decimals():
    code, out, _ = run('rotation_vector', 'quaternion', '0', '0', '1', '--precision', '3')
    assert out == '0.000 0.000 0.479 0.878\n'  # sin 0.5, cos 0.5
    code, out, _ = run('rotation_vector', 'quaternion', '0', '0', '1', '--precision', '0')
    assert out == '0 0 0 1\n'
    code, out, err = run('euler', 'matrix', '0', '0', '0', '--precision', '18')
    assert code == 2 and out == '' and '--precision' in err


def test_json_output_is_full_precision_and_describes_the_conversion():
    code, out, err = run('quaternion', 'euler', '0', '0', str(S), str(S), '--json',
                         '--to-convention', 'ZYX', '--degrees')
    assert (code, err) == (0, '')
    record = json.loads(out)
    assert record['from'] == 'quaternion' and record['to'] == 'euler'
    assert record['to_convention'] == 'rzyx'  # reported in the canonical spelling
    assert record['degrees'] is True
    assert record['input'] == pytest.approx([0, 0, S, S])
    assert record['output'] == pytest.approx([90, 0, 0], abs=1e-12)
    code, out, _ = run('rotation_vector', 'quaternion', '0', '0', '1', '--json')
    z = json.loads(out)['output'][2]
    assert z == pytest.approx(math.sin(0.5), abs=1e-15) and z != round(z, 6)


def test_json_with_precision_rounds():
    code, out, _ = run('rotation_vector', 'quaternion', '0', '0', '1', '--json',
                       '--precision', '4')
    assert json.loads(out)['output'] == [0.0, 0.0, 0.4794, 0.8776]


def test_json_lines_for_stdin_carry_the_line_number():
    code, out, err = run('quaternion', 'quaternion', '--json',
                         stdin='# header\n0 0 0 1\n\n0 0 0 -2\n')
    assert (code, err) == (0, '')
    records = [json.loads(line) for line in out.splitlines()]
    assert [r['line'] for r in records] == [2, 4]
    assert records[1]['output'] == [0.0, 0.0, 0.0, 1.0]  # normalised, canonical (w >= 0)


def test_list_shows_representations_with_layouts_and_conventions():
    code, out, err = run('--list')
    assert (code, err) == (0, '')
    for name in ('quaternion', 'matrix', 'euler', 'rodrigues', 'rotation_vector', 'mrp',
                 'axis_angle'):
        assert '\n  ' + name + ' ' in out
    assert 'x y z w' in out and 'r00 r01 r02' in out and 'ax ay az angle' in out
    rows = [line.split() for line in out.splitlines()]
    assert ['sxyz', 'xyz', 'rpy'] in rows
    assert ['rzyx', 'ZYX', 'ypr'] in rows
    assert ['rzxz', 'ZXZ'] in rows
    assert sum(1 for r in rows if r and r[0][0] in 'sr' and len(r[0]) == 4) == 24


def test_list_as_json():
    code, out, _ = run('--list', '--json')
    listing = json.loads(out)
    assert len(listing['representations']) == 7
    assert len(listing['conventions']) == 24
    assert listing['conventions']['szxz'] == ['szxz', 'zxz']


@pytest.mark.parametrize('args, message', [
    (['quaternion', 'euler', '0', '0', '0', '0'], 'zero quaternion'),
    (['quaternion', 'euler', '0', '0', '1'], 'quaternion expects 4 values, got 3'),
    (['euler', 'quaternion', '0', 'x', '0'], "'x' is not a number"),
    (['euler', 'quaternion', '0', 'nan', '0'], 'not finite'),
    (['euler', 'quaternion', '0', '0', '-inf'], 'not finite'),
    (['matrix', 'quaternion', *'1 0 0 0 1 0 0 0 2'.split()], 'orthonormal'),
    (['rotation_vector', 'rodrigues', '0', '0', str(math.pi)], '180'),
    (['axis_angle', 'quaternion', '0', '0', '0', '1'], 'zero axis'),
    (['quaternion', 'eulr', '0', '0', '0', '1'], "unknown representation 'eulr'"),
    (['quaternion', 'euler', '0', '0', '0', '1', '--to-convention', 'xyZ'],
     "unknown Euler convention 'xyZ'"),
    (['quaternion', 'matrix', '0', '0', '0', '1', '--to-convention', 'rzyx'],
     'to_convention (--to-convention) applies only when the output representation is euler, '
     'not matrix'),
    (['euler', 'quaternion', '0', '0', '0', '--from-convention', 'nope'], 'nope'),
    (['euler'], 'FROM and TO are required'),
    ([], 'FROM and TO are required'),
    (['euler', 'matrix', '0', '0', '0', '--bogus'], 'unrecognized arguments: --bogus'),
])
def test_bad_input_exit_2_message_on_stderr_nothing_on_stdout(args, message):
    code, out, err = run(*args)
    assert code == 2
    assert out == ''
    assert message in err
    assert 'Traceback' not in err


def test_rotvec_of_pi_has_no_gibbs_vector_message_from_core():
    code, out, err = run('rotation_vector', 'rodrigues', '0', '0', str(math.pi))
    assert (code, out) == (2, '')
    assert err.startswith('rot-convert: ') and err.count('\n') == 1


STDIN = """\
# comments and blank lines are skipped
0 0 0 1

0, 0, 1, 1
0,0,0,0
1 0 0 0   # trailing comment
0 0 0 oops
0 0 1
0 1 0 1
"""
GOOD = {2: [0, 0, 0], 4: [0, 0, math.pi / 2], 6: [math.pi, 0, 0], 9: [0, math.pi / 2, 0]}


def test_stdin_stops_at_the_first_bad_line_without_keep_going():
    code, out, err = run('quaternion', 'rotation_vector', stdin=STDIN)
    assert code == 2
    np.testing.assert_allclose(numbers(out), [GOOD[2], GOOD[4]], atol=1e-6)
    assert err == 'rot-convert: line 5: zero quaternion (norm 0) does not describe a rotation\n'


def test_stdin_with_keep_going_reports_every_bad_line_and_converts_the_rest():
    code, out, err = run('quaternion', 'rotation_vector', '--keep-going', stdin=STDIN)
    assert code == 2
    np.testing.assert_allclose(numbers(out), list(GOOD.values()), atol=1e-6)
    lines = err.splitlines()
    assert len(lines) == 3
    assert lines[0].startswith('rot-convert: line 5: zero quaternion')
    assert lines[1] == "rot-convert: line 7: 'oops' is not a number"
    assert lines[2] == 'rot-convert: line 8: quaternion expects 4 values, got 3'


def test_stdin_all_good_exits_0_with_one_line_per_rotation():
    stdin = '\n'.join(line for n, line in enumerate(STDIN.splitlines(), 1)
                      if n in GOOD or not line.strip() or line.startswith('#'))
    rows = ok('quaternion', 'rotation_vector', stdin=stdin)
    np.testing.assert_allclose(rows, list(GOOD.values()), atol=1e-6)


def test_empty_stdin_prints_nothing_and_succeeds():
    assert run('euler', 'matrix', stdin='') == (0, '', '')
    assert run('euler', 'matrix', stdin='# only a comment\n\n') == (0, '', '')


def test_array_path_and_line_by_line_path_agree():
    # An all-good input goes through the core's (N, k) path in blocks; one bad line sends its
    # block through the one-rotation path. The good lines must print the same numbers, within
    # the core's batch-versus-single bound (not bit for bit: numpy's arctan2 may differ from
    # libm's by an ulp).
    quats = random_quaternions(2000, seed=11)
    body = ''.join(' '.join(map(repr, q.tolist())) + '\n' for q in quats)
    for to_repr in ('euler', 'matrix', 'axis_angle', 'rodrigues'):
        fast = run('quaternion', to_repr, '--json', stdin=body)
        slow = run('quaternion', to_repr, '--json', '--keep-going', stdin='0 0 0 0\n' + body)
        assert fast[0] == 0 and slow[0] == 2
        assert slow[2].startswith('rot-convert: line 1: zero quaternion')
        fast_rows, slow_rows = numbers_json(fast[1]), numbers_json(slow[1])
        assert len(fast_rows) == len(slow_rows) == 2000
        assert_rows_match_single(fast_rows, slow_rows, to_repr)
        assert [json.loads(r)['line'] for r in slow[1].splitlines()] == list(range(2, 2002))


def test_bulk_input_is_fast():
    quats = random_quaternions(20000, seed=5)
    body = ''.join(' '.join(map(repr, q.tolist())) + '\n' for q in quats)
    code, out, err = run('quaternion', 'euler', stdin=body)
    assert code == 0 and len(out.splitlines()) == 20000
    got = np.array(numbers(out))
    np.testing.assert_allclose(got, Rotation.from_quat(quats).as_euler('xyz'), atol=2e-6)


def test_imports_no_rclpy():
    wrapper = (
        'import runpy, sys\n'
        "sys.argv = ['rot-convert', 'quaternion', 'euler', '0', '0', '0', '1']\n"
        'try:\n'
        "    runpy.run_module('rot_convert.cli', run_name='__main__')\n"
        'except SystemExit as exc:\n'
        '    code = exc.code\n'
        "print('rclpy' in sys.modules, code)\n")
    done = subprocess.run([sys.executable, '-c', wrapper], capture_output=True, text=True,
                          env=process_env(), timeout=TIMEOUT)
    assert done.stdout.splitlines()[-1] == 'False 0', done.stderr


def test_help_exits_0_and_mentions_stdin():
    code, out, _ = run('--help')
    assert code == 0
    assert 'standard input' in out and '--keep-going' in out


def test_installed_console_script_runs():
    exe = shutil.which('rot-convert', path=process_env().get('PATH'))
    if exe is None:
        pytest.skip('rot-convert is not on PATH (source scripts/env.sh after scripts/setup)')
    done = subprocess.run([exe, 'euler', 'quaternion', '--degrees', '-90', '0', '0'],
                          capture_output=True, text=True, env=process_env(), timeout=TIMEOUT)
    assert done.returncode == 0, done.stderr
    assert numbers(done.stdout) == [pytest.approx([-S, 0, 0, S], abs=1e-6)]


def test_closed_stdout_stops_quietly_with_141(tmp_path):
    source = tmp_path / 'many.txt'
    source.write_text('0 0 0 1\n' * 200000)
    with open(source) as stdin:
        proc = subprocess.Popen([sys.executable, '-m', 'rot_convert.cli', 'quaternion', 'euler'],
                                stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                env=process_env(), text=True)
    try:
        assert proc.stdout.readline() == '0.000000 0.000000 0.000000\n'
        proc.stdout.close()  # like `| head -1`
        assert proc.wait(timeout=TIMEOUT) == 141
        assert 'Traceback' not in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


# -- input and output units apart (issue 24) ----------------------------------------------------

@pytest.mark.parametrize('args, expected', [
    # Hand-derived: yaw pi/2 rad is 90 degrees; a rotation of 90 degrees about z.
    (['euler', 'euler', '0', '0', repr(math.pi / 2), '--output-degrees'], [0, 0, 90]),
    (['euler', 'euler', '0', '0', '90', '--input-degrees'], [0, 0, math.pi / 2]),
    (['euler', 'rotation_vector', '0', '0', '90', '--degrees'], [0, 0, 90]),
    (['euler', 'rotation_vector', '0', '0', '90', '--input-degrees', '--output-degrees'],
     [0, 0, 90]),
    (['rotation_vector', 'axis_angle', '0', '0', repr(math.pi / 2), '--output-degrees'],
     [0, 0, 1, 90]),
    (['quaternion', 'euler', '0', '0', repr(S), repr(S), '--output-degrees'], [0, 0, 90]),
    (['euler', 'quaternion', '0', '0', '90', '--input-degrees'], [0, 0, S, S]),
])
def test_input_and_output_units_are_separate(args, expected):
    [row] = ok(*args, '--precision', '12')
    assert row == pytest.approx(expected, abs=1e-9)


def test_mixed_units_on_standard_input_match_one_at_a_time_and_json_names_both():
    lines = ['0 0 %r' % (k * 0.7) for k in range(-4, 5)]
    code, out, err = run('euler', 'rotation_vector', '--output-degrees', '--json',
                         stdin='\n'.join(lines) + '\n')
    assert (code, err) == (0, '')
    records = [json.loads(line) for line in out.splitlines()]
    assert all(r['degrees'] is True and r['input_degrees'] is False for r in records)
    for line, record in zip(lines, records, strict=True):
        yaw = float(line.split()[2])
        [single] = ok('euler', 'rotation_vector', *line.split(), '--output-degrees',
                      '--precision', '12')
        assert single == pytest.approx(record['output'], abs=1e-9)
        assert record['output'] == pytest.approx([0.0, 0.0, math.degrees(yaw)], abs=1e-9)
