"""
Speed and memory of ``rot-convert bag`` on an Imu MCAP bag, against rosbags' own floor.

    python bench/bag_speed.py [--messages 1000000 100000] [--repeats 3] [--dir /tmp]
                              [--runs csv parquet ...]

For each size, an Imu bag (MCAP, random orientations) is generated once in ``--dir`` and kept
for later runs. Then, alternating side by side in fresh processes:

- floor: rosbags opens the bag, reads every message and deserialises it (nothing else);
- tool:  ``rot-convert bag BAG --csv FILE`` end to end (reading, deserialising, extracting,
  converting in blocks, writing CSV at full precision), the same with ``--precision 6``
  (``csv-p6``), with ``--json FILE``, with ``--parquet FILE`` (``parquet``, needs pyarrow);
- pool:  ``rot-convert bag A B --parquet DIR --jobs 2``: the same bag under two names converted
  by two worker processes of the process pool (twice the messages; its peak memory is that of
  the largest process, a worker: ``os.wait4`` of the parent covers the workers it waited for).

Wall and CPU times (user + system) are the best of ``--repeats``, process start-up included in
both; on a loaded machine the CPU ratio is the steadier one. Peak memory is each process's
maximum resident set size (``os.wait4``), in MiB and MB (10^6 bytes). The load average is
printed before and after; the last lines give the targets' figures. The target of issues #16
and #20: the tool (CSV at full precision, written under a temporary name and renamed, as every
output is) within 1.5x of the floor; peak memory that does not grow with the bag's length.
Issue #23: Parquet within 1.2x of the floor at 1e6 messages, at most 100 MB per worker.
Figures: docs/speed.md.
"""

import argparse
import importlib.util
import os
from pathlib import Path
import shutil
import subprocess
import sys
import time

import numpy as np

REPO = Path(__file__).resolve().parents[1]

FLOOR = """
import sys
from rosbags.rosbag2 import Reader
from rosbags.typesys import Stores, get_typestore
store = get_typestore(Stores.ROS2_JAZZY)
count = 0
with Reader(sys.argv[1]) as reader:
    deserialise = store.deserialize_cdr
    for connection, _, raw in reader.messages(reader.connections):
        deserialise(raw, connection.msgtype)
        count += 1
print(count)
"""


