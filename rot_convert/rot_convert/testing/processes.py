"""
The real-process harness shared by the ROS tests and the benchmark.

One place for what every test or bench that starts processes needs:

- ROS isolation: a random ``ROS_DOMAIN_ID`` and localhost-only discovery, set in this process's
  environment before rclpy loads, so children inherit it and parallel sessions never meet
  (:func:`isolate_ros_environment`);
- the child's environment, with the copy of ``rot_convert`` this process imports first on its
  path (:func:`process_env`);
- a child process with its combined output kept in a file, stopped with a bounded wait and its CPU
  and memory readable from /proc (:class:`ChildProcess`, :class:`ProcessGroup`);
- bounded spinning of any rclpy executor (:func:`spin_until`, :func:`spin_for`) and a test-side
  node that uses it (:class:`RosHarness`);
- the pytest fixtures built from them (``start_process``, ``start_node``, ``start_module_node``,
  ``rclpy_context``, ``ros``, ``module_ros``), which conftest.py imports.

Nothing here imports rclpy at import time: the ROS-free suite imports this package too. Every wait
has a timeout, in seconds.
"""

import json
import os
import pathlib
import random
import signal
import subprocess
import sys
import tempfile
import time

import pytest

import rot_convert

#: The directory holding the ``rot_convert`` package this process imports (the source tree's
#: ``rot_convert/`` or an install's site-packages); children get it first on PYTHONPATH.
PACKAGE_PARENT = pathlib.Path(rot_convert.__file__).resolve().parents[1]
#: Prefix of the one JSON line a child prints at the end (see :meth:`ChildProcess.result`).
RESULT_PREFIX = 'RESULT '


def isolate_ros_environment(domain_ids=range(1, 101), keep_domain=False):
    """
    Give this process (and so its children) a private ROS graph; return the domain id.

    A random ``ROS_DOMAIN_ID`` from `domain_ids` (with `keep_domain`, one already set is kept),
    ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``, no static peers, unbuffered Python output and
    no colour codes in logs. Call it before anything imports rclpy.
    """
    if not (keep_domain and os.environ.get('ROS_DOMAIN_ID', '').isdigit()):
        os.environ['ROS_DOMAIN_ID'] = str(random.SystemRandom().choice(domain_ids))
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.pop('ROS_STATIC_PEERS', None)
    os.environ.setdefault('RCUTILS_COLORIZED_OUTPUT', '0')
    os.environ['PYTHONUNBUFFERED'] = '1'
    return int(os.environ['ROS_DOMAIN_ID'])


def package_file(*parts):
    """
    Return the path of a file the package ships (``config/converter.yaml``, ``launch/...``).

    From the source tree when this process imports rot_convert from it, else from the package's
    share directory in the ament index (an installed workspace).
    """
    if (PACKAGE_PARENT / 'package.xml').is_file():
        return PACKAGE_PARENT.joinpath(*parts)
    from ament_index_python.packages import get_package_share_directory

    return pathlib.Path(get_package_share_directory('rot_convert')).joinpath(*parts)


def repository_root():
    """Return the repository checkout holding this rot_convert (with bench/), or None."""
    root = PACKAGE_PARENT.parent
    if (root / 'bench').is_dir() and (PACKAGE_PARENT / 'package.xml').is_file():
        return root
    return None


def process_env(**extra):
    """Return the environment for a child: this one, this process's rot_convert first, `extra`."""
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(
        p for p in (str(PACKAGE_PARENT), env.get('PYTHONPATH', '')) if p)
    env.update(extra)
    return env


def node_command(*ros_args):
    """Return the argv of ``python -m rot_convert [--ros-args ARGS...]`` (the converter node)."""
    cmd = [sys.executable, '-m', 'rot_convert']
    if ros_args:
        cmd += ['--ros-args', *ros_args]
    return cmd


def module_command(module, *args):
    """Return the argv of ``python -m MODULE ARGS...``."""
    return [sys.executable, '-m', module, *args]


