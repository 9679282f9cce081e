# Parameters of the rot_convert converter node (ros2 run rot_convert converter
# --ros-args --params-file converter.yaml). `/**` matches the node under any name and namespace.
# The values below are the defaults; docs/node.md is the reference.
/**:
  ros__parameters:
    # Euler convention of ~/in/euler, ~/out/euler and of service requests that leave theirs empty.
    # sxyz = ROS roll, pitch, yaw (REP 103); also rzyx, szxz, ... or scipy's xyz / ZYX, rpy, ypr.
    euler_convention: sxyz
    # Angles of ~/in/euler and ~/in/rotation_vector, and of ~/out/euler and
    # ~/out/rotation_vector, in degrees instead of radians (REP 103: radians). The old `degrees`
    # (both at once) is retired: giving it stops the node with a message.
    input_degrees: false
    output_degrees: false
    # Quaternion, Euler and rotation-vector outputs continuous per input topic (no sign flips, no
    # jumps at 180 degrees or at gimbal lock; values may leave their principal ranges), per frame
    # (a new frame_id starts afresh); restarts when the stamp goes backwards or a parameter changes.
    continuous: false
    # Topics ~/in/<name> to subscribe to and ~/out/<name> to publish on (read-only: restart to
    # change them).
    inputs: [pose, quaternion, euler, rodrigues, rotation_vector, imu, odom, transform, pose_cov]
    outputs: [quaternion, euler, rodrigues, rotation_vector, pose]
    # Per-topic QoS overrides (defaults: subscriptions best_effort, publishers reliable, depth
    # 10, volatile). The topic is the resolved name, including any namespace and remap, e.g.:
    # qos_overrides:
    #   /rot_convert/in/imu:
    #     subscription:
    #       reliability: reliable
    #       depth: 50
    #   /rot_convert/out/euler:
    #     publisher:
    #       durability: transient_local
