"""
Soak (issue 24): 10 minutes at 80 % of the loss-free rate measured in the same run, five outputs.

Not part of any test run. One command, about 17 minutes (the search 5 to 7, the soak 10):
``python bench/soak.py`` (``--minutes 10 --fraction 0.8 --search-window 20``; the report is
JSON on stdout and in ``--json`` (default bench/soak_results.json), a summary on stderr at the
end, a progress line every 30 s). ``--minutes 1 --search-window 5`` for a quick look;
``--rate HZ`` skips the search (diagnostics only: not the soak the issue asks for).

Processes: the node; a publisher child (``soak.py publish``: the paced sends and nothing else);
``--receivers`` receiver children (``soak.py receive``: the five outputs counted, ~/out/pose
timed; default 1 process for all five); this driver (the node's /diagnostics, /proc, the rate
search's bookkeeping); a bare rclpy service (bench/bare_service.py); 8 service clients
(``soak.py client``). The driver once also published, from a thread beside the executor that
took the five outputs: one GIL for 1.6k sends and 7.9k receptions a second, so every stall of
one delayed the other and the sends came in bursts. The publisher and the receivers handle the
messages as CDR bytes (rclpy's serialized publish, raw subscriptions): deserializing the five
outputs cost the receiver 42 % of a core at 1.4k msg/s, and that receiver falling behind after
a stall was how the 10-minute soak failed before; on bytes it needs 28 % at 2k msg/s.

1. The node (``python -m rot_convert``, all five outputs, ~/in/pose reliable, every queue
   ``--depth`` deep, 10 000 by default: the node's documented ``qos_overrides`` parameters) is
   started and its highest loss-free rate is searched as rosbench does (steps of 1.5x, then 3
   bisections), but strictly (a rate passes only if its one trial does: no retry) and in
   windows of ``--search-window`` s (grace 0.5 s): a trial passes when every output got every
   message within the window plus the grace, so it needs the whole pipeline to sustain the
   rate for the window; short windows pass on a moment of free CPU (5 s windows found 3797
   msg/s on the loaded machine, and the soak at 80 % of it lost 83 %).
2. PoseStamped messages go to ~/in/pose at `fraction` of that rate for `minutes`; each carries
   its send time (CLOCK_MONOTONIC, shared by all processes) in ``pose.position.x``, which the
   node keeps on ~/out/pose: latency p50 / p99 from publication to ~/out/pose. The publisher
   reports its own lateness behind the schedule (a stall is caught up at once, and measured).
   The soak starts once the node has used under a fifth of a core for 2 s in a row: the failed
   trials' backlog drained (:func:`settle`). The node's RSS and CPU are sampled from /proc
   every second; the CPU of every process of the benchmark, the driver's garbage-collection
   time and the machine's idle and stolen CPU (/proc/stat: a VM's host taking the CPU shows as
   steal) are reported.
3. From before the rate search to the end, 8 client processes each call the node's ~/convert
   and a bare rclpy service (bench/bare_service.py) in turn, each `--call-rate` times a second,
   waiting up to 3 s per call and not re-sending; their counts start afresh with the soak
   (SIGUSR1), so the answered fractions of both services, reported side by side, are those of
   the same 10 minutes under the same load (unanswered calls under load are the DDS service
   stack's, ros2/rmw#372). The loss-free rate is thus measured with the service load on.

Required (the verdict in the report): zero messages lost on every output, no process crashed
(the node, the publisher, the bare service and every client exit 0, no traceback), node RSS
growth under 1 MB from the end of the warm-up (the first minute, or a tenth of a shorter run)
to the end.
"""

import argparse
import array
import datetime
import gc
import json
import os
import pathlib
import select
import signal
import statistics
import struct
import subprocess
import sys
import tempfile
import threading
import time

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / 'rot_convert'))  # the source tree, ahead of an installed one
sys.path.insert(0, str(HERE))

NODE_SERVICE = '/rot_convert/convert'
BARE_SERVICE = '/bench/bare/convert'
CLIENTS = 8
CALL_TIMEOUT = 3.0
SOAK_DEPTH = 10000
RSS_LIMIT_MB = 1.0
SETTLE_LIMIT = 180.0  # s the soak waits at most for the search's backlog to drain


# -- the client child: python bench/soak.py client RATE SERVICE... -------------------------------

def run_client(rate, services):
    """
    Call each of `services` in turn, each at `rate` calls per second, until SIGINT.

    Each call waits up to CALL_TIMEOUT s and is not re-sent. SIGUSR1 starts the counts afresh
    (the soak window begins); SIGINT ends the loop and prints one RESULT line per service.
    """
    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.signals import SignalHandlerOptions

    from rot_convert.testing import processes
    from rot_convert_interfaces.srv import ConvertRotation

    flags = {'stop': False, 'reset': False}
    signal.signal(signal.SIGINT, lambda *_: flags.update(stop=True))
    signal.signal(signal.SIGUSR1, lambda *_: flags.update(reset=True))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('soak_client_%d' % os.getpid())
    executor = EventsExecutor()  # waits in C++: a SingleThreadedExecutor cost 8 x 5 % of a core
    executor.add_node(node)
    clients = [node.create_client(ConvertRotation, name) for name in services]
    ready = all(processes.spin_until(executor, c.service_is_ready, 30.0, step=0.02)
                for c in clients)
    print('READY' if ready else 'NOT READY', flush=True)
    request = ConvertRotation.Request(from_representation='euler', values=[0.1, 0.2, 0.3],
                                      to_representation='quaternion')

    def fresh():
        return [{'sent': 0, 'answered': 0, 'failed_answers': 0, 'latencies': []}
                for _ in services]

    counts = fresh()
    rounds = 0
    start = time.monotonic()
    while not flags['stop']:
        if flags['reset']:
            flags['reset'] = False
            counts, rounds, start = fresh(), 0, time.monotonic()
        due = start + rounds / rate
        if due > time.monotonic():
            time.sleep(due - time.monotonic())
        rounds += 1
        for client, count in zip(clients, counts, strict=True):
            t0 = time.perf_counter()
            future = client.call_async(request)
            count['sent'] += 1
            executor.spin_until_future_complete(future, timeout_sec=CALL_TIMEOUT)
            if future.done():
                count['latencies'].append(time.perf_counter() - t0)
                count['answered'] += 1
                count['failed_answers'] += not future.result().success
            else:
                client.remove_pending_request(future)
    result = {}
    for name, count in zip(services, counts, strict=True):
        latencies = count.pop('latencies')
        count['latency_median_ms'] = statistics.median(latencies) * 1e3 if latencies else None
        count['latency_max_ms'] = max(latencies) * 1e3 if latencies else None
        result[name] = count
    print(processes.RESULT_PREFIX + json.dumps(result), flush=True)
    executor.shutdown(timeout_sec=2.0)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


