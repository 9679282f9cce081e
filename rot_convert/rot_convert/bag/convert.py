"""
:func:`convert_bag`: one bag to a pyarrow Table, as a library call (no global state).

It does what ``rot-convert bag BAG --parquet FILE`` does, with the same options as keyword
arguments, and returns the rows (the columns of :mod:`rot_convert.bag.parquet`) instead of
writing them. Every call opens its own bag and keeps its own state, so any engine can map it
over files, in threads, processes or on a cluster::

    from dask.distributed import Client
    from rot_convert.bag import convert_bag
    client = Client()                        # or Client('scheduler:8786')
    tables = client.gather(client.map(convert_bag, paths, degrees=True))

The table is held in memory (about 100 bytes a row); for a bag too large for that, write
Parquet with the command (``--parquet``), which streams.
"""

import argparse
import io

from rot_convert import parse_convention
from rot_convert.bag.blocks import value_names
from rot_convert.bag.command import _run, _StopError, EXIT_DAMAGED
from rot_convert.bag.parquet import ArrowTable
from rot_convert.bag.source import BagError, CorruptBagError
from rot_convert.bag.window import TimeBound


def convert_bag(path, *, topics=None, field=None, frames=None, to='euler', convention=None,
                degrees=False, continuous=False, start=None, end=None, with_position=False,
                damaged='raise'):
    """
    Convert the orientations of the bag at ``path``; return a ``pyarrow.Table``.

    Keyword arguments as the command's options: ``topics`` (names or globs), ``field``,
    ``frames`` (``['odom:base_link', ...]``), ``to``, ``convention`` (``--to-convention``),
    ``degrees``, ``continuous``, ``start``/``end`` (text as ``--start``: ``'+10s'``, epoch
    seconds, an ISO time), ``with_position``. Raises :class:`~rot_convert.bag.source.BagError`
    (not a bag, no such topic, ...) and :class:`rot_convert.ConversionError` (a bad option);
    for a damaged bag :class:`~rot_convert.bag.source.CorruptBagError`, or with
    ``damaged='keep'`` the rows read before the damage.
    """
    if damaged not in ('raise', 'keep'):
        raise ValueError(f"damaged: 'raise' or 'keep', not {damaged!r}")
    args = argparse.Namespace(
        bag=str(path), bags=[str(path)], topic=list(topics) if topics else None, field=field,
        frames=list(frames) if frames else None, to=to, to_convention=convention,
        degrees=degrees, continuous=continuous, with_position=with_position,
        start=None if start is None else TimeBound(str(start)),
        end=None if end is None else TimeBound(str(end)),
        csv=None, json=None, parquet=None, partition=None, tum=None, plot=None, write=None,
        outputs='quaternion,euler,rodrigues,rotation_vector', precision=None, quiet=True,
        jobs=None, info=False)
    euler = to == 'euler'
    names = value_names(to, parse_convention(convention).name if euler else None, degrees)
    table = ArrowTable(path, names, euler, with_position)
    err = io.StringIO()
    try:
        code = _run(args, io.StringIO(), err, table=table)
    except _StopError as exc:  # stopped part-way (e.g. a --topic that clashes): no table
        raise BagError(str(exc)) from None
    if code == EXIT_DAMAGED and damaged == 'raise':
        raise CorruptBagError(err.getvalue().strip().replace('rot-convert bag: ', ''))
    return table.table()
