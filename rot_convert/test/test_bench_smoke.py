"""
Smoke test of the speed benchmark (bench/speed.py --quick): it runs and reports every section.

No figure is compared with anything: speed is never asserted here (shared, noisy machines). Only
that every section is there and every figure is a finite positive number.
"""

import json
import math
import subprocess
import sys

import pytest

from rot_convert.testing.processes import process_env, repository_root

REPO = repository_root()

SINGLE_CASES = {
    'quaternion -> euler sxyz', 'quaternion -> euler rzxz', 'euler sxyz -> quaternion',
    'matrix -> quaternion', 'quaternion -> matrix', 'quaternion -> rotation_vector',
    'rotation_vector -> quaternion', 'quaternion -> rodrigues'}
ARRAY_CASES = {'quaternion -> euler sxyz', 'euler sxyz -> quaternion', 'matrix -> quaternion',
               'quaternion -> rotation_vector'}


def _positive(value):
    return isinstance(value, (int, float)) and math.isfinite(value) and value > 0


@pytest.fixture(scope='module')
def report(tmp_path_factory):
    if REPO is None:
        pytest.skip('bench/ is not here: rot_convert is not imported from a repository checkout')
    out = tmp_path_factory.mktemp('bench') / 'speed.json'
    proc = subprocess.run(
        [sys.executable, str(REPO / 'bench' / 'speed.py'), '--quick', '--json', str(out)],
        env=process_env(), cwd=REPO, capture_output=True, text=True, timeout=180)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return json.loads(out.read_text()), proc.stdout


@pytest.mark.ros
def test_single_calls_every_case_and_library(report):
    data, _ = report
    rows = {r['case']: r for r in data['single']}
    assert set(rows) == SINGLE_CASES
    for case, row in rows.items():
        us = row['us_per_call']
        assert _positive(us['rot_convert']) and _positive(us['scipy']), case
        for lib in ('transforms3d', 'transformations'):
            assert lib in row['na'] or _positive(us[lib]), (case, lib)
    for case in ('quaternion -> euler sxyz', 'quaternion -> euler rzxz'):
        assert _positive(rows[case]['us_per_call']['transformations'])


@pytest.mark.ros
def test_arrays_every_case_at_three_sizes(report):
    data, _ = report
    sizes = sorted({r['n'] for r in data['arrays']})
    assert len(sizes) == 3
    assert {(r['case'], r['n']) for r in data['arrays']} == {
        (case, n) for case in ARRAY_CASES for n in sizes}
    assert {r['setting'] for r in data['arrays']} == {'normal', 'no-avx512'}  # both, one run
    for row in data['arrays']:
        assert _positive(row['ns_per_rotation']['rot_convert'])
        assert _positive(row['ns_per_rotation']['scipy'])


@pytest.mark.ros
def test_node_against_its_floors_the_one_and_five_output_relays(report):
    data, _ = report
    pairs = {(r['outputs'], r['relay_outputs'], bool(r.get('earlier_run'))) for r in data['node']}
    assert pairs == {('euler', 1, False), ('all five', 5, False), ('all five', 1, True)}
    for row in data['node']:
        for side in ('node', 'relay'):
            for key in ('latency_median_us', 'latency_p99_us', 'max_rate_hz'):
                assert _positive(row[side][key]), (row['outputs'], side, key)


@pytest.mark.ros
def test_rejected_and_good_message_cost_side_by_side(report):
    data, stdout = report
    rejection = data['rejection']
    assert rejection['messages_per_kind'] > 0
    assert rejection['good_lost'] == 0 and rejection['published_for_nan'] == 0
    for key in ('good_cpu_us', 'nan_cpu_us'):
        assert math.isfinite(rejection[key]), key
    assert 'NaN QuaternionStamped rejected' in stdout


@pytest.mark.ros
def test_memory_before_and_after(report):
    mem = report[0]['memory']
    assert mem['messages'] > 0 and mem['lost'] == 0
    for key in ('rss_start_mb', 'rss_warm_mb', 'rss_end_mb'):
        assert _positive(mem[key]), key


@pytest.mark.ros
def test_one_table_with_targets(report):
    data, stdout = report
    assert data['rows'] and all('target' in r and 'met' in r for r in data['rows'])
    for heading in ('1 single', '2 arrays', '3 node', '4 memory'):
        assert heading in stdout
    assert 'QUICK' in stdout
