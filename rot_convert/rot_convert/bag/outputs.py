"""
The files ``rot-convert bag`` writes: checked before the bag is read, written atomically.

A recording is the user's data. :func:`check` refuses, before anything is read or written, an
output that resolves to the input bag (a bare ``.mcap``/``.db3``/``.bag`` file, or the bag
directory) or to anything inside the bag directory (also the directory of a bare file that has a
``metadata.yaml`` beside it: a file of a rosbag2 directory), through symlinks, ``..``, a
trailing ``/`` or a hard link; an output whose folder does not exist or is not writable; a
file output that names a directory or an existing file that is not writable; a ``--write``
target that exists; and two outputs that name the same path.

:class:`Outputs` writes each output under a temporary name beside its target, a hidden
``.NAME.partial-XXXXXXXX.SUFFIX`` file, or for ``--write`` a hidden
``.NAME.partial-XXXXXXXX/`` folder holding the bag ``NAME/`` (so the files inside it are
named as they will be), and renames them to their final names only when every output is
complete (:meth:`Outputs.commit`). After an error or Ctrl-C, :meth:`Outputs.discard` deletes
them: nothing is ever left under a final name that was not finished. An existing file that is
not a regular file (``/dev/null``, a named pipe) is written directly, as standard output is.

A dataset (``--parquet DIR --partition topic``, :func:`check_dataset`) is a directory that
may exist and may hold other bags' files: one bag's files ``DIR/topic=.../NAME.parquet`` are
written under a hidden ``.DIR.partial-XXXXXXXX/`` folder beside it (with the same relative
names) and moved into ``DIR`` on commit, replacing that bag's files of an earlier run.
"""

import os
from pathlib import Path
import secrets
import shutil
import signal
import stat
import threading


class OutputError(Exception):
    """An output path that is refused (exit 2, before the bag is read)."""


def _real(path):
    return os.path.realpath(os.fspath(path))


def _inside(path, folder):
    return path == folder or path.startswith(folder.rstrip(os.sep) + os.sep)


def _input_files(bag):
    """Return the (st_dev, st_ino) of the input's files (to catch hard links)."""
    identities = set()
    try:
        entries = os.scandir(bag) if os.path.isdir(bag) else None
    except OSError:
        return identities
    if entries is None:
        try:
            info = os.stat(bag)
            identities.add((info.st_dev, info.st_ino))
        except OSError:
            pass
        return identities
    with entries:
        for entry in entries:
            try:
                info = entry.stat()
            except OSError:
                continue
            identities.add((info.st_dev, info.st_ino))
    return identities


def _refuse_the_bag(where, real, bag):
    """Raise OutputError when the real path ``real`` is the input ``bag`` or inside it."""
    source = _real(bag)
    if real == source:
        raise OutputError(f'{where} is the input bag {bag}; an output never replaces the '
                          'recording')
    if os.path.isdir(source) and _inside(real, source):
        raise OutputError(f'{where} is inside the input bag {bag}; outputs never go into '
                          'the recording')
    folder = os.path.dirname(source)
    if not os.path.isdir(source) and os.path.isfile(os.path.join(folder, 'metadata.yaml')) and (
            _inside(real, folder)):
        raise OutputError(f'{where} is inside the rosbag2 directory {folder} of the input '
                          f'{bag}; outputs never go into the recording')
    return source


def check(option, path, bag, directory=False):
    """
    Return the real path ``option`` (e.g. ``--csv``) may write ``path`` to; OutputError if not.

    ``directory``: the output is a new directory (``--write``), which must not exist.
    """
    text = os.fspath(path)
    if not text:
        raise OutputError(f'{option}: an empty file name')
    where = f'{option} {text}'
    real = _real(text)
    source = _refuse_the_bag(where, real, bag)
    try:
        info = os.stat(real)
    except OSError:
        info = None
    if info is not None and (info.st_dev, info.st_ino) in _input_files(source):
        raise OutputError(f'{where} is a file of the input bag {bag} (a hard link); an '
                          'output never replaces the recording')
    if directory:
        if os.path.lexists(text) or os.path.lexists(real):
            raise OutputError(f'{where} exists already; --write makes a new bag and never '
                              'overwrites')
    else:
        if text.endswith(os.sep) or text.endswith('/.') or text in ('.', '..'):
            raise OutputError(f'{where}: a file name is needed, not a folder')
        if info is not None and stat.S_ISDIR(info.st_mode):
            raise OutputError(f'{where} is a directory; give a file name')
        if info is not None and not os.access(real, os.W_OK):
            raise OutputError(f'{where} exists and is not writable')
    return _in_writable_folder(where, real)


def _in_writable_folder(where, real):
    """Return ``real`` if its folder exists and is writable; OutputError naming ``where``."""
    folder = os.path.dirname(real)
    if not os.path.isdir(folder):
        raise OutputError(f'{where}: no such folder {folder}')
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f'{where}: the folder {folder} is not writable')
    return real


def check_dataset(option, path, bag):
    """
    Return the real path of the dataset directory ``path`` (``--parquet DIR --partition``).

    It may exist (a directory, writable) or not (made on commit); its parent folder, which
    holds the temporary folder, must be writable. OutputError if not, or inside the bag.
    """
    text = os.fspath(path)
    if not text:
        raise OutputError(f'{option}: an empty directory name')
    where = f'{option} {text}'
    real = _real(text)
    _refuse_the_bag(where, real, bag)
    if os.path.lexists(real) and not os.path.isdir(real):
        raise OutputError(f'{where} is not a directory; --partition writes a directory')
    if os.path.isdir(real) and not os.access(real, os.W_OK | os.X_OK):
        raise OutputError(f'{where} is not writable')
    return _in_writable_folder(where, real)


