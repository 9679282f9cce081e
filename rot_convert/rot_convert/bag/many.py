"""
Several bags in one call: one output per bag in a directory, converted in parallel processes.

``rot-convert bag A B C --parquet out/`` (or a folder that holds bags, ``fleet/``) converts
each bag on its own, exactly as ``rot-convert bag A --parquet out/A.parquet`` would: the same
checks, the same atomic outputs (every output path is checked against every input bag before
any is read), the same exit code per bag. ``--csv``, ``--json`` and ``--parquet`` name a
directory (made when it does not exist); bag ``NAME`` (``NAME/``, ``NAME.mcap``, ``NAME.bag``)
goes to ``DIR/NAME.csv``, ``DIR/NAME.jsonl`` or ``DIR/NAME.parquet``. Every Parquet file has
the ``bag`` column, so the directory reads as one table (``pandas.read_parquet(DIR)``,
DuckDB's ``read_parquet('DIR/*.parquet')``). With ``--partition topic`` the directory is one
Hive dataset that every bag adds its files to, ``DIR/topic=.../NAME.parquet``
(:class:`rot_convert.bag.parquet.ParquetDataset`), each bag's files moved in when it is done.

Bags are converted ``--jobs`` at a time (default: the number of cores) in the standard
library's process pool (:class:`concurrent.futures.ProcessPoolExecutor`); beyond one machine,
map :func:`rot_convert.bag.convert_bag` with an engine such as Dask (docs/cli.md). A bag that
fails is named on stderr with its reason; the others are still converted, and the exit code is
then :data:`~rot_convert.bag.EXIT_SOME_FAILED` (4).

A folder of bags is a directory without ``metadata.yaml`` that holds at least one rosbag2
directory (a folder with ``metadata.yaml``) or ROS 1 ``.bag`` file; its bags are those, and its
``.mcap`` and ``.db3`` files, in name order. (A directory holding only ``.mcap`` files is one
recording that was not closed, as for a single bag.)
"""

import copy
import io
import os
from pathlib import Path
import signal
import time

from rot_convert.bag import outputs
from rot_convert.bag.collector import collect_less
from rot_convert.bag.source import BagError
from rot_convert.commands.toolkit import EXIT_BAD_INPUT, EXIT_DAMAGED, EXIT_INTERRUPTED

#: Several bags, some of which failed (each named on stderr; the others are written).
EXIT_SOME_FAILED = 4

#: Suffix of the file each table option writes per bag.
SUFFIXES = {'csv': '.csv', 'json': '.jsonl', 'parquet': '.parquet'}
_BAG_FILES = ('.mcap', '.db3', '.bag')


def _is_folder_of_bags(path):
    try:  # an unreadable path is not a folder of bags: opening it as a bag says why
        if not path.is_dir() or (path / 'metadata.yaml').exists():
            return False
        return any(_is_bag_entry(e, ('.bag',)) for e in path.iterdir())
    except OSError:
        return False


def _is_bag_entry(entry, suffixes=_BAG_FILES):
    """Return whether ``entry`` of a folder is a bag (an unreadable folder counts: named later)."""
    try:
        if entry.is_dir():
            return (entry / 'metadata.yaml').is_file()
        return entry.is_file() and entry.suffix in suffixes
    except PermissionError:
        return True


def expand(paths):
    """Return the bags of ``paths``: each path, or the bags of a folder of bags, in order."""
    bags = []
    for text in paths:
        path = Path(text)
        if _is_folder_of_bags(path):
            bags.extend(str(e) for e in sorted(path.iterdir()) if _is_bag_entry(e))
        else:
            bags.append(text)
    return list(dict.fromkeys(bags))


def bag_name(bag):
    """Return the output name of ``bag``: its folder's name, or its file name without suffix."""
    path = Path(os.fspath(bag).rstrip('/') or '/')
    return path.stem if path.suffix in _BAG_FILES else path.name


