"""
rot-convert bag: convert the orientations recorded in a rosbag2 bag (MCAP or sqlite3) offline.

The bag tool is the offline twin of the converter node. It reads a recording with ``rosbags``
(pure Python, no ROS install needed), finds every ``geometry_msgs/msg/Quaternion`` in the
recorded message types with :mod:`rot_convert.orientations`, converts them in blocks through the
core's array path and writes CSV or JSON Lines (:mod:`.table`), a new bag with the node's outputs
added (:mod:`.outbag`) and a plot (:mod:`.plot`, matplotlib imported only when asked for).

Modules: :mod:`.source` (opening the bag, choosing topics, reading orientations), :mod:`.blocks`
(the conversion of one block, continuity), :mod:`.table`, :mod:`.outbag`, :mod:`.plot`,
:mod:`.command` (the command line, ``rot-convert bag`` and ``ros2 run rot_convert bag``) and
:mod:`.demo` (a demo recording to try it on); for fleets of recordings: :mod:`.info` (``bag
info``), :mod:`.many` (several bags, a process pool), :mod:`.parquet` (Arrow and Parquet),
:mod:`.convert` (:func:`convert_bag`, the library call), :mod:`.window` (``--start``/``--end``),
:mod:`.positions` (``--with-position``) and :mod:`.tum` (``--tum``).

This package imports no rclpy; pyarrow only for Parquet and :func:`convert_bag`.
"""


def convert_bag(path, **options):
    """Convert one bag to a pyarrow Table: see :func:`rot_convert.bag.convert.convert_bag`."""
    from rot_convert.bag.convert import convert_bag as convert
    return convert(path, **options)
