"""
A test mode standing in for another vector math library (numpy's AVX-512 code, for example).

numpy's arctan2, arctan and hypot, as rot_convert sees them, are off by one ulp on a seeded
share of their results.

On CPUs with AVX-512 numpy dispatches its own SIMD ``arctan2``, ``arctan`` and ``hypot``; those
differ from libm (``math.atan2``, ...) by one ulp on a few percent of arguments. Elsewhere numpy
uses libm, and the core's array path and one-rotation path round alike. This mode makes any
machine behave like the first kind, so the tests of the batch-versus-single bound and of accuracy
prove something on every CPU.

These three are everything that can differ between the two paths: the core's array code calls no
other numpy function whose float64 result depends on the CPU (``test_core_vmath.py`` checks its
source against a list: arithmetic, comparisons, ``sqrt`` (correctly rounded), ``fmod`` and
``copysign`` (exact), and ``sin``/``cos``, which numpy computes with libm for float64, as
``math`` does, also checked there), and it evaluates the same expressions in the same order as
the one-rotation code: normalisation as sqrt of the left-to-right sum of squares on both paths
(``math.hypot``, which numpy has no equal of, is no longer used by either), the same pivots,
clamps and range checks. So on a CPU whose numpy uses libm the paths agree bit for bit, and this
mode stands in for any other CPU. (``hypot`` stays wrapped for code that may use it again.)

:class:`Perturbation` wraps the three functions where the core looks them up: the ``np`` global
of every loaded ``rot_convert`` module (except ``rot_convert.testing``) is replaced by a proxy of
numpy whose three attributes are wrapped; functions bound by name (``_arctan2 = np.arctan2``) are
replaced too. numpy itself, scipy and the tests' own numpy calls are left alone, so the oracles
stay exact. Each wrapped call computes libm's result (``math.atan2``, ``math.atan``,
``math.hypot`` element by element, so the mode gives the same numbers on every CPU), then moves a
share of its elements one ulp (``np.nextafter`` towards +inf or -inf, at random) using one seeded
generator, so a run is reproducible. Calls with keyword arguments or other dtypes than float64 go
to numpy unchanged (the core makes none). It keeps what any faithfully rounded library keeps:
exact special cases (zero, non-finite results, ``arctan2`` with a zero argument, ``hypot`` with
a zero argument), the sign and ``hypot >= max(|x|, |y|)``. It does *not* keep ``|arctan2| <=
float(pi)`` (``<= float(pi / 2)`` for ``x >= 0``) or ``|arctan| <= float(pi / 2)``: pi and pi / 2
lie between their float and the next one up, so a faithfully rounded library may return that next
float (one ulp beyond), and so may this mode; the core clamps where its ranges depend on it.

Turn it on for a whole pytest session with ``ROT_CONVERT_TEST_VMATH=perturb`` (conftest reads it
through the ``vmath_session`` fixture), or per test with the ``perturbed_vmath`` fixture. Both
fixtures are defined here; conftest imports them. Each test restarts the generator from its own
node id, so a test perturbs alike alone or in a full run.
"""

import contextlib
import math
import os
import sys
import types
import zlib

import numpy as np
import pytest

#: Environment variable that selects the mode for a test session.
ENVIRONMENT = 'ROT_CONVERT_TEST_VMATH'
#: Share of result elements moved by one ulp.
DEFAULT_SHARE = 0.1
DEFAULT_SEED = 20261215
WRAPPED = ('arctan2', 'arctan', 'hypot')

# The largest results a faithfully rounded arctan2 / arctan may give: one ulp above float(pi)
# and float(pi / 2), which are below pi and pi / 2.
_PI_UP = math.nextafter(math.pi, math.inf)
_HALF_PI_UP = math.nextafter(math.pi / 2, math.inf)
_ORIGINAL = {name: getattr(np, name) for name in WRAPPED}
# The base of the perturbed results: libm through math, element by element, the same on every
# CPU (numpy's own SIMD versions would add their own ulp on AVX-512 machines).
_LIBM = {'arctan2': np.frompyfunc(math.atan2, 2, 1), 'arctan': np.frompyfunc(math.atan, 1, 1),
         'hypot': np.frompyfunc(math.hypot, 2, 1)}


