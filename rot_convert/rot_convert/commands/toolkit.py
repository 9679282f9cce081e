"""
What the three commands (``rot-convert``, ``rot-convert echo``, ``rot-convert bag``) share.

- the exit codes (one set of names for all three; each command's help says which it uses);
- the output options: ``--precision`` (:func:`precision`), ``--degrees`` as short for
  ``--input-degrees --output-degrees`` (:func:`resolve_degrees`);
- number formatting: :func:`format_values` for text and :func:`json_values` for JSON, both
  writing -0.0 as 0.0;
- the end of a run: :func:`guarded` turns Ctrl-C and a reader of standard output that went away
  (``| head``) into exit codes, with no traceback.

The stop flag the commands install before their slow imports is :class:`rot_convert.startup.
StopFlag`. This module imports only the standard library.

"""

import argparse
import os
import sys

#: Exit code: everything done.
EXIT_OK = 0
#: Exit code for bad input or usage, as argparse uses for usage errors.
EXIT_BAD_INPUT = 2
#: Exit code of ``rot-convert bag`` for a damaged bag (what was readable is written).
EXIT_DAMAGED = 3
#: Exit code after Ctrl-C (128 + SIGINT, as shells report it).
EXIT_INTERRUPTED = 130
#: Exit code when the reader of standard output went away (128 + SIGPIPE, as shells report it).
EXIT_BROKEN_PIPE = 141

#: Default number of decimals in text output.
DEFAULT_PRECISION = 6


def precision(text):
    """Return ``--precision``'s number of decimals, 0 to 17 (argparse ``type``)."""
    try:
        digits = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f'expected an integer 0-17, got {text!r}') from None
    if not 0 <= digits <= 17:
        raise argparse.ArgumentTypeError(f'expected an integer 0-17, got {digits}')
    return digits


def resolve_degrees(args):
    """Fold ``--degrees`` into ``args.input_degrees`` and ``args.output_degrees``."""
    args.input_degrees = args.input_degrees or args.degrees
    args.output_degrees = args.output_degrees or args.degrees


def text_format(digits):
    """Return the %-format of one number with ``digits`` decimals (None: the default)."""
    return '%%.%df' % (DEFAULT_PRECISION if digits is None else digits)


def format_values(values, fmt):
    """
    Return ``values`` formatted with ``fmt`` (see :func:`text_format`), separated by spaces.

    A value that rounds to zero is written without a sign: -0.000 is 0.000.
    """
    text = ' '.join([fmt % v for v in values])
    if '-0' in text:  # rarely: only then look at the numbers one by one
        text = ' '.join([_unsigned_zero(number) for number in text.split(' ')])
    return text


def _unsigned_zero(number):
    return number[1:] if number[0] == '-' and not number.strip('-0.') else number


def json_values(values, digits=None):
    """Return ``values`` as plain floats for JSON, rounded to ``digits`` decimals if given."""
    # Adding 0.0 turns -0.0 into 0.0 and leaves every other float as it is.
    if digits is None:
        return [float(v) + 0.0 for v in values]
    return [round(float(v), digits) + 0.0 for v in values]


def guarded(run, out=None, on_interrupt=None):
    """
    Return ``run()``'s exit code; Ctrl-C and a closed standard output give exit codes instead.

    KeyboardInterrupt: ``on_interrupt()`` (if given, e.g. a message on stderr), then
    :data:`EXIT_INTERRUPTED`. BrokenPipeError: :func:`silence` ``out`` (default stdout), then
    :data:`EXIT_BROKEN_PIPE`, quietly, as cat does.
    """
    try:
        return run()
    except KeyboardInterrupt:
        if on_interrupt is not None:
            on_interrupt()
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        silence(sys.stdout if out is None else out)
        return EXIT_BROKEN_PIPE


def silence(out):
    """Point ``out``'s file descriptor at /dev/null: its reader went away, exit stays quiet."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), out.fileno())


def flush_or_silence(out):
    """Flush ``out``; if its reader went away, :func:`silence` it."""
    try:
        out.flush()
    except (BrokenPipeError, ValueError):
        silence(out)
