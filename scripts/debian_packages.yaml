# The Debian packages behind the official rosdep keys and ROS packages that package.xml names, as rosdep would resolve
# them with Debian's own ROS 1 packaging (where rosdep cannot reach its index, as on the machines this package is
# developed on). The keys the official database lacks are in ../rosdep.yaml, once, for every platform; none is here.
# scripts/setup reads both (one `key: {debian: [...]}` line per key, as here) and installs the packages of every key
# that package.xml names; scripts/check_setup fails when package.xml names a key that neither maps.
# Keys that only a developer script needs (scripts/setup --plot, --rviz, --screenshot) are at the end.

# ---- build ----
catkin: {debian: [catkin, python3-catkin-pkg, python3-empy]}
cmake: {debian: [cmake]}
eigen: {debian: [libeigen3-dev]}
yaml-cpp: {debian: [libyaml-cpp-dev]}
# urdfdom and its headers, and console_bridge, whose handler gathers urdfdom's messages
urdfdom: {debian: [liburdfdom-dev, liburdfdom-headers-dev, libconsole-bridge-dev]}
tinyxml2: {debian: [libtinyxml2-dev]}
benchmark: {debian: [libbenchmark-dev]}
message_generation: {debian: [ros-message-generation, python3-genmsg, python3-gencpp, python3-genpy]}
message_runtime: {debian: [ros-message-runtime]}
roscpp: {debian: [libroscpp-dev, librosconsole-dev]}
tf2_ros: {debian: [libtf2-ros-dev]}
diagnostic_updater: {debian: [libdiagnostic-updater-dev]}
interactive_markers: {debian: [libinteractive-markers-dev]}
# the nodelet library, its manager and loader (rosrun nodelet nodelet), and pluginlib
nodelet: {debian: [libnodelet-dev, libnodeletlib-dev, libnodeletlib-tools, python3-nodelet]}
pluginlib: {debian: [pluginlib-dev]}
# the messages and services (Config, Reconfigure), the dynparam tool and the Python client
dynamic_reconfigure: {debian: [libdynamic-reconfigure-config-init-mutex-dev, python3-dynamic-reconfigure]}
# message packages: C++ headers, the .msg files, and the Python modules (scripts and benchmarks use those)
diagnostic_msgs: {debian: [libdiagnostic-msgs-dev, ros-diagnostic-msgs, python3-diagnostic-msgs]}
geometry_msgs: {debian: [libgeometry-msgs-dev, ros-geometry-msgs, python3-geometry-msgs]}
rosgraph_msgs: {debian: [libros-rosgraph-msgs-dev, ros-rosgraph-msgs, python3-rosgraph-msgs]}
sensor_msgs: {debian: [libsensor-msgs-dev, ros-sensor-msgs, python3-sensor-msgs]}
std_msgs: {debian: [libstd-msgs-dev, ros-std-msgs, python3-std-msgs]}
std_srvs: {debian: [libstd-srvs-dev, ros-std-srvs, python3-std-srvs]}
tf2_msgs: {debian: [libtf2-msgs-dev, ros-tf2-msgs]}
visualization_msgs: {debian: [libvisualization-msgs-dev, ros-visualization-msgs, python3-visualization-msgs]}

# ---- run: the ROS tools the README's commands use ----
roslaunch: {debian: [python3-roslaunch, rosout]}
rosbash: {debian: [rosbash]}
rospack: {debian: [rospack-tools]}
rosnode: {debian: [python3-rosnode]}
rosparam: {debian: [python3-rosparam]}
rostopic: {debian: [python3-rostopic]}
rosservice: {debian: [python3-rosservice]}
rospy: {debian: [python3-rospy]}
robot_state_publisher: {debian: [ros-robot-state-publisher]}
rviz: {debian: [rviz]}

# ---- test ----
gtest: {debian: [googletest, libgtest-dev]}
rostest: {debian: [librostest-dev, python3-rostest]}
rosbag: {debian: [librosbag-dev, python3-rosbag]}
topic_tools: {debian: [libtopic-tools-dev]}
python3-catkin-lint: {debian: [catkin-lint]}
clang-format: {debian: [clang-format]}
liburdfdom-tools: {debian: [liburdfdom-tools]}
liborocos-kdl-dev: {debian: [liborocos-kdl-dev]}
kdl_parser: {debian: [libkdl-parser-dev]}
ccache: {debian: [ccache]}
python3-rosdep: {debian: [python3-rosdep2]}
python3-sympy: {debian: [python3-sympy]}

# ---- developer scripts only (not in package.xml) ----
# a C++ compiler, which rosdep and package.xml take as given (scripts/setup installs it always)
build-essential: {debian: [build-essential]}
python3-matplotlib: {debian: [python3-matplotlib]}
xvfb: {debian: [xvfb]}
libgl1-mesa-dri: {debian: [libgl1-mesa-dri]}
imagemagick: {debian: [imagemagick]}
xdotool: {debian: [xdotool]}
# scripts/setup --clang: the second compiler of scripts/test (its sanitizer build), with its sanitizer runtimes
clang-16: {debian: [clang-16, libclang-rt-16-dev]}
