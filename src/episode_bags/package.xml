<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>episode_bags</name>
  <version>0.1.0</version>
  <description>
    Bags of spacegnc episodes: a rosbag2 directory with MCAP storage written chunk by chunk so
    that a killed recorder leaves every finished chunk readable, its reader and repair, the
    recorder and replay nodes, and the spacegnc bag command.
  </description>
  <maintainer email="maintainers@spacegnc.dev">spacegnc maintainers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>spacegnc_util</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>rclpy</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-zstandard-pip</exec_depend>
  <exec_depend>python3-foxglove-sdk-pip</exec_depend>
  <!-- python3-mcap-pip, python3-zstandard-pip and python3-foxglove-sdk-pip are not in
       rosdistro: tools/rosdep/spacegnc.yaml defines them; every pip release is pinned in the
       repository's requirements.lock -->

  <test_depend>python3-pytest</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>geometry_msgs</test_depend>
  <test_depend>nav_msgs</test_depend>
  <test_depend>sensor_msgs</test_depend>
  <test_depend>std_msgs</test_depend>
  <test_depend>mcap-ros2-support</test_depend>
  <test_depend>python3-numpy</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
