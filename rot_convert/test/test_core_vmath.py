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

from rot_convert import convert
from rot_convert.testing import samples, vmath
from rot_convert.testing.asserts import assert_rows_match_single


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
    assert (np.abs(arctan(big)) <= math.pi / 2).all()
    assert (np.abs(arctan2(np.array([1e-300, -1e-300]), np.array([-1.0, -1.0]))) <= math.pi).all()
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
