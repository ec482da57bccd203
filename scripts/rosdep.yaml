# The Debian (bookworm) packages behind every dependency key of package.xml, in rosdep's source format, so that a
# rosdep that can reach no index can still be pointed at this file (a sources.list.d entry "yaml file://...").
# scripts/setup reads it (one `key: {debian: [...]}` line per key, as here) and installs the packages of every key
# that package.xml names; scripts/check_setup fails when package.xml names a key that is missing here.
# Keys that only a developer script needs (scripts/setup --plot, --rviz, --screenshot) are at the end.

# ---- build ----
catkin: {debian: [catkin, python3-catkin-pkg, python3-empy]}
cmake: {debian: [cmake]}
build-essential: {debian: [build-essential]}
eigen: {debian: [libeigen3-dev]}
sundials: {debian: [libsundials-dev]}
ginac: {debian: [libginac-dev]}
yaml-cpp: {debian: [libyaml-cpp-dev]}
xbyak: {debian: [libxbyak-dev]}
benchmark: {debian: [libbenchmark-dev]}
message_generation: {debian: [ros-message-generation, python3-genmsg, python3-gencpp, python3-genpy]}
message_runtime: {debian: [ros-message-runtime]}
roscpp: {debian: [libroscpp-dev, librosconsole-dev]}
tf2_ros: {debian: [libtf2-ros-dev]}
# message packages: C++ headers, the .msg files, and the Python modules (scripts and benchmarks use those)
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
catkin_lint: {debian: [catkin-lint]}
clang-format: {debian: [clang-format]}
liburdfdom-tools: {debian: [liburdfdom-tools]}
ccache: {debian: [ccache]}
python3-sympy: {debian: [python3-sympy]}

# ---- developer scripts only (not in package.xml) ----
python3-matplotlib: {debian: [python3-matplotlib]}
xvfb: {debian: [xvfb]}
libgl1-mesa-dri: {debian: [libgl1-mesa-dri]}
imagemagick: {debian: [imagemagick]}
xdotool: {debian: [xdotool]}
