"""
The commands' stop flag (rot_convert.startup.StopFlag) and the dispatcher's use of it.

Real signals sent to this process; the handlers in place before each test are put back after
it. ``rot-convert echo`` as a real process under signals: test_echo.py, test_early_signals.py.
"""

import os
import signal

import pytest

from rot_convert import cli
from rot_convert.startup import STOP_SIGNALS, StopFlag


@pytest.fixture(autouse=True)
def _keep_handlers():
    before = {signum: signal.getsignal(signum) for signum in STOP_SIGNALS}
    yield
    for signum, handler in before.items():
        signal.signal(signum, handler)


def test_a_signal_is_recorded_and_the_handlers_put_back():
    before = {signum: signal.getsignal(signum) for signum in STOP_SIGNALS}
    flag = StopFlag().install()
    assert all(signal.getsignal(signum) is flag for signum in STOP_SIGNALS)
    assert not flag.requested
    flag.restore()
    assert {signum: signal.getsignal(signum) for signum in STOP_SIGNALS} == before


def test_install_is_once_and_a_stop_leaves_the_signals_ignored():
    before = signal.getsignal(signal.SIGINT)
    flag = StopFlag().install()
    assert flag.install() is flag  # a second install keeps the first one's previous handlers
    os.kill(os.getpid(), signal.SIGTERM)
    os.kill(os.getpid(), signal.SIGINT)
    assert flag.requested and flag.received == [signal.SIGTERM, signal.SIGINT]
    flag.restore()
    assert all(signal.getsignal(signum) is signal.SIG_IGN for signum in STOP_SIGNALS)
    assert before is not signal.SIG_IGN


def test_rot_convert_echo_installs_the_handlers_once(monkeypatch, capsys):
    calls = []
    real = signal.signal

    def counting(signum, handler):
        calls.append((signum, handler))
        return real(signum, handler)

    monkeypatch.setattr(signal, 'signal', counting)
    # A bad option: refused before ROS is touched, after the dispatcher installed its flag.
    assert cli.main(['echo', '/x', '--to', 'matrix', '--to-convention', 'rzyx']) == 2
    assert 'applies only when the output representation is euler' in capsys.readouterr().err
    installed = [signum for signum, handler in calls if isinstance(handler, StopFlag)]
    assert sorted(installed) == sorted(STOP_SIGNALS)
