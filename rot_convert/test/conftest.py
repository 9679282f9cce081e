"""
Shared test set-up: ROS isolation, hypothesis profile, and real-process ROS helpers.

Every test session gets its own random ROS_DOMAIN_ID and localhost-only discovery, set here before
anything imports rclpy, so parallel sessions on one machine never hear each other. Processes a test
starts are stopped by the fixture that started them; every wait has a bounded timeout.
"""

import os
import pathlib
import random
import signal
import subprocess
import sys
import tempfile
import time

from hypothesis import settings
import pytest

from rot_convert.testing.vmath import (  # noqa: F401 - fixtures, found by pytest by name
    perturbed_vmath,
    vmath_session,
    vmath_test_seed,
)

os.environ['ROS_DOMAIN_ID'] = str(random.SystemRandom().randint(1, 100))
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.pop('ROS_STATIC_PEERS', None)
os.environ.setdefault('RCUTILS_COLORIZED_OUTPUT', '0')
os.environ['PYTHONUNBUFFERED'] = '1'

settings.register_profile('ci', derandomize=True, deadline=None, print_blob=True)
settings.load_profile(os.environ.get('HYPOTHESIS_PROFILE', 'ci'))

REPO = pathlib.Path(__file__).resolve().parents[2]
PACKAGE_SOURCE = REPO / 'rot_convert'
INSTALL = REPO / 'install'


def process_env(**extra):
    """Environment for a child process: this session's ROS isolation, the source tree first."""
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(
        p for p in (str(PACKAGE_SOURCE), env.get('PYTHONPATH', '')) if p)
    env.update(extra)
    return env


class ChildProcess:
    """A process started by a test, with its combined output kept in a temporary file."""

    def __init__(self, cmd, env=None):
        self.cmd = list(cmd)
        self._log = tempfile.NamedTemporaryFile(prefix='rot_convert_test_', suffix='.log')
        self.proc = subprocess.Popen(
            self.cmd, env=env or process_env(), stdin=subprocess.DEVNULL,
            stdout=self._log, stderr=subprocess.STDOUT, start_new_session=True)

    def output(self):
        """Everything the process printed so far."""
        with open(self._log.name, errors='replace') as f:
            return f.read()

    def wait(self, timeout):
        """Exit code, or None if it is still running after `timeout` seconds."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, sig=signal.SIGINT, timeout=5.0):
        """Send `sig`, wait up to `timeout` s, kill if needed; return (exit code, seconds)."""
        start = time.monotonic()
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        code = self.wait(timeout)
        elapsed = time.monotonic() - start
        if code is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=5)
        return code, elapsed

    def close(self):
        if self.proc.poll() is None:
            self.stop(signal.SIGKILL, timeout=5)
        self._log.close()


@pytest.fixture
def start_process():
    """Start a child process (argv list); every process started is stopped at teardown."""
    started = []

    def start(cmd, env=None):
        child = ChildProcess(cmd, env)
        started.append(child)
        return child

    yield start
    for child in started:
        child.close()


@pytest.fixture
def start_node(start_process):
    """Start the converter node as `python -m rot_convert --ros-args ARGS...`."""

    def start(*ros_args, env=None):
        cmd = [sys.executable, '-m', 'rot_convert']
        if ros_args:
            cmd += ['--ros-args', *ros_args]
        return start_process(cmd, env)

    return start


class RosHarness:
    """A test-side rclpy node with bounded spinning helpers."""

    def __init__(self, context):
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node

        self.node = Node(f'test_harness_{os.getpid()}_{random.randrange(1 << 30)}',
                         context=context)
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout):
        """Spin until predicate() is true; return whether it became true within `timeout` s."""
        deadline = time.monotonic() + timeout
        while not predicate():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            self.executor.spin_once(timeout_sec=min(0.05, remaining))
        return True

    def spin_for(self, seconds):
        """Spin for `seconds`, handling whatever arrives."""
        self.spin_until(lambda: False, seconds)

    def collect(self, msg_type, topic, qos=10):
        """Subscribe to `topic`; return the list that received messages are appended to."""
        received = []
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def wait_for_subscribers(self, publisher, count=1, timeout=10.0):
        return self.spin_until(lambda: publisher.get_subscription_count() >= count, timeout)

    def wait_for_publishers(self, topic, count=1, timeout=10.0):
        return self.spin_until(lambda: self.node.count_publishers(topic) >= count, timeout)

    def call(self, client, request, timeout=10.0):
        """Call a service and return its response, or None on timeout."""
        if not self.spin_until(client.service_is_ready, timeout):
            return None
        future = client.call_async(request)
        self.spin_until(future.done, timeout)
        return future.result() if future.done() else None

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.executor.shutdown(timeout_sec=1.0)


@pytest.fixture(scope='session')
def rclpy_context():
    """One rclpy context for the test process, shut down at the end of the session."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(context=context, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    yield context
    rclpy.try_shutdown(context=context)


@pytest.fixture
def ros(rclpy_context):
    """A fresh test node on this session's domain."""
    harness = RosHarness(rclpy_context)
    yield harness
    harness.close()


# -- Appended for the converter node and service tests (test_node_*.py, test_service*.py). ------

def node_command(*ros_args):
    """Argv of `python -m rot_convert [--ros-args ARGS...]`."""
    cmd = [sys.executable, '-m', 'rot_convert']
    if ros_args:
        cmd += ['--ros-args', *ros_args]
    return cmd


@pytest.fixture(scope='module')
def start_module_node():
    """Like start_node, but the node processes live until the end of the test module."""
    started = []

    def start(*ros_args, env=None):
        child = ChildProcess(node_command(*ros_args), env)
        started.append(child)
        return child

    yield start
    for child in started:
        child.close()


@pytest.fixture(scope='module')
def module_ros(rclpy_context):
    """A test node shared by the tests of one module (keeps discovery out of each test)."""
    harness = RosHarness(rclpy_context)
    yield harness
    harness.close()


def wait_for_service(ros, client, process=None, timeout=20.0):
    """Wait until `client`'s service is ready; fail with the process output if it is not."""
    if not ros.spin_until(client.service_is_ready, timeout):
        output = process.output() if process is not None else ''
        pytest.fail(f'service {client.srv_name} not ready after {timeout} s\n{output}')


_STAMPS = iter(range(1000, 1 << 30))


def stamp(msg, frame_id='test_frame'):
    """Give msg.header a unique stamp (sec) and `frame_id`; return the sec used as a key."""
    sec = next(_STAMPS)
    msg.header.stamp.sec = sec
    msg.header.stamp.nanosec = 987654321
    msg.header.frame_id = frame_id
    return sec


def with_stamp(received, sec):
    """Messages of `received` whose header.stamp.sec is `sec`."""
    return [m for m in received if m.header.stamp.sec == sec]


def publish_until(ros, publisher, msg, done, timeout=10.0, period=0.25):
    """Publish msg every `period` s until done() (discovery may drop the first); bounded."""
    deadline = time.monotonic() + timeout
    while True:
        publisher.publish(msg)
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return False
        if ros.spin_until(done, min(period, remaining)):
            return True


def latest_diagnostics(received, name_prefix):
    """The key/values of the newest DiagnosticStatus whose name starts with name_prefix."""
    for array in reversed(received):
        for status in array.status:
            if status.name.startswith(name_prefix):
                return {kv.key: kv.value for kv in status.values}
    return None
