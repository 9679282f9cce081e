"""ament_flake8 with ament's own configuration, as in a package made by `ros2 pkg create`."""

import os
import pathlib

from ament_flake8.main import main_with_errors
import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1]
# The benchmarks and the Python scripts live beside the package in this repository.
EXTRA = [PACKAGE.parent / 'bench', *sorted((PACKAGE.parent / 'scripts').glob('*.py'))]


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8(monkeypatch):
    monkeypatch.chdir(PACKAGE)
    paths = [os.curdir] + [str(p) for p in EXTRA if p.exists()]
    rc, errors = main_with_errors(argv=paths)
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
