"""
A live demo of the converter node: a rotating pose goes in, every representation comes out.

``python -m rot_convert.demo [--duration S] [--degrees] [--convention C]`` (or ``scripts/demo``,
or ``ros2 run rot_convert demo``)

1. starts the converter node as a child process (``python -m rot_convert --ros-args ...``, same
   environment, parameters ``euler_convention``, ``input_degrees`` and ``output_degrees`` from
   the options);
2. publishes, in this process, a smoothly rotating ``geometry_msgs/PoseStamped`` on
   ``/rot_convert/in/pose`` at 10 Hz (yaw turning, pitch and roll swinging), with a reliable
   publisher, which matches the node's best-effort subscription;
3. prints one line per converted message, combining the node's ``/rot_convert/out/euler``,
   ``/rot_convert/out/quaternion`` and ``/rot_convert/out/rotation_vector`` for the same stamp,
   next to the roll, pitch and yaw that went in.

It stops after ``--duration`` seconds of publishing, or on Ctrl-C (SIGINT) or SIGTERM; the child
node is stopped too (SIGINT, then SIGTERM, then SIGKILL if it does not exit). Exit code 0 on a
clean stop, 1 if the node did not start or exited early.
"""

import argparse
import math
import os
import signal
import subprocess
import sys
import time

NODE = '/rot_convert'
RATE_HZ = 10.0
#: How long to wait for the node to appear (process start, DDS discovery).
STARTUP_TIMEOUT = 30.0
#: How long an incomplete line waits for its other outputs before it is printed as it is.
PENDING_TIMEOUT = 0.5
OUTPUTS = ('euler', 'quaternion', 'rotation_vector')


def input_angles(t):
    """
    Roll, pitch, yaw in radians at time ``t`` seconds: a smooth, never-stopping rotation.

    Yaw turns at 0.5 rad/s (wrapped to [-pi, pi)), pitch swings +-0.5 rad and roll +-0.4 rad;
    pitch stays far from +-90 degrees, so sxyz angles never reach gimbal lock.
    """
    yaw = math.remainder(0.5 * t, 2.0 * math.pi)
    pitch = 0.5 * math.sin(0.31 * t)
    roll = 0.4 * math.sin(0.53 * t + 1.0)
    return roll, pitch, yaw


def _parser():
    parser = argparse.ArgumentParser(
        prog='python -m rot_convert.demo',
        description='Start the converter node, feed it a rotating pose, print its outputs live.')
    parser.add_argument('--duration', metavar='S', type=float, default=None,
                        help='stop after S seconds of publishing (default: run until Ctrl-C)')
    parser.add_argument('--degrees', action='store_true',
                        help="set the node's input_degrees and output_degrees parameters: "
                             'Euler angles and rotation vector in degrees, in and out')
    parser.add_argument('--convention', metavar='C', default='sxyz',
                        help="the node's euler_convention parameter (default sxyz = roll, pitch, "
                             'yaw)')
    return parser


def _vec(values, digits):
    # round(...) + 0.0 turns a -0.0 into 0.0, so nothing prints as -0.0000.
    return '(' + ', '.join('%+.*f' % (digits, round(v, digits) + 0.0) for v in values) + ')'


def _topic(topic):
    """Return the resolved name of a topic record on the default node: /rot_convert/in/pose."""
    return NODE + topic.relative[1:]


def _stamp_key(stamp):
    return (stamp.sec, stamp.nanosec)


class Demo:
    """The in-process half of the demo: the pose publisher and the printing subscribers."""

    def __init__(self, node, args, out):
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        from rot_convert.ros.topics import INPUT, OUTPUT

        self.node = node
        self.args = args
        self.out = out
        self.unit = 'deg' if args.degrees else 'rad'
        self.start = None
        self.count = 0
        self.printed = 0
        self.sent = {}
        self.pending = {}
        pose = INPUT['pose']
        self._pose_type = pose.msg_type
        reliable = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
        self.publisher = node.create_publisher(pose.msg_type, _topic(pose), reliable)
        self.subscriptions = [
            node.create_subscription(OUTPUT[name].msg_type, _topic(OUTPUT[name]),
                                     self._make_callback(name), reliable)
            for name in OUTPUTS]

    def connected(self):
        """Whether the node subscribes to our pose and publishes all three outputs to us."""
        return (self.publisher.get_subscription_count() >= 1 and
                all(s.get_publisher_count() >= 1 for s in self.subscriptions))

    def publish(self):
        """Publish the pose of the current time (called by a 10 Hz timer)."""
        from rot_convert import convert

        now = time.monotonic()
        if self.start is None:
            self.start = now
        t = now - self.start
        rpy = input_angles(t)
        qx, qy, qz, qw = convert(list(rpy), 'euler', 'quaternion', from_convention='sxyz')
        msg = self._pose_type()
        msg.header.stamp = self.node.get_clock().now().to_msg()
        msg.header.frame_id = 'demo'
        msg.pose.position.x = math.cos(0.5 * t)
        msg.pose.position.y = math.sin(0.5 * t)
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = float(qx), float(qy), float(qz), float(qw)
        self.sent[_stamp_key(msg.header.stamp)] = (self.count, t, rpy)
        self.count += 1
        self.publisher.publish(msg)
        self.flush_stale()

    def elapsed(self):
        """Seconds since the first pose was published."""
        return 0.0 if self.start is None else time.monotonic() - self.start

    def _make_callback(self, name):
        def callback(msg):
            if name == 'quaternion':
                q = msg.quaternion
                values = (q.x, q.y, q.z, q.w)
            else:
                values = (msg.vector.x, msg.vector.y, msg.vector.z)
            key = _stamp_key(msg.header.stamp)
            entry = self.pending.setdefault(key, {'since': time.monotonic()})
            entry[name] = values
            if all(n in entry for n in OUTPUTS):
                self._print(key, self.pending.pop(key))
        return callback

    def flush_stale(self, everything=False):
        """Print lines whose missing outputs did not come within PENDING_TIMEOUT."""
        now = time.monotonic()
        for key in sorted(self.pending):
            if everything or now - self.pending[key]['since'] > PENDING_TIMEOUT:
                self._print(key, self.pending.pop(key))

    def _print(self, key, entry):
        number, t, rpy = self.sent.pop(key, (None, None, None))
        digits = 2 if self.args.degrees else 4
        if rpy is not None:
            shown = [math.degrees(a) for a in rpy] if self.args.degrees else rpy
            head = '#%-4d t=%5.1fs  in rpy=%s %s' % (number, t, _vec(shown, digits), self.unit)
        else:
            head = 'stamp %d.%09d' % key
        parts = [head]
        if 'euler' in entry:
            euler = _vec(entry['euler'], digits)
            parts.append('-> euler %s=%s %s' % (self.args.convention, euler, self.unit))
        if 'quaternion' in entry:
            parts.append('q xyzw=%s' % _vec(entry['quaternion'], 4))
        if 'rotation_vector' in entry:
            parts.append('rotvec=%s %s' % (_vec(entry['rotation_vector'], digits), self.unit))
        missing = [n for n in OUTPUTS if n not in entry]
        if missing:
            parts.append('(no %s)' % ', '.join(missing))
        self.out.write('  '.join(parts) + '\n')
        self.out.flush()
        self.printed += 1


