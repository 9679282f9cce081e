"""
Child processes of the reliability tests: a publisher, a service client and a counter.

Each runs in its own process so it keeps its rate while the test process checks outputs:

    python -m rot_convert.testing.children publish|client|count JSON_SPEC

Each prints ``READY`` (or ``NOT MATCHED`` / ``NOT READY``) once its peers are discovered and one
``RESULT {json}`` line at the end (:meth:`ChildProcess.result
<rot_convert.testing.processes.ChildProcess.result>` reads it). :func:`child_command` builds
the argv.
"""

import json
import math
import os
import sys
import time

from rot_convert.testing import processes
from rot_convert.testing import ros_messages as rm

UNIT_TOL = 1e-9
MODES = ('publish', 'client', 'count')


def child_command(mode, spec):
    """Return the argv that runs child `mode` (one of MODES) with `spec` (a dict)."""
    if mode not in MODES:
        raise ValueError(f'unknown child mode {mode!r}; accepted: {", ".join(MODES)}')
    return processes.module_command('rot_convert.testing.children', mode, json.dumps(spec))


def _print_result(data):
    print(processes.RESULT_PREFIX + json.dumps(data), flush=True)


def _start(name):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor

    rclpy.init()
    node = rclpy.create_node(f'{name}_{os.getpid()}')
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    return node, executor


def _finish(node):
    import rclpy

    node.destroy_node()
    rclpy.try_shutdown()


def _wait_acked(publishers, timeout):
    """
    Wait until every reliable publisher's messages are acknowledged; return whether they were.

    A loaded node may still be taking messages when the last one is sent: exiting before the
    acknowledgements would drop what is still in the writer's queue.
    """
    from rclpy.duration import Duration

    deadline = time.monotonic() + timeout
    return all(p.wait_for_all_acked(Duration(seconds=max(0.0, deadline - time.monotonic())))
               for p in publishers)


def run_publisher(spec):
    """
    Publish on NODE/in/<name> for each name in spec['topics'].

    spec: topics, kind ('hostile' | 'good' | 'params'), count (per topic, or None), rate (per
    topic, Hz), duration (max s), prefix, reliable, depth, settle and linger (s before the first
    and after the last message), ack_timeout (s to wait, reliable only, until every message is
    acknowledged by the subscribers, before the linger).
    """
    node, executor = _start('reliability_publisher')
    qos = rm.reliable_qos(spec.get('depth', 1000), spec.get('reliable', True))
    names = spec['topics']
    prefix = spec.get('prefix', 'p')
    kind = spec.get('kind', 'hostile')
    pubs = {name: node.create_publisher(rm.input_class(name), f'{rm.NODE}/in/{name}', qos)
            for name in names}
    matched = processes.spin_until(executor, lambda: all(
        p.get_subscription_count() >= 1 for p in pubs.values()), 20.0, step=0.02)
    processes.spin_for(executor, spec.get('settle', 0.5), step=0.01)
    print('READY' if matched else 'NOT MATCHED', flush=True)
    count = spec.get('count')
    period = 1.0 / spec['rate']
    duration = spec.get('duration', 60.0)
    per_topic = dict.fromkeys(names, 0)
    start = time.perf_counter()
    i = 0
    built = {}
    while (count is None or i < count) and time.perf_counter() - start < duration:
        target = start + i * period
        now = time.perf_counter()
        if target > now:
            time.sleep(target - now)
        for name in names:
            topic_prefix = f'{prefix}.{name}'
            if kind == 'hostile':
                msg = rm.build_message(name, i, topic_prefix)
            else:  # the same few hundred rotations over and over, renumbered
                key = (name, i % 500)
                if key not in built:
                    built[key] = rm.build_message(name, key[1], topic_prefix,
                                                  'good' if kind == 'good' else kind)
                msg = built[key]
                msg.header.frame_id = f'{topic_prefix}/{i}'
                msg.header.stamp.sec = i
            pubs[name].publish(msg)
            per_topic[name] += 1
        i += 1
        if i % 200 == 0:
            executor.spin_once(timeout_sec=0)
            print(f'PUBLISHED {i}', flush=True)
    elapsed = time.perf_counter() - start
    acked = _wait_acked(pubs.values(), spec.get('ack_timeout', 30.0)) if spec.get(
        'reliable', True) else None
    processes.spin_for(executor, spec.get('linger', 2.0), step=0.01)
    _print_result({'published': sum(per_topic.values()), 'per_topic': per_topic,
                   'elapsed': elapsed, 'rate': i / elapsed if elapsed else 0.0,
                   'matched': matched, 'acked': acked})
    _finish(node)


