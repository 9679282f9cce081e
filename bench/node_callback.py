"""
The converter node's in-process cost per message: its subscription callback, called directly.

Several source trees are compared side by side in one process (``--trees A B``: e.g. the commit
before a change and after it). Each tree's ``rot_convert`` is imported in turn, under its own
copy of the package's modules (swapped into ``sys.modules`` while that tree runs), and makes one
ConverterNode per case (real rclpy, real DDS publishers with no subscriber). The trees' callbacks
are then called on the same prepared messages, batch by batch, alternately: the calling
thread's CPU time per call (``time.thread_time_ns``: time spent waiting for a core on a shared
machine does not count) is what the node spends on a message in Python (read, convert, write
every output, publish), without the executor and the transport in front of it. ``--rounds``
repeats the whole in fresh processes; the ratios are per process, then their median.

    python bench/node_callback.py --trees /tmp/before /work/wt/branch --rounds 5
"""

import argparse
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import time

#: (input, continuous, rejected) cases, each measured in every round; a rejected case's messages
#: carry a NaN quaternion component (the node warns, throttled, and publishes nothing).
CASES = (('pose', False, False), ('quaternion', False, False), ('imu', False, False),
         ('pose', True, False), ('quaternion', False, True))


def _case_name(name, continuous, rejected):
    return f'{name}{" continuous" if continuous else ""}{" NaN (rejected)" if rejected else ""}'


def _messages(msg_type, name, count, rejected):
    """Return `count` messages of input `name`, rotations about a tilted axis, stamps rising."""
    messages = []
    for i in range(count):
        msg = msg_type()
        half = 0.0137 * i  # past 180 degrees and around: continuity has work to do
        s = math.sin(half) / math.sqrt(3.0)
        q = {'pose': lambda m: m.pose.orientation, 'quaternion': lambda m: m.quaternion,
             'imu': lambda m: m.orientation}[name](msg)
        q.x, q.y, q.z, q.w = math.nan if rejected else s, s, s, math.cos(half)
        msg.header.stamp.sec, msg.header.stamp.nanosec = 1000 + i // 1000, (i % 1000) * 1000
        msg.header.frame_id = 'bench'
        messages.append(msg)
    return messages


def _own_modules():
    return {name: module for name, module in sys.modules.items()
            if name == 'rot_convert' or name.startswith('rot_convert.')}


def _load(tree, count):
    """Import `tree`'s rot_convert; return (its modules, {case: (node, callback, messages)})."""
    for name in _own_modules():
        del sys.modules[name]
    sys.path.insert(0, str(pathlib.Path(tree) / 'rot_convert'))
    try:
        from rclpy.parameter import Parameter

        import rot_convert
        from rot_convert.ros.node import ConverterNode
        from rot_convert.ros.topics import INPUT
    finally:
        sys.path.pop(0)
    source = pathlib.Path(rot_convert.__file__).resolve()
    assert source.is_relative_to(pathlib.Path(tree).resolve()), (source, tree)  # that tree's
    cases = {}
    for name, continuous, rejected in CASES:
        node = ConverterNode(parameter_overrides=[
            Parameter('continuous', value=continuous), Parameter('inputs', value=[name])])
        callback = node.make_callback(name)
        messages = _messages(INPUT[name].msg_type, name, count, rejected)
        for msg in messages[:200]:  # warm up: every module the path needs is imported now
            callback(msg)
        node._plan = type(node._plan).build(node._plan.settings, node._outputs)  # fresh states
        cases[_case_name(name, continuous, rejected)] = (node, callback, messages, rejected)
    return _own_modules(), cases


def worker(trees, count, repeats):
    """Measure every case of every tree in this process, interleaved; print JSON."""
    import rclpy

    rclpy.init()
    try:
        loaded = [_load(tree, count) for tree in trees]
        best = {tree: dict.fromkeys(loaded[0][1], math.inf) for tree in trees}
        for repeat in range(repeats):
            order = list(zip(trees, loaded, strict=True))
            for tree, (modules, cases) in order if repeat % 2 == 0 else order[::-1]:
                sys.modules.update(modules)  # the tree's own modules while its code runs
                for case, (_, callback, messages, _) in cases.items():
                    start = time.thread_time_ns()
                    for msg in messages:
                        callback(msg)
                    per_message = (time.thread_time_ns() - start) / len(messages) / 1000.0
                    best[tree][case] = min(best[tree][case], per_message)
        for _, cases in loaded:
            for case, (node, _, _, rejected) in cases.items():
                stats = next(iter(node._input_stats.values()))
                assert (stats.rejected == stats.received) if rejected else (
                    stats.rejected == 0), (case, stats.last_rejection)
                node.destroy_node()
    finally:
        rclpy.try_shutdown()
    print(json.dumps(best))


def _table(kind, values, args):
    """Print one table: us per message per case and tree, and each tree's ratio to the first."""
    first = args.trees[0]
    print(f'node callback, us of CPU per message ({kind} over {args.rounds} processes, each '
          f'the best of {args.repeats} x {args.messages} messages per tree)')
    names = [pathlib.Path(t).name for t in args.trees]
    width = max(12, *map(len, names)) + 2
    print(f'{"case":<22}' + ''.join(f'{name:>{width}}' for name in names) +
          ''.join(f'{"/ " + name:>{width + 2}}' for name in names[1:]))
    for case in values[first]:
        line = f'{case:<22}' + ''.join(f'{values[t][case]:>{width}.2f}' for t in args.trees)
        line += ''.join(f'{values[t][case] / values[first][case]:>{width + 2}.3f}'
                        for t in args.trees[1:])
        print(line)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trees', nargs='+', default=[str(pathlib.Path(__file__).parents[1])],
                        help='source trees (repository roots) to compare')
    parser.add_argument('--rounds', type=int, default=5, help='processes, one after another')
    parser.add_argument('--messages', type=int, default=1000)
    parser.add_argument('--repeats', type=int, default=10)
    parser.add_argument('--json', metavar='FILE', default=None)
    parser.add_argument('--worker', action='store_true', help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.trees, args.messages, args.repeats)
        return 0
    runs = []
    for number in range(args.rounds):
        done = subprocess.run(
            [sys.executable, __file__, '--worker', '--trees', *args.trees, '--messages',
             str(args.messages), '--repeats', str(args.repeats)],
            capture_output=True, text=True, timeout=900, env=dict(os.environ))
        if done.returncode != 0:
            sys.stderr.write(done.stdout + done.stderr)
            return 1
        runs.append(json.loads(done.stdout.strip().splitlines()[-1]))
        print(f'round {number + 1}/{args.rounds} done', file=sys.stderr)
    cases = list(runs[0][args.trees[0]])
    summary = {}
    for kind, reduce in (('median', statistics.median), ('min', min)):
        summary[kind] = {tree: {case: reduce(r[tree][case] for r in runs) for case in cases}
                         for tree in args.trees}
        _table(kind, summary[kind], args)
    first = args.trees[0]
    summary['ratios'] = {tree: {case: statistics.median(
        r[tree][case] / r[first][case] for r in runs) for case in cases}
        for tree in args.trees[1:]}
    print(f'ratio to {pathlib.Path(first).name}: median over the processes of the ratio in '
          'each')
    width = max(12, *(len(pathlib.Path(t).name) for t in args.trees)) + 4
    for case in cases:
        print(f'{case:<22}' + ''.join(f'{summary["ratios"][t][case]:>{width}.3f}'
                                      for t in args.trees[1:]))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({'runs': runs, **summary}, indent=1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
