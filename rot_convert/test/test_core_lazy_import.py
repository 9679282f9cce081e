"""
``import rot_convert`` is lazy (PEP 562): numpy and the core load on first use of a public name.

The entry points rely on it to install their signal handlers before numpy is imported
(test_early_signals.py); users rely on ``from rot_convert import convert`` and ``import *``.
"""

import subprocess
import sys

import pytest

import rot_convert
import rot_convert.core
from rot_convert.testing.processes import process_env


def _run(code):
    """Run `code` in a fresh interpreter (this copy of rot_convert first); return its stdout."""
    return subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                          check=True, timeout=60, env=process_env()).stdout.strip()


def test_import_loads_neither_numpy_nor_the_core():
    out = _run('import sys, rot_convert; '
               "print('numpy' in sys.modules, 'rot_convert.core' in sys.modules, "
               "'convert' in dir(rot_convert))")
    assert out == 'False False True'


def test_first_use_loads_the_core_once_and_binds_every_name():
    out = _run('import sys, rot_convert; f = rot_convert.convert; '
               'print("numpy" in sys.modules, f is rot_convert.core.convert, '
               'all(n in vars(rot_convert) for n in rot_convert.__all__))')
    assert out == 'True True True'


def test_core_attribute_still_works_after_a_bare_import():
    out = _run('import rot_convert; '
               'print(rot_convert.core.__name__, callable(rot_convert.convert))')
    assert out == 'rot_convert.core True'


def test_public_names_are_the_cores():
    assert rot_convert.__all__ == rot_convert.core.__all__
    for name in rot_convert.__all__:
        assert getattr(rot_convert, name) is getattr(rot_convert.core, name), name


def test_from_imports_work():
    out = _run('from rot_convert import *; from rot_convert import convert as c; '
               'print(c is convert, sorted(REPRESENTATIONS)[0], '
               '[float(v) + 0.0 for v in convert([0.0, 0.0, 0.0], "euler", "quaternion")])')
    assert out == 'True axis_angle [0.0, 0.0, 0.0, 1.0]'


def test_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="module 'rot_convert' has no attribute 'nope'"):
        rot_convert.nope  # noqa: B018
