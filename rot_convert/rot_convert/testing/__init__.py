"""
Helpers shared by rot_convert's tests and benchmarks; not part of the library's API.

- :mod:`~rot_convert.testing.samples`: seeded random rotations of every representation, hard
  sets (near gimbal lock, tiny angles, near 180 degrees), the value-count and identity tables.
- :mod:`~rot_convert.testing.oracles`: scipy, transforms3d, transformations and the definitions
  of docs/rotations.md, each imported on first use.
- :mod:`~rot_convert.testing.asserts`: ``assert_same_rotation``, ``assert_in_range``,
  ``assert_rows_match_single`` (the batch-versus-single bound), ``canonical``.
- :mod:`~rot_convert.testing.vmath`: the perturbed vector-math test mode and its fixtures.
- :mod:`~rot_convert.testing.processes`: the real-process harness of the ROS tests and bench.
- :mod:`~rot_convert.testing.ros_messages`: message factories and field readers (ROS tests).
- :mod:`~rot_convert.testing.children`: child-process entry points (ROS tests).

Importing this package or any of its modules needs neither rclpy nor scipy nor hypothesis
(modules that use them import them inside their functions); vmath and processes need pytest.
"""