class _NumpyProxy(types.ModuleType):
    """numpy with some attributes replaced; every other lookup goes to numpy."""

    def __init__(self, replacements):
        super().__init__('numpy')
        self.__dict__.update(replacements)

    def __getattr__(self, name):
        return getattr(np, name)


class Perturbation:
    """
    numpy's arctan2, arctan and hypot, seen from rot_convert, off by one ulp on `share` of results.

    Use as a context manager or with :meth:`activate` / :meth:`deactivate`. ``counts`` holds,
    per function, [elements computed, elements moved], so a test can prove the mode is active.
    """

    def __init__(self, share=DEFAULT_SHARE, seed=DEFAULT_SEED):
        if not 0.0 <= share <= 1.0:
            raise ValueError('share must be in [0, 1], got %r' % (share,))
        self.share = share
        self.rng = np.random.default_rng(seed)
        self.counts = {name: [0, 0] for name in WRAPPED}
        self._saved = []
        self.wrappers = {name: self._wrap(name) for name in WRAPPED}

    # -- the perturbed functions -------------------------------------------------------------

    def reseed(self, seed):
        """Restart the generator (for example per test, so each test is reproducible alone)."""
        self.rng = np.random.default_rng(seed)

    def _wrap(self, name):
        original = _ORIGINAL[name]
        libm = _LIBM[name]
        keep = {'arctan2': self._keep_arctan2, 'arctan': self._keep_arctan,
                'hypot': self._keep_hypot}[name]

        def perturbed(*args, **kwargs):
            operands = args[:original.nin]
            if kwargs or len(args) != original.nin or np.result_type(*operands) != np.float64:
                return original(*args, **kwargs)  # not the core's plain float64 calls: exact
            base = np.asarray(libm(*operands), dtype=float)
            # arctan2(y, x >= 0) stays within one ulp of [-pi/2, pi/2], as a faithful one does.
            half_plane = np.asarray(operands[1]) >= 0.0 if name == 'arctan2' else False
            return self._move(name, base, keep(*operands), half_plane)

        perturbed.__name__ = name
        perturbed.__doc__ = 'libm %s, one ulp off on a seeded share of results.' % name
        return perturbed

    @staticmethod
    def _keep_arctan2(y, x):
        # atan2 with a zero argument gives 0, +-pi or +-pi/2 exactly (C99 Annex F).
        return (np.asarray(y) == 0.0) | (np.asarray(x) == 0.0)

    @staticmethod
    def _keep_arctan(x):
        return np.zeros(np.shape(x), dtype=bool)

    @staticmethod
    def _keep_hypot(x, y):
        # hypot(x, +-0) = |x| exactly.
        return (np.asarray(x) == 0.0) | (np.asarray(y) == 0.0)

    def _move(self, name, values, keep, half_plane=False):
        flat = values.reshape(-1)
        half_plane = np.broadcast_to(half_plane, values.shape).reshape(-1)
        keep = np.broadcast_to(keep, values.shape).reshape(-1)
        chosen = self.rng.random(flat.size) < self.share
        up = self.rng.random(flat.size) < 0.5
        chosen &= ~keep & np.isfinite(flat) & (flat != 0.0)
        moved = np.where(up, np.nextafter(flat, math.inf), np.nextafter(flat, -math.inf))
        if name == 'arctan2':
            chosen &= np.abs(moved) <= np.where(half_plane, _HALF_PI_UP, _PI_UP)
        elif name == 'arctan':
            chosen &= np.abs(moved) <= _HALF_PI_UP
        chosen &= np.sign(moved) == np.sign(flat)
        if name == 'hypot':
            chosen &= moved >= flat  # never below max(|x|, |y|): step up only
        flat = np.where(chosen, moved, flat)
        self.counts[name][0] += flat.size
        self.counts[name][1] += int(np.count_nonzero(chosen))
        out = flat.reshape(values.shape)
        return np.float64(out.item()) if out.ndim == 0 else out

    # -- installing them where rot_convert looks -----------------------------------------------

    def activate(self):
        """Install the wrappers in every loaded rot_convert module (imports rot_convert first)."""
        if self._saved:
            return self
        # Load the whole core first, so that all its modules are patched: `import rot_convert`
        # is lazy, and the registry imports each representation's module on first use.
        from rot_convert.core import continuity, ops, representations, transform  # noqa: F401

        for name in representations.names():
            representations.hooks(name)

        proxy = _NumpyProxy(self.wrappers)
        for module_name, module in list(sys.modules.items()):
            if module is None or not _patched_module(module_name):
                continue
            for key, value in list(vars(module).items()):
                replacement = proxy if value is np else None
                for name, original in _ORIGINAL.items():
                    if value is original:
                        replacement = self.wrappers[name]
                if replacement is not None:
                    self._saved.append((module, key, value))
                    setattr(module, key, replacement)
        if not self._saved:
            raise RuntimeError('vmath perturbation found no numpy use in rot_convert to patch')
        return self

    def deactivate(self):
        """Put the original objects back."""
        while self._saved:
            module, key, value = self._saved.pop()
            setattr(module, key, value)

    @contextlib.contextmanager
    def paused(self):
        """Within the block, rot_convert sees numpy's own functions again."""
        was_active = self.active
        self.deactivate()
        try:
            yield self
        finally:
            if was_active:
                self.activate()

    @contextlib.contextmanager
    def sharing(self, share):
        """Within the block, move `share` of the results (0: libm's results unchanged)."""
        saved = self.share
        self.share = share
        try:
            yield self
        finally:
            self.share = saved

    def patched_modules(self):
        """Names of the modules whose globals are replaced now."""
        return sorted({module.__name__ for module, _, _ in self._saved})

    @property
    def active(self):
        """Whether the wrappers are installed."""
        return bool(self._saved)

    def moved(self):
        """Total number of results moved by one ulp so far."""
        return sum(moved for _, moved in self.counts.values())

    def __enter__(self):
        return self.activate()

    def __exit__(self, *exc):
        self.deactivate()


