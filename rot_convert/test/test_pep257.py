"""ament_pep257 with ament's own configuration, as in a package made by `ros2 pkg create`."""

import os
import pathlib

from ament_pep257.main import main
import pytest

PACKAGE = pathlib.Path(__file__).resolve().parents[1]
# The benchmarks and the Python scripts live beside the package in this repository.
EXTRA = [PACKAGE.parent / 'bench', *sorted((PACKAGE.parent / 'scripts').glob('*.py'))]


@pytest.mark.linter
@pytest.mark.pep257
def test_pep257(monkeypatch):
    monkeypatch.chdir(PACKAGE)
    paths = [os.curdir] + [str(p) for p in EXTRA if p.exists()]
    rc = main(argv=paths)
    assert rc == 0, 'Found code style errors / warnings'
