"""
Plot the converted values over time.

One subplot per value (roll, pitch, yaw, ...), one line per topic and field, gimbal-lock samples
marked with red crosses.

matplotlib is imported only when a plot is asked for, with the Agg backend (no display needed).
The file type follows the name: ``.png`` (raster, 100 dpi) or ``.svg``. The figure is
:data:`WIDTH_INCHES` wide and :data:`ROW_INCHES` per subplot plus :data:`EXTRA_INCHES` high,
so a PNG of an Euler plot is 1000 x 850 pixels. Invalid samples leave a gap in their line.
"""

import numpy as np

#: Figure width, inches (1000 px in a PNG).
WIDTH_INCHES = 10.0
#: Height of one subplot, inches.
ROW_INCHES = 2.5
#: Height for the title and the time axis, inches.
EXTRA_INCHES = 1.0
#: Dots per inch of a PNG.
DPI = 100
#: At most this many series get a legend entry.
LEGEND_ENTRIES = 12
#: File types accepted by --plot.
SUFFIXES = ('.png', '.svg')


class PlotData:
    """Collects the series to plot, block by block (kept in memory: a plot needs them all)."""

    def __init__(self, names):
        self.names = list(names)
        self.series = {}
        self.start_ns = None

    def add(self, keys, receive_ns, values, locks):
        """Add one converted block: per row its series key, receive time, values, lock flag."""
        if not keys:
            return
        if self.start_ns is None:
            self.start_ns = min(receive_ns)
        times = (np.array(receive_ns, dtype=np.int64) - self.start_ns) * 1e-9
        index = {}
        for i, key in enumerate(keys):
            index.setdefault(key, []).append(i)
        for key, rows in index.items():
            rows = np.array(rows)
            entry = self.series.setdefault(key, ([], [], []))
            entry[0].append(times[rows])
            entry[1].append(values[rows])
            entry[2].append(np.zeros(len(rows), bool) if locks is None else locks[rows])

    def save(self, path, title):
        """Draw the figure and write it to ``path`` (.png or .svg)."""
        import matplotlib
        matplotlib.use('Agg')
        from matplotlib import pyplot

        count = len(self.names)
        figure, axes = pyplot.subplots(
            count, 1, sharex=True, squeeze=False,
            figsize=(WIDTH_INCHES, ROW_INCHES * count + EXTRA_INCHES), dpi=DPI)
        axes = axes[:, 0]
        marked = False
        for number, (key, (times, values, locks)) in enumerate(self.series.items()):
            t = np.concatenate(times)
            v = np.concatenate(values)
            lock = np.concatenate(locks)
            label = ' '.join(key) if number < LEGEND_ENTRIES else None
            for column, ax in enumerate(axes):
                ax.plot(t, v[:, column], linewidth=1.0, label=label)
                if lock.any():
                    ax.plot(t[lock], v[lock, column], 'x', color='red', markersize=6,
                            label=None if marked or column else 'gimbal lock')
            marked = marked or bool(lock.any())
        for name, ax in zip(self.names, axes, strict=True):
            quantity, _, unit = name.rpartition('_')
            if unit in ('deg', 'rad'):
                ax.set_ylabel(f'{quantity} [{unit}]')
            else:
                ax.set_ylabel(name)
            ax.grid(True, alpha=0.3)
        axes[0].set_title(title, loc='left')
        if self.series:  # above the first subplot, right of the title: it hides no data
            entries = min(len(self.series), LEGEND_ENTRIES) + int(marked)
            axes[0].legend(loc='lower right', bbox_to_anchor=(1.0, 1.0), fontsize='small',
                           ncol=min(entries, 3), frameon=False, borderaxespad=0.2)
        axes[-1].set_xlabel('bag receive time since the first sample [s]')
        figure.subplots_adjust(left=0.09, right=0.98, top=0.95, bottom=0.08, hspace=0.15)
        figure.savefig(path, dpi=DPI)
        pyplot.close(figure)
