"""
rot-convert: convert rotations between representations at the command line, without ROS.

Usage::

    rot-convert FROM TO [VALUES...] [--from-convention C] [--to-convention C]
                [--degrees | --input-degrees | --output-degrees] [--json] [--precision N]
                [--keep-going] [--continuous]
    rot-convert --list [--json]
    rot-convert echo TOPIC [...]      (a live ROS topic's orientations: rot_convert.commands.echo)
    rot-convert bag BAG ...          (recorded bags: see rot_convert.bag.command)

With VALUES (spaces or commas, negative numbers need no ``--``) one rotation is converted. Without
VALUES one rotation per line is read from standard input (spaces and/or commas between numbers;
blank lines and ``#`` comments are skipped), and one result line is written per input line.

Exit codes: 0 when everything converted; 2 for a usage error or when any rotation could not be
converted (the core's message goes to stderr, prefixed with the input line number for standard
input, and nothing is written to stdout for that rotation). Without ``--keep-going`` standard input
processing stops at the first bad line (the lines before it are already written); with it every
bad line is reported and all the others are converted, and the exit code is still 2.

Standard input is converted in blocks through the core's (N, k) array path; a block containing a
bad line is converted again line by line, with the same results either way (within the core's
batch-versus-single bound: 4 units in the last place of the row's largest value). When standard
input is a terminal every line is converted as soon as it is typed.

With ``--continuous`` the results of standard input are continuous over time, across the blocks
read (:class:`rot_convert.ContinuityState`): no yaw wrap at +-180 degrees, no quaternion sign
flips, Euler angles smooth through gimbal lock; values may leave their principal ranges. A bad
line skipped with ``--keep-going`` does not break it: the next good line continues the last.

Units: ``--input-degrees`` reads the input's angles (Euler angles, rotation-vector magnitude,
axis-angle angle) in degrees, ``--output-degrees`` writes the output's in degrees; ``--degrees`` is
short for both (what it always meant). Radians otherwise. The names and conventions are checked by
:func:`rot_convert.request.check_request`, the same check the node's ~/convert service makes.

This module imports no rclpy; :mod:`rot_convert.cli` dispatches ``rot-convert`` here.
"""

import argparse
import json
import sys

import rot_convert  # the core (numpy) loads on first use, inside main()
from rot_convert.commands import toolkit
from rot_convert.request import check_request, convert_units, RequestError

#: Lines converted together through the array path when standard input is not a terminal.
BLOCK_LINES = 8192

_EPILOG = """\
examples:
  rot-convert quaternion euler 0 0 0.7071068 0.7071068 --to-convention rzyx --degrees
  rot-convert euler matrix -1.2 0 0              (negative values need no --)
  rot-convert rotation_vector quaternion --json < vectors.txt
  rot-convert --list
  rot-convert echo /imu/data --degrees        (live topic; rot-convert echo --help)
  rot-convert bag recording/ --degrees --csv imu.csv   (rosbag2 bags: rot-convert bag --help)

exit codes: 0 all converted; 2 usage error or any rotation not converted (message on
stderr, with the line number for standard input; --keep-going converts the other lines).
"""


class _UsageError(Exception):
    """A problem with the command line itself, reported like an argparse error."""


def _parser():
    parser = argparse.ArgumentParser(
        prog='rot-convert',
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description='Convert 3-D rotations between representations (no ROS needed). With no '
                    'VALUES,\nreads one rotation per line from standard input (spaces or commas; '
                    'blank lines\nand # comments skipped).',
        epilog=_EPILOG)
    parser.add_argument('from_repr', metavar='FROM', nargs='?',
                        help='input representation (see --list)')
    parser.add_argument('to_repr', metavar='TO', nargs='?',
                        help='output representation (see --list)')
    parser.add_argument('values', metavar='VALUES', nargs='*',
                        help='one rotation: numbers separated by spaces or commas; omit to read '
                             'one rotation per line from standard input')
    parser.add_argument('--from-convention', metavar='C', default=None,
                        help='Euler convention of the input when FROM is euler (default sxyz)')
    parser.add_argument('--to-convention', metavar='C', default=None,
                        help='Euler convention of the output when TO is euler (default sxyz)')
    parser.add_argument('--degrees', action='store_true',
                        help='short for --input-degrees --output-degrees: Euler angles, '
                             'rotation-vector magnitude and axis-angle angle in degrees, in and '
                             'out (default radians)')
    parser.add_argument('--input-degrees', action='store_true',
                        help="the input's angles in degrees (default radians)")
    parser.add_argument('--output-degrees', action='store_true',
                        help="the output's angles in degrees (default radians)")
    parser.add_argument('--json', action='store_true',
                        help='one JSON object per rotation (per line for standard input); '
                             'full precision unless --precision is given')
    parser.add_argument('--precision', metavar='N', type=toolkit.precision, default=None,
                        help='decimals in the output (0-17; default %d for text, full precision '
                             'for --json)' % toolkit.DEFAULT_PRECISION)
    parser.add_argument('--keep-going', action='store_true',
                        help='standard input: report bad lines on stderr and convert the rest '
                             '(the exit code is still 2 if any line failed)')
    parser.add_argument('--continuous', action='store_true',
                        help='standard input: each result nearest the previous one among the '
                             'values of its rotation (yaw past 180 degrees, no quaternion sign '
                             'flips, smooth through gimbal lock)')
    parser.add_argument('--list', action='store_true',
                        help='list the representations (with their value layouts) and the '
                             'Euler conventions, then exit')
    return parser


