"""
The examples in the docstrings of the core and the CLI run, and show what they print.

Every module under `rot_convert.core`, and `rot_convert.cli`, is run through `doctest` (the way
transforms3d runs its docstring examples). This file is ROS-free, so the examples also run on
Python 3.12 + numpy 1.26.4 (scripts/test-py312): show plain floats and lists, not numpy reprs,
which differ between numpy 1.x and 2.x.
"""

import doctest
import importlib
import pkgutil

import pytest

import rot_convert.core

MODULES = sorted(
    ['rot_convert.cli'] + [info.name for info in pkgutil.walk_packages(
        rot_convert.core.__path__, prefix='rot_convert.core.')])
FLAGS = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE


@pytest.mark.parametrize('name', MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=FLAGS, report=True)
    assert result.failed == 0, f'{result.failed} of {result.attempted} examples in {name} failed'
