"""
The series state: continuity over time, one state per series, for the node, echo and bag.

A series is ``(topic, frame_id, child_frame_id, field)`` (:func:`series_key`): the orientations
of one field of one topic in one frame, e.g. ``/imu`` ``imu_link`` ``orientation``, or ``/tf``
``odom`` -> ``base_link`` wherever that transform sits in its TFMessage. Each series has its
own state (a :class:`rot_convert.ContinuityState`, or several) and starts afresh when its
stamp goes backwards (a bag of two runs, a re-initialised sensor); equal stamps continue, and a
message without a header (stamp None) never restarts it. A new frame is a new series, so two
sources with different frames on one topic are each continuous.

Stamps are integer nanoseconds since the epoch (:func:`rot_convert.orientations.reader.
stamp_ns`), so stamps a nanosecond apart are told apart.
"""

import re

#: Series a long-running :class:`SeriesState` keeps (the node, echo); beyond it, the oldest
#: series is forgotten (a topic whose frame_id changes with every message must not grow without
#: bound).
MAX_SERIES = 4096

_UNINDEXED = {}
_INDICES = re.compile(r'\[\d+\]')


def series_key(topic, frame_id, child_frame_id, field):
    """
    Return the series key of an orientation: ``(topic, frame_id, child_frame_id, field)``.

    A transform (a child_frame_id that is not None) is one series per (topic, parent, child)
    wherever it sits in its message: its field is given without indices
    (``transforms[].transform.rotation``). Other orientations keep the field with indices, so
    the poses of a PoseArray are one series per index.

    >>> series_key('/tf', 'odom', 'base_link', 'transforms[3].transform.rotation')
    ('/tf', 'odom', 'base_link', 'transforms[].transform.rotation')
    >>> series_key('/poses', 'map', None, 'poses[3].orientation')
    ('/poses', 'map', None, 'poses[3].orientation')
    """
    if child_frame_id is not None:
        label = _UNINDEXED.get(field)
        if label is None:
            label = _UNINDEXED[field] = _INDICES.sub('[]', field)
        field = label
    return (topic, frame_id, child_frame_id, field)


class SeriesState:
    """
    The states of many series: ``make(key)`` builds a series' state, which has ``reset()``.

    ``limit``: the number of series kept (None: every one, as the bag tool keeps them).

    :meth:`follow` is the whole rule for one orientation; the bag tool, which continues a block
    of rows per series in one call, uses :meth:`state` and :meth:`went_back` for the same rule.
    """

    __slots__ = ('_make', '_series', 'limit')

    def __init__(self, make, limit=MAX_SERIES):
        self._make = make
        self._series = {}  # key -> [state, last stamp or None]
        self.limit = limit

    def __len__(self):
        return len(self._series)

    def _entry(self, key):
        entry = self._series.get(key)
        if entry is None:
            if self.limit is not None and len(self._series) >= self.limit:
                del self._series[next(iter(self._series))]  # the oldest series
            entry = self._series[key] = [self._make(key), None]
        return entry

    def state(self, key):
        """Return the state of series ``key`` (a new one for a series not seen yet)."""
        return self._entry(key)[0]

    def went_back(self, key, stamp_ns):
        """Note ``stamp_ns`` (None: no stamp) of series ``key``; return whether it went back."""
        if stamp_ns is None:
            return False
        entry = self._entry(key)
        last, entry[1] = entry[1], stamp_ns
        return last is not None and stamp_ns < last

    def follow(self, key, stamp_ns):
        """Return the state of series ``key`` for an orientation stamped ``stamp_ns``."""
        entry = self._series.get(key) or self._entry(key)  # the node's per-message path
        if stamp_ns is not None:
            last, entry[1] = entry[1], stamp_ns
            if last is not None and stamp_ns < last:
                entry[0].reset()
        return entry[0]

    def reset(self):
        """Forget every series."""
        self._series.clear()
