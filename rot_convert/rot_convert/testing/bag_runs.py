"""
Run ``rot-convert bag`` in tests with the input bag checked untouched, before and after.

Every bag-tool test calls the command through :func:`run` (in process) or :func:`run_child`
(a fresh interpreter, optionally as the unprivileged user ``nobody``); both hash every file of
the input (the bare file, or everything under the bag directory, symlinks not followed) before
the command runs and assert the same hashes, names and sizes after it.
"""

import hashlib
import os
from pathlib import Path
import subprocess
import sys

from rot_convert.bag import command

REPO = Path(__file__).resolve().parents[3]
#: The unprivileged user tests run the command as (the tests themselves run as root).
NOBODY = 65534


def tree_hashes(path):
    """Return {relative path: sha256 or link target} of ``path`` (a file or a directory)."""
    path = Path(path)
    if not os.path.lexists(path):
        return None
    if path.is_symlink():
        return {'': 'symlink -> ' + os.readlink(path)}
    if path.is_file():
        return {'': hashlib.sha256(path.read_bytes()).hexdigest()}
    found = {}
    try:
        walk = list(os.walk(path))
    except OSError:
        return {'': 'unreadable'}
    for folder, dirs, files in walk:
        for name in dirs + files:
            full = Path(folder) / name
            key = str(full.relative_to(path))
            if full.is_symlink():
                found[key] = 'symlink -> ' + os.readlink(full)
            elif full.is_file():
                try:
                    found[key] = hashlib.sha256(full.read_bytes()).hexdigest()
                except OSError:
                    found[key] = 'unreadable'
            else:
                found[key] = 'directory'
    return found


class InputGuard:
    """Hashes of an input taken now; :meth:`check` asserts they still hold."""

    def __init__(self, path):
        self.path = path
        self.before = tree_hashes(path)

    def check(self):
        after = tree_hashes(self.path)
        assert after == self.before, f'the input {self.path} changed: {self.before} -> {after}'


def run(args, capsys):
    """Run ``rot-convert bag ARGS`` in process; return (exit code, stdout, stderr)."""
    args = [str(a) for a in args]
    guard = InputGuard(args[0])
    code = command.main(args)
    captured = capsys.readouterr()
    guard.check()
    return code, captured.out, captured.err


#: Run in the child: import everything the command may import, drop root if asked, run it.
_CHILD = """
import os, sys
import rot_convert.bag.command as command
import rot_convert.bag.table, rot_convert.bag.outbag, rot_convert.bag.plot
import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot, matplotlib.backends.backend_agg, matplotlib.backends.backend_svg
import encodings.idna, secrets, shutil
import importlib, pkgutil, rosbags
for found in pkgutil.walk_packages(rosbags.__path__, 'rosbags.'):  # it imports some lazily
    try:
        importlib.import_module(found.name)
    except Exception:  # an optional part (e.g. a missing extra): the command does not use it
        pass
uid = int(sys.argv[1])
if uid >= 0:
    # The interpreter lives under /root (mode 700): it is started as root and gives up root
    # here, after every module it needs is loaded, as a setuid program would.
    os.setgroups([])
    os.setgid(uid)
    os.setuid(uid)
sys.exit(command.main(sys.argv[2:]))
"""


def run_child(args, user=None, timeout=120, cwd=None):
    """
    Run ``rot-convert bag ARGS`` in a fresh interpreter; return the CompletedProcess.

    ``user``: a uid to run as (e.g. :data:`NOBODY`); its modules are imported as root first.
    """
    args = [str(a) for a in args]
    guard = InputGuard(args[0])
    env = dict(os.environ)
    paths = [str(REPO / 'rot_convert'), env.get('PYTHONPATH')]
    env['PYTHONPATH'] = os.pathsep.join(p for p in paths if p)
    done = subprocess.run(
        [sys.executable, '-c', _CHILD, str(-1 if user is None else user), *args],
        capture_output=True, text=True, timeout=timeout, env=env, check=False,
        cwd=cwd or REPO)
    guard.check()
    return done
