"""
The perturbed vector-math test mode (rot_convert.testing.vmath) is real, not a silent no-op.

The mode stands in for numpy's AVX-512 arctan2, arctan and hypot: it must reach the core's array
path, move results by exactly one ulp, keep the exact special cases, and leave numpy itself and
the oracles alone.
"""

import contextlib
import math
import sys

import numpy as np
import pytest

from rot_convert import convert, quaternion_angle
from rot_convert.testing import samples, vmath
from rot_convert.testing.asserts import assert_in_range, assert_rows_match_single


def _libm(name, *args):
    f = {'arctan2': math.atan2, 'arctan': math.atan, 'hypot': math.hypot}[name]
    return np.array([f(*row) for row in zip(*args, strict=True)])


def test_session_mode_follows_the_environment(vmath_session):
    wanted = vmath.from_environment() is not None
    assert (vmath_session is not None) == wanted
    if wanted:
        assert vmath_session.active
        before = vmath_session.moved()
        convert(samples.random_quaternions(500, 1), 'quaternion', 'euler')
        assert vmath_session.moved() > before


def test_perturbation_reaches_the_array_path_and_changes_results(perturbed_vmath):
    q = samples.random_quaternions(4000, 2)
    singles = [convert(row, 'quaternion', 'euler', to_convention='rzxz') for row in q.tolist()]
    with perturbed_vmath.sharing(0.0):
        libm = convert(q, 'quaternion', 'euler', to_convention='rzxz')
    before = list(perturbed_vmath.counts['arctan2'])
    moved = convert(q, 'quaternion', 'euler', to_convention='rzxz')
    calls, shifted = (after - b for after, b in zip(perturbed_vmath.counts['arctan2'], before,
                                                    strict=True))
    assert calls >= 2 * len(q)  # the array path's two arctan2 per row went through the wrapper
    share = perturbed_vmath.share  # 10 % unless ROT_CONVERT_TEST_VMATH says otherwise
    assert 0.7 * share * calls < shifted < 1.3 * share * calls, (shifted, calls)
    changed = np.count_nonzero((moved != libm).any(axis=1))
    assert changed > 0.5 * share * len(q), changed
    # Changed, yet within the batch-versus-single bound.
    assert_rows_match_single(moved, singles, 'euler')
    assert_rows_match_single(libm, singles, 'euler')


def test_paused_restores_numpy_everywhere(perturbed_vmath):
    assert any(name.startswith('rot_convert.core') for name in perturbed_vmath.patched_modules())
    wrappers = set(map(id, perturbed_vmath.wrappers.values()))
    with perturbed_vmath.paused():
        assert perturbed_vmath.patched_modules() == []
        for name, module in list(sys.modules.items()):
            if name == 'rot_convert' or name.startswith('rot_convert.'):
                for value in vars(module).values():
                    assert id(value) not in wrappers and not isinstance(value, vmath._NumpyProxy)
    assert perturbed_vmath.active


def test_numpy_itself_and_the_oracles_are_untouched(perturbed_vmath):
    assert perturbed_vmath.active
    assert np.arctan2 is vmath._ORIGINAL['arctan2']
    assert np.hypot is vmath._ORIGINAL['hypot'] and np.arctan is vmath._ORIGINAL['arctan']


@pytest.mark.parametrize('name', vmath.WRAPPED)
def test_every_moved_result_is_one_ulp_from_libm(name):
    perturbation = vmath.Perturbation(share=1.0, seed=5)
    rng = np.random.default_rng(5)
    args = [rng.normal(size=2000) * 10.0 ** rng.integers(-5, 5, 2000)
            for _ in range(2 if name != 'arctan' else 1)]
    got = perturbation.wrappers[name](*args)
    base = _libm(name, *args)
    up, down = np.nextafter(base, math.inf), np.nextafter(base, -math.inf)
    assert ((got == up) | (got == down) | (got == base)).all()
    assert np.count_nonzero(got != base) > 0.45 * got.size  # share 1.0: all but the clamped
    assert perturbation.counts[name] == [got.size, int(np.count_nonzero(got != base))]


