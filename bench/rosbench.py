"""
Sections 3 and 4 of bench/speed.py: the node against bare relays, its rejection cost, its memory.

The system under test (the node, ``python -m rot_convert``, or ``bench/relay.py``) runs as its own
process; this process is the driver. Processes, isolation and spinning come from the shared test
harness (``rot_convert.testing.processes``). Every process under test gets the same executor
(``ROT_CONVERT_EXECUTOR``) and a reliable, deep input queue. The driver itself always uses rclpy's
EventsExecutor (measured: with the SingleThreadedExecutor the driver saturated a core at ~2k msg/s
before the relay did, and capped both sides alike), so its own cost is the same in every
measurement; ``BENCH_DRIVER_EXECUTOR=single`` switches it back.

- Floors: the one-output relay (PoseStamped in, the same message out) is the floor of the node
  with one output (Euler); the five-output relay (PoseStamped in, five precomputed messages of
  the node's output types out, header copied) is the floor of the node with all five outputs.
- Latency: ping-pong, one message in flight; the next PoseStamped goes out from the callback that
  received the last reply (for several outputs: the last of them). Relay and node pings are taken
  in alternating blocks, both processes up, so drift on the machine hits both alike.
- Rate: the driver publishes at a fixed rate for a fixed window and counts what comes back within
  the window plus a short grace; a rate passes when every output topic got every message. Rates
  step up by 1.5x until one fails (twice: one retry absorbs a hiccup), then bisect. The relay's
  and the node's searches run interleaved, trial by trial. If the driver cannot itself publish at
  the asked rate the result is marked driver-limited.
- Rejection cost: the node's own CPU time (/proc) per message, for good QuaternionStamped
  (converted, all five outputs) and NaN ones (rejected, nothing published), sent at the same
  rate in alternating windows that last until the node's CPU is quiet again; its idle CPU per
  second (timers), from idle windows, is subtracted.
- Memory: a fresh node, every output on; RSS (/proc) when it is ready, after 1k and after all the
  messages (flow-controlled: at most a few hundred in flight, so none is ever dropped).
"""

import importlib
import math
import os
import pathlib
import statistics
import sys
import threading
import time

from rot_convert.testing import processes

# A private domain, localhost-only discovery; set before rclpy loads so the children inherit it.
processes.isolate_ros_environment(range(101, 201), keep_domain=True)

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent

NODE_IN = '/rot_convert/in/'
NODE_OUT = '/rot_convert/out/'
ALL_OUTPUTS = ('quaternion', 'euler', 'rodrigues', 'rotation_vector', 'pose')
RELAY_IN = '/bench/relay/in'
RELAY_OUT = '/bench/relay/out'
RELAY5_IN = '/bench/relay5/in'
RELAY5_OUT = '/bench/relay5/out'
DEPTH = 1000  # input queue depth of node and relay, and the driver's queues


def child_env(executor):
    """Return the environment of a process under test: the executor named as the node reads it."""
    return processes.process_env(ROT_CONVERT_EXECUTOR=executor)  # 'single' or 'events'


def start_relay(executor, outputs=1):
    """Start bench/relay.py with one output (the same message) or the node's five."""
    topic_in, topic_out = (RELAY_IN, RELAY_OUT) if outputs == 1 else (RELAY5_IN, RELAY5_OUT)
    cmd = [sys.executable, str(HERE / 'relay.py'), '--outputs', str(outputs), '--in', topic_in,
           '--out', topic_out, '--reliable', '--depth', str(DEPTH), '--pub-depth', str(DEPTH)]
    return processes.ChildProcess(cmd, child_env(executor))


def relay_topics(outputs):
    """Return (input topic, output topics) of the relay with `outputs` outputs."""
    if outputs == 1:
        return RELAY_IN, [RELAY_OUT]
    return RELAY5_IN, [f'{RELAY5_OUT}/{name}' for name in ALL_OUTPUTS]


