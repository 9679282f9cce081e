"""
Helpers shared by rot_convert's tests and benchmarks; not part of the library's API.

- :mod:`~rot_convert.testing.samples`: seeded random rotations of every representation, hard
  sets (near gimbal lock, tiny angles, near 180 degrees), the value-count and identity tables.
- :mod:`~rot_convert.testing.oracles`: scipy, transforms3d, transformations and the definitions
  of docs/rotations.md, each imported on first use.
- :mod:`~rot_convert.testing.asserts`: ``assert_same_rotation``, ``assert_in_range``,
  ``assert_rows_match_single`` (the batch-versus-single bound), ``canonical``.
- :mod:`~rot_convert.testing.vmath`: the perturbed vector-math test mode and its fixtures.
- :mod:`~rot_convert.testing.processes`: the real-process harness of the ROS tests.

Importing this package or samples, oracles and asserts needs numpy only (no rclpy, scipy or
hypothesis); vmath needs pytest.
"""
