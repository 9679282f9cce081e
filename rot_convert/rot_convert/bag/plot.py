"""
Plot the converted values over time.

One panel per topic (a row of subplots, one per value: roll, pitch, yaw, ...), one line per
series in it (:attr:`rot_convert.bag.blocks.Row.series`: each transform of a /tf is its own
line, wherever it sits in its messages), each series of a panel in its own colour, gimbal-lock
samples marked with red crosses. The title sits above the panels and each panel's legend to the
right of it, so no legend covers the title or the data.

Memory is bounded whatever the bag's length: each series keeps at most about
:data:`MAX_POINTS` points per value. Past that, consecutive samples are grouped into buckets and
each bucket keeps its minimum and maximum (in time order), so the extremes and the envelope of
the curve are drawn as they are; the bucket size doubles as the series grows. Gimbal-lock
marks are thinned to at most :data:`MAX_LOCK_MARKS` per series the same way (every other one).

matplotlib is imported only when a plot is asked for, with the Agg backend (no display needed).
The file type follows the name: ``.png`` (raster, 100 dpi) or ``.svg``. The figure is
:data:`WIDTH_INCHES` + :data:`LEGEND_INCHES` wide and :data:`ROW_INCHES` per topic plus
:data:`EXTRA_INCHES` high, so a PNG of one topic is 1250 x 350 pixels. Invalid samples leave a
gap in their line.
"""

import numpy as np

#: Width of the subplots, inches.
WIDTH_INCHES = 10.0
#: Width of the legend column right of the panels, inches.
LEGEND_INCHES = 2.5
#: Height of one topic's panel, inches.
ROW_INCHES = 2.5
#: Height for the title and the time axis, inches.
EXTRA_INCHES = 1.0
#: Dots per inch of a PNG.
DPI = 100
#: At most this many series of a panel get a legend entry (then "+ N more").
LEGEND_ENTRIES = 12
#: File types accepted by --plot.
SUFFIXES = ('.png', '.svg')
#: Points kept per series and value before buckets are merged (about 2 per pixel column).
MAX_POINTS = 4000
#: Gimbal-lock marks kept per series.
MAX_LOCK_MARKS = 2000


def min_max_buckets(times, values, size):
    """
    Reduce rows of (n, k) ``times`` and ``values`` to buckets of ``size`` consecutive rows.

    Return ``(times, values, rest)``: per full bucket and column the first minimum and the first
    maximum in time order (2 rows per bucket, (2 * buckets, k) arrays; a bucket of NaN stays
    NaN, a gap), and ``rest``, the number of trailing rows that fill no bucket (not included).
    """
    count, width = values.shape
    buckets = count // size
    rest = count - buckets * size
    t = times[:buckets * size].reshape(buckets, size, width)
    v = values[:buckets * size].reshape(buckets, size, width)
    nan = np.isnan(v)
    low = np.where(nan, np.inf, v).argmin(axis=1)
    high = np.where(nan, -np.inf, v).argmax(axis=1)
    order = np.stack([np.minimum(low, high), np.maximum(low, high)], axis=1)  # (b, 2, k)
    picked_t = np.take_along_axis(t, order, axis=1).reshape(2 * buckets, width)
    picked_v = np.take_along_axis(v, order, axis=1).reshape(2 * buckets, width)
    return picked_t, picked_v, rest


class _Series:
    """One series' points: kept buckets, the raw rows of an unfinished bucket, lock marks."""

    def __init__(self, width):
        self.width = width
        self.size = 1  # raw rows per bucket; 1: every row kept as it is
        self.t = np.empty((0, width))
        self.v = np.empty((0, width))
        self.raw_t = np.empty((0, width))
        self.raw_v = np.empty((0, width))
        self.lock_t = np.empty(0)
        self.lock_v = np.empty((0, width))

    def add(self, times, values, locks):
        times = np.repeat(times[:, None], self.width, axis=1)
        if self.size == 1:
            self.t = np.concatenate([self.t, times])
            self.v = np.concatenate([self.v, values])
        else:
            raw_t = np.concatenate([self.raw_t, times])
            raw_v = np.concatenate([self.raw_v, values])
            t, v, rest = min_max_buckets(raw_t, raw_v, self.size)
            self.t = np.concatenate([self.t, t])
            self.v = np.concatenate([self.v, v])
            self.raw_t, self.raw_v = raw_t[len(raw_t) - rest:], raw_v[len(raw_v) - rest:]
        while len(self.t) > MAX_POINTS:
            # Merge: 4 points (2 buckets, or 4 raw rows) into one bucket's min and max.
            t, v, rest = min_max_buckets(self.t, self.v, 4)
            self.t = np.concatenate([t, self.t[len(self.t) - rest:]])
            self.v = np.concatenate([v, self.v[len(self.v) - rest:]])
            self.size = 4 if self.size == 1 else 2 * self.size
        if locks is not None and locks.any():
            self.lock_t = np.concatenate([self.lock_t, times[locks, 0]])
            self.lock_v = np.concatenate([self.lock_v, values[locks]])
            while len(self.lock_t) > MAX_LOCK_MARKS:
                self.lock_t, self.lock_v = self.lock_t[::2], self.lock_v[::2]

    def points(self):
        """Return (times (n, k), values (n, k)) to draw, in time order."""
        return (np.concatenate([self.t, self.raw_t]), np.concatenate([self.v, self.raw_v]))