def start_node(executor, outputs, inputs=('pose',)):
    """Start the node with the relay's QoS (reliable, depth DEPTH) on `inputs` and `outputs`."""
    args = ['-p', 'outputs:=[%s]' % ','.join("'%s'" % o for o in outputs)]
    for name in inputs:
        over = 'qos_overrides.%s%s.subscription.' % (NODE_IN, name)
        args += ['-p', over + 'reliability:=reliable', '-p', over + 'depth:=%d' % DEPTH]
    for name in outputs:
        args += ['-p', 'qos_overrides.%s%s.publisher.depth:=%d' % (NODE_OUT, name, DEPTH)]
    return processes.ChildProcess(processes.node_command(*args), child_env(executor))


def msg_class(type_name):
    pkg, _, name = type_name.split('/')
    return getattr(importlib.import_module(pkg + '.msg'), name)


class Target:
    """The driver's view of one process under test: its input publisher and output counters."""

    def __init__(self, driver, label, child, topic_in, topics_out, msg=None):
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        self.driver, self.label, self.child = driver, label, child
        node = driver.node
        qos = QoSProfile(depth=DEPTH, reliability=ReliabilityPolicy.RELIABLE)
        if msg is None:
            msg = PoseStamped()
            msg.pose.orientation.x, msg.pose.orientation.w = 0.1, 0.99498743710662
        msg.header.frame_id = 'bench'
        self.msg = msg
        self.pub = node.create_publisher(type(msg), topic_in, qos)
        self.topic_in, self.topics_out = topic_in, list(topics_out)
        self.phase = 0
        self.counts = [0] * len(self.topics_out)
        self.on_reply = None
        self.trial_log = []
        self.cpu_log = []  # (rate, [driver, child] CPU seconds per second) per trial
        self.subs = []
        types = driver.wait_for_types(self.topics_out, child)
        for index, topic in enumerate(self.topics_out):
            self.subs.append(node.create_subscription(
                msg_class(types[topic]), topic, self._callback(index), qos))

    def _callback(self, index):
        def callback(msg):
            stamp = msg.header.stamp
            if stamp.sec != self.phase:
                return
            self.counts[index] += 1
            if self.on_reply is not None:
                self.on_reply(index, stamp.nanosec)
        return callback

    def new_phase(self):
        self.phase += 1
        self.counts = [0] * len(self.topics_out)

    def send(self, seq):
        stamp = self.msg.header.stamp
        stamp.sec, stamp.nanosec = self.phase, seq
        self.pub.publish(self.msg)

    def ready(self, timeout=30.0):
        """Wait for discovery both ways, then until one message makes the full round trip."""
        d = self.driver
        if not d.spin_until(lambda: self.pub.get_subscription_count() >= 1 and all(
                s.get_publisher_count() >= 1 for s in self.subs), timeout):
            raise RuntimeError('%s: no match on its topics\n%s'
                               % (self.label, self.child.output()))
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.new_phase()
            self.send(0)
            if d.spin_until(lambda: min(self.counts) >= 1, 1.0):
                self.new_phase()
                return
        raise RuntimeError('%s: no reply\n%s' % (self.label, self.child.output()))

    # ---------------------------------------------------------------- latency

    def pingpong(self, count, timeout=30.0):
        """Round-trip times (s) of `count` ping-pongs, one message in flight."""
        self.new_phase()
        times = []
        n_out = len(self.topics_out)
        state = {'seq': 0, 'got': 0, 't0': 0.0}
        clock = time.perf_counter

        def on_reply(index, seq):
            if seq != state['seq']:
                return
            state['got'] += 1
            if state['got'] < n_out:
                return
            times.append(clock() - state['t0'])
            state['seq'] = seq + 1
            state['got'] = 0
            if len(times) < count:
                state['t0'] = clock()
                self.send(seq + 1)

        self.on_reply = on_reply
        try:
            state['t0'] = clock()
            self.send(0)
            deadline = time.monotonic() + timeout
            executor = self.driver.executor
            while len(times) < count and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.2)
                if clock() - state['t0'] > 1.0:  # lost: start a fresh sequence number
                    state['seq'] += 1
                    state['got'] = 0
                    state['t0'] = clock()
                    self.send(state['seq'])
        finally:
            self.on_reply = None
        return times

    # ---------------------------------------------------------------- rate

    def trial(self, rate, window, grace):
        """Publish at `rate` for `window` s; (all arrived in time, achieved send rate)."""
        self.new_phase()
        total = max(1, int(rate * window))
        cpu0 = self._cpu()
        elapsed = self.paced_send(total, rate, window * 3 + 10)
        cpu1 = self._cpu()
        self.cpu_log.append((rate, [(b - a) / elapsed for a, b in zip(cpu0, cpu1, strict=True)]))
        d = self.driver
        d.spin_until(lambda: min(self.counts) >= total, grace)
        ok = min(self.counts) >= total
        late = total - min(self.counts)
        lost = self.drain(total)
        achieved = total / elapsed if elapsed > 0 else float('inf')
        self.trial_log.append({'rate': rate, 'ok': ok, 'sent_rate': achieved, 'late': late,
                               'lost': lost})
        return ok, achieved

    def paced_send(self, total, rate, timeout):
        """Send `total` messages at `rate` from a thread while spinning; return the seconds."""
        sent = [0]
        clock = time.perf_counter

        def sender():
            start = clock()
            while sent[0] < total:
                due = min(total, int((clock() - start) * rate) + 1)
                while sent[0] < due:
                    self.send(sent[0])
                    sent[0] += 1
                time.sleep(0.0005)
            sent.append(clock() - start)

        thread = threading.Thread(target=sender, daemon=True)
        thread.start()
        self.driver.spin_until(lambda: not thread.is_alive(), timeout)
        thread.join()
        return sent[1]

    def _cpu(self):
        """Return [driver, child] CPU seconds (user + system) so far."""
        return [sum(os.times()[:2]), self.child.cpu_seconds()]

    def drain(self, total, quiet=0.5, limit=20.0):
        """Spin until every message of this phase is back or nothing has come for `quiet` s."""
        d = self.driver
        deadline = time.monotonic() + limit
        last = sum(self.counts)
        while min(self.counts) < total and time.monotonic() < deadline:
            d.spin_until(lambda: False, quiet)
            now = sum(self.counts)
            if now == last:
                break
            last = now
        lost = total - min(self.counts)
        self.new_phase()
        return lost

    def rate_search(self, window, grace, start_rate, bisections):
        """
        Search the highest loss-free rate: a generator of the rates to try.

        It yields a rate, is sent back (ok, achieved send rate) of a trial at it, and returns
        the result dict. Steps of 1.5x until a rate fails twice in a row, then bisections. A
        trial in which the driver itself fell behind the rate is repeated once too; if it falls
        behind again the search ends there, marked driver-limited.
        """
        best, fail, rate, limited = 0.0, None, start_rate, False
        self.trial_log, self.cpu_log = [], []
        while True:
            ok, achieved = yield rate
            if not ok or achieved < 0.97 * rate:  # failed, or the driver fell behind: once more
                ok, achieved = yield rate
            if ok and achieved < 0.97 * rate:  # passed, but the driver could not send faster
                limited = True
                best = max(best, achieved)
                break
            if not ok:
                fail = rate
                break
            best = rate
            rate *= 1.5
        lo, hi = best, fail
        if lo > 0 and hi is not None and not limited:
            for _ in range(bisections):
                mid = (lo * hi) ** 0.5
                ok, _achieved = yield mid
                if not ok:
                    ok, _achieved = yield mid
                if ok:
                    lo = mid
                else:
                    hi = mid
        return {'max_rate_hz': lo, 'first_failing_hz': hi, 'driver_limited': limited,
                'trials': self.trial_log, 'cpu': self.cpu_log}

    def max_rate(self, window, grace, start_rate, bisections):
        """Return the rate search's result for this target alone."""
        return max_rates([self], window, grace, start_rate, bisections)[0]

    # ---------------------------------------------------------------- bulk

    def flood(self, count, in_flight=200, timeout=600.0):
        """Send `count` messages, at most `in_flight` unanswered (on the first output topic)."""
        self.new_phase()
        sent = 0
        executor = self.driver.executor
        deadline = time.monotonic() + timeout
        while self.counts[0] < count and time.monotonic() < deadline:
            while sent < count and sent - self.counts[0] < in_flight:
                self.send(sent % 1000000000)
                sent += 1
            executor.spin_once(timeout_sec=0.5)
        got = self.counts[0]
        self.new_phase()
        return sent, got