# -- the messages as CDR bytes --------------------------------------------------------------------

# Both children handle the messages as CDR bytes (little-endian, after a 4-byte encapsulation
# header): a stamped message starts with header.stamp.sec (int32) and .nanosec (uint32), then
# header.frame_id (uint32 length with the NUL, the characters).
_STAMP_SEC, _STAMP_NANOSEC, _FRAME_ID = 4, 8, 12
_uint_at = struct.Struct('<I').unpack_from


def _pose_x_offset(cdr):
    """Return where a serialized PoseStamped's pose.position.x (float64) is in `cdr`."""
    if cdr[1] != 1:
        raise ValueError('not little-endian CDR: encapsulation %r' % bytes(cdr[:4]))
    end_of_frame_id = _FRAME_ID + 4 + _uint_at(cdr, _FRAME_ID)[0]
    return 4 + (end_of_frame_id - 4 + 7) // 8 * 8  # float64 aligned to 8 within the body


# -- the publisher child: python bench/soak.py publish TOPIC --------------------------------------

def run_publisher(topic, depth):
    """
    Publish PoseStamped on `topic` at paced rates, as told on stdin, until EOF or SIGINT.

    Each stdin line ``PHASE TOTAL RATE`` sends TOTAL messages at RATE per second: message `seq`
    is due ``seq / RATE`` s after the start and carries ``header.stamp = (PHASE, seq)`` and its
    send time (``time.monotonic()``, a clock every process on the host shares) in
    ``pose.position.x``, which the node keeps on ``~/out/pose``. A stall is caught up at once
    (every message already due goes out back to back) and measured: each message's lateness
    behind its due time. Once a second it prints ``PROGRESS sent worst_lateness``, at the end
    ``DONE {json}``. Nothing but the publishing runs here, so the driver's receiving and
    spinning can neither delay it nor be delayed by it.
    """
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.serialization import serialize_message
    from rclpy.signals import SignalHandlerOptions

    stop = {'now': False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(now=True))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('soak_publisher_%d' % os.getpid())
    qos = QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)
    publisher = node.create_publisher(PoseStamped, topic, qos)
    msg = PoseStamped()
    msg.header.frame_id = 'bench'
    msg.pose.orientation.x, msg.pose.orientation.w = 0.1, 0.99498743710662
    # Sent serialized (rclpy's publish of bytes): one message's CDR, its stamp and position.x
    # written in place; a message object would be converted and serialized on every send.
    cdr = bytearray(serialize_message(msg))
    x_offset = _pose_x_offset(cdr)
    put_int, put_uint, put_double = (struct.Struct(f).pack_into for f in ('<i', '<I', '<d'))
    deadline = time.monotonic() + 30.0
    while publisher.get_subscription_count() < 1 and time.monotonic() < deadline:
        time.sleep(0.05)
    gc.freeze()  # nothing made so far is ever collected; the loop below allocates no containers
    print('READY' if publisher.get_subscription_count() else 'NOT MATCHED', flush=True)
    clock = time.monotonic
    for line in sys.stdin:
        if stop['now']:
            break
        phase, total, rate = line.split()
        total, rate = int(total), float(rate)
        lateness = array.array('d', bytes(8 * total))
        put_int(cdr, _STAMP_SEC, int(phase))
        start = clock()
        next_progress = start + 1.0
        worst = 0.0
        seq = 0
        while seq < total and not stop['now']:
            now = clock()
            due = min(total, int((now - start) * rate) + 1)
            while seq < due:
                now = clock()
                late = now - start - seq / rate
                lateness[seq] = late
                worst = max(worst, late)
                put_uint(cdr, _STAMP_NANOSEC, seq)
                put_double(cdr, x_offset, now)
                publisher.publish(bytes(cdr))
                seq += 1
            if now >= next_progress:
                print('PROGRESS %d %.6f' % (seq, worst), flush=True)
                worst, next_progress = 0.0, now + 1.0
            wait = start + seq / rate - clock()
            if wait > 0:
                time.sleep(wait)
        elapsed = clock() - start
        late = sorted(lateness[:seq])
        print('DONE ' + json.dumps({
            'sent': seq, 'seconds': elapsed,
            'lateness_p50_ms': _percentile(late, 0.5) * 1e3 if late else None,
            'lateness_p99_ms': _percentile(late, 0.99) * 1e3 if late else None,
            'lateness_max_ms': late[-1] * 1e3 if late else None}), flush=True)
    node.destroy_publisher(publisher)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


# -- the receiver child: python bench/soak.py receive TOPIC TYPE DEPTH ----------------------------

