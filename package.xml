<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>lagrangian_sim</name>
  <version>0.1.0</version>
  <description>
    Simulators of the classic Lagrangian systems of a mechanics course: the inverted pendulum on a cart, the spring
    pendulum and Atwood's machine. Each system is defined once, in the terms of Lagrangian mechanics (generalised
    coordinates, point-mass positions, potential, applied forces); its mass matrix, Euler-Lagrange equations and
    accelerations are derived from that definition by automatic differentiation and integrated with SUNDIALS CVODE.
  </description>
  <maintainer email="maintainers@lagrangian-sim.invalid">lagrangian_sim maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <buildtool_depend>cmake</buildtool_depend>

  <depend>eigen</depend>
  <depend>ginac</depend>
  <depend>sundials</depend>
  <!-- URDF parsing (the parser ROS's urdf package wraps): the URDF front end -->
  <depend>urdfdom</depend>
  <depend>tinyxml2</depend>
  <depend>diagnostic_msgs</depend>
  <!-- /diagnostics, and the dynamic_reconfigure protocol's messages (the server is ours: the tables are data) -->
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>geometry_msgs</depend>
  <depend>interactive_markers</depend>
  <!-- the simulator and the controller as nodelets (nodelet_plugins.xml) -->
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <build_depend>message_generation</build_depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <!-- the command-line tools the README's commands use -->
  <exec_depend>rosbash</exec_depend>
  <exec_depend>rospack</exec_depend>
  <exec_depend>rosnode</exec_depend>
  <exec_depend>rosparam</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>rosservice</exec_depend>
  <!-- use_robot_state_publisher:=true and rviz:=true in the launch files -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- system files (the symbolic library) and the robot_description tool's reading of the node's yaml config -->
  <depend>yaml-cpp</depend>
  <!-- sundials, ginac and xbyak are not in the official rosdep database: rosdep.yaml maps them -->
  <!-- the compiled expressions as x86-64 machine code (an assembler in headers; interpreted without it) -->
  <build_depend>xbyak</build_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-catkin-lint</test_depend>
  <test_depend>clang-format</test_depend>
  <!-- SymPy reads the printed equations back (test_symbolic) -->
  <test_depend>python3-sympy</test_depend>
  <!-- the record-and-replay rostest -->
  <test_depend>rosbag</test_depend>
  <test_depend>topic_tools</test_depend>
  <!-- check_urdf -->
  <test_depend>liburdfdom-tools</test_depend>
  <!-- scripts/test's builds of the same sources (the SUNDIALS version matrix) from a compiler cache -->
  <test_depend>ccache</test_depend>
  <!-- scripts/check_setup resolves rosdep.yaml's keys for every platform with rosdep itself -->
  <test_depend>python3-rosdep</test_depend>
  <build_depend>benchmark</build_depend>
  <!-- MuJoCo's mj_forward on the benchmark's chains, an anchor of the chain benchmark (its rows are left out without it) -->
  <build_depend>mujoco</build_depend>
  <!-- KDL, and kdl_parser (ROS's own reading of a URDF into KDL): the tests' independent reference for a kinematic
       tree's and a URDF's M, h and frames (test_kinematic_trees, test_urdf), and an anchor of the robot benchmark -->
  <build_depend>liborocos-kdl-dev</build_depend>
  <build_depend>kdl_parser</build_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