def _protect_negative_numbers(argv):
    """
    Keep negative numbers such as ``-1.2``, ``-1e-3`` or ``-1,0,0`` from being read as options.

    argparse only recognises ``-1`` and ``-1.5`` as numbers (not ``-1e-3``, ``-.5e2``, ``-inf`` or
    a comma-separated rotation); a leading space makes such a token a positional argument, and the
    number parser ignores the space again. No option here takes a negative number.
    """
    out = []
    for arg in argv:
        if len(arg) > 1 and arg[0] == '-' and arg[1] != '-' and _is_numbers(arg):
            arg = ' ' + arg
        out.append(arg)
    return out


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _is_numbers(text):
    parts = text.replace(',', ' ').split()
    return bool(parts) and all(_is_number(part) for part in parts)


def _parse_numbers(tokens):
    """Split tokens on spaces and commas into floats; raise ConversionError for a non-number."""
    parts = ' '.join(tokens).replace(',', ' ').split()
    try:
        return [float(part) for part in parts]
    except ValueError:
        bad = next(part for part in parts if not _is_number(part))
        raise rot_convert.ConversionError('%r is not a number' % bad) from None


class _Converter:
    """Converts rotations with the options of one command line and writes the results."""

    def __init__(self, args, out, err):
        self.args = args
        self.fmt = toolkit.text_format(args.precision)
        self.out = out
        self._pending = []
        self.err = err
        self.failed = False
        self.to_convention = None
        if args.to_repr == 'euler':
            self.to_convention = rot_convert.parse_convention(args.to_convention).name
        self.from_convention = None
        if args.from_repr == 'euler':
            self.from_convention = rot_convert.parse_convention(args.from_convention).name
        self.continuity = None
        if args.continuous:
            self.continuity = rot_convert.ContinuityState(
                args.to_repr, convention=args.to_convention, degrees=args.output_degrees)

    def convert(self, rotations):
        """Convert a list of flat rotations; return the list of results (lists of floats)."""
        if len(rotations) == 1:
            results = [self._one(rotations[0])]
        else:
            results = self._one(rotations).tolist()
        if self.continuity is not None:  # only after the whole list converted
            results = self.continuity.step(results).tolist()
        return results

    def _one(self, values):
        a = self.args
        return convert_units(values, a.from_repr, a.to_repr, from_convention=a.from_convention,
                             to_convention=a.to_convention, input_degrees=a.input_degrees,
                             output_degrees=a.output_degrees)

    def write(self, values, result, line=None):
        if self.args.json:
            record = {'from': self.args.from_repr, 'to': self.args.to_repr}
            if self.from_convention:
                record['from_convention'] = self.from_convention
            if self.to_convention:
                record['to_convention'] = self.to_convention
            record['degrees'] = self.args.output_degrees  # the unit of 'output' (and 'input')
            if self.args.input_degrees != self.args.output_degrees:
                record['input_degrees'] = self.args.input_degrees
            if line is not None:
                record['line'] = line
            record['input'] = [float(v) for v in values]
            record['output'] = toolkit.json_values(result, self.args.precision)
            self._pending.append(json.dumps(record))
        else:
            self._pending.append(toolkit.format_values(result, self.fmt))

    def flush(self):
        """Write the results kept so far to the output, one per line."""
        if self._pending:
            self._pending.append('')
            self.out.write('\n'.join(self._pending))
            self._pending = []
        self.out.flush()

    def report(self, message, line=None):
        self.flush()  # results of earlier lines first
        self.failed = True
        where = '' if line is None else 'line %d: ' % line
        self.err.write('rot-convert: %s%s\n' % (where, message))
        self.err.flush()