def distinct_colours(count):
    """Return ``count`` distinct RGBA colours (tab10 up to 10, tab20 up to 20, else hsv)."""
    from matplotlib import colormaps

    if count <= 10:
        return [colormaps['tab10'](i) for i in range(count)]
    if count <= 20:
        return [colormaps['tab20'](i) for i in range(count)]
    return [colormaps['hsv'](i / count) for i in range(count)]


def series_label(key):
    """Return a legend text for a series key: ``odom -> base_link``, ``imu_link orientation``."""
    _, frame, child, field = key
    if child is not None:
        return f'{frame} -> {child}'
    return f'{frame} {field}' if frame else field


class PlotData:
    """Collects the series to plot, block by block, in bounded memory (see the module)."""

    def __init__(self, names):
        self.names = list(names)
        self.series = {}
        self.start_ns = None

    def add(self, meta, values, locks):
        """Add one converted block: its :class:`~rot_convert.bag.blocks.Row` list and values."""
        if not meta:
            return
        receive = np.fromiter((row.receive_ns for row in meta), dtype=np.int64, count=len(meta))
        if self.start_ns is None:
            self.start_ns = int(receive.min())
        times = (receive - self.start_ns) * 1e-9
        index = {}
        for i, row in enumerate(meta):
            index.setdefault(row.series, []).append(i)
        for key, rows in index.items():
            rows = np.array(rows)
            series = self.series.get(key)
            if series is None:
                series = self.series[key] = _Series(len(self.names))
            series.add(times[rows], values[rows], None if locks is None else locks[rows])

    def topics(self):
        """Return {topic: [(series key, series), ...]} in order of first appearance."""
        found = {}
        for key, series in self.series.items():
            found.setdefault(key[0], []).append((key, series))
        return found

    def draw(self, title):
        """Return the matplotlib figure (Agg backend)."""
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot

        topics = self.topics() or {'(no orientation)': []}
        rows, columns = len(topics), len(self.names)
        height = ROW_INCHES * rows + EXTRA_INCHES
        width = WIDTH_INCHES + LEGEND_INCHES
        figure, axes = pyplot.subplots(rows, columns, sharex=True, squeeze=False,
                                       figsize=(width, height), dpi=DPI)
        for row, (topic, entries) in enumerate(topics.items()):
            colours = distinct_colours(len(entries))
            marked = False
            for number, (key, series) in enumerate(entries):
                t, v = series.points()
                label = series_label(key) if number < LEGEND_ENTRIES else None
                for column, ax in enumerate(axes[row]):
                    ax.plot(t[:, column], v[:, column], linewidth=1.0, color=colours[number],
                            marker='.' if len(t) < 2 else None,  # one sample: a dot
                            label=label if column == 0 else None)
                    if len(series.lock_t):
                        ax.plot(series.lock_t, series.lock_v[:, column], 'x', color='red',
                                markersize=6,
                                label='gimbal lock' if column == 0 and not marked else None)
                marked = marked or bool(len(series.lock_t))
            handles, labels = axes[row][0].get_legend_handles_labels()
            if len(entries) > LEGEND_ENTRIES:
                handles.append(matplotlib.lines.Line2D([], [], linestyle=''))
                labels.append(f'+ {len(entries) - LEGEND_ENTRIES} more')
            if handles:
                axes[row][-1].legend(handles, labels, loc='upper left', fontsize='small',
                                     bbox_to_anchor=(1.03, 1.0), frameon=False,
                                     borderaxespad=0.0, title=topic,
                                     title_fontproperties={'size': 'small', 'weight': 'bold'})
            axes[row][0].set_title(topic, loc='left', fontsize='medium')
            for name, ax in zip(self.names, axes[row], strict=True):
                quantity, _, unit = name.rpartition('_')
                ax.set_ylabel(f'{quantity} [{unit}]' if unit in ('deg', 'rad') else name)
                ax.grid(True, alpha=0.3)
        for ax in axes[-1]:
            ax.set_xlabel('receive time since the first sample [s]')
        figure.suptitle(title, x=0.01, ha='left', y=1.0 - 0.1 / height, va='top')
        figure.subplots_adjust(left=0.85 / width, right=(WIDTH_INCHES - 0.1) / width,
                               top=1.0 - 0.55 / height, bottom=0.6 / height,
                               hspace=0.35, wspace=0.3)
        return figure

    def save(self, path, title):
        """Draw the figure and write it to ``path`` (.png or .svg)."""
        from matplotlib import pyplot

        figure = self.draw(title)
        figure.savefig(path, dpi=DPI)
        pyplot.close(figure)
