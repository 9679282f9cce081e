"""
The message side shared by the node, ``rot-convert echo`` and ``rot-convert bag``; no rclpy.

- :mod:`~rot_convert.orientations.fields`: the finder, which fields of a message type are
  orientations (rclpy message classes and rosbags' typestore alike);
- :mod:`~rot_convert.orientations.reader`: one reader per field, records of (label, quaternion,
  stamp, frame_id, child_frame_id, problem), one wording per problem (REP 145, NaN, zero);
- :mod:`~rot_convert.orientations.series`: one continuity state per series (topic, frame_id,
  child_frame_id, field) on integer-nanosecond stamps;
- :mod:`~rot_convert.orientations.topics`: the converter node's topic table as data (names,
  type names, representations), which the bag tool's ``--write`` reads without rclpy.
"""