def _targets(args, bags):
    """Check every output before any bag is read; return {bag: {option: file}} (BagError)."""
    for option, value in (('--plot', args.plot), ('--write', args.write), ('--tum', args.tum)):
        if value is not None:
            raise BagError(f'{option} takes one bag; {len(bags)} bags were given (convert them '
                           'one by one, or use --csv, --json or --parquet DIR)')
    folders = {kind: getattr(args, kind) for kind in SUFFIXES if getattr(args, kind) is not None}
    if not folders or '-' in folders.values():
        raise BagError(f'{len(bags)} bags: name an output directory with --csv DIR, --json DIR '
                       'or --parquet DIR (one output per bag); standard output takes one bag')
    names = {}
    for bag in bags:
        name = bag_name(bag)
        if name in names:
            raise BagError(f'two bags would write the same outputs {name}.*: {names[name]} and '
                           f'{bag}; convert them in separate calls')
        names[name] = bag
    for kind, folder in folders.items():
        option = f'--{kind}'
        if not os.path.isdir(folder):
            for bag in bags:  # the new folder must not land in any bag
                outputs.check(option, folder, bag, directory=True)
            try:
                os.mkdir(folder)
            except OSError as exc:
                raise BagError(f'{option} {folder}: cannot make the directory: '
                               f'{exc.strerror}') from None
    if args.partition is not None and 'parquet' in folders:
        for bag in bags:  # each bag checks its own files in it (command._Run._dataset)
            outputs.check_dataset('--parquet', folders['parquet'], bag)
    targets = {}
    for name, bag in names.items():
        mine = targets[bag] = {}
        for kind, folder in folders.items():
            if kind == 'parquet' and args.partition is not None:
                mine[kind] = folder  # the dataset, which every bag adds its files to
                continue
            path = os.path.join(folder, name + SUFFIXES[kind])
            for other in bags:  # outside every input bag, and never one of its files
                outputs.check(f'--{kind}', path, other)
            mine[kind] = path
    return targets


#: In a pool's worker: the pool's stop event, set by the parent at Ctrl-C (see _worker_start).
_stop = None


def _worker_start(stop):
    """
    Each worker ignores Ctrl-C between bags; during one, it stops that bag (see _convert).

    ``stop``: set by the parent at Ctrl-C, so that a bag the pool had already queued is not
    started (its future can no longer be cancelled).
    """
    global _stop
    _stop = stop
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    collect_less()  # for the worker's whole life


def _convert(convert_one, interrupt, args, bag, files):
    """
    Convert one bag (in a worker): return ``(bag, exit code, stderr text, messages)``.

    ``convert_one(args, out, err, stats)`` and the SIGINT handler ``interrupt`` are the
    command's (:mod:`rot_convert.bag.command`, passed in: this module does not import it).
    """
    mine = copy.copy(args)
    mine.bag = bag
    mine.bags = [bag]
    for kind, path in files.items():
        setattr(mine, kind, path)
    err = io.StringIO()
    stats = {}
    previous = signal.getsignal(signal.SIGINT)
    try:
        # The handler first, then the event: a Ctrl-C is either seen here or stops the bag.
        signal.signal(signal.SIGINT, interrupt)
        if _stop is not None and _stop.is_set():
            interrupt(signal.SIGINT, None)  # as the signal would: ignores the next, raises
        code = convert_one(mine, io.StringIO(), err, stats)
    except KeyboardInterrupt:  # before its bag was opened
        err.write('rot-convert bag: interrupted (Ctrl-C) before reading; nothing written\n')
        code = EXIT_INTERRUPTED
    except Exception as exc:  # noqa: BLE001 - one bag's failure never stops the others
        err.write(f'rot-convert bag: cannot convert: {type(exc).__name__}: {exc}\n')
        code = EXIT_BAD_INPUT
    finally:
        signal.signal(signal.SIGINT, previous)
    return bag, code, err.getvalue(), stats.get('messages', 0)


