"""
A Ctrl-C in the first moments of ``rot-convert echo`` and of the node: never numpy's traceback.

Both entry points install their SIGINT/SIGTERM handlers before numpy (and rclpy) are imported:
``import rot_convert`` loads the core only on first use (PEP 562), ``rot_convert.commands.echo``
and ``rot_convert.cli`` reach the core through attributes, and the node's ``converter()``
installs its handlers before importing the node (all of it: rot_convert/startup.py). Real
processes, SIGINT sent:

- at the moment the child maps numpy's extension module, in the middle of numpy's import (the
  window this was written for): exit 0, nothing else accepted;
- at fixed moments after the start (0 to 400 ms). A signal before the interpreter installed any
  handler ends the process by the kernel's default action (exit -2, nothing printed). One in
  the interpreter's own start-up (site, runpy, the entry module's standard-library imports)
  still ends in Python's KeyboardInterrupt: that window comes before any function of
  rot_convert runs (docs/cli.md, docs/node.md). So a traceback is accepted only if all its
  frames are interpreter or module-level import frames; a frame inside a function of
  rot_convert, or in numpy or rclpy, fails. In that window CPython may also drop the
  KeyboardInterrupt (raised in a weakref callback of importlib); then a second SIGINT must
  stop the process with exit 0.
"""

import re
import signal
import time

import pytest

from rot_convert.testing import processes

pytestmark = pytest.mark.ros

#: Moments after the start (s) at which SIGINT is sent.
DELAYS = (0.0, 0.05, 0.1, 0.2, 0.4)
#: Bound of every wait for an exit, in seconds.
TIMEOUT = 30.0
#: Seconds after which a child still running may have lost the signal (see lost_in_start_up).
LOST_WAIT = 10.0
#: A shared object that numpy maps at the start of its import (numpy 1.26 and 2.x).
NUMPY_EXTENSION = '_multiarray_umath'
#: A traceback's frame lines: file and function.
_FRAME = re.compile(r'File "([^"]+)", line \d+, in (\S+)')
#: Packages whose frames in a traceback mean the signal landed after start-up.
_LATE = ('/numpy/', '/rclpy/', '/rot_convert/core/')


def _echo_command(index):
    # A topic nobody publishes, waited for long enough that only the signal ends the run.
    return processes.module_command('rot_convert.commands.echo', f'/early_signal/absent_{index}',
                                    '--timeout', '60')


def _cli_echo_command(index):
    # rot-convert echo: the cli module first, then echo (neither imports numpy at import time).
    return processes.module_command('rot_convert.cli', 'echo', f'/early_signal/cli_{index}',
                                    '--timeout', '60')


def _node_command(index):
    return processes.node_command('-r', f'__node:=early_signal_{index}', '-p',
                                  'outputs:=[euler]')


COMMANDS = {'echo': _echo_command, 'cli_echo': _cli_echo_command, 'node': _node_command}


def _maps(child):
    try:
        with open(f'/proc/{child.pid}/maps') as f:
            return f.read()
    except OSError:
        return ''


def _wait_mapped(child, name, timeout=TIMEOUT):
    """Poll (every ms) until the child maps a shared object called `name`; return whether."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and child.running():
        if name in _maps(child):
            return True
        time.sleep(0.001)
    return False


def start_up_traceback(output):
    """Return whether `output` is a KeyboardInterrupt raised before rot_convert code ran."""
    frames = _FRAME.findall(output)
    if not frames or not output.rstrip().endswith('KeyboardInterrupt'):
        return False
    for path, function in frames:
        if any(part in path for part in _LATE):
            return False
        if '/rot_convert/' in path and function != '<module>':
            return False
    return True


def lost_in_start_up(output):
    """
    Return whether CPython dropped the KeyboardInterrupt in its own start-up.

    A KeyboardInterrupt raised inside a weakref callback of importlib's module locks is printed
    as "Exception ignored in: <function _get_module_lock.<locals>.cb ...>" and discarded, so the
    signal is lost and the process goes on.
    """
    return ('Exception ignored in: <function _get_module_lock' in output
            and 'KeyboardInterrupt' in output and not any(p in output for p in _LATE))


def _outcome(child):
    """Return (problem or None, how it ended) for a child sent SIGINT."""
    code = child.wait(LOST_WAIT)
    output = child.output()
    if code is None and lost_in_start_up(output):
        # Seen about once in a hundred runs with the signal in that window: a second Ctrl-C,
        # as a user would give, must then stop it cleanly.
        child.proc.send_signal(signal.SIGINT)
        code = child.wait(TIMEOUT)
        if code == 0:
            return None, "lost in the interpreter's start-up, the second SIGINT: exit 0"
        return f'second SIGINT: exit {code}\n{child.output()[-2000:]}', None
    if code is None:
        code = child.wait(TIMEOUT)
    if code == 0 and 'Traceback' not in output:
        return None, 'exit 0'
    if code == -signal.SIGINT and not output:
        return None, 'killed before the interpreter installed a handler'
    if code in (1, -signal.SIGINT) and start_up_traceback(output):
        return None, "in the interpreter's start-up"
    return f'exit {code}\n{child.output()[-2000:]}', None


@pytest.mark.parametrize('target', sorted(COMMANDS))
def test_sigint_at_fixed_moments_after_start(start_process, target):
    failures = []
    endings = {}
    for index, delay in enumerate(DELAYS):
        child = start_process(COMMANDS[target](index))
        time.sleep(delay)
        child.proc.send_signal(signal.SIGINT)
        problem, ending = _outcome(child)
        endings[delay] = ending
        if problem:
            failures.append(f'{target}, SIGINT {delay * 1e3:.0f} ms after start: {problem}')
    assert not failures, '\n'.join(failures)
    print(target, endings)  # shown with pytest -s: where the signals landed


@pytest.mark.parametrize('target', sorted(COMMANDS))
def test_sigint_while_numpy_is_imported(start_process, target):
    # Signals sent the moment numpy's extension appears: numpy's import is still running
    # (it imports tens of modules after mapping the extension). Here the handlers must already
    # be in place, so the exit is 0 and nothing is killed by the default action.
    failures = []
    for index in range(3):
        child = start_process(COMMANDS[target](100 + index))
        mapped = _wait_mapped(child, NUMPY_EXTENSION)
        child.proc.send_signal(signal.SIGINT)
        code = child.wait(TIMEOUT)
        output = child.output()
        if not mapped or code != 0 or 'Traceback' in output:
            failures.append(f'{target} run {index}: numpy mapped {mapped}, exit {code}\n'
                            f'{output[-2000:]}')
    assert not failures, '\n'.join(failures)
