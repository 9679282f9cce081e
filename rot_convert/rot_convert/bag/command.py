"""
The ``rot-convert bag`` command (also ``ros2 run rot_convert bag``).

Usage::

    rot-convert bag BAG... [--topic T ...] [--field PATH] [--frames PARENT:CHILD ...]
                    [--start T] [--end T] [--to REPR] [--to-convention C] [--degrees]
                    [--continuous] [--with-position] [--csv FILE | --json [FILE]]
                    [--parquet FILE|DIR [--partition topic]] [--tum FILE] [--precision N]
                    [--plot FILE.png|.svg] [--write OUT_BAG] [--outputs NAMES]
                    [--jobs N] [--quiet]
    rot-convert bag info BAG... [--json]      (or --info: topics, counts, frames; no conversion)

Several bags (or a folder of bags) are converted one output per bag into the directory that
--csv, --json or --parquet name, in parallel processes (:mod:`rot_convert.bag.many`).

Without --csv, --json, --plot and --write, CSV goes to standard output. Every output path is
checked before the bag is read (:mod:`rot_convert.bag.outputs`: never into the input bag), and
every output file is written under a temporary name and renamed when the run is complete.

Exit codes (:data:`EXIT_CODES`): 0 done (invalid orientations are marked in the ``problem``
column and counted on stderr); 2 bad input or output (not a bag, a topic that is not there or
has no orientation, an output path that is refused, an error while writing), one message on
stderr, no output file left; 3 the bag is damaged (truncated, corrupt, an MCAP file without its
summary): everything readable up to the damage was converted and written, stderr says where it
stops and how to repair the file; 4 several bags, some of which failed (each is named on
stderr; the others are converted); 130 interrupted (Ctrl-C: no output file left, stderr says
where reading stopped); 141 the reader of standard output went away.
"""

import argparse
import os
import signal
import sys
import threading
import time

import numpy as np

from rot_convert import ConversionError, parse_convention
from rot_convert.bag import outputs
from rot_convert.bag.blocks import (
    Block,
    BLOCK_MESSAGES,
    Continuity,
    convert_block,
    FrameSelection,
    gimbal_lock_mask,
    parse_frame_pattern,
    problems_of,
    Row,
    value_names,
)
from rot_convert.bag.collector import collecting_less
from rot_convert.bag.many import bag_name, EXIT_SOME_FAILED, expand, run_many
from rot_convert.bag.outputs import OutputError, Outputs
from rot_convert.bag.positions import POSITION_NAMES, Positions
from rot_convert.bag.source import Bag, BagError, CorruptBagError
from rot_convert.bag.window import TimeBound, window
from rot_convert.commands.toolkit import (
    EXIT_BAD_INPUT,
    EXIT_DAMAGED,
    EXIT_INTERRUPTED,
    guarded,
    precision,
)
from rot_convert.core import representations
from rot_convert.orientations.reader import NO_ORIENTATION, says_no_orientation
from rot_convert.request import check_request, RequestError

#: Exit codes and their meaning (the usage text and docs/cli.md say the same).
EXIT_CODES = {
    0: 'done',
    EXIT_BAD_INPUT: 'bad input or output; nothing written',
    EXIT_DAMAGED: 'damaged bag; what was readable is converted and written',
    EXIT_SOME_FAILED: 'several bags, some failed (named on stderr); the others are written',
    EXIT_INTERRUPTED: 'interrupted; nothing written',
}
#: Seconds between two progress updates.
PROGRESS_PERIOD = 0.5