class Driver:
    """The benchmark's own rclpy node and executor, in a private context."""

    def __init__(self):
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.node import Node

        self.context = processes.init_context()
        self.node = Node('bench_driver_%d' % os.getpid(), context=self.context)
        if os.environ.get('BENCH_DRIVER_EXECUTOR', 'events') == 'events':
            from rclpy.experimental import EventsExecutor

            self.executor = EventsExecutor(context=self.context)
        else:
            self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout):
        """Spin until predicate() is true; return whether it was within `timeout` s."""
        return processes.spin_until(self.executor, predicate, timeout)

    def wait_for_types(self, topics, child, timeout=30.0):
        found = {}

        def look():
            if not child.running():
                raise RuntimeError('process exited (%s)\n%s'
                                   % (child.proc.returncode, child.output()))
            for name, types in self.node.get_topic_names_and_types():
                if name in topics and self.node.count_publishers(name) > 0:
                    found[name] = types[0]
            return len(found) == len(topics)

        if not self.spin_until(look, timeout):
            raise RuntimeError('topics %s not published; found %s\n%s'
                               % (topics, found, child.output()))
        return found

    def drop(self, target):
        for sub in target.subs:
            self.node.destroy_subscription(sub)
        self.node.destroy_publisher(target.pub)
        target.child.close()

    def close(self):
        import rclpy

        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)