def _start_node(args):
    unit = 'true' if args.degrees else 'false'
    cmd = [sys.executable, '-m', 'rot_convert', '--ros-args',
           '-p', 'euler_convention:=%s' % args.convention,
           '-p', 'input_degrees:=%s' % unit, '-p', 'output_degrees:=%s' % unit]
    return subprocess.Popen(cmd, env=dict(os.environ), stdin=subprocess.DEVNULL,
                            preexec_fn=_die_with_parent)


def _die_with_parent():
    """In the child: get SIGTERM if the demo dies without stopping it (Linux only)."""
    try:
        import ctypes

        ctypes.CDLL('libc.so.6', use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _stop_node(child, log):
    """Stop the child node: it may already be exiting (Ctrl-C reaches the whole group)."""
    for sig, wait in ((None, 1.0), (signal.SIGINT, 5.0), (signal.SIGTERM, 3.0),
                      (signal.SIGKILL, 3.0)):
        if child.poll() is not None:
            break
        if sig is not None:
            child.send_signal(sig)
        try:
            child.wait(timeout=wait)
        except subprocess.TimeoutExpired:
            continue
    log('converter node stopped (exit code %s)' % child.returncode)
    return child.returncode


def main(argv=None):
    """Run the demo; return the exit code (0 clean stop, 1 node failure)."""
    args = _parser().parse_args(argv)

    def log(text):
        sys.stderr.write('demo: %s\n' % text)
        sys.stderr.flush()

    from rot_convert import ConversionError, parse_convention
    try:
        parse_convention(args.convention)
    except ConversionError as exc:
        log(str(exc))
        return 2

    import rclpy
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

    child = _start_node(args)  # before rclpy.init starts any thread (preexec_fn)
    log('started the converter node (pid %d): euler_convention=%s degrees=%s'
        % (child.pid, args.convention, str(args.degrees).lower()))
    rclpy.init(args=None)
    node = None
    code = 0
    try:
        node = rclpy.create_node('rot_convert_demo')
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        demo = Demo(node, args, sys.stdout)
        deadline = time.monotonic() + STARTUP_TIMEOUT
        while not demo.connected():
            if child.poll() is not None:
                log('the converter node exited early (exit code %s)' % child.returncode)
                return 1
            if time.monotonic() > deadline:
                log('the converter node did not appear within %.0f s' % STARTUP_TIMEOUT)
                return 1
            executor.spin_once(timeout_sec=0.1)
        log('connected; publishing a rotating pose on %s/in/pose at %g Hz%s'
            % (NODE, RATE_HZ, '' if args.duration is None else
               ' for %g s' % args.duration))
        node.create_timer(1.0 / RATE_HZ, demo.publish)
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.05)
            if args.duration is not None and demo.elapsed() >= args.duration:
                break
            if child.poll() is not None:
                log('the converter node exited (exit code %s)' % child.returncode)
                code = 1
                break
        # Let the last messages arrive, then print what is still incomplete.
        end = time.monotonic() + 0.5
        while rclpy.ok() and time.monotonic() < end and (demo.pending or demo.sent):
            executor.spin_once(timeout_sec=0.05)
        demo.flush_stale(everything=True)
        log('published %d poses, printed %d conversions' % (demo.count, demo.printed))
    except (KeyboardInterrupt, ExternalShutdownException):
        log('interrupted')
    finally:
        _stop_node(child, log)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return code


if __name__ == '__main__':
    sys.exit(main())
