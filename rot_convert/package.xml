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
  <exec_depend>rot_convert_interfaces</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <!-- launch/converter.launch.py -->
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <!-- rot-convert bag (offline tool, never the node): its plot needs matplotlib, and it reads
       and writes bags with rosbags (PyPI, pinned in requirements/tools.txt). rosdep has no key
       for rosbags, so it cannot be an exec_depend here: a ROS-native user runs
       `pip install rosbags` (on Ubuntu 24.04 in a venv made with the system-site-packages option,
       which still sees the apt-installed ROS packages). -->
  <exec_depend>python3-matplotlib</exec_depend>

  <!-- Tests and benchmarks: pytest with its timeout plugin, the oracles, the linters. -->
  <test_depend>std_msgs</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-scipy</test_depend>
  <test_depend>python3-transforms3d</test_depend>
  <!-- Gohlke's `transformations` (an oracle and a benchmark reference) has no rosdep key:
       `pip install transformations`. Its tests skip, naming it, only when it is absent. -->
  <test_depend>python3-psutil</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>python3-catkin-pkg-modules</test_depend>
  <test_depend>ament_flake8</test_depend>
  <test_depend>ament_pep257</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
