<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>rot_convert</name>
  <version>0.1.0</version>
  <description>
    Converts 3-D rotations between quaternions, rotation matrices, Euler/fixed angles (all 24
    conventions), Rodrigues (Gibbs) vectors, rotation vectors, modified Rodrigues parameters and
    axis-angle: a ROS-free core library, a converter node for topics and a conversion service.
  </description>
  <maintainer email="rot-convert@example.com">rot_convert developers</maintainer>
  <license>Apache-2.0</license>

  <!-- Every import of the package, its launch file, tests and benchmarks maps to one of these
       rosdep keys; test/test_dependencies.py checks it. -->

  <!-- The node, the service and the command line. -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>rot_convert_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- launch/converter.launch.py -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- rot-convert bag (offline tool, never the node): it reads and writes bags with rosbags
       (PyPI, pinned in requirements/tools.txt; its sqlite3 back-end apsw comes with it), and its
       plot needs matplotlib. rosdistro's key for rosbags is a pip key, python3-rosbags-pip:
       `rosdep install` runs pip for it, which Ubuntu 24.04 (PEP 668) refuses system-wide until
       pip is allowed to (PIP_BREAK_SYSTEM_PACKAGES=1 or pip's config; rosdep says so when it
       stops), or `pip install rosbags` by hand in a venv made with the system-site-packages
       option (one that still sees the apt-installed ROS packages). -->
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- The Parquet output of `rot-convert bag` and rot_convert.bag.convert_bag need pyarrow,
       which has no rosdep key in rosdistro: `pip install pyarrow` (requirements/tools.txt).
       Only those two import it; without it they stop with exit 2 naming the pip command, and
       the rest of the tool works. -->

  <!-- Tests and benchmarks: pytest with its timeout plugin, the oracles, the linters. -->
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-mpmath</test_depend>
  <test_depend>python3-scipy</test_depend>
  <test_depend>python3-transforms3d</test_depend>
  <!-- No rosdep key, so not declared (test_dependencies.py lists them): Gohlke's
       `transformations` (an oracle and a benchmark reference; `pip install transformations`)
       and `mcap` (the MCAP project's reader, one bag test; `pip install mcap`), and
       `mcap_ros2` (`pip install mcap-ros2-support`: writes and decodes the bag tests'
       recordings from another writer, rot_convert/testing/foreign_bags.py). Their tests
       skip, naming the module, only when it is absent; CI has both and nothing skips there. -->
  <test_depend>python3-psutil</test_depend>
  <!-- The bag tool's Parquet files read back by pandas and DuckDB (its key is a pip key,
       python-duckdb-pip). dask.distributed (test_bag_dask.py) has no key: `pip install
       dask distributed`; that test skips, naming the module, only when it is absent. -->
  <test_depend>python3-pandas</test_depend>
  <test_depend>python-duckdb-pip</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-catkin-pkg-modules</test_depend>
  <!-- test_echo.py publishes a std_msgs type that carries no orientation. -->
  <test_depend>std_msgs</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