def spin_slices(executor, predicate, timeout, step=0.05):
    """
    Spin `executor` in slices of `step` s until predicate() is true; return whether it was.

    A slice of ``spin_until_future_complete`` dispatches everything that arrives within it in
    the executor (``spin_once`` returns to Python after every callback). Its future is completed
    by a timer thread: rclpy's EventsExecutor (7.1) returns at its timeout only once its queue is
    empty, so while the process is behind a timeout alone would not end the slice.
    """
    from rclpy.task import Future

    deadline = time.monotonic() + timeout
    while not predicate():
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            return False
        end = Future()  # no executor: its done callbacks run in the timer's thread
        timer = threading.Timer(min(step, remaining), end.set_result, (None,))
        timer.start()
        executor.spin_until_future_complete(end, timeout_sec=min(step, remaining))
        timer.cancel()
    return True


def run_receiver(depth, topics):
    """
    Count the messages per phase (``header.stamp.sec``) on each of `topics` until stdin ends.

    `topics` alternate names and types (``package/msg/Name``). Prints ``READY`` once the node
    publishes on all of them, then ``COUNT index phase n`` whenever a count changed (at most
    every 50 ms). A PoseStamped topic (~/out/pose) is also timed: now minus the send time the
    publisher put in ``pose.position.x``; stdin ``LATENCY phase`` prints ``LATENCY {json}`` with
    that phase's percentiles. SIGINT ends it too.
    """
    import importlib

    import rclpy
    from rclpy.experimental import EventsExecutor
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from rclpy.signals import SignalHandlerOptions

    stop = {'now': False}
    signal.signal(signal.SIGINT, lambda *_: stop.update(now=True))
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node('soak_receiver_%d' % os.getpid())
    counts = [{} for _ in topics[::2]]  # per topic: phase -> messages
    latency = {'phase': None, 'values': array.array('d')}
    clock = time.monotonic

    phase_of = struct.Struct('<i').unpack_from
    double_at = struct.Struct('<d').unpack_from

    def make_callback(count, timed):
        def callback(data):  # the message's CDR bytes (a raw subscription): see _pose_x_offset
            now = clock()
            phase = phase_of(data, _STAMP_SEC)[0]
            count[phase] = count.get(phase, 0) + 1
            if timed:
                if phase != latency['phase']:
                    latency['phase'], latency['values'] = phase, array.array('d')
                latency['values'].append(now - double_at(data, _pose_x_offset(data))[0])
        return callback

    qos = QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)
    subs = []
    for count, topic, type_name in zip(counts, topics[::2], topics[1::2], strict=True):
        package, _, name = type_name.split('/')
        msg_type = getattr(importlib.import_module(package + '.msg'), name)
        subs.append(node.create_subscription(
            msg_type, topic, make_callback(count, name == 'PoseStamped'), qos, raw=True))
    executor = EventsExecutor()
    executor.add_node(node)
    matched = spin_slices(executor, lambda: all(s.get_publisher_count() for s in subs), 30.0)
    gc.freeze()
    print('READY' if matched else 'NOT MATCHED', flush=True)
    os.set_blocking(sys.stdin.fileno(), False)
    reported, partial = {}, b''
    while not stop['now']:
        spin_slices(executor, lambda: False, 0.05)
        for index, count in enumerate(counts):
            for phase, n in list(count.items()):
                if reported.get((index, phase)) != n:
                    reported[index, phase] = n
                    print('COUNT %d %d %d' % (index, phase, n), flush=True)
        if not select.select([sys.stdin], [], [], 0)[0]:
            continue
        chunk = os.read(sys.stdin.fileno(), 4096)
        if not chunk:
            break
        *lines, partial = (partial + chunk).split(b'\n')
        for line in lines:
            word, _, phase = line.decode().partition(' ')
            if word == 'LATENCY':
                values = sorted(latency['values']) if latency['phase'] == int(phase) else []
                print('LATENCY ' + json.dumps({
                    'samples': len(values),
                    'p50_ms': _percentile(values, 0.5) * 1e3 if values else None,
                    'p99_ms': _percentile(values, 0.99) * 1e3 if values else None,
                    'max_ms': values[-1] * 1e3 if values else None}), flush=True)
    executor.shutdown(timeout_sec=2.0)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


# -- the soak -------------------------------------------------------------------------------------

def _type_name(msg_type):
    """Return 'package/msg/Name' of a message class."""
    return '%s/msg/%s' % (msg_type.__module__.split('.')[0], msg_type.__name__)


def _percentile(sorted_values, fraction):
    last = len(sorted_values) - 1
    return sorted_values[min(last, int(round(fraction * last)))]


def _machine_jiffies():
    """Return (idle, steal, total) CPU time of the whole machine so far, in clock ticks."""
    with open('/proc/stat') as f:
        ticks = [int(x) for x in f.readline().split()[1:9]]  # user .. steal
    return ticks[3] + ticks[4], ticks[7], sum(ticks)


def _machine_percent(before, after):
    """Return the machine's (idle, stolen) CPU between two _machine_jiffies(), in % of all."""
    total = max(1, after[2] - before[2])
    return 100 * (after[0] - before[0]) / total, 100 * (after[1] - before[1]) / total


def _crash_free(child, code):
    return code == 0 and 'Traceback' not in child.output()


def start_node(rosbench):
    """Start the node: all five outputs, ~/in/pose reliable, every queue SOAK_DEPTH deep."""
    from rot_convert.testing import processes

    over = 'qos_overrides.%spose.subscription.' % rosbench.NODE_IN
    args = ['-p', over + 'reliability:=reliable', '-p', over + 'depth:=%d' % SOAK_DEPTH]
    for name in rosbench.ALL_OUTPUTS:
        args += ['-p', 'qos_overrides.%s%s.publisher.depth:=%d'
                 % (rosbench.NODE_OUT, name, SOAK_DEPTH)]
    return processes.ChildProcess(processes.node_command(*args), rosbench.child_env('events'))