def max_rates(targets, window, grace, start_rate, bisections):
    """
    Run the rate searches of `targets` interleaved, trial by trial; return their results.

    Each target's trial at its next rate follows the other's, so a noisy moment on the machine
    hits both searches alike instead of one of them.
    """
    searches = [t.rate_search(window, grace, start_rate, bisections) for t in targets]
    pending = {i: next(search) for i, search in enumerate(searches)}
    results = [None] * len(targets)
    while pending:
        for i in list(pending):
            outcome = targets[i].trial(pending[i], window, grace)
            try:
                pending[i] = searches[i].send(outcome)
            except StopIteration as done:
                results[i] = done.value
                del pending[i]
    return results


def _lat_stats(times):
    us = sorted(t * 1e6 for t in times)
    p99 = us[min(len(us) - 1, int(round(0.99 * (len(us) - 1))))]
    return {'latency_median_us': statistics.median(us), 'latency_p99_us': p99,
            'latency_samples': len(us)}


def _pair(driver, relay, node, pings, blocks, rate_args, notes, label):
    """Ping-pong both in alternating blocks, then the rate search of each; (node, relay) stats."""
    relay_times, node_times = [], []
    for _ in range(blocks):
        relay_times += relay.pingpong(pings)
        node_times += node.pingpong(pings)
    relay_rate, node_rate = max_rates([relay, node], *rate_args)
    out = node.child.output()
    if 'Traceback' in out:
        notes.append('node [%s] printed a traceback:\n%s' % (label, out[-2000:]))
    return ({**_lat_stats(node_times), **node_rate}, {**_lat_stats(relay_times), **relay_rate})