def make_bag(path, count):
    """Write an Imu MCAP bag of ``count`` messages at 200 Hz (skipped when it exists)."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import get_typestore, Stores

    if (path / 'metadata.yaml').exists():
        return
    store = get_typestore(Stores.ROS2_JAZZY)
    t = store.types
    rng = np.random.default_rng(16)
    quaternions = rng.normal(size=(count, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1)[:, None]
    zeros = np.zeros(9)
    vector = t['geometry_msgs/msg/Vector3'](x=0.0, y=0.0, z=9.81)
    start = time.perf_counter()
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        connection = writer.add_connection('/imu/data', 'sensor_msgs/msg/Imu', typestore=store)
        for i, q in enumerate(quaternions.tolist()):
            stamp_ns = 1_700_000_000_000_000_000 + i * 5_000_000
            msg = t['sensor_msgs/msg/Imu'](
                header=t['std_msgs/msg/Header'](
                    stamp=t['builtin_interfaces/msg/Time'](sec=stamp_ns // 10**9,
                                                           nanosec=stamp_ns % 10**9),
                    frame_id='imu_link'),
                orientation=t['geometry_msgs/msg/Quaternion'](x=q[0], y=q[1], z=q[2], w=q[3]),
                orientation_covariance=zeros, angular_velocity=vector,
                angular_velocity_covariance=zeros, linear_acceleration=vector,
                linear_acceleration_covariance=zeros)
            writer.write(connection, stamp_ns + 100_000,
                         store.serialize_cdr(msg, 'sensor_msgs/msg/Imu'))
    print(f'# generated {path} ({count} messages) in {time.perf_counter() - start:.1f} s',
          flush=True)


def measure(argv):
    """Run ``argv`` in a fresh process; return (wall s, CPU s, peak RSS MiB)."""
    env = dict(os.environ)
    paths = [str(REPO / 'rot_convert'), env.get('PYTHONPATH')]
    env['PYTHONPATH'] = os.pathsep.join(p for p in paths if p)
    start = time.perf_counter()
    process = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)
    error = process.stderr.read().decode()
    process.stderr.close()
    if process.returncode != 0:
        raise RuntimeError(f'{argv} failed ({process.returncode}): {error}')
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--messages', type=int, nargs='+', default=[100_000, 1_000_000])
    parser.add_argument('--repeats', type=int, default=3)
    parser.add_argument('--dir', type=Path, default=Path('/tmp'))
    parser.add_argument('--runs', nargs='+', default=None, metavar='RUN',
                        help='only these runs (floor, csv, csv-p6, json, parquet, pool); the '
                             'floor is always run')
    parser.add_argument('--generate', nargs=2, metavar=('BAG', 'COUNT'),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.generate:
        make_bag(Path(args.generate[0]), int(args.generate[1]))
        return
    python = sys.executable
    print(f'# python {sys.version.split()[0]}, {os.cpu_count()} cpus, load '
          f'{os.getloadavg()[0]:.1f}; best of {args.repeats}, fresh process each')
    print(f'{"messages":>9} {"run":<6} {"wall s":>8} {"msg/s":>10} {"x floor":>8} '
          f'{"CPU s":>8} {"x floor":>8} {"peak MiB":>9} {"peak MB":>8}')
    for count in args.messages:
        bag = args.dir / f'rot_convert_bench_imu_{count}'
        if not (bag / 'metadata.yaml').exists():
            # In a child: a child forked from a parent that grew while generating would report
            # the parent's size as its own peak RSS.
            subprocess.run([python, __file__, '--generate', str(bag), str(count)], check=True)
        out = args.dir / f'rot_convert_bench_imu_{count}.out'
        runs = {
            'floor': [python, '-c', FLOOR, str(bag)],
            'csv': [python, '-m', 'rot_convert.cli', 'bag', str(bag), '--csv', str(out)],
            'csv-p6': [python, '-m', 'rot_convert.cli', 'bag', str(bag), '--csv', str(out),
                       '--precision', '6'],
            'json': [python, '-m', 'rot_convert.cli', 'bag', str(bag), '--json', str(out)],
        }
        if importlib.util.find_spec('pyarrow') is not None:
            twin = args.dir / f'rot_convert_bench_imu_{count}_twin'
            if not twin.exists():
                twin.symlink_to(bag.name)
            pool = args.dir / f'rot_convert_bench_imu_{count}_pool'
            runs['parquet'] = [python, '-m', 'rot_convert.cli', 'bag', str(bag), '--parquet',
                               str(out) + '.parquet']
            runs['pool'] = [python, '-m', 'rot_convert.cli', 'bag', str(bag), str(twin),
                            '--parquet', str(pool), '--jobs', '2']
        if args.runs:
            runs = {name: argv for name, argv in runs.items()
                    if name == 'floor' or name in args.runs}
        best = {name: (float('inf'), float('inf'), 0.0) for name in runs}
        for _ in range(args.repeats):
            for name, argv in runs.items():
                wall, cpu, rss = measure(argv)
                old = best[name]
                best[name] = (min(old[0], wall), min(old[1], cpu), max(old[2], rss))
        floor_wall, floor_cpu, _ = best['floor']
        for name, (wall, cpu, rss) in best.items():
            if name == 'pool':  # twice the messages: ratios per message, as the others'
                wall, cpu = wall / 2, cpu / 2
            print(f'{count:>9} {name:<6} {wall:>8.2f} {count / wall:>10,.0f} '
                  f'{wall / floor_wall:>8.2f} {cpu:>8.2f} {cpu / floor_cpu:>8.2f} {rss:>9.1f} '
                  f'{rss * 2**20 / 1e6:>8.1f}', flush=True)
        for name, target in (('csv', 1.5), ('parquet', 1.2), ('pool', 1.2)):
            if name in best:
                wall, cpu, rss = best[name]
                per = 2 if name == 'pool' else 1  # the pool converts the bag twice
                print(f'# {count} messages, {name}: {cpu / per / floor_cpu:.2f}x the floor CPU '
                      f'time (wall {wall / per / floor_wall:.2f}x; target {target}x), peak '
                      f'{rss:.1f} MiB = {rss * 2**20 / 1e6:.1f} MB'
                      + (' (target 100 MB per worker)' if name != 'csv' else ''), flush=True)
        out.unlink(missing_ok=True)
        Path(str(out) + '.parquet').unlink(missing_ok=True)
        shutil.rmtree(args.dir / f'rot_convert_bench_imu_{count}_pool', ignore_errors=True)
    print(f'# load average at the end {os.getloadavg()[0]:.1f}')


if __name__ == '__main__':
    main()
