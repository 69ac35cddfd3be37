<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>dem_twin</name>
  <version>0.1.0</version>
  <description>
    Live digital twin of conveyor transfer chutes: a GPU DEM solver (NVIDIA Warp) that simulates
    bulk material through the chute's CAD geometry under the plant's belt speed, moisture and
    feed rate, and publishes impact-energy (wear) grids, predicted sound levels and its status.
  </description>
  <maintainer email="maintainers@users.noreply.demtwin.example">dem_twin maintainers</maintainer>
  <license>Apache-2.0</license>

  <!-- ROS packages (from the ros-jazzy-* wheels; dem_msgs is built from ./dem_msgs) -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rmw_fastrtps_cpp</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>dem_msgs</exec_depend>

  <!-- Python libraries (rosdep keys; the exact versions are pinned in requirements.txt) -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-trimesh-pip</exec_depend>
  <exec_depend>python3-warp-lang-pip</exec_depend>
  <exec_depend>python3-mcap-pip</exec_depend>
  <exec_depend>python3-mcap-ros2-support-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>python3-rerun-sdk-pip</exec_depend>

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