def node_vs_relay(driver, executor, quick, notes):
    """
    Latency and rate of the node against its floor, one executor.

    The node with the Euler output against the one-output relay, and the node with all five
    outputs against the five-output relay; each pair measured side by side. Also the node with
    five outputs against the one-output relay's figures of the first pair (the former floor).
    """
    pings, blocks = (40, 2) if quick else (100, 4)   # per block; blocks alternate relay/node
    rate_args = (0.3, 0.2, 400, 1) if quick else (2.0, 0.25, 500, 3)
    results = []
    for outputs, relay_outputs in ((('euler',), 1), (ALL_OUTPUTS, 5)):
        label = 'euler' if outputs == ('euler',) else 'all five'
        relay = Target(driver, 'relay%d' % relay_outputs, start_relay(executor, relay_outputs),
                       *relay_topics(relay_outputs))
        try:
            relay.ready()
            node = Target(driver, 'node', start_node(executor, outputs), NODE_IN + 'pose',
                          [NODE_OUT + o for o in outputs])
            try:
                node.ready()
                node_stats, relay_stats = _pair(driver, relay, node, pings, blocks, rate_args,
                                                notes, label)
            finally:
                driver.drop(node)
        finally:
            driver.drop(relay)
        results.append({'executor': executor, 'outputs': label, 'relay_outputs': relay_outputs,
                        'node': node_stats, 'relay': relay_stats})
    results.append({**results[1], 'relay_outputs': 1, 'relay': results[0]['relay'],
                    'earlier_run': True})
    return results


def _drain_cpu(driver, target, need=None, quiet=0.3, limit=30.0):
    """
    Spin until the process under test is quiet: no CPU tick in `quiet` s (and `need` replies).

    The CPU a message costs is spent when the node takes it, which on a loaded machine can be
    after the last one was sent; waiting for quiet keeps it in the window of its own kind.
    """
    tick = 1.0 / os.sysconf('SC_CLK_TCK')
    deadline = time.monotonic() + limit
    last = target.child.cpu_seconds()
    while time.monotonic() < deadline:
        driver.spin_until(lambda: False, quiet)
        now = target.child.cpu_seconds()
        done = need is None or min(target.counts) >= need
        if now - last < tick / 2 and done:
            return
        last = now


def rejection_cost(driver, executor, quick):
    """
    Node CPU per message (/proc) for good and for NaN QuaternionStamped, all five outputs on.

    Rounds of three windows (good, NaN, idle): `count` messages at `rate` (none for idle), then
    until the node's CPU is quiet (and every good message is back on every output). The idle
    windows give the node's CPU per second without traffic (its timers), subtracted for each
    window's length.
    """
    from geometry_msgs.msg import QuaternionStamped

    count, rate, rounds = (600, 500.0, 2) if quick else (2000, 500.0, 3)
    msg = QuaternionStamped()
    good = (0.1, 0.0, 0.0, 0.99498743710662)
    node = Target(driver, 'node', start_node(executor, ALL_OUTPUTS, inputs=('quaternion',)),
                  NODE_IN + 'quaternion', [NODE_OUT + o for o in ALL_OUTPUTS], msg=msg)
    q = msg.quaternion
    cpu = dict.fromkeys(('good', 'nan', 'idle'), 0.0)
    seconds = dict.fromkeys(cpu, 0.0)
    lost = published_for_nan = 0
    try:
        q.x, q.y, q.z, q.w = good
        node.ready()
        _drain_cpu(driver, node)
        for _ in range(rounds):
            for kind in ('good', 'nan', 'idle'):
                q.x, q.y, q.z, q.w = good if kind == 'good' else (math.nan,) * 4
                node.new_phase()
                t0 = time.monotonic()
                cpu0 = node.child.cpu_seconds()
                if kind == 'idle':
                    driver.spin_until(lambda: False, count / rate + 0.3)
                else:
                    node.paced_send(count, rate, count / rate * 3 + 10)
                    _drain_cpu(driver, node, need=count if kind == 'good' else None)
                cpu[kind] += node.child.cpu_seconds() - cpu0
                seconds[kind] += time.monotonic() - t0
                if kind == 'good':
                    lost += count - min(node.counts)
                elif kind == 'nan':
                    published_for_nan += max(node.counts)
    finally:
        driver.drop(node)
    n = count * rounds
    idle_rate = cpu['idle'] / seconds['idle']

    def per_message(kind):
        return (cpu[kind] - idle_rate * seconds[kind]) / n * 1e6

    return {'executor': executor, 'messages_per_kind': n, 'rate_hz': rate,
            'good_cpu_us': per_message('good'), 'nan_cpu_us': per_message('nan'),
            'idle_cpu_per_s': idle_rate, 'window_s': seconds,
            'good_lost': lost, 'published_for_nan': published_for_nan,
            'clock_tick_us': 1e6 / os.sysconf('SC_CLK_TCK')}