_EPILOG = """\
examples:
  rot-convert bag recording/ --degrees --csv imu.csv          (every orientation topic)
  rot-convert bag run.mcap --topic /imu/data --degrees --continuous --plot imu.png
  rot-convert bag recording/ --topic /odom --json | head
  rot-convert bag recording/ --write converted/ --degrees     (input + <topic>/euler, ...)
  rot-convert bag run.mcap --topic /tf --frames odom:base_link --degrees --continuous
  rot-convert bag info recording/                          (topics, counts, frames, TF pairs)
  rot-convert bag fleet/ --parquet out/ --jobs 4           (one out/<bag>.parquet per bag)
  rot-convert bag fleet/ --parquet ds/ --partition topic   (ds/topic=%2Fodom/<bag>.parquet)
  rot-convert bag run.mcap --topic /odom --start +10s --end +20s --with-position --csv o.csv
  rot-convert bag run.mcap --topic /tf --frames odom:base_link --tum odom.tum

/tf: one row per transform with frame_id and child_frame_id; one series per (topic, frame_id,
child_frame_id) for --continuous, the plot and --write (/tf/<parent>/<child>/euler, ...).

exit codes: 0 done (invalid orientations are marked in the problem column and counted);
2 not a bag, no such topic, no orientation, an output that would land in the input bag, an
  output folder that is missing or not writable, --write exists, or an error while writing
  (no output file is left);
3 damaged bag (truncated, corrupt, an MCAP file without its summary): everything readable up
  to the damage is converted and written; stderr says where it stops and how to repair it;
4 several bags, some failed: each failed bag is named on stderr, the others are written;
130 Ctrl-C (no output file is left; stderr says where reading stopped).
outputs are written under a hidden temporary name beside the target (.NAME.partial-XXXXXXXX)
and renamed when complete; outputs never go into the input bag.
several bags (or a folder holding bags): --csv/--json/--parquet name an existing or new
directory, one output per bag (DIR/<bag name>.csv, ...), --jobs processes (default: the
number of cores); --plot, --write and --tum take one bag.
--parquet DIR --partition topic (one bag or several): a Hive dataset, DIR/topic=<topic
percent-encoded>/<bag name>.parquet, DIR made or added to (a bag's files replace its earlier ones).
"""


