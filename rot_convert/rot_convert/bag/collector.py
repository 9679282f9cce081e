"""
The cyclic garbage collector while bags are converted: it runs less often.

Used by the command (:mod:`rot_convert.bag.command`) and by each pool worker
(:mod:`rot_convert.bag.many`).
"""

import contextlib
import gc


#: Allocations between two young-generation collections while converting (CPython's: 700).
GC_THRESHOLD = (10_000, 20, 20)


def collect_less():
    """
    Run CPython's cyclic garbage collector less often from now on; return the old threshold.

    Reading keeps a block of rows (tuples of ints and strings) alive, so the collector, which
    counts allocations, ran about 4000 times per 1e6 Imu messages, and each full collection
    scanned every object of the imported modules: 1.3 s of 15 s CPU. With those objects frozen
    (:func:`gc.freeze`) and :data:`GC_THRESHOLD`, 0.3 s. The rows and messages are freed by
    reference counting; the collector only finds reference cycles, of which reading makes none.
    """
    threshold = gc.get_threshold()
    gc.freeze()
    gc.set_threshold(*GC_THRESHOLD)
    return threshold


@contextlib.contextmanager
def collecting_less():
    """:func:`collect_less` for the duration of a ``with`` block (a command run in process)."""
    threshold = collect_less()
    try:
        yield
    finally:
        gc.set_threshold(*threshold)
        gc.unfreeze()