def measure_memory(driver, executor, quick):
    total = 2000 if quick else 100000
    node = Target(driver, 'node', start_node(executor, ALL_OUTPUTS), NODE_IN + 'pose',
                  [NODE_OUT + 'euler'])
    try:
        node.ready()
        time.sleep(0.5)
        start = node.child.rss_mb()
        node.flood(1000)
        warm = node.child.rss_mb()
        t0 = time.monotonic()
        sent, got = node.flood(total - 1000)
        seconds = time.monotonic() - t0
        time.sleep(0.5)
        end = node.child.rss_mb()
    finally:
        driver.drop(node)
    return {'executor': executor, 'outputs': 'all five', 'messages': total,
            'rss_start_mb': start, 'rss_warm_mb': warm, 'rss_end_mb': end,
            'lost': sent - got, 'flood_rate_hz': (total - 1000) / seconds}


def _executor_available():
    """Whether the node reads ROT_CONVERT_EXECUTOR (it may not offer the choice)."""
    node_src = REPO / 'rot_convert' / 'rot_convert' / 'ros'
    return any('ROT_CONVERT_EXECUTOR' in p.read_text() for p in node_src.glob('*.py'))


def run(quick, executors, node=True, memory=True):
    notes = []
    if quick:
        executors = executors[:1]
    if 'events' in executors and not _executor_available():
        notes.append('the node does not read ROT_CONVERT_EXECUTOR: events executor skipped')
        executors = [e for e in executors if e != 'events'] or ['single']
    driver = Driver()
    out = {'notes': notes}
    try:
        if node:
            out['node'] = []
            for executor in executors:
                try:
                    out['node'] += node_vs_relay(driver, executor, quick, notes)
                except RuntimeError as exc:  # a process that never answered: say so, go on
                    notes.append('section 3 [%s] failed: %s' % (executor, str(exc)[-1500:]))
            out['executors'] = _compare_executors(out['node'])
            try:
                out['rejection'] = rejection_cost(driver, executors[0], quick)
            except RuntimeError as exc:
                notes.append('section 3 rejection cost failed: %s' % str(exc)[-1500:])
        if memory:
            try:
                out['memory'] = measure_memory(driver, executors[0], quick)
            except RuntimeError as exc:
                notes.append('section 4 failed: %s' % str(exc)[-1500:])
    finally:
        driver.close()
    return out


def _compare_executors(rows):
    """Events vs single-threaded executor, for the relay and for the node, where both were run."""
    by = {(r['executor'], r['outputs']): r for r in rows if not r.get('earlier_run')}
    out = []
    for outputs in ('euler', 'all five'):
        a, b = by.get(('single', outputs)), by.get(('events', outputs))
        if not (a and b):
            continue
        for key, what in (('latency_median_us', 'latency median'),
                          ('max_rate_hz', 'max lossless rate')):
            node_ratio = b['node'][key] / a['node'][key]
            relay_ratio = b['relay'][key] / a['relay'][key]
            entry = {'what': 'events/single %s [%s]' % (what, outputs), 'unit': 'ratio',
                     'relay_outputs': b['relay_outputs'],
                     'node': node_ratio, 'relay': relay_ratio,
                     'ratio': 'node %.2fx relay %.2fx' % (node_ratio, relay_ratio)}
            out.append(entry)
    return out