class NodeCounters:
    """The node's own counts of ~/in/pose, from its /diagnostics: where a loss happened."""

    def __init__(self, driver):
        from diagnostic_msgs.msg import DiagnosticArray

        self.values = {}
        self.sub = driver.node.create_subscription(DiagnosticArray, '/diagnostics',
                                                   self._on_diagnostics, 10)

    def _on_diagnostics(self, array):
        for status in array.status:
            if status.name.endswith(': converter'):
                self.values = {v.key: v.value for v in status.values}

    def snapshot(self):
        """Return (received, converted) of ~/in/pose and published per output, as ints."""
        kv = self.values
        published = {k.split()[0][4:]: int(v) for k, v in kv.items()
                     if k.startswith('out/') and k.endswith(' published')}
        return {'received': int(kv.get('in/pose received', -1)),
                'converted': int(kv.get('in/pose converted', -1)), 'published': published}


class GcClock:
    """Time this process spends in the cyclic garbage collector, per generation (seconds)."""

    def __init__(self):
        self.seconds = [0.0, 0.0, 0.0]
        self.count = [0, 0, 0]
        self._t0 = 0.0
        gc.callbacks.append(self._callback)

    def _callback(self, phase, info):
        if phase == 'start':
            self._t0 = time.perf_counter()
        else:
            generation = info['generation']
            self.seconds[generation] += time.perf_counter() - self._t0
            self.count[generation] += 1

    def close(self):
        gc.callbacks.remove(self._callback)