def _patched_module(name):
    return (name == 'rot_convert' or name.startswith('rot_convert.')) and not (
        name == 'rot_convert.testing' or name.startswith('rot_convert.testing.'))


def from_environment(environ=None):
    """
    Return the Perturbation that ``ROT_CONVERT_TEST_VMATH`` asks for (not yet active) or None.

    ``perturb`` selects the default share and seed; ``perturb:SHARE`` or ``perturb:SHARE:SEED``
    set them. Unset or empty means no perturbation; anything else is an error naming the value.
    """
    text = (os.environ if environ is None else environ).get(ENVIRONMENT, '').strip()
    if not text or text == 'off':
        return None
    parts = text.split(':')
    try:
        if parts[0] != 'perturb' or len(parts) > 3:
            raise ValueError('unknown mode')
        share = float(parts[1]) if len(parts) > 1 else DEFAULT_SHARE
        seed = int(parts[2]) if len(parts) > 2 else DEFAULT_SEED
        return Perturbation(share=share, seed=seed)
    except ValueError as exc:
        raise ValueError("%s must be 'perturb', 'perturb:SHARE' or 'perturb:SHARE:SEED' (SHARE in "
                         '[0, 1]), got %r (%s)' % (ENVIRONMENT, text, exc)) from None


def seed_of(nodeid):
    """Return a generator seed derived from a pytest node id (stable across runs, machines)."""
    return zlib.crc32(nodeid.encode('utf-8'))


@pytest.fixture(scope='session', autouse=True)
def vmath_session():
    """Yield the session's Perturbation, active for the run, if ROT_CONVERT_TEST_VMATH asks."""
    perturbation = from_environment()
    if perturbation is None:
        yield None
        return
    with perturbation:
        yield perturbation


@pytest.fixture(autouse=True)
def vmath_test_seed(request, vmath_session):
    """Restart the session's generator from the test's node id (no-op without the mode)."""
    if vmath_session is not None:
        vmath_session.reseed(seed_of(request.node.nodeid))


@pytest.fixture
def perturbed_vmath(request, vmath_session):
    """Yield an active Perturbation for this test: the session's, or one for the test alone."""
    if vmath_session is not None:
        yield vmath_session
        return
    with Perturbation(seed=seed_of(request.node.nodeid)) as perturbation:
        yield perturbation