def check_dataset_file(option, path, bag):
    """Raise OutputError when the dataset file ``path`` is the bag, in it or one of its files."""
    where = f'{option} {os.fspath(path)}'
    real = _real(path)
    source = _refuse_the_bag(where, real, bag)
    try:
        info = os.stat(real)
    except OSError:
        return
    if (info.st_dev, info.st_ino) in _input_files(source):
        raise OutputError(f'{where} is a file of the input bag {bag} (a hard link); an '
                          'output never replaces the recording')


def check_distinct(named):
    """Raise OutputError when two of ``{option: real path}`` name the same or nested paths."""
    items = [(option, real) for option, real in named.items() if real is not None]
    for i, (first, a) in enumerate(items):
        for second, b in items[i + 1:]:
            if _inside(a, b) or _inside(b, a):
                raise OutputError(f'{first} and {second} name the same path {a}')


class HeldInterrupts:
    """Ctrl-C ignored while temporary files are renamed or deleted (main thread only)."""

    def __enter__(self):
        self.old = None
        if threading.current_thread() is threading.main_thread():
            self.old = signal.signal(signal.SIGINT, signal.SIG_IGN)
        return self

    def __exit__(self, *exc_info):
        if self.old is not None:
            signal.signal(signal.SIGINT, self.old)
        return False


class Outputs:
    """The outputs of one run under their temporary names; :meth:`commit` or :meth:`discard`."""

    def __init__(self):
        self.pending = []  # (temporary path, final path, kind: file, directory or a file name)

    def _name(self, final, directory):
        final = Path(final)
        suffix = '' if directory else final.suffix
        stem = final.name if directory else final.name[:len(final.name) - len(suffix)]
        return final.with_name(f'.{stem}.partial-{secrets.token_hex(4)}{suffix}')

    def file(self, final):
        """
        Return the path to write the file ``final`` at, created empty.

        It is a temporary name, or ``final`` itself when that exists and is not a regular file
        (a device or a pipe, which cannot be replaced).
        """
        try:
            info = os.stat(final)
        except OSError:
            info = None
        if info is not None and not stat.S_ISREG(info.st_mode):
            return Path(final)
        while True:
            temporary = self._name(final, False)
            try:
                os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            except FileExistsError:
                continue
            except OSError as exc:
                raise OutputError(f'cannot write {temporary}: {exc.strerror}') from None
            self.pending.append((temporary, Path(final), _FILE))
            return temporary

    def _holder(self, final):
        while True:
            holder = self._name(final, True)
            try:
                os.mkdir(holder, 0o700)
            except FileExistsError:
                continue
            except OSError as exc:
                raise OutputError(f'cannot write {holder}: {exc.strerror}') from None
            return holder

    def directory(self, final):
        """Return the path of the new directory to make for ``final`` (not yet existing)."""
        inner = self._holder(final) / Path(final).name
        self.pending.append((inner, Path(final), _DIRECTORY))
        return inner

    def dataset(self, final, name):
        """
        Return the temporary folder of this run's files named ``name`` in the dataset ``final``.

        Files written at ``FOLDER/PART/name`` are moved to ``final/PART/name`` on commit; the
        files ``final/*/name`` of an earlier run that this one did not write are deleted then.
        """
        holder = self._holder(final)
        self.pending.append((holder, Path(final), name))
        return holder

    def commit(self):
        """Rename every output to its final name (outputs written in place stay as they are)."""
        with HeldInterrupts():
            pending, self.pending = self.pending, []
            for number, (temporary, final, kind) in enumerate(pending):
                try:
                    if kind is _DIRECTORY:
                        os.rename(temporary, final)  # refuses an existing non-empty directory
                        os.rmdir(temporary.parent)
                    elif kind is not _FILE:
                        _merge(temporary, final, kind)
                    elif temporary != final:
                        os.replace(temporary, final)
                except OSError as exc:
                    self.pending = pending[number:]
                    self.discard()
                    raise OutputError(f'cannot rename {temporary} to {final}: '
                                      f'{exc.strerror}') from None

    def discard(self):
        """Delete every output that is not committed."""
        with HeldInterrupts():
            pending, self.pending = self.pending, []
            for temporary, final, kind in pending:
                if kind is _DIRECTORY:
                    shutil.rmtree(temporary.parent, ignore_errors=True)
                elif kind is not _FILE:
                    shutil.rmtree(temporary, ignore_errors=True)
                elif temporary != final:
                    try:
                        os.unlink(temporary)
                    except OSError:
                        pass  # already gone


_FILE = object()  # the kinds of pending outputs; a dataset's kind is its files' name
_DIRECTORY = object()


def _merge(holder, final, name):
    """Move ``holder/PART/name`` to ``final/PART/name``; delete the other ``final/*/name``."""
    os.makedirs(final, exist_ok=True)
    written = set()
    for part in sorted(os.listdir(holder)):
        os.makedirs(final / part, exist_ok=True)
        os.replace(holder / part / name, final / part / name)
        os.rmdir(holder / part)
        written.add(part)
    for part in sorted(os.listdir(final)):
        old = final / part / name
        if part not in written and not part.startswith('.') and os.path.isfile(old):
            os.unlink(old)  # this bag's file of an earlier run, for a part not written now
            try:
                os.rmdir(final / part)
            except OSError:
                pass  # other bags' files are there
    os.rmdir(holder)