class LineChild:
    """A child of this script, told what to do on stdin, that answers in lines on stdout."""

    def __init__(self, args, env, prefix):
        self._log = tempfile.NamedTemporaryFile(prefix=prefix, suffix='.log')
        self.proc = subprocess.Popen(
            [sys.executable, str(pathlib.Path(__file__).resolve()), *args],
            env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._log,
            text=True, start_new_session=True)
        os.set_blocking(self.proc.stdout.fileno(), False)
        self._partial = b''  # read from the pipe itself: a buffered reader would hold lines back
        self.ready = False

    def cpu_seconds(self):
        """Return the child's user + system CPU time so far, in s."""
        with open(f'/proc/{self.proc.pid}/stat') as f:
            fields = f.read().rsplit(')', 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')

    def poll(self):
        """Read what the child printed so far (without blocking); return whether it lives."""
        while select.select([self.proc.stdout], [], [], 0)[0]:
            chunk = os.read(self.proc.stdout.fileno(), 65536)
            if not chunk:
                return False
            *lines, self._partial = (self._partial + chunk).split(b'\n')
            for line in lines:
                self._line(line.decode())
        return self.proc.poll() is None

    def tell(self, line):
        """Send one command line to the child."""
        self.proc.stdin.write(line + '\n')
        self.proc.stdin.flush()

    def _line(self, line):
        raise NotImplementedError

    def stop(self, timeout=10.0):
        """End the child (EOF on stdin, then SIGINT, then SIGKILL); return (exit code, output)."""
        try:
            self.proc.stdin.close()
        except OSError:
            pass
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.send_signal(signal.SIGINT)
            try:
                code = self.proc.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                code = self.proc.wait(timeout=5)
        with open(self._log.name, errors='replace') as f:
            output = f.read()
        self._log.close()
        return code, output


class Publisher(LineChild):
    """The publisher child (:func:`run_publisher`): paced sends on the node's ~/in/pose."""

    def __init__(self, topic, env):
        super().__init__(['publish', topic, str(SOAK_DEPTH)], env, 'soak_publisher_')
        self.sent, self.worst = 0, 0.0  # from the latest PROGRESS line
        self.done = None  # the latest DONE report

    def _line(self, line):
        word, _, rest = line.strip().partition(' ')
        if word == 'READY':
            self.ready = True
        elif word == 'PROGRESS':
            sent, worst = rest.split()
            self.sent, self.worst = int(sent), max(self.worst, float(worst))
        elif word == 'DONE':
            self.done = json.loads(rest)

    def start(self, phase, total, rate):
        """Start sending `total` messages of `phase` at `rate`; :attr:`done` is set at the end."""
        self.done, self.sent, self.worst = None, 0, 0.0
        self.tell('%d %d %r' % (phase, total, rate))

    def take_worst(self):
        """Return the worst lateness (s) reported since the last call, and forget it."""
        worst, self.worst = self.worst, 0.0
        return worst


class Receiver(LineChild):
    """A receiver child (:func:`run_receiver`): some of the node's output topics, counted."""

    def __init__(self, topics, env):
        args = [str(SOAK_DEPTH)] + [x for topic in topics for x in topic]
        super().__init__(['receive', *args], env, 'soak_receiver_')
        self.topics = [name for name, _ in topics]
        self.counts = [{} for _ in topics]  # per topic: phase -> messages received
        self.latency = None  # the latest LATENCY report

    def _line(self, line):
        word, _, rest = line.strip().partition(' ')
        if word == 'READY':
            self.ready = True
        elif word == 'COUNT':
            index, phase, n = rest.split()
            self.counts[int(index)][int(phase)] = int(n)
        elif word == 'LATENCY':
            self.latency = json.loads(rest)


def soak_classes(rosbench):
    """Return (SoakDriver, SoakTarget): rosbench's Driver and Target with the soak's changes."""

    class SoakDriver(rosbench.Driver):
        """
        rosbench's driver, spun in slices (:func:`spin_slices`), polling the children each slice.

        It takes only the node's /diagnostics; the outputs go to the receiver children.
        """

        def __init__(self):
            super().__init__()
            self.pollers = []

        def spin_until(self, predicate, timeout, step=0.05):
            def polled():
                for poll in self.pollers:
                    poll()
                return predicate()
            return spin_slices(self.executor, polled, timeout, step)

    class SoakTarget(rosbench.Target):
        """
        rosbench's view of the node: sends by the publisher child, counts by the receivers.

        The five outputs are shared out over ``--receivers`` children (1 to 5): one process
        taking all five costs the least CPU; on the loaded machine it fell behind while the node
        kept up, so it can be spread.
        """

        def __init__(self, driver, child, publisher, receivers):
            self.driver, self.label, self.child = driver, 'node', child
            self.publisher, self.receivers = publisher, receivers
            self.slots = [(r, i) for r in receivers for i in range(len(r.topics))]
            self.topics_out = [r.topics[i] for r, i in self.slots]
            self.phase = 0
            self.counts = [0] * len(self.slots)
            self.on_reply = None
            self.trial_log, self.cpu_log, self.send_reports, self.subs = [], [], [], []
            driver.pollers.append(self._poll)

        def _poll(self):
            for receiver in self.receivers:
                if not receiver.poll():
                    raise RuntimeError('a receiver child exited: %s' % receiver.topics)
            for index, (receiver, slot) in enumerate(self.slots):
                self.counts[index] = receiver.counts[slot].get(self.phase, 0)

        def ready(self, timeout=30.0):
            """Wait for every child to match the node, then for one full round trip."""
            children = [self.publisher, *self.receivers]

            def all_ready():
                self.publisher.poll()  # the receivers are polled by the driver
                return all(c.ready for c in children)

            if not self.driver.spin_until(all_ready, timeout):
                raise RuntimeError('the publisher or a receiver did not match the node\n%s'
                                   % self.child.output())
            deadline = time.monotonic() + timeout
            while time.monotonic() < deadline:
                self.new_phase()
                self.paced_send(1, 100.0, 10.0)
                if self.driver.spin_until(lambda: min(self.counts) >= 1, 1.0):
                    self.new_phase()
                    return
            raise RuntimeError('node: no reply\n%s' % self.child.output())

        def latency(self, timeout=30.0):
            """Return the ~/out/pose receiver's latency report of this phase."""
            pose = self.slots[self.topics_out.index(rosbench.NODE_OUT + 'pose')][0]
            pose.latency = None
            pose.tell('LATENCY %d' % self.phase)
            self.driver.spin_until(lambda: pose.latency is not None, timeout)
            return pose.latency or {}

        def rate_search(self, window, grace, start_rate, bisections):
            """
            Search the highest loss-free rate as rosbench does, but strictly (generator).

            A rate passes only if its one trial does. Rosbench retries a failed trial once (a
            hiccup should not end a speed search); for a rate to soak at, a pass after a failure
            at the same rate is luck, not a rate the pipeline sustains. A trial in which the
            publisher fell 3 % behind fails too. Steps of 1.5x until a trial fails, then
            `bisections` bisections.
            """
            self.trial_log, self.cpu_log = [], []
            best, fail, rate = 0.0, None, start_rate
            while fail is None:
                ok, achieved = yield rate
                if ok and achieved >= 0.97 * rate:
                    best, rate = rate, rate * 1.5
                else:
                    fail = rate
            lo, hi = best, fail
            for _ in range(bisections if lo > 0 else 0):
                mid = (lo * hi) ** 0.5
                ok, achieved = yield mid
                if ok and achieved >= 0.97 * mid:
                    lo = mid
                else:
                    hi = mid
            return {'max_rate_hz': lo, 'first_failing_hz': hi, 'driver_limited': False,
                    'trials': self.trial_log, 'cpu': self.cpu_log}

        def paced_send(self, total, rate, timeout):
            """Have the publisher child send `total` at `rate` while spinning; return seconds."""
            pub = self.publisher
            if not pub.poll():
                raise RuntimeError('the publisher child exited')
            pub.start(self.phase, total, rate)
            if not self.driver.spin_until(lambda: not pub.poll() or pub.done, timeout):
                raise RuntimeError('the publisher child did not finish in %.0f s' % timeout)
            if pub.done is None:
                raise RuntimeError('the publisher child exited')
            self.send_reports.append(pub.done)
            return pub.done['seconds']

    return SoakDriver, SoakTarget


def settle(driver, child, busy=0.2, quiet=2, limit=SETTLE_LIMIT):
    """
    Spin until the node used under `busy` of a core in each of `quiet` seconds in a row.

    Return the seconds it took (at most `limit`: then the soak starts anyway, and the report
    says so). The rate search's failed trials leave the node a backlog (10 000-deep queues
    full, repairs under way) that can take a minute to drain; a soak started on it fails from
    its first second. The node's CPU tells when it is done: its /diagnostics cannot, as its
    timer waits behind the backlog in the same executor (counts unchanged for 2 s were taken
    for quiet once, with 170 000 messages still queued).
    """
    t0 = time.monotonic()
    calm = 0
    cpu = child.cpu_seconds()
    while calm < quiet and time.monotonic() - t0 < limit:
        driver.spin_until(lambda: False, 1.0)
        now = child.cpu_seconds()
        calm = calm + 1 if now - cpu < busy else 0
        cpu = now
    return time.monotonic() - t0


def soak(driver, node, seconds, rate, log, others):
    """
    Publish at `rate` for `seconds`; return the topic figures (counts, latency, RSS, CPU).

    `others` maps a label to a list of objects with ``cpu_seconds()``: the CPU they use beside
    the node and the driver is reported per label.
    """
    total = int(rate * seconds)
    gc_clock = GcClock()
    counters = NodeCounters(driver)
    settle_seconds = settle(driver, node.child)
    log('the node settled in %.0f s; soaking' % settle_seconds)
    counters.values = {}
    driver.spin_until(lambda: counters.values, 5.0)  # a report made after the settling
    before = counters.snapshot()
    node.new_phase()
    last = [t.rsplit('/', 1)[1] for t in node.topics_out].index('pose')  # ~/out/pose

    warm_up = min(60.0, seconds / 10)
    samples = []  # (seconds, node RSS MB, node CPU s)
    trace = []  # per second: what the 30 s notes and the report's trace are made of
    pub = node.publisher

    def cpu_of_others():
        return {label: sum(p.cpu_seconds() for p in procs) for label, procs in others.items()}

    t0 = time.monotonic()
    cpu0, own0, others0 = node.child.cpu_seconds(), sum(os.times()[:2]), cpu_of_others()
    machine = [_machine_jiffies()]
    pub.start(node.phase, total, rate)
    next_note = 30.0
    noted = {'t': 0.0, 'cpu': 0.0, 'own': 0.0, 'gc': 0.0, 'late': 0.0, 'jiffies': machine[0]}
    try:
        while pub.poll() and pub.done is None:
            driver.spin_until(lambda: not pub.poll() or pub.done, 1.0)
            t = time.monotonic() - t0
            samples.append((t, node.child.rss_mb(), node.child.cpu_seconds() - cpu0))
            machine.append(_machine_jiffies())
            idle, steal = _machine_percent(*machine[-2:])
            row = {'idle': idle, 'steal': steal, 't': t, 'cpu': samples[-1][2],
                   'own': sum(os.times()[:2]) - own0, 'gc': sum(gc_clock.seconds),
                   'sent': pub.sent,
                   'in': counters.snapshot()['received'] - before['received'],
                   'out': node.counts[last], 'late': pub.take_worst()}
            trace.append(row)
            if t >= next_note:
                span = t - noted['t']
                idle, steal = _machine_percent(noted['jiffies'], machine[-1])
                log('  %4.0f s: sent %d, node got %d, out/pose %d; last %.0f s: node CPU %.0f %%,'
                    ' driver CPU %.0f %% (gc %.2f s), publisher %.3f s late at worst; RSS %.2f MB;'
                    ' machine idle %.0f %%, stolen %.1f %%'
                    % (t, row['sent'], row['in'], row['out'], span,
                       100 * (row['cpu'] - noted['cpu']) / span,
                       100 * (row['own'] - noted['own']) / span, row['gc'] - noted['gc'],
                       max(r['late'] for r in trace if r['t'] > noted['t']), samples[-1][1],
                       idle, steal))
                noted = {**row, 'jiffies': machine[-1]}
                next_note += 30.0
        if pub.done is None:
            raise RuntimeError('the publisher child exited during the soak')
        elapsed = pub.done['seconds']
        driver.spin_until(lambda: min(node.counts) >= total, 30.0)  # the last in flight
        lag = time.monotonic() - t0 - elapsed
        driver.spin_until(lambda: False, 1.5)  # duplicates would come now; and a last report
        latency = node.latency()
    finally:
        gc_clock.close()
    wall = time.monotonic() - t0
    cpu_others = {label: round(100 * (v - others0[label]) / wall, 1)
                  for label, v in cpu_of_others().items()}
    own_cpu = 100 * (sum(os.times()[:2]) - own0) / wall
    cpu_others['receivers (%d)' % len(node.receivers)] = cpu_others.pop('receivers')
    after = counters.snapshot()
    driver.node.destroy_subscription(counters.sub)
    counts = dict(zip(node.topics_out, node.counts, strict=True))
    node.new_phase()
    after_warm_up = next(rss for t, rss, _ in samples if t >= warm_up)
    return {
        'rate_hz': rate, 'seconds': seconds, 'sent': pub.done['sent'],
        'settle_seconds': round(settle_seconds, 1), 'settled': settle_seconds < SETTLE_LIMIT,
        'send_rate_held_hz': pub.done['sent'] / elapsed,
        'publisher_lateness_ms': {k[9:-3]: pub.done[k] for k in pub.done
                                  if k.startswith('lateness_')},
        'received': counts,
        'lost': {topic: total - n for topic, n in counts.items()},
        'latency_p50_ms': latency.get('p50_ms'), 'latency_p99_ms': latency.get('p99_ms'),
        'latency_max_ms': latency.get('max_ms'), 'latency_samples': latency.get('samples'),
        'last_output_after_last_input_s': round(lag, 2),
        'warm_up_s': warm_up,
        'node_rss_start_mb': samples[0][1], 'node_rss_after_warm_up_mb': after_warm_up,
        'node_rss_end_mb': samples[-1][1], 'node_rss_max_mb': max(s[1] for s in samples),
        'node_rss_growth_after_warm_up_mb': samples[-1][1] - after_warm_up,
        'node_cpu_percent_mean': 100.0 * samples[-1][2] / samples[-1][0],
        # CPU (% of one core, mean over the soak) of the benchmark's own processes
        'cpu_percent_mean': {'driver': round(own_cpu, 1), **cpu_others},
        # The node's own counts over the soak (its /diagnostics): what reached it and what it
        # published; a loss between these and `received` above is the driver's side.
        'node_received': after['received'] - before['received'],
        'node_converted': after['converted'] - before['converted'],
        'node_published': {k: v - before['published'].get(k, 0)
                           for k, v in after['published'].items()},
        'node_rss_every_30_s_mb': [round(rss, 2) for t, rss, _ in samples[29::30]],
        'driver_gc_seconds': [round(x, 3) for x in gc_clock.seconds],
        'driver_gc_collections': gc_clock.count,
        # every 10 s: seconds, sent, node received, ~/out/pose received, publisher's lateness
        # (s, worst), the machine's idle and stolen CPU (% of all cores, least and most of a
        # 1 s sample: a VM's host taking the CPU shows as steal)
        'trace_every_10_s': [[round(r['t']), r['sent'], r['in'], r['out'],
                              round(max(x['late'] for x in trace[i - 9:i + 1]), 3),
                              round(min(x['idle'] for x in trace[i - 9:i + 1]), 1),
                              round(max(x['steal'] for x in trace[i - 9:i + 1]), 1)]
                             for i, r in enumerate(trace) if i % 10 == 9],
        'machine_idle_percent_mean': round(_machine_percent(machine[0], machine[-1])[0], 1),
        'machine_steal_percent_mean': round(_machine_percent(machine[0], machine[-1])[1], 2),
        'machine_steal_percent_max_1_s': round(max(r['steal'] for r in trace), 1),
    }


def start_clients(rate, processes):
    """Start the CLIENTS client processes, each calling the node's and the bare service."""
    cmd = [sys.executable, str(pathlib.Path(__file__).resolve()), 'client', str(rate),
           NODE_SERVICE, BARE_SERVICE]
    return [processes.ChildProcess(cmd, processes.process_env()) for _ in range(CLIENTS)]


def client_figures(clients):
    """Stop the clients; return per service the answered fraction, and the crashed clients."""
    results, crashed = [], 0
    for child in clients:
        code, _ = child.stop(signal.SIGINT, timeout=CALL_TIMEOUT * 2 + 10.0)
        result = child.result()
        if result is None or not _crash_free(child, code):
            crashed += 1
        else:
            results.append(result)
    out = {'clients': len(clients), 'clients_crashed': crashed}
    for label, name in (('node', NODE_SERVICE), ('bare', BARE_SERVICE)):
        rows = [r[name] for r in results]
        sent = sum(r['sent'] for r in rows)
        answered = sum(r['answered'] for r in rows)
        out[label] = {
            'service': name, 'calls_sent': sent, 'calls_answered': answered,
            'answered_fraction': answered / sent if sent else None,
            'failed_answers': sum(r['failed_answers'] for r in rows),
            'latency_median_ms_per_client': [r['latency_median_ms'] for r in rows],
            'latency_max_ms': max((r['latency_max_ms'] or 0.0) for r in rows) if rows else None}
    return out


def run(minutes, fraction, call_rate, log, search_window=20.0, fixed_rate=None,
        n_receivers=1):
    import rosbench
    from rot_convert.testing import processes

    rosbench.DEPTH = SOAK_DEPTH  # the driver's queues as deep as the node's
    out = {'date': datetime.datetime.now(datetime.UTC).isoformat(timespec='seconds'),
           'minutes': minutes, 'fraction': fraction, 'clients_per_service': CLIENTS,
           'calls_per_second_per_client': call_rate, 'cpus': os.cpu_count(),
           'depth': SOAK_DEPTH, 'receivers': n_receivers,
           'load_average_start': os.getloadavg()}
    from rot_convert.ros.topics import OUTPUTS

    soak_driver, soak_target = soak_classes(rosbench)
    driver = soak_driver()
    child = start_node(rosbench)
    bare = processes.ChildProcess([sys.executable, str(HERE / 'bare_service.py'),
                                   '--service', BARE_SERVICE], rosbench.child_env('events'))
    publisher = Publisher(rosbench.NODE_IN + 'pose', processes.process_env())
    topics = [(rosbench.NODE_OUT + topic.name, _type_name(topic.msg_type)) for topic in OUTPUTS]
    receivers = [Receiver(topics[i::n_receivers], processes.process_env())
                 for i in range(n_receivers)]
    node = None
    clients = []
    try:
        node = soak_target(driver, child, publisher, receivers)
        node.ready()
        clients = start_clients(call_rate, processes)
        for c in clients:
            if not c.wait_output('READY', 40.0):
                raise RuntimeError('a service client did not start:\n' + c.output())
        if fixed_rate:
            log('no rate search (diagnostic run): soaking at the given rate')
            search = {'max_rate_hz': fixed_rate / fraction, 'first_failing_hz': None,
                      'driver_limited': None, 'trials': [], 'cpu': []}
            out['rate_given_hz'] = fixed_rate
        else:
            log('searching the loss-free rate (service clients calling) ...')
            search = node.max_rate(search_window, 0.5, 500, 3)
        out['search_window_s'] = search_window
        out['loss_free_rate_hz'] = search['max_rate_hz']
        out['first_failing_hz'] = search['first_failing_hz']
        out['driver_limited'] = search['driver_limited']
        out['search_trials'] = search['trials']
        out['search_cpu'] = search['cpu']
        rate = fraction * search['max_rate_hz']
        seconds = minutes * 60.0
        log('loss-free %.0f msg/s; soaking %.0f s at %.0f msg/s, %d clients calling ...'
            % (search['max_rate_hz'], seconds, rate, CLIENTS))
        for c in clients:
            c.proc.send_signal(signal.SIGUSR1)  # the counts start with the soak
        others = {'publisher': [publisher], 'receivers': receivers,
                  'service clients (%d)' % CLIENTS: clients, 'bare service': [bare]}
        out['topics'] = soak(driver, node, seconds, rate, log, others)
        out['services'] = client_figures(clients)
        out['load_average_end'] = os.getloadavg()
    finally:
        for c in clients:
            c.close()
        if node is not None:
            for sub in node.subs:
                driver.node.destroy_subscription(sub)
        node_code, _ = child.stop()
        bare_code, _ = bare.stop()
        for label, children in (('publisher', [publisher]), ('receivers', receivers)):
            stopped = [c.stop() for c in children]
            out[label + '_exit'] = [code for code, _ in stopped]
            out[label + '_crash_free'] = all(code == 0 and 'Traceback' not in output
                                             for code, output in stopped)
            if not out[label + '_crash_free']:
                out[label + '_output_tail'] = [output[-3000:] for _, output in stopped]
        out['node_exit'] = node_code
        out['bare_service_exit'] = bare_code
        out['node_crash_free'] = _crash_free(child, node_code)
        out['bare_service_crash_free'] = _crash_free(bare, bare_code)
        if not out['node_crash_free']:
            out['node_output_tail'] = child.output()[-3000:]
        child.close()
        bare.close()
        driver.close()
    topics = out['topics']
    out['verdict'] = {
        'zero_loss': all(v == 0 for v in topics['lost'].values()),
        'zero_crashes': (out['node_crash_free'] and out['bare_service_crash_free']
                         and out['publisher_crash_free'] and out['receivers_crash_free']
                         and out['services']['clients_crashed'] == 0),
        'rss_growth_under_1_mb': topics['node_rss_growth_after_warm_up_mb'] < RSS_LIMIT_MB,
    }
    return out


def summary(out):
    """Return the lines of the report the README's Reliability section quotes."""
    t, services = out['topics'], out['services']
    rows = ['soak: %s' % ', '.join('%s %s' % (k.replace('_', ' '), 'yes' if v else 'NO')
                                   for k, v in out['verdict'].items()),
            '%s, settled in %.0f s, soak %.0f msg/s for %.0f s, %d sent'
            ' (held %.1f msg/s; publisher late p99 %.1f ms, max %.1f ms)'
            % ('no search: rate given' if out.get('rate_given_hz') else 'loss-free rate %.0f msg/s'
               ' (%g s windows)' % (out['loss_free_rate_hz'], out['search_window_s']),
               t['settle_seconds'], t['rate_hz'], t['seconds'],
               t['sent'], t['send_rate_held_hz'], t['publisher_lateness_ms']['p99'],
               t['publisher_lateness_ms']['max'])]
    rows += ['  %s: received %d, lost %d' % (topic, n, t['lost'][topic])
             for topic, n in t['received'].items()]
    rows += ['node received %d, converted %d, published %s; node CPU %.0f %% of a core'
             % (t['node_received'], t['node_converted'],
                sorted(set(t['node_published'].values())), t['node_cpu_percent_mean']),
             'latency p50 %.2f ms, p99 %.2f ms, max %.1f ms (publication to ~/out/pose)'
             % (t['latency_p50_ms'] or 0, t['latency_p99_ms'] or 0, t['latency_max_ms'] or 0),
             'node RSS %.2f MB after the %.0f s warm-up, %.2f MB at the end: %+.2f MB'
             % (t['node_rss_after_warm_up_mb'], t['warm_up_s'], t['node_rss_end_mb'],
                t['node_rss_growth_after_warm_up_mb']),
             'CPU %% of a core: %s' % ', '.join(
                 '%s %.0f' % kv for kv in t['cpu_percent_mean'].items())]
    for label in ('node', 'bare'):
        s = services[label]
        rows.append('service %s: %d of %d answered (%.2f %%), %d failed answers'
                    % (s['service'], s['calls_answered'], s['calls_sent'],
                       100 * (s['answered_fraction'] or 0), s['failed_answers']))
    rows.append('load average %s at the start, %s at the end' % (
        '/'.join('%.1f' % x for x in out['load_average_start']),
        '/'.join('%.1f' % x for x in out.get('load_average_end', ()))))
    return rows


def main(argv=None):
    """Run the soak (or, as ``client RATE SERVICE...``, one client child); return 0 or 1."""
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ['client']:
        return run_client(float(argv[1]), argv[2:])
    if argv[:1] == ['publish']:
        return run_publisher(argv[1], int(argv[2]))
    if argv[:1] == ['receive']:
        return run_receiver(int(argv[1]), argv[2:])
    parser = argparse.ArgumentParser(description=__doc__.split('\n', 2)[1])
    parser.add_argument('--minutes', type=float, default=10.0)
    parser.add_argument('--fraction', type=float, default=0.8,
                        help='fraction of the loss-free rate to soak at (default 0.8)')
    parser.add_argument('--call-rate', type=float, default=10.0,
                        help='calls per second of each client to each service (default 10)')
    parser.add_argument('--search-window', type=float, default=20.0,
                        help='seconds per trial of the loss-free rate search (default 20)')
    parser.add_argument('--rate', type=float, default=None,
                        help='diagnostics only: soak at this rate, no search (not the soak)')
    parser.add_argument('--depth', type=int, default=SOAK_DEPTH,
                        help='history depth of ~/in/pose, the outputs and the driver (default %d)'
                        % SOAK_DEPTH)
    parser.add_argument('--receivers', type=int, choices=range(1, 6), default=1,
                        help='processes the five outputs are counted in (default 1)')
    parser.add_argument('--json', metavar='FILE', default=str(HERE / 'soak_results.json'),
                        help='also write the report here (default bench/soak_results.json)')
    args = parser.parse_args(argv)
    globals()['SOAK_DEPTH'] = args.depth

    def log(text):
        print(text, file=sys.stderr, flush=True)

    out = run(args.minutes, args.fraction, args.call_rate, log, args.search_window, args.rate,
              args.receivers)
    text = json.dumps(out, indent=1)
    print(text)
    if args.json:
        pathlib.Path(args.json).write_text(text + '\n')
    for line in summary(out):
        log(line)
    return 0 if all(out['verdict'].values()) else 1


if __name__ == '__main__':
    sys.exit(main())