def test_exact_cases_stay_exact():
    perturbation = vmath.Perturbation(share=1.0, seed=6)
    arctan2, arctan, hypot = (perturbation.wrappers[n] for n in ('arctan2', 'arctan', 'hypot'))
    y = np.array([0.0, -0.0, 0.0, 1.0, -2.0, 0.0])
    x = np.array([1.0, -1.0, -1.0, 0.0, -0.0, 0.0])
    exact = np.array([0.0, -math.pi, math.pi, math.pi / 2, -math.pi / 2, 0.0])
    assert np.array_equal(arctan2(y, x), exact)
    assert np.array_equal(hypot(np.array([3.0, 0.0, -2.5]), np.array([0.0, 4.0, 0.0])),
                          [3.0, 4.0, 2.5])
    assert arctan(np.array([0.0]))[0] == 0.0
    big = np.array([1e300, -1e300])
    # At most one ulp beyond float(pi / 2) and float(pi), as a faithfully rounded library.
    assert (np.abs(arctan(big)) <= math.nextafter(math.pi / 2, 4.0)).all()
    assert (np.abs(arctan2(np.array([1e-300, -1e-300]), np.array([-1.0, -1.0])))
            <= math.nextafter(math.pi, 4.0)).all()
    half_plane = arctan2(np.full(200, 1.0), np.full(200, 1e-30))
    assert (half_plane <= math.nextafter(math.pi / 2, 4.0)).all()
    assert (half_plane > math.pi / 2).any()  # the one ulp above float(pi / 2) does occur
    h = hypot(np.array([1e-3, 5.0]), np.array([1.0, 1e-9]))
    assert (h >= [1.0, 5.0]).all()
    assert isinstance(arctan2(0.5, 0.25), np.float64)


def test_same_seed_same_numbers(vmath_session):
    q = samples.random_quaternions(300, 3)
    runs = []
    outside = vmath_session.paused() if vmath_session else contextlib.nullcontext()
    with outside:
        for _ in range(2):
            with vmath.Perturbation(seed=11):
                runs.append(convert(q, 'quaternion', 'rotation_vector'))
    assert np.array_equal(runs[0], runs[1])


@pytest.mark.parametrize('text, share, seed', [
    ('perturb', vmath.DEFAULT_SHARE, vmath.DEFAULT_SEED), ('perturb:0.5', 0.5, vmath.DEFAULT_SEED),
    (' perturb:1:42 ', 1.0, 42)])
def test_environment_values(text, share, seed):
    perturbation = vmath.from_environment({vmath.ENVIRONMENT: text})
    assert perturbation.share == share and not perturbation.active
    assert np.array_equal(perturbation.rng.random(3), np.random.default_rng(seed).random(3))


@pytest.mark.parametrize('text', ['', 'off', '  '])
def test_environment_off(text):
    assert vmath.from_environment({vmath.ENVIRONMENT: text}) is None
    assert vmath.from_environment({}) is None


@pytest.mark.parametrize('text', ['on', 'perturb:2', 'perturb:x', 'perturb:0.1:2:3'])
def test_environment_bad_value_is_named(text):
    with pytest.raises(ValueError, match=vmath.ENVIRONMENT):
        vmath.from_environment({vmath.ENVIRONMENT: text})


# ---------------------------------------------------------------------------------------------
# Range promises (docs/core.md) under full-share perturbation: every arctan2, arctan and hypot
# result of the array path one ulp off (or kept, where an exact case or the sign demands it),
# up to one ulp beyond float(pi) and float(pi / 2). Before the clamps in axis_angle.py and
# rotation_vector.py, arctan2(|xyz|, w >= 0) one ulp above float(pi / 2) gave an axis-angle
# angle of pi + 1 ulp (180.00000000000003 degrees).

def _range_samples():
    """Return unit quaternions that reach every range's ends: half turns, locks, tiny angles."""
    axes = samples.random_unit_vectors(300, 21)
    near_lock = tuple(k * 1e-16 for k in range(1, 60))  # inside and just outside the snap band
    rows = [samples.random_quaternions(2000, 20), samples.hard_quaternions(),
            samples.near_half_turn_quaternions(40, seed=22),
            samples.quaternions_from_axis_angle(axes, np.full(len(axes), math.pi)),
            # w a few ulp above zero: atan2(|xyz|, w) rounds to float(pi / 2)
            np.column_stack([axes, np.full(len(axes), 1e-17)])]
    for spelling in samples.TF_SPELLINGS:
        angles = np.vstack([samples.lock_rows(spelling, distances=(0.0,) + near_lock),
                            samples.near_lock_euler(spelling, distances=near_lock,
                                                    per_distance=1, seed=23)[0],
                            samples.principal_euler(spelling, 50, 24)])
        rows.append(convert(angles, 'euler', 'quaternion', from_convention=spelling))
    q = np.vstack(rows)
    return q / np.linalg.norm(q, axis=1)[:, None]


@pytest.fixture(scope='module')
def range_samples():
    return _range_samples()


@pytest.mark.parametrize('degrees', [False, True])
@pytest.mark.parametrize('rep, convention', [(r, None) for r in (
    'quaternion', 'matrix', 'rotation_vector', 'mrp', 'axis_angle')] + [
    ('euler', s) for s in samples.TF_SPELLINGS])
