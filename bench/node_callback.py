"""
The converter node's in-process cost per message: its subscription callback, called directly.

A ConverterNode (real rclpy, real DDS publishers with no subscriber) is made in a child process,
and its callback of one input is called on prepared messages: the time per call is what the
node spends on a message in Python (read, convert, write every output, publish), without the
executor and the transport in front of it. Several source trees are compared side by side in
one run, alternately, each in its own process (``--trees A B``: e.g. main and a branch), so a
change of the message layer is measured against what it replaces on the same machine at the
same time.

    python bench/node_callback.py --trees /work/main /work/wt/branch --rounds 7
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

#: (input, continuous) cases, each measured in every round.
CASES = (('pose', False), ('quaternion', False), ('imu', False), ('pose', True))


def _messages(name, count):
    """Return `count` messages of input `name`, rotations about a tilted axis, stamps rising."""
    from rot_convert.ros.topics import INPUT

    messages = []
    for i in range(count):
        msg = INPUT[name].msg_type()
        half = 0.0137 * i  # past 180 degrees and around: continuity has work to do
        s = math.sin(half) / math.sqrt(3.0)
        q = {'pose': lambda m: m.pose.orientation, 'quaternion': lambda m: m.quaternion,
             'imu': lambda m: m.orientation}[name](msg)
        q.x, q.y, q.z, q.w = s, s, s, math.cos(half)
        msg.header.stamp.sec, msg.header.stamp.nanosec = 1000 + i // 1000, (i % 1000) * 1000
        msg.header.frame_id = 'bench'
        messages.append(msg)
    return messages


def worker(tree, count, repeats):
    """Measure every case in this process with the source tree `tree`; print JSON."""
    sys.path.insert(0, str(pathlib.Path(tree) / 'rot_convert'))
    import rclpy
    from rclpy.parameter import Parameter

    import rot_convert
    from rot_convert.ros.node import ConverterNode

    source = pathlib.Path(rot_convert.__file__).resolve()
    assert source.is_relative_to(pathlib.Path(tree).resolve()), (source, tree)  # that tree's
    rclpy.init()
    result = {}
    try:
        for name, continuous in CASES:
            node = ConverterNode(parameter_overrides=[
                Parameter('continuous', value=continuous),
                Parameter('inputs', value=[name])])
            callback = node.make_callback(name)
            messages = _messages(name, count)
            for msg in messages[:200]:  # warm up (first conversions, allocations)
                callback(msg)
            node._plan = type(node._plan).build(node._plan.settings, node._outputs)  # fresh
            best = math.inf
            for _ in range(repeats):
                start = time.perf_counter_ns()
                for msg in messages:
                    callback(msg)
                best = min(best, (time.perf_counter_ns() - start) / count)
            stats = node._input_stats[name]
            assert stats.rejected == 0, stats.last_rejection
            result[f'{name}{" continuous" if continuous else ""}'] = best / 1000.0  # us
            node.destroy_node()
    finally:
        rclpy.try_shutdown()
    print(json.dumps(result))


def _table(kind, values, args):
    """Print one table: us per message per case and tree, and each tree's ratio to the first."""
    first = args.trees[0]
    print(f'node callback, us per message ({kind} of {args.rounds} rounds, each the best of '
          f'{args.repeats} x {args.messages} messages)')
    print(f'{"case":<22}' + ''.join(f'{pathlib.Path(t).name:>16}' for t in args.trees) +
          ''.join(f'{"ratio " + pathlib.Path(t).name:>22}' for t in args.trees[1:]))
    for case in values[first]:
        line = f'{case:<22}' + ''.join(f'{values[t][case]:>16.2f}' for t in args.trees)
        line += ''.join(f'{values[t][case] / values[first][case]:>22.3f}'
                        for t in args.trees[1:])
        print(line)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trees', nargs='+', default=[str(pathlib.Path(__file__).parents[1])],
                        help='source trees (repository roots) to compare')
    parser.add_argument('--rounds', type=int, default=5)
    parser.add_argument('--messages', type=int, default=2000)
    parser.add_argument('--repeats', type=int, default=5)
    parser.add_argument('--json', metavar='FILE', default=None)
    parser.add_argument('--worker', metavar='TREE', default=None, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker is not None:
        worker(args.worker, args.messages, args.repeats)
        return 0
    runs = {tree: [] for tree in args.trees}
    for number in range(args.rounds):
        for tree in args.trees:  # alternately, so drift of the machine hits every tree alike
            done = subprocess.run(
                [sys.executable, __file__, '--worker', tree, '--messages', str(args.messages),
                 '--repeats', str(args.repeats)],
                capture_output=True, text=True, timeout=600, env=dict(os.environ))
            if done.returncode != 0:
                sys.stderr.write(done.stdout + done.stderr)
                return 1
            runs[tree].append(json.loads(done.stdout.strip().splitlines()[-1]))
        print(f'round {number + 1}/{args.rounds} done', file=sys.stderr)
    cases = list(runs[args.trees[0]][0])
    summary = {}
    for kind, reduce in (('median', statistics.median), ('min', min)):
        summary[kind] = {tree: {case: reduce(r[case] for r in rounds) for case in cases}
                         for tree, rounds in runs.items()}
        _table(kind, summary[kind], args)
    # Each round's trees ran one after the other: the ratio within a round is the least
    # exposed to the load of a shared machine, which changes from minute to minute.
    first = args.trees[0]
    summary['paired'] = {tree: {case: statistics.median(
        r[case] / f[case] for r, f in zip(runs[tree], runs[first], strict=True))
        for case in cases} for tree in args.trees[1:]}
    print(f'ratio to {pathlib.Path(first).name}, median over the rounds of the ratio within '
          'each round')
    for case in cases:
        print(f'{case:<22}' + ''.join(f'{summary["paired"][t][case]:>16.3f}'
                                      for t in args.trees[1:]))
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps({'runs': runs, **summary}, indent=1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