def run_many(args, bags, err, convert_one, interrupt):
    """
    Convert ``bags`` (more than one, or a folder's) into one output each; return the code.

    ``convert_one`` and ``interrupt``: see :func:`_convert`.
    """
    targets = _targets(args, bags)
    jobs = min(args.jobs or os.cpu_count() or 1, len(bags))
    progress = err.isatty() and not args.quiet
    started = time.monotonic()
    results = {}
    messages = 0

    def report(result):
        nonlocal messages
        bag, code, text, count = result
        results[bag] = code
        messages += count
        if progress:
            rate = messages / max(time.monotonic() - started, 1e-9)
            err.write(f'\r\033[Krot-convert bag: {len(results)}/{len(bags)} bags, '
                      f'{messages:,} messages, {rate:,.0f} msg/s ')
        for line in text.splitlines():
            if progress:
                err.write('\n')
            if bag not in line:
                line = line.replace('rot-convert bag: ', f'rot-convert bag: {bag}: ', 1)
            err.write(line)
            if not progress:
                err.write('\n')
        err.flush()

    interrupted = False
    try:
        if jobs == 1:
            for bag in bags:
                result = _convert(convert_one, interrupt, args, bag, targets[bag])
                report(result)
                if result[1] == EXIT_INTERRUPTED:  # Ctrl-C stopped it: no other bag starts
                    interrupted = True
                    break
        else:
            from concurrent.futures import as_completed, ProcessPoolExecutor  # only for a pool
            import multiprocessing
            # spawn: no fork of a parent that may hold threads, and the workers get the
            # parent's sys.path (forkserver's do not in Python 3.11).
            context = multiprocessing.get_context('spawn')
            stop = context.Event()
            with ProcessPoolExecutor(jobs, mp_context=context, initializer=_worker_start,
                                     initargs=(stop,)) as pool:
                futures = [pool.submit(_convert, convert_one, interrupt, args, bag, targets[bag])
                           for bag in bags]
                try:
                    for future in as_completed(futures):
                        report(future.result())
                except KeyboardInterrupt:  # a terminal's Ctrl-C reaches the workers too
                    interrupted = True
                    stop.set()  # then the signal: see _convert
                    for future in futures:
                        future.cancel()
                    for worker in multiprocessing.active_children():  # SIGINT to the parent
                        try:  # alone (kill -INT) stops the bags in progress too
                            os.kill(worker.pid, signal.SIGINT)
                        except OSError:
                            pass  # already gone
                    for future in futures:  # what the running ones say (where they stopped)
                        if not future.cancelled() and future.result() is not None and (
                                future.result()[0] not in results):
                            report(future.result())
    except KeyboardInterrupt:
        interrupted = True
    if progress:
        err.write('\n')
    stopped = [bag for bag in bags if results.get(bag, EXIT_INTERRUPTED) ==
               EXIT_INTERRUPTED]
    failed = [bag for bag in bags if bag not in stopped and
              results.get(bag) not in (0, EXIT_DAMAGED)]
    damaged = [bag for bag in bags if results.get(bag) == EXIT_DAMAGED]
    done = len(bags) - len(failed) - len(stopped)
    elapsed = time.monotonic() - started
    err.write(f'rot-convert bag: {done} of {len(bags)} bags converted ({messages:,} messages in '
              f'{elapsed:.1f} s, {jobs} process{"es" if jobs > 1 else ""})'
              + (f'; failed: {", ".join(failed)}' if failed else '')
              + (f'; interrupted, nothing written: {", ".join(stopped)}' if stopped else '')
              + (f'; damaged, converted up to the damage: {", ".join(damaged)}' if damaged
                 else '') + '\n')
    if interrupted:
        return EXIT_INTERRUPTED
    if failed:
        return EXIT_SOME_FAILED
    return EXIT_DAMAGED if damaged else 0