def test_ranges_hold_under_full_share_perturbation(vmath_session, range_samples, rep,
                                                   convention, degrees):
    outside = vmath_session.paused() if vmath_session else contextlib.nullcontext()
    seed = samples.spelling_seed('%s %s %s' % (rep, convention, degrees))
    with outside, vmath.Perturbation(share=1.0, seed=seed) as p:
        out = convert(range_samples, 'quaternion', rep, to_convention=convention,
                      degrees=degrees)
    assert p.moved() > 0 or rep in ('quaternion', 'matrix', 'mrp')
    assert_in_range(rep, out, convention, degrees)
    if rep == 'axis_angle':  # the closed end is reached, not only approached
        assert out[:, 3].max() == (180.0 if degrees else math.pi)


def _atan2_one_ulp_high(y, x):
    return math.nextafter(math.atan2(y, x), math.copysign(math.inf, math.atan2(y, x)))


@pytest.mark.parametrize('degrees', [False, True])
def test_single_path_clamps_a_high_atan2(monkeypatch, range_samples, degrees):
    # The one-rotation path uses libm (math.atan2); here it is one ulp high on every call.
    from rot_convert.core import axis_angle, ops, rotation_vector
    for module in (axis_angle, ops, rotation_vector):
        monkeypatch.setattr(module, '_atan2', _atan2_one_ulp_high)
    half = 180.0 if degrees else math.pi
    for rep in ('axis_angle', 'rotation_vector'):
        rows = [convert(q, 'quaternion', rep, degrees=degrees) for q in range_samples.tolist()]
        assert_in_range(rep, rows, None, degrees)
    assert max(row[3] for row in (convert(q, 'quaternion', 'axis_angle', degrees=degrees)
                                  for q in range_samples.tolist())) == half
    assert quaternion_angle([0, 0, 0, 1], [1, 0, 0, 0], degrees=degrees) == half


# ---------------------------------------------------------------------------------------------
# What the mode stands in for: the only CPU-dependent numpy functions of the array path.

#: The core modules behind convert()'s array path.
ARRAY_PATH_MODULES = ('angles', 'axis_angle', 'conversion', 'euler', 'inputs', 'matrix', 'mrp',
                      'quaternion', 'rodrigues', 'rotation_vector')
#: numpy names whose float64 results are the same on every CPU: exact or correctly rounded
#: operations, array handling, and sin/cos (libm for float64; test below).
CPU_INDEPENDENT = {
    'abs', 'add', 'any', 'array', 'asarray', 'ascontiguousarray', 'bool_', 'copysign', 'copyto',
    'cos', 'divide', 'dtype', 'empty', 'errstate', 'flatnonzero', 'float64', 'fmod', 'isfinite',
    'max', 'maximum', 'minimum', 'multiply', 'ndarray', 'negative', 'nextafter', 'sin', 'sqrt',
    'subtract', 'where', 'zeros', 'ones', 'integer', 'floating', 'number', 'object_',
    'result_type', 'can_cast', 'atleast_1d', 'atleast_2d', 'shape', 'ndim', 'asanyarray',
    'isinf', 'isnan', 'False_', 'True_', 'greater', 'less_equal'}


def test_the_array_path_uses_no_other_cpu_dependent_numpy_function():
    import pathlib
    import re

    import rot_convert.core as core

    folder = pathlib.Path(core.__file__).parent
    for name in ARRAY_PATH_MODULES:
        used = set(re.findall(r'\bnp\.(\w+)', (folder / ('%s.py' % name)).read_text()))
        unexpected = used - CPU_INDEPENDENT - set(vmath.WRAPPED)
        assert not unexpected, (name, sorted(unexpected))


def test_numpy_float64_sin_and_cos_agree_with_libm_to_one_ulp():
    # The assumption above, in the form the batch-versus-single bound needs: numpy's float64
    # sin/cos (libm's on the CPUs seen so far) are within one ulp of math's. Never asserted
    # bit for bit: a numpy build may vectorise them on another CPU (the house rule); a SIMD
    # version further off than an ulp would have to be wrapped by the perturbation mode too.
    x = np.random.default_rng(8).uniform(-40.0, 40.0, 20000)
    x = np.concatenate([x, x * 1e10, [1e300, -1e16, 5e-324, 0.0, -0.0]])
    for vector, scalar in ((np.sin, math.sin), (np.cos, math.cos)):
        single = np.array([scalar(v) for v in x])
        ulps = np.abs(vector(x) - single) / np.spacing(np.abs(single))
        assert ulps.max() <= 1.0, (vector.__name__, float(ulps.max()))