def _parser():
    parser = argparse.ArgumentParser(
        prog='rot-convert bag', formatter_class=argparse.RawDescriptionHelpFormatter,
        description='Convert the orientations recorded in a rosbag2 bag (MCAP or sqlite3) or '
                    "a ROS 1 bag to CSV,\nJSON Lines, a new bag with the converter node's "
                    'outputs, or a plot. No ROS install needed.',
        epilog=_EPILOG)
    parser.add_argument('bags', metavar='BAG', nargs='+',
                        help='a rosbag2 directory (metadata.yaml + .mcap or .db3 files), a '
                             'bare .mcap file, or a ROS 1 .bag file; never modified. Several, '
                             'or a folder holding bags: one output per bag (see below)')
    parser.add_argument('--info', action='store_true',
                        help="show each bag's topics, orientation fields, message counts, "
                             'time spans and frames (TF: parent->child), without converting '
                             '(--json: as JSON); also `rot-convert bag info BAG...`')
    parser.add_argument('--topic', metavar='T', nargs='+', action='extend', default=None,
                        help='topics to convert, or globs among the orientation topics, e.g. '
                             '"/robot*/odom" (default: every topic whose type carries a '
                             'geometry_msgs/Quaternion)')
    parser.add_argument('--field', metavar='PATH', default=None,
                        help='only this orientation field, e.g. pose.pose.orientation or '
                             'poses[].orientation')
    parser.add_argument('--frames', metavar='PARENT:CHILD', nargs='+', action='extend',
                        type=_frame_pattern, default=None,
                        help='only these transforms (TF, TransformStamped, Odometry), by '
                             'frame_id and child_frame_id; globs allowed, e.g. odom:base_link '
                             '"map:*" (rows of other types are kept)')
    parser.add_argument('--start', metavar='T', type=_time_bound, default=None,
                        help='only messages received at or after T: epoch seconds, an ISO '
                             'time (2023-11-14T22:13:20Z; UTC without an offset), or after the '
                             "bag's first message (+10s, +250ms, +2min)")
    parser.add_argument('--end', metavar='T', type=_time_bound, default=None,
                        help='only messages received at or before T (as --start)')
    parser.add_argument('--to', metavar='REPR', default='euler', choices=representations.names(),
                        help='output representation (default euler)')
    parser.add_argument('--to-convention', metavar='C', default=None,
                        help='Euler convention of the output (default sxyz: roll, pitch, yaw)')
    parser.add_argument('--degrees', '--output-degrees', dest='degrees', action='store_true',
                        help='output angles in degrees (default radians); the input, a recorded '
                             'quaternion, has no unit, so this is the output unit alone')
    parser.add_argument('--continuous', action='store_true',
                        help='values continuous over time per topic and field (no jumps at '
                             '+-180 degrees, no quaternion sign flips; angles may leave their '
                             'principal ranges), in the table, the plot and --write')
    table = parser.add_mutually_exclusive_group()
    table.add_argument('--csv', metavar='FILE', default=None,
                       help='write CSV to FILE (- = standard output, the default when no other '
                            'output is asked for)')
    table.add_argument('--json', metavar='FILE', nargs='?', const='-', default=None,
                       help='write JSON Lines (one object per orientation) to FILE (default '
                            'standard output)')
    parser.add_argument('--with-position', action='store_true',
                        help='add x_m, y_m, z_m, the position beside the orientation (poses, '
                             'transforms, odometry; NaN for other types), to CSV and Parquet')
    parser.add_argument('--parquet', metavar='FILE', default=None,
                        help='write Parquet to FILE (typed columns, a bag column; needs '
                             'pyarrow: pip install pyarrow)')
    parser.add_argument('--partition', choices=['topic'], default=None,
                        help='with --parquet DIR: a Hive-partitioned dataset, '
                             'DIR/topic=<topic percent-encoded>/<bag name>.parquet')
    parser.add_argument('--tum', metavar='FILE', default=None,
                        help='write one trajectory as TUM lines "t x y z qx qy qz qw" (evo); '
                             'the rows must be one series of poses, transforms or odometry')
    parser.add_argument('--plot', metavar='FILE', default=None,
                        help='plot the values over time to FILE.png or FILE.svg')
    parser.add_argument('--write', metavar='OUT_BAG', default=None,
                        help='write a new bag: the input messages plus <topic>/<output> as the '
                             'converter node publishes them')
    parser.add_argument('--outputs', metavar='NAMES', default='quaternion,euler,rodrigues,'
                        'rotation_vector',
                        help='outputs added by --write, comma-separated (default: '
                             'quaternion,euler,rodrigues,rotation_vector)')
    parser.add_argument('--precision', metavar='N', type=precision, default=None,
                        help='decimals of the values in CSV and JSON (0-17; default full '
                             'precision, the shortest text that reads back exactly)')
    parser.add_argument('--jobs', metavar='N', type=_jobs, default=None,
                        help='with several bags, convert N bags at a time in separate '
                             'processes (default: the number of cores)')
    parser.add_argument('--quiet', action='store_true',
                        help='no progress on stderr (there is none when stderr is not a '
                             'terminal)')
    return parser