class ChildProcess:
    """
    A process started by a test or the benchmark, in its own session.

    stdin is closed; stdout and stderr go together into a temporary file, so a child that prints
    a lot never blocks on a pipe, and :meth:`output` can be read at any time.
    """

    def __init__(self, cmd, env=None):
        self.cmd = list(cmd)
        self._log = tempfile.NamedTemporaryFile(prefix='rot_convert_child_', suffix='.log')
        self.proc = subprocess.Popen(
            self.cmd, env=env or process_env(), stdin=subprocess.DEVNULL,
            stdout=self._log, stderr=subprocess.STDOUT, start_new_session=True)

    @property
    def pid(self):
        """Return the child's process id."""
        return self.proc.pid

    def running(self):
        """Return whether the child has not exited yet."""
        return self.proc.poll() is None

    def output(self):
        """Return everything the process printed so far."""
        with open(self._log.name, errors='replace') as f:
            return f.read()

    def wait(self, timeout):
        """Return the exit code, or None if it is still running after `timeout` s."""
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None

    def wait_output(self, text, timeout):
        """Wait until `text` appears in the output (or the child exits); return whether it did."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if text in self.output():
                return True
            if not self.running():
                break
            time.sleep(0.05)
        return text in self.output()

    def result(self):
        """Return the dict of the child's last ``RESULT {json}`` line, or None."""
        found = None
        for line in self.output().splitlines():
            if line.startswith(RESULT_PREFIX):
                found = json.loads(line[len(RESULT_PREFIX):])
        return found

    def cpu_seconds(self):
        """Return the child's user + system CPU time in s, read from /proc/PID/stat."""
        with open(f'/proc/{self.pid}/stat') as f:
            # The command name (field 2) may hold spaces; the fields after its ')' are fixed.
            fields = f.read().rsplit(')', 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')

    def rss_mb(self):
        """Return the child's resident set size in MB (1e6 bytes), read from /proc/PID/statm."""
        with open(f'/proc/{self.pid}/statm') as f:
            pages = int(f.read().split()[1])
        return pages * os.sysconf('SC_PAGE_SIZE') / 1e6

    def stop(self, sig=signal.SIGINT, timeout=5.0):
        """Send `sig`, wait up to `timeout` s, kill if needed; return (exit code, seconds)."""
        start = time.monotonic()
        if self.running():
            self.proc.send_signal(sig)
        code = self.wait(timeout)
        elapsed = time.monotonic() - start
        if code is None:
            os.killpg(self.pid, signal.SIGKILL)
            self.proc.wait(timeout=5)
        return code, elapsed

    def close(self):
        """Stop the child if it still runs (SIGINT, then SIGKILL) and drop its output file."""
        if self.running():
            self.stop(signal.SIGINT, timeout=5.0)
        self._log.close()


class ProcessGroup:
    """Children started together and closed together (the fixtures' bookkeeping)."""

    def __init__(self):
        self.children = []

    def start(self, cmd, env=None):
        """Start `cmd` (an argv list) as a :class:`ChildProcess` and return it."""
        child = ChildProcess(cmd, env)
        self.children.append(child)
        return child

    def start_node(self, *ros_args, env=None):
        """Start the converter node with ``--ros-args ROS_ARGS`` and return it."""
        return self.start(node_command(*ros_args), env)

    def close(self):
        """Close every child started, newest first."""
        while self.children:
            self.children.pop().close()


# -- rclpy: spinning, a test-side node ---------------------------------------------------------

def spin_until(executor, predicate, timeout, step=0.05):
    """Spin `executor` until predicate() is true; return whether it was within `timeout` s."""
    deadline = time.monotonic() + timeout
    while not predicate():
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return False
        executor.spin_once(timeout_sec=min(step, remaining))
    return True


def spin_for(executor, seconds, step=0.05):
    """Spin `executor` for `seconds`, handling whatever arrives."""
    spin_until(executor, lambda: False, seconds, step)


def init_context(args=None):
    """Return a fresh, initialised rclpy Context that leaves signal handling to this process."""
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(args=args, context=context,
               signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    return context


class RosHarness:
    """A test-side rclpy node on its own executor, with bounded waits."""

    def __init__(self, context, name='test_harness', executor=None):
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node

        self.context = context
        self.node = Node(f'{name}_{os.getpid()}_{random.randrange(1 << 30)}', context=context)
        self.executor = executor or SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout):
        """Spin until predicate() is true; return whether it became true within `timeout` s."""
        return spin_until(self.executor, predicate, timeout)

    def spin_for(self, seconds):
        """Spin for `seconds`, handling whatever arrives."""
        spin_for(self.executor, seconds)

    def collect(self, msg_type, topic, qos=10):
        """Subscribe to `topic`; return the list that received messages are appended to."""
        received = []
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def wait_for_subscribers(self, publisher, count=1, timeout=10.0):
        """Return whether `publisher` has `count` subscribers within `timeout` s."""
        return self.spin_until(lambda: publisher.get_subscription_count() >= count, timeout)

    def wait_for_publishers(self, topic, count=1, timeout=10.0):
        """Return whether `topic` has `count` publishers within `timeout` s."""
        return self.spin_until(lambda: self.node.count_publishers(topic) >= count, timeout)

    def endpoint_qos(self, topic, kind, node_name=None, process=None, timeout=15.0):
        """
        Return the QoS profiles of `topic`'s endpoints once discovery shows at least one.

        `kind` is 'publisher' or 'subscription'; `node_name`, if given, keeps only that node's.
        Fails the test after `timeout` s, naming the topic (and `process`'s output), as
        wait_for_service does. Discovery reports endpoints one by one, so wait for each topic
        asked about, never only for the first.
        """
        getter = (self.node.get_publishers_info_by_topic if kind == 'publisher'
                  else self.node.get_subscriptions_info_by_topic)
        found = []

        def seen():
            found[:] = [i.qos_profile for i in getter(topic)
                        if node_name is None or i.node_name == node_name]
            return bool(found)

        if not self.spin_until(seen, timeout):
            output = process.output() if process is not None else ''
            pytest.fail(f'no {kind} on {topic} after {timeout} s\n{output}')
        return found

    def wait_for_service(self, client, process=None, timeout=20.0):
        """Wait until `client`'s service is ready; fail naming it (and `process`'s output)."""
        if not self.spin_until(client.service_is_ready, timeout):
            output = process.output() if process is not None else ''
            pytest.fail(f'service {client.srv_name} not ready after {timeout} s\n{output}')

    def call(self, client, request, timeout=10.0, attempts=2):
        """
        Call a service; return its response, or None if `attempts` calls got none in `timeout` s.

        A call with no answer is sent again: Fast DDS drops a response when the server has not
        yet matched the client's response reader (the server logs "failed to send response
        (timeout)"; compare ros2/rmw#372), which a loaded machine makes likelier. Pass
        attempts=1 for a request that must not be repeated (a lifecycle transition).
        """
        if not self.spin_until(client.service_is_ready, timeout):
            return None
        for _ in range(attempts):
            future = client.call_async(request)
            if self.spin_until(future.done, timeout):
                return future.result()
            client.remove_pending_request(future)
        return None

    def publish_until(self, publisher, msg, done, timeout=10.0, period=0.25):
        """Publish `msg` every `period` s until done() (discovery may drop the first); bounded."""
        deadline = time.monotonic() + timeout
        while True:
            publisher.publish(msg)
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            if self.spin_until(done, min(period, remaining)):
                return True

    def close(self):
        """Shut the executor down, then destroy the node."""
        self.executor.shutdown(timeout_sec=5.0)  # first: see rot_convert.ros.lifecycle
        self.node.destroy_node()


# -- pytest fixtures (conftest.py imports them) ------------------------------------------------

@pytest.fixture
def start_process():
    """Start a child process (argv list, env); every process started is stopped at teardown."""
    group = ProcessGroup()
    yield group.start
    group.close()


@pytest.fixture
def start_node():
    """Start the converter node as ``python -m rot_convert --ros-args ARGS...`` (env=...)."""
    group = ProcessGroup()
    yield group.start_node
    group.close()


@pytest.fixture(scope='module')
def start_module_node():
    """Start converter nodes as start_node does, stopped at the end of the test module."""
    group = ProcessGroup()
    yield group.start_node
    group.close()


@pytest.fixture(scope='session')
def rclpy_context():
    """Yield one rclpy context for the test process, shut down at the end of the session."""
    import rclpy

    context = init_context()
    yield context
    rclpy.try_shutdown(context=context)


@pytest.fixture
def ros(rclpy_context):
    """Yield a fresh test node (a RosHarness) on this session's domain."""
    harness = RosHarness(rclpy_context)
    yield harness
    harness.close()


@pytest.fixture(scope='module')
def module_ros(rclpy_context):
    """Yield a test node shared by the tests of one module (keeps discovery out of each test)."""
    harness = RosHarness(rclpy_context)
    yield harness
    harness.close()


@pytest.fixture
def converter(rclpy_context, request):
    """
    Yield make(**parameters): a real ConverterNode in this test process; destroyed at teardown.

    The nodes go into the namespace named by the test module's ``NS`` (default ``/inproc``);
    `parameters` are parameter overrides, as ``-p name:=value`` would give.
    """
    from rclpy.parameter import Parameter

    from rot_convert.ros.node import ConverterNode

    namespace = getattr(request.module, 'NS', '/inproc')
    made = []

    def make(**parameters):
        overrides = [Parameter(k, value=v) for k, v in parameters.items()]
        node = ConverterNode(context=rclpy_context, namespace=namespace,
                             parameter_overrides=overrides)
        made.append(node)
        return node

    yield make
    for node in made:
        node.destroy_node()
