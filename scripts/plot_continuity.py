#!/usr/bin/env python3
"""
Draw docs/continuity.png: the same orientation trace with and without rot_convert's continuous().

The trace is a vehicle that turns two and a half times and pitches up through 90 degrees and
back (a path that crosses gimbal lock), sampled at 100 Hz; its quaternions are given the random
signs a sensor may publish. The figure shows, for that one trace, yaw and pitch as
``convert()`` gives them (principal ranges: wraps at +-180 degrees, the second Euler solution
after the lock) and as ``continuous()`` gives them, and the quaternion's w before and after.

Usage: scripts/plot_continuity.py [--output docs/continuity.png]. Deterministic (seeded); needs
matplotlib (requirements/test.txt), no display (Agg).

"""

import argparse
import pathlib
import sys

from matplotlib.figure import Figure
import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / 'rot_convert'))  # the source tree, ahead of any installed copy

from rot_convert import continuous, convert  # noqa: E402 (after the path set-up)


def trace():
    """Return time (s), smooth roll-pitch-yaw (degrees, sxyz) and signed-at-random quaternions."""
    time = np.linspace(0.0, 20.0, 2001)
    yaw = -60.0 + 45.0 * time + 20.0 * np.sin(0.9 * time)  # 2.5 turns with a wiggle
    pitch = 100.0 * np.exp(-((time - 12.0) / 2.5) ** 2)  # up to 100 degrees and back
    roll = 8.0 * np.sin(1.7 * time)
    smooth = np.column_stack([roll, pitch, yaw])
    quats = convert(smooth, 'euler', 'quaternion', degrees=True)
    signs = np.where(np.random.default_rng(15).random(len(time)) < 0.5, -1.0, 1.0)
    return time, smooth, quats * signs[:, None]


def draw(path):
    """Draw the figure into ``path`` (the format follows the suffix)."""
    time, smooth, quats = trace()
    plain = convert(quats, 'quaternion', 'euler', degrees=True)
    smooth_out = continuous(plain, 'euler', degrees=True)
    quats_out = continuous(quats, 'quaternion')
    fig = Figure(figsize=(9.0, 7.0), dpi=100, layout='constrained')
    axes = fig.subplots(3, 1, sharex=True)
    panels = [
        (axes[0], 2, 'yaw (deg)', 'convert(): wraps at +-180 and jumps at the lock'),
        (axes[1], 1, 'pitch (deg)', 'convert(): folds back at 90 (the second solution)'),
    ]
    for ax, column, label, plain_label in panels:
        ax.plot(time, plain[:, column], color='tab:red', lw=1.0, label=plain_label)
        ax.plot(time, smooth_out[:, column], color='tab:blue', lw=1.6,
                label='continuous(): nearest the previous sample')
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc='upper left', fontsize=8)
    axes[2].plot(time, quats[:, 3], '.', color='tab:red', ms=1.5,
                 label='quaternion w as published (random sign)')
    axes[2].plot(time, quats_out[:, 3], color='tab:blue', lw=1.6,
                 label='continuous(): dot(q_i, q_i-1) >= 0')
    axes[2].set_ylabel('quaternion w')
    axes[2].set_xlabel('time (s)')
    axes[2].grid(True, alpha=0.3)
    axes[2].legend(loc='lower left', fontsize=8)
    fig.suptitle('One orientation trace (roll, pitch, yaw in sxyz), with and without continuous()')
    fig.savefig(path)


def main(argv=None):
    """Parse the command line and draw the figure; return 0."""
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--output', type=pathlib.Path, default=REPO / 'docs' / 'continuity.png',
                        help='image file to write (.png or .svg; default docs/continuity.png)')
    args = parser.parse_args(argv)
    draw(args.output)
    print(args.output)
    return 0


if __name__ == '__main__':
    sys.exit(main())