def run_client(spec):
    """
    Call NODE/convert with good requests, in turn or abandoned.

    spec['mode'] 'serial' (default): spec['calls'] requests numbered from spec['offset'], each
    retried up to spec['attempts'] times when no answer comes in spec['timeout'] s; the result
    lists every answer for the test to check. spec['mode'] 'abandon': fire spec['calls']
    requests (spec['big']: 10000 values each) without waiting, then sleep until killed.
    """
    from rot_convert_interfaces.srv import ConvertRotation

    node, executor = _start('reliability_client')
    client = node.create_client(ConvertRotation, f'{rm.NODE}/convert')
    ready = processes.spin_until(executor, client.service_is_ready, 20.0, step=0.02)
    print('READY' if ready else 'NOT READY', flush=True)
    calls = spec['calls']
    if spec.get('mode') == 'abandon':
        futures = []
        for i in range(calls):
            req, _ = rm.good_request(i)
            if spec.get('big'):
                req.values = [0.5] * 10000
            futures.append(client.call_async(req))
        print('SENT', flush=True)
        processes.spin_for(executor, 0.001, step=0.01)
        time.sleep(spec.get('sleep', 60.0))
        return
    timeouts = 0
    answers = []  # [index, success, values]: the test process judges them
    latencies = []
    lost = []
    for i in range(calls):
        index = spec.get('offset', 0) + i
        req, _ = rm.good_request(index)
        # A call whose answer does not come within `timeout` is sent again, up to `attempts`
        # times: ROS services over the default services QoS do not promise delivery.
        for _attempt in range(spec.get('attempts', 3)):
            t0 = time.perf_counter()
            future = client.call_async(req)
            if processes.spin_until(executor, future.done, spec.get('timeout', 3.0), step=0.02):
                break
            lost.append(i)
            client.remove_pending_request(future)
        else:
            timeouts += 1
            continue
        latencies.append(time.perf_counter() - t0)
        res = future.result()
        answers.append([index, bool(res.success), [float(v) for v in res.values]])
    _print_result({'answers': answers, 'timeouts': timeouts, 'lost': lost,
                   'max_latency': max(latencies) if latencies else None})
    _finish(node)


def run_counter(spec):
    """
    Count PoseStamped messages on spec['topic']: unique frame ids, non-finite and non-unit ones.

    Stops when spec['expect'] unique ids arrived, spec['idle'] s passed without one, or after
    spec['timeout'] s.
    """
    from geometry_msgs.msg import PoseStamped

    node, executor = _start('reliability_counter')
    seen = set()
    stats = {'received': 0, 'nonfinite': 0, 'nonunit': 0, 'last': time.monotonic()}

    def on_msg(msg):
        stats['received'] += 1
        stats['last'] = time.monotonic()
        seen.add(msg.header.frame_id)
        o = msg.pose.orientation
        vals = (o.x, o.y, o.z, o.w, msg.pose.position.x, msg.pose.position.y,
                msg.pose.position.z)
        if not all(math.isfinite(v) for v in vals):
            stats['nonfinite'] += 1
        elif abs(math.sqrt(o.x * o.x + o.y * o.y + o.z * o.z + o.w * o.w) - 1.0) > UNIT_TOL:
            stats['nonunit'] += 1

    node.create_subscription(PoseStamped, spec['topic'], on_msg,
                             rm.reliable_qos(spec.get('depth', 10000)))
    ready = processes.spin_until(
        executor, lambda: node.count_publishers(spec['topic']) >= 1, 20.0, step=0.02)
    processes.spin_for(executor, 0.5, step=0.01)
    print('READY' if ready else 'NOT READY', flush=True)
    start = time.monotonic()
    expect = spec.get('expect')
    while time.monotonic() - start < spec.get('timeout', 120.0):
        executor.spin_once(timeout_sec=0.05)
        if expect is not None and len(seen) >= expect:
            break
        if stats['received'] and time.monotonic() - stats['last'] > spec.get('idle', 5.0):
            break
    _print_result({'received': stats['received'], 'unique': len(seen),
                   'nonfinite': stats['nonfinite'], 'nonunit': stats['nonunit'],
                   'duplicates': stats['received'] - len(seen)})
    _finish(node)


def main(argv=None):
    """Run the child mode named by argv[1] with the JSON spec argv[2]."""
    argv = sys.argv if argv is None else argv
    runner = {'publish': run_publisher, 'client': run_client, 'count': run_counter}[argv[1]]
    runner(json.loads(argv[2]))
    return 0


if __name__ == '__main__':
    sys.exit(main())