def _time_bound(text):
    try:
        return TimeBound(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _jobs(text):
    try:
        jobs = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected a number of processes, got {text!r}') from None
    if jobs < 1:
        raise argparse.ArgumentTypeError(f'expected at least 1 process, got {jobs}')
    return jobs


def _frame_pattern(text):
    try:
        parse_frame_pattern(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


class _Progress:
    """A percentage with messages per second on stderr, at most every PROGRESS_PERIOD s."""

    def __init__(self, total, stream, enabled):
        self.total = max(total, 1)
        self.stream = stream
        self.enabled = enabled
        self.start = time.monotonic()
        self.last = self.start
        self.shown = False

    def update(self, done):
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self.last < PROGRESS_PERIOD:
            return
        self.last = now
        rate = done / max(now - self.start, 1e-9)
        self.stream.write(f'\rrot-convert bag: {100.0 * done / self.total:5.1f}% '
                          f'{done}/{self.total} messages, {rate:,.0f} msg/s ')
        self.stream.flush()
        self.shown = True

    def finish(self):
        if self.shown:
            self.stream.write('\n')
            self.stream.flush()


def _extractor(topic, block, frames=None):
    """
    Return ``extract(msg, receive_ns)`` that appends a message's rows to ``block``.

    The topic's readers (:class:`rot_convert.orientations.reader.Reader`) give the rows; one
    orientation per message is read with their getters directly, the hot path.

    ``frames`` (a :class:`~rot_convert.bag.blocks.FrameSelection`, ``--frames``) drops the
    transforms it does not select; rows without a child_frame_id are always kept. With
    ``block.positions`` set (``--with-position``), each row's position is added there too.
    """
    meta, quaternions, problems = block.meta, block.quaternions, block.problems
    name = topic.name
    keep = frames.selects if frames is not None else None
    positions = block.positions
    if topic.one_per_message and (keep is None or topic.readers[0].child is None) and (
            positions is None):
        reader = topic.readers[0]
        get_q, get_h, get_c, get_child, label = (
            reader.quaternion, reader.header, reader.covariance, reader.child, reader.label)

        def extract_one(msg, receive_ns):
            q = get_q(msg)
            quaternions.extend((q.x, q.y, q.z, q.w))
            if get_h is None:
                meta.append(Row(name, receive_ns, None, None, '', None, label))
            else:
                h = get_h(msg)
                s = h.stamp
                meta.append(Row(name, receive_ns, s.sec, s.nanosec, h.frame_id,
                                get_child(msg) if get_child is not None else None, label))
            if get_c is None:
                problems.append(None)
            else:
                problems.append(NO_ORIENTATION if says_no_orientation(get_c(msg)) else None)
        return extract_one

    readers = topic.readers

    def extract_many(msg, receive_ns):
        for reader in readers:
            for label, q, h, child, problem in reader.items(msg):
                if h is None:
                    row = Row(name, receive_ns, None, None, '', child, label)
                else:
                    row = Row(name, receive_ns, h.stamp.sec, h.stamp.nanosec, h.frame_id,
                              child, label)
                if keep is not None and child is not None and not keep(row.frame_id, child):
                    continue
                quaternions.extend((q.x, q.y, q.z, q.w))
                meta.append(row)
                problems.append(problem)
                if positions is not None:
                    positions.add(msg, label)
    return extract_many


class _StopError(Exception):
    """A run that stopped part-way (error or Ctrl-C): where reading stopped, for stderr."""


class _Run:
    """One run of the command: options, outputs and counters."""

    def __init__(self, args, out, err, table=None):
        self.args = args
        self.out = out
        self.err = err
        self.euler = args.to == 'euler'
        self.convention = parse_convention(args.to_convention).name if self.euler else None
        self.names = value_names(args.to, self.convention, args.degrees)
        self.positions = args.with_position or args.tum is not None
        #: Column names of the table outputs' values: the position first with --with-position.
        self.wide_names = (*(POSITION_NAMES if args.with_position else ()), *self.names)
        self.tables = [] if table is None else [table]  # CSV or JSON, Parquet, TUM
        self.library = table is not None  # convert_bag: the one table is the caller's
        self.plot = None
        self.plot_path = None
        self.outbag = None
        self.files = []
        self.invalid = {}
        self.rows = 0
        self.converted = 0  # messages whose block was converted and handed to the outputs
        self.stopped = None  # (messages read, topic, receive ns) when reading stopped early
        self.total = 0
        self.outputs = Outputs()
        self.targets = {}
        self.continuity = Continuity(args.to, self.convention, args.degrees) if (
            args.continuous) else None
        self.frames = FrameSelection(args.frames) if args.frames else None

    def check_outputs(self):
        """Check every output path and option before the bag is opened (OutputError/BagError)."""
        args = self.args
        bag = args.bag
        if args.plot is not None:
            from rot_convert.bag.plot import SUFFIXES
            if os.path.splitext(args.plot)[1].lower() not in SUFFIXES:
                raise BagError(f'--plot {args.plot}: the file name must end in .png or .svg')
            self.targets['--plot'] = outputs.check('--plot', args.plot, bag)
        if args.write is not None:
            from rot_convert.bag.outbag import OUTPUTS
            names = [o.strip() for o in args.outputs.split(',') if o.strip()]
            unknown = [o for o in names if o not in OUTPUTS]
            if unknown or not names:
                raise BagError(f'--outputs: unknown {", ".join(unknown) or "(none given)"}; '
                               f'accepted: {", ".join(OUTPUTS)}')
            self.targets['--write'] = outputs.check('--write', args.write, bag, directory=True)
        if args.parquet is not None:
            from rot_convert.bag.parquet import require
            require()
        partition = args.partition
        if partition is not None and args.parquet in (None, '-'):
            raise BagError('--partition needs --parquet DIR (the dataset directory)')
        for option, value in (('--csv', args.csv), ('--json', args.json),
                              ('--parquet', args.parquet), ('--tum', args.tum)):
            if value is not None and value != '-':
                check = outputs.check_dataset if (
                    option == '--parquet' and partition is not None) else outputs.check
                self.targets[option] = check(option, value, bag)
        if args.parquet == '-':
            raise BagError('--parquet needs a file name (Parquet is not written to standard '
                           'output)')
        outputs.check_distinct(self.targets)

    def open_outputs(self, bag, topics):
        args = self.args
        table_path = args.csv if args.csv is not None else args.json
        if table_path is None and args.plot is None and args.write is None and (
                args.parquet is None and args.tum is None and not self.library):
            table_path = '-'
        if args.plot is not None:
            from rot_convert.bag.plot import PlotData
            self.plot = PlotData(self.names)
            self.plot_path = self.outputs.file(self.targets['--plot'])
        if args.write is not None:
            from rot_convert.bag.outbag import OutBag
            names = [o.strip() for o in args.outputs.split(',') if o.strip()]
            self.outbag = OutBag(self.outputs.directory(self.targets['--write']), bag, topics,
                                 names, self.convention, args.degrees, args.continuous)
        if table_path is not None:
            from rot_convert.bag.table import CsvTable, JsonTable
            if table_path == '-':
                stream = self.out
            else:
                option = '--csv' if args.csv is not None else '--json'
                path = self.outputs.file(self.targets[option])
                try:
                    stream = open(path, 'w', newline='', encoding='utf-8')
                except OSError as exc:
                    raise BagError(f'cannot write {table_path}: {exc.strerror}') from None
                self.files.append(stream)
            kind = JsonTable if args.json is not None else CsvTable
            self.tables.append(kind(stream, self.wide_names, self.euler, args.precision))
        if args.parquet is not None and args.partition is not None:
            self.tables.append(self._dataset(topics))
        elif args.parquet is not None:
            from rot_convert.bag.parquet import ParquetTable
            path = self.outputs.file(self.targets['--parquet'])
            self.tables.append(ParquetTable(path, args.bag, self.names, self.euler,
                                            args.with_position))
        if args.tum is not None:
            from rot_convert.bag.tum import TumTable
            if args.tum == '-':
                stream = self.out
            else:
                stream = open(self.outputs.file(self.targets['--tum']), 'w', encoding='utf-8')
                self.files.append(stream)
            self.tables.append(TumTable(stream))

    def _dataset(self, topics):
        """Open ``--parquet DIR --partition topic``: the bag's files DIR/topic=.../NAME.parquet."""
        from rot_convert.bag.parquet import ParquetDataset, partition_name
        args = self.args
        final = self.targets['--parquet']
        name = bag_name(args.bag) + '.parquet'
        for topic in topics:  # no file of the dataset may be (a hard link to) a file of the bag
            outputs.check_dataset_file(
                '--parquet', os.path.join(final, partition_name(topic.name), name), args.bag)
        return ParquetDataset(self.outputs.dataset(final, name), name, args.bag, self.names,
                              self.euler, args.with_position)

    def convert(self, block, messages):
        """Convert one block (``messages`` read) and hand it to every output."""
        if not block.meta and not block.messages:
            self.converted += messages
            return
        quaternions = block.quaternion_array()
        problems = list(block.problems)
        for i, problem in enumerate(problems_of(quaternions)):
            if problem is not None and problems[i] is None:
                problems[i] = problem
        values = convert_block(quaternions, problems, self.args.to, self.convention,
                               self.args.degrees)
        if self.continuity is not None:
            self.continuity.apply(block.meta, values, problems)
        locks = gimbal_lock_mask(values, self.convention, self.args.degrees) if (
            self.euler) else None
        if self.tables:
            wide = values if not self.args.with_position else np.hstack(
                [block.positions.array(), values])
            for table in self.tables:
                table.write(block, wide, locks, problems)
        if self.plot is not None:
            self.plot.add(block.meta, values, locks)
        if self.outbag is not None:
            self.outbag.write_block(block, quaternions, problems)
        for problem in problems:
            if problem is not None:
                self.invalid[problem] = self.invalid.get(problem, 0) + 1
        self.rows += len(block.meta)
        self.converted += messages

    def finish(self, bag_path):
        """Complete every output under its temporary name, then rename them all."""
        for table in self.tables:
            table.close()
        for stream in self.files:
            stream.close()
        self.files = []
        if self.outbag is not None:
            self.outbag.close()
            self.outbag = None
        if self.plot is not None:
            what = self.args.to + (f' {self.convention}' if self.euler else '') + (
                ', continuous' if self.args.continuous else '')
            self.plot.save(self.plot_path, f'{os.path.basename(str(bag_path).rstrip("/"))}: '
                                           f'{what}')
        self.outputs.commit()

    def abandon(self):
        """Delete every output not yet renamed (after an error or Ctrl-C; a second is held)."""
        with outputs.HeldInterrupts():
            for table in self.tables:
                abandon = getattr(table, 'abandon', None)  # Parquet: close files, unfinished
                if abandon is not None:
                    try:
                        abandon()
                    except OSError:
                        pass  # deleted next
            for stream in self.files:
                try:
                    stream.close()
                except OSError:
                    pass  # e.g. the disk is full: the file is deleted next
            self.files = []
            if self.outbag is not None:
                self.outbag.discard()
                self.outbag = None
            self.outputs.discard()

    def where(self):
        """Return where reading stopped and what happened to the outputs, for stderr."""
        files = ('no output file was written (the partial ones were deleted)' if self.targets
                 else 'the table on standard output is incomplete')
        if self.stopped is None:
            return f'; {files}' if self.targets else ''
        read, topic, receive_ns = self.stopped
        at = f', {topic} at receive_time_ns {receive_ns}' if topic is not None else ''
        return (f'; reading stopped after message {read} of {self.total}{at}; '
                f'{self.converted} messages converted; {files}')


def check_options(args):
    """Refuse options that do not go together (BagError, RequestError), before any bag."""
    check_request('quaternion', args.to, None, args.to_convention)  # as rot-convert's check
    if args.with_position and args.json is not None:
        raise BagError('--with-position applies to --csv, --parquet and --tum, not --json')


def _run(args, out, err, table=None, stats=None):
    """
    Convert the one bag ``args.bag``; return the exit code (raise on errors, see _main).

    ``table``: the caller's table output (:func:`rot_convert.bag.convert_bag`), instead of
    the table options. ``stats`` (a dict) gets ``messages`` and ``rows``, the counts converted.
    """
    check_options(args)
    run = _Run(args, out, err, table)
    run.check_outputs()  # before anything is read or written
    damage = None
    with Bag(args.bag) as bag:
        topics = bag.choose(args.topic, args.field)
        if args.write is not None and bag.ros1:
            raise BagError(f'--write makes a rosbag2 bag from a rosbag2 input; {args.bag} is a '
                           'ROS 1 bag: convert it first with rosbags-convert (`rosbags-convert '
                           '--src IN.bag --dst OUT_DIR`), or use --csv, --json or --plot')
        try:
            run.open_outputs(bag, topics)
            damage = _read(bag, topics, run, err)
            run.finish(args.bag)
        except BaseException as exc:
            run.abandon()
            if isinstance(exc, OSError) and not isinstance(exc, BrokenPipeError):
                raise _StopError(f'cannot write: {exc.strerror or exc}{run.where()}') from None
            if isinstance(exc, (BagError, ConversionError, OutputError)):
                raise _StopError(f'{exc}{run.where()}') from None
            if isinstance(exc, KeyboardInterrupt):
                raise _StopError(f'interrupted (Ctrl-C){run.where()}') from exc
            raise
    if stats is not None:
        stats.update(messages=run.converted, rows=run.rows)
    if run.invalid:
        total = sum(run.invalid.values())
        detail = ', '.join(f'{count} {reason}' for reason, count in run.invalid.items())
        err.write(f'rot-convert bag: {total} of {run.rows} orientations invalid, marked in '
                  f'the problem column and not converted ({detail})\n')
    if damage is not None:
        err.write(f'rot-convert bag: {damage}\n')
        return EXIT_DAMAGED
    return 0


def _read(bag, topics, run, err):
    """Read and convert every message; return None, or what stopped reading at the damage."""
    block = Block()
    if run.positions:
        block.positions = Positions()
    extract = {}
    for topic in topics:
        function = _extractor(topic, block, run.frames)
        for connection in topic.connections:
            extract[connection.id] = (function, connection.msgtype)
    writing = run.outbag is not None
    connections = bag.connections if writing else [c for t in topics for c in t.connections]
    total = run.total = sum(c.msgcount for c in connections) or bag.message_count
    progress = _Progress(total, err, not run.args.quiet and err.isatty())
    deserialise = bag.deserialise
    meta = block.meta
    messages = block.messages
    done = 0
    pending = 0
    connection = receive_ns = None
    # Hot loop, one pass per message: errors raised by rosbags (reading, decoding) mean a
    # damaged bag; they are told apart from this module's own by where they are caught.
    start, stop = window(run.args.start, run.args.end, bag.start_ns)
    source = iter(bag.messages(connections, start, stop))
    try:
        while True:
            try:
                connection, receive_ns, raw = next(source)
            except StopIteration:
                break
            except Exception as exc:  # noqa: BLE001 - rosbags raises many kinds on bad data
                if isinstance(exc, CorruptBagError):
                    raise
                raise CorruptBagError(f'{type(exc).__name__}: {exc}') from None
            found = extract.get(connection.id)
            first = len(meta)
            if found is not None:
                function, msgtype = found
                try:
                    msg = deserialise(raw, msgtype)
                except Exception as exc:  # noqa: BLE001 - the CDR decoder raises many kinds
                    raise CorruptBagError(f'a {msgtype} message on {connection.topic} does '
                                          f'not decode ({type(exc).__name__}: {exc})') from None
                function(msg, receive_ns)
            if writing:
                messages.append((connection, receive_ns, raw, first, len(meta)))
            pending += 1
            if pending >= BLOCK_MESSAGES:
                run.convert(block, pending)
                block.clear()
                done += pending
                pending = 0
                progress.update(done)
        run.convert(block, pending)
        done += pending
        pending = 0
    except CorruptBagError as exc:
        # The message that failed added nothing to the block: what was read before it is written.
        run.convert(block, pending)
        block.clear()
        progress.finish()
        last = (f' (the last one read: {connection.topic} at receive_time_ns {receive_ns})'
                if connection is not None else '')
        note = f' ({bag.damage})' if bag.damage and bag.damage not in str(exc) else ''
        return (f'{bag.path} is damaged: {exc}{note}. Reading stopped there: {run.converted} '
                f'messages read and converted{last}; every output is complete up to that '
                f'point. {_repair_hint(bag)}')
    except BaseException:
        run.stopped = (done + pending, None if connection is None else connection.topic,
                       receive_ns)
        progress.finish()
        raise
    block.clear()
    progress.finish()
    if run.frames is not None and run.frames.unmatched():
        seen = ', '.join(f'{p}:{c}' for p, c in run.frames.seen) or 'none'
        err.write(f'rot-convert bag: --frames {" ".join(run.frames.unmatched())} matched no '
                  f'transform; the transforms there are: {seen}\n')
    if bag.damage:  # read to its end, but the recording itself is damaged (no metadata.yaml)
        return (f'{bag.path} is damaged: {bag.damage}. All {run.converted} messages in it '
                f'were read and converted. {_repair_hint(bag)}')
    return None


def _repair_hint(bag):
    if bag.repair:
        return bag.repair
    if bag.ros1:
        return "ROS 1's `rosbag reindex` repairs an unindexed bag."
    if bag.storage == 'sqlite3':
        return ("The sqlite3 shell's `.recover` command salvages what is left of a damaged "
                '.db3 file.')
    files = [bag.path] if bag.path.is_file() else sorted(bag.path.glob('*.mcap'))
    name = files[0] if len(files) == 1 else 'FILE'
    return (f'To repair: `mcap recover {name} -o FIXED.mcap` (the mcap command-line tool)'
            + (f'; `ros2 bag reindex {bag.path}` rebuilds metadata.yaml'
               if bag.path.is_dir() else '') + '.')


def _interrupt(signum, frame):
    """SIGINT: stop reading; a second one (``ros2 launch`` sends two) waits for the clean-up."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise KeyboardInterrupt


def main(argv=None):
    """Run ``rot-convert bag``; return the exit code (see :data:`EXIT_CODES`)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    if argv[:1] == ['info']:  # `rot-convert bag info BAG...` (a bag named info: ./info)
        argv = ['--info', *argv[1:]]
    info_json = '--info' in argv and '--json' in argv
    if info_json:  # --json takes no file with --info (it would swallow the bag's name)
        argv = [a for a in argv if a != '--json']
    args = _parser().parse_args(argv)
    if info_json:
        args.json = '-'
    if args.parquet is not None and 'pyarrow' not in sys.modules:
        # This process (and each pool worker, which inherits it) writes Parquet: Arrow's
        # default allocator (mimalloc) keeps about 20 MB of freed blocks, the system's does not.
        os.environ.setdefault('ARROW_DEFAULT_MEMORY_POOL', 'system')
    if threading.current_thread() is not threading.main_thread():
        return _main(args)  # the collector and the signals are the process's: left alone
    with collecting_less():
        previous = signal.signal(signal.SIGINT, _interrupt)
        try:
            return _main(args)
        finally:
            signal.signal(signal.SIGINT, previous)


def _main(args):
    out, err = sys.stdout, sys.stderr
    return guarded(lambda: _dispatch(args, out, err), on_interrupt=lambda: err.write(
        'rot-convert bag: interrupted (Ctrl-C) before reading; nothing written\n'))


def _dispatch(args, out, err):
    if args.info:
        from rot_convert.bag.info import show
        return show(args.bags, args.json is not None, out, err)
    bags = expand(args.bags)
    if len(bags) > 1 or bags != args.bags:
        try:
            check_options(args)
            return run_many(args, bags, err, convert_one, _interrupt)
        except (BagError, ConversionError, OutputError, RequestError) as exc:
            err.write(f'rot-convert bag: {exc}\n')
            return EXIT_BAD_INPUT
    args.bag = bags[0]
    return convert_one(args, out, err)


def convert_one(args, out, err, stats=None):
    """Convert the one bag ``args.bag``; return the exit code, errors written to ``err``."""
    try:
        return _run(args, out, err, stats=stats)
    except (BagError, ConversionError, OutputError, RequestError, _StopError) as exc:
        err.write(f'rot-convert bag: {exc}\n')
        if isinstance(exc.__cause__, KeyboardInterrupt):
            return EXIT_INTERRUPTED
        return EXIT_BAD_INPUT


if __name__ == '__main__':
    sys.exit(main())