def _check_names(args):
    """Validate names and conventions once, before any input is read (as ~/convert does)."""
    try:
        check_request(args.from_repr, args.to_repr, args.from_convention, args.to_convention)
    except RequestError as exc:
        raise _UsageError(str(exc)) from None
    toolkit.resolve_degrees(args)


def _read_lines(stream):
    """Yield (line number, numbers or ConversionError) for each rotation line of stream."""
    for number, line in enumerate(stream, start=1):
        text = line.split('#', 1)[0].strip()
        if not text:
            continue
        try:
            yield number, _parse_numbers([text])
        except rot_convert.ConversionError as exc:
            yield number, exc


def _blocks(stream, size):
    block = []
    for item in _read_lines(stream):
        block.append(item)
        if len(block) >= size:
            yield block
            block = []
    if block:
        yield block


def _run_block(conv, block):
    """Convert one block of lines; return False when processing must stop (bad line, no -k)."""
    good = [(n, v) for n, v in block if not isinstance(v, rot_convert.ConversionError)]
    if len(good) == len(block) and len({len(v) for _, v in block}) == 1:
        try:
            results = conv.convert([v for _, v in block])
        except rot_convert.ConversionError:
            pass  # some row is bad: redo the block line by line to find it
        else:
            for (n, v), r in zip(block, results, strict=True):
                conv.write(v, r, line=n)
            return True
    for n, v in block:
        if not isinstance(v, rot_convert.ConversionError):
            try:
                r = conv.convert([v])[0]
            except rot_convert.ConversionError as exc:
                v = exc
            else:
                conv.write(v, r, line=n)
                continue
        conv.report(v, line=n)
        if not conv.args.keep_going:
            return False
    return True


def _list(out, as_json):
    from rot_convert.core import representations  # loads the core: after the signal set-up

    layouts = representations.layouts()
    groups = {}
    for spelling in rot_convert.CONVENTIONS:
        groups.setdefault(rot_convert.parse_convention(spelling).name, []).append(spelling)
    if as_json:
        out.write(json.dumps({
            'representations': layouts,
            'conventions': groups}, indent=2) + '\n')
        return
    out.write('Representations (values in this order):\n')
    width = max(len(name) for name in layouts)
    for name, layout in layouts.items():
        out.write('  %-*s  %s\n' % (width, name, layout))
    out.write('\nEuler conventions (s = static/extrinsic axes, r = rotating/intrinsic axes;\n'
              'each row lists equivalent spellings; default sxyz = ROS roll, pitch, yaw):\n')
    for spellings in groups.values():
        out.write('  ' + '  '.join('%-4s' % s for s in spellings).rstrip() + '\n')


def main(argv=None):
    """Run ``rot-convert FROM TO ...``; return the exit code (0 ok, 2 bad input or usage)."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser()
    args = parser.parse_intermixed_args(_protect_negative_numbers(argv))
    return toolkit.guarded(lambda: _main(parser, args, sys.stdout, sys.stderr))


def _main(parser, args, out, err):
    try:
        if args.list:
            _list(out, args.json)
            return toolkit.EXIT_OK
        if args.from_repr is None or args.to_repr is None:
            parser.error('FROM and TO are required (or --list)')
        try:
            _check_names(args)
        except _UsageError as exc:
            parser.error(str(exc))
        conv = _Converter(args, out, err)
        if args.values:
            try:
                values = _parse_numbers(args.values)
                conv.write(values, conv.convert([values])[0])
            except rot_convert.ConversionError as exc:
                conv.report(exc)
        else:
            size = 1 if sys.stdin.isatty() else BLOCK_LINES
            for block in _blocks(sys.stdin, size):
                if not _run_block(conv, block):
                    break
                conv.flush()
        conv.flush()
        return toolkit.EXIT_BAD_INPUT if conv.failed else toolkit.EXIT_OK
    except rot_convert.ConversionError as exc:
        err.write('rot-convert: %s\n' % exc)
        return toolkit.EXIT_BAD_INPUT


if __name__ == '__main__':
    sys.exit(main())
