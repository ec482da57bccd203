cmake_minimum_required(VERSION 3.16)
project(lagrangian_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# rosrun skips every executable under <package>/build/, taking it for an in-source build, so the devel space of a
# standalone build in ./build would be invisible to it. That build keeps its devel space in ./devel instead, with
# build/devel linked to it, so that `source build/devel/setup.bash` stays the command to use.
if(NOT DEFINED CATKIN_DEVEL_PREFIX AND CMAKE_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build")
  set(CATKIN_DEVEL_PREFIX "${PROJECT_SOURCE_DIR}/devel")
  file(MAKE_DIRECTORY "${CATKIN_DEVEL_PREFIX}")
  if(NOT EXISTS "${CMAKE_BINARY_DIR}/devel")
    file(CREATE_LINK "${CATKIN_DEVEL_PREFIX}" "${CMAKE_BINARY_DIR}/devel" SYMBOLIC)
  endif()
endif()

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs interactive_markers message_generation nodelet
  pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs tf2_msgs tf2_ros visualization_msgs)
find_package(Eigen3 REQUIRED)

# SUNDIALS 3.1 to 7.x: CVODE and IDA on serial vectors and dense matrices (src/integrators/sundials_compat.h holds what
# differs between the versions). Debian's and Ubuntu's libsundials-dev by default; another installation through
# CMAKE_PREFIX_PATH or -DSUNDIALS_DIR=<its prefix, or its lib/cmake/sundials>. Found by path in every version (3.x has
# no CMake config package), so that catkin exports plain libraries to downstream packages. Its headers are used only
# inside the core library's sources, never in installed headers.
set(_sundials_hints)
if(SUNDIALS_DIR)
  list(APPEND _sundials_hints "${SUNDIALS_DIR}" "${SUNDIALS_DIR}/../../..")
endif()
find_path(SUNDIALS_INCLUDE_DIR sundials/sundials_config.h HINTS ${_sundials_hints} PATH_SUFFIXES include)
if(NOT SUNDIALS_INCLUDE_DIR)
  message(FATAL_ERROR "${PROJECT_NAME}: SUNDIALS not found: install libsundials-dev (scripts/setup does), or give "
                      "its prefix with -DSUNDIALS_DIR=... or CMAKE_PREFIX_PATH")
endif()
file(STRINGS "${SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h" _sundials_version
  REGEX "^#define SUNDIALS_VERSION \"")
string(REGEX REPLACE "^#define SUNDIALS_VERSION \"([0-9]+\\.[0-9]+\\.[0-9]+).*" "\\1" SUNDIALS_VERSION
  "${_sundials_version}")
if(NOT SUNDIALS_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$" OR SUNDIALS_VERSION VERSION_LESS 3.1
    OR NOT SUNDIALS_VERSION VERSION_LESS 8)
  message(FATAL_ERROR "${PROJECT_NAME} needs SUNDIALS 3.1 to 7.x; ${SUNDIALS_INCLUDE_DIR} has '${_sundials_version}'")
endif()
set(_sundials_names sundials_cvode sundials_ida sundials_nvecserial sundials_sunlinsoldense sundials_sunmatrixdense)
if(NOT SUNDIALS_VERSION VERSION_LESS 4)
  list(APPEND _sundials_names sundials_sunnonlinsolfixedpoint)
endif()
if(NOT SUNDIALS_VERSION VERSION_LESS 7)
  list(APPEND _sundials_names sundials_core)
endif()
set(SUNDIALS_INCLUDE_DIRS ${SUNDIALS_INCLUDE_DIR})
set(SUNDIALS_LIBRARIES)
# Beside the headers found: a SUNDIALS given by prefix must not be mixed with the system's libraries.
get_filename_component(_sundials_prefix "${SUNDIALS_INCLUDE_DIR}" DIRECTORY)
foreach(lib ${_sundials_names})
  find_library(SUNDIALS_${lib}_LIBRARY ${lib} HINTS "${_sundials_prefix}" ${_sundials_hints}
    PATH_SUFFIXES lib lib64 "lib/${CMAKE_LIBRARY_ARCHITECTURE}")
  if(NOT SUNDIALS_${lib}_LIBRARY)
    message(FATAL_ERROR "${PROJECT_NAME}: lib${lib} of SUNDIALS ${SUNDIALS_VERSION} not found")
  endif()
  list(APPEND SUNDIALS_LIBRARIES ${SUNDIALS_${lib}_LIBRARY})
endforeach()
# An MPI-enabled SUNDIALS 7 (Debian's) declares its SUNComm as MPI_Comm in the headers the core includes. Only that
# type is used: without OMPI_SKIP_MPICXX (MPICH_SKIP_MPICXX), mpi.h in C++ brings Open MPI's C++ bindings, whose
# symbols are in a library nothing else needs.
set(SUNDIALS_DEFINITIONS)
file(STRINGS "${SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h" _sundials_mpi REGEX "^#define SUNDIALS_MPI_ENABLED 1")
if(_sundials_mpi AND NOT SUNDIALS_VERSION VERSION_LESS 7)
  find_package(MPI REQUIRED COMPONENTS C)
  list(APPEND SUNDIALS_INCLUDE_DIRS ${MPI_C_INCLUDE_DIRS})
  list(APPEND SUNDIALS_LIBRARIES ${MPI_C_LIBRARIES})
  set(SUNDIALS_DEFINITIONS OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
if(_sundials_mpi)
  set(_sundials_mpi ", MPI-enabled")
endif()
message(STATUS "${PROJECT_NAME}: SUNDIALS ${SUNDIALS_VERSION} (${SUNDIALS_INCLUDE_DIR}${_sundials_mpi})")

# GiNaC (Debian's libginac-dev, with CLN), for the symbolic derivation; found by path, like SUNDIALS, so that
# catkin_package() can export it.
find_path(GINAC_INCLUDE_DIRS ginac/ginac.h)
find_library(GINAC_LIBRARY ginac)
find_library(CLN_LIBRARY cln)
if(NOT GINAC_INCLUDE_DIRS OR NOT GINAC_LIBRARY OR NOT CLN_LIBRARY)
  message(FATAL_ERROR "${PROJECT_NAME}: GiNaC and CLN not found: install libginac-dev (scripts/setup does)")
endif()
set(GINAC_LIBRARIES ${GINAC_LIBRARY} ${CLN_LIBRARY})

add_message_files(FILES ConstraintEvent.msg ConstraintForces.msg ControllerStatus.msg Energy.msg)
add_service_files(FILES FindEquilibrium.srv GetEnergy.srv GetEquations.srv Linearize.srv SetState.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES ${PROJECT_NAME}_control ${PROJECT_NAME}_core ${PROJECT_NAME}_ros ${PROJECT_NAME}_symbolic
    ${PROJECT_NAME}_urdf
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater dynamic_reconfigure geometry_msgs interactive_markers
    message_runtime nodelet pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs tf2_msgs tf2_ros visualization_msgs
  DEPENDS EIGEN3 GINAC SUNDIALS
)

# Warnings in our own targets only (ROS, Eigen and SUNDIALS headers come in as system headers); errors only in our own
# checks (scripts/test turns the option on), never in a user's build, where another compiler may warn of new things.
# -fno-math-errno lets the compiler merge sin/cos of one angle into one sincos call; nothing here reads errno.
option(${PROJECT_NAME}_WARNINGS_AS_ERRORS "make compiler warnings in the package's own code errors (-Werror)" OFF)
# -fmacro-prefix-map: __FILE__ (in ROS_INFO's and assert's locations) relative to the package, so that no installed
# binary names the source tree it was built from.
set(LAGRANGIAN_SIM_CXX_FLAGS -Wall -Wextra -fno-math-errno -fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
if(${PROJECT_NAME}_WARNINGS_AS_ERRORS)
  list(APPEND LAGRANGIAN_SIM_CXX_FLAGS -Werror)
endif()
# scripts/test builds the package a second time, with clang, in a build directory of its own, under AddressSanitizer
# (with LeakSanitizer) and UndefinedBehaviorSanitizer, and runs the engine's gtests there; any finding aborts the
# test. GCC 12 reports false maybe-uninitialized warnings in instrumented code, so that one is not an error with GCC.
option(${PROJECT_NAME}_SANITIZE "build with -fsanitize=address,undefined" OFF)
if(${PROJECT_NAME}_SANITIZE)
  list(APPEND LAGRANGIAN_SIM_CXX_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
    -DLAGRANGIAN_SIM_NO_FORCED_INLINING)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    list(APPEND LAGRANGIAN_SIM_CXX_FLAGS -Wno-maybe-uninitialized)
  endif()
  add_link_options(-fsanitize=address,undefined)
endif()

include_directories(include)
include_directories(SYSTEM ${EIGEN3_INCLUDE_DIRS} ${SUNDIALS_INCLUDE_DIRS} ${GINAC_INCLUDE_DIRS} ${catkin_INCLUDE_DIRS})

# ---- the core: the mechanics, the integrators and the analyses, plain C++ on Eigen and SUNDIALS, no ROS ------
add_library(${PROJECT_NAME}_core
  src/analyses/equilibrium.cpp
  src/analyses/linearization.cpp
  src/analyses/stationary_path.cpp
  src/analyses/stationary_point.cpp
  src/integrators/constrained_dynamics.cpp
  src/integrators/contact_set.cpp
  src/integrators/contacts.cpp
  src/integrators/cvode_integrator.cpp
  src/integrators/dae_form.cpp
  src/integrators/discrete_form.cpp
  src/integrators/ida_integrator.cpp
  src/integrators/integration_form.cpp
  src/integrators/integrator.cpp
  src/integrators/ode_form.cpp
  src/integrators/rk4_integrator.cpp
  src/integrators/simulation.cpp
  src/integrators/sundials_compat.cpp
  src/integrators/variational_integrator.cpp
  src/model/compiled_model.cpp
  src/model/expression_program.cpp
  src/model/formulation.cpp
  src/model/inertia.cpp
  src/model/kinematic_tree.cpp
  src/model/model.cpp
  src/model/native_program.cpp
  src/model/point_pull.cpp
  src/model/tape.cpp
  src/model/tree_programs.cpp
  src/presentation/kinematics.cpp
  src/presentation/presentation.cpp
  src/presentation/urdf_writer.cpp
)
target_link_libraries(${PROJECT_NAME}_core ${SUNDIALS_LIBRARIES})
target_compile_definitions(${PROJECT_NAME}_core PRIVATE ${SUNDIALS_DEFINITIONS})
# The fused instructions (a * b + c) round as the two they replace: no contraction into a hardware FMA, whatever
# -march a user builds with.
set_source_files_properties(src/model/expression_program.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The integrators' hot path (forwardDynamics) inlines the program's run and the solve for q'': nothing in the library
# is meant to be interposed, and -fPIC alone keeps every call to an exported function through the PLT.
set_source_files_properties(src/model/compiled_model.cpp PROPERTIES COMPILE_OPTIONS -fno-semantic-interposition)
# The programs as x86-64 machine code (Xbyak, headers only: a build dependency); elsewhere (ARM: a Jetson, a
# Raspberry Pi), without Xbyak, or with LAGRANGIAN_SIM_NATIVE_CODE=OFF they are interpreted, to the same bits.
#catkin_lint: ignore_once global_var_collision
option(LAGRANGIAN_SIM_NATIVE_CODE "translate compiled expressions into x86-64 machine code where possible" ON)
include(CheckIncludeFileCXX)
check_include_file_cxx(xbyak/xbyak.h LAGRANGIAN_SIM_XBYAK_FOUND)
if(NOT LAGRANGIAN_SIM_NATIVE_CODE)
  message(STATUS "${PROJECT_NAME}: LAGRANGIAN_SIM_NATIVE_CODE=OFF: compiled expressions are interpreted")
elseif(LAGRANGIAN_SIM_XBYAK_FOUND AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set_source_files_properties(src/model/native_program.cpp PROPERTIES COMPILE_DEFINITIONS LAGRANGIAN_SIM_HAVE_XBYAK=1)
else()
  message(STATUS "${PROJECT_NAME}: no Xbyak (libxbyak-dev) or not x86-64: compiled expressions are interpreted")
endif()
target_compile_options(${PROJECT_NAME}_core PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})

# ---- control: the Riccati equation and the LQR gain (Eigen only; the controller node's library) -------------------
add_library(${PROJECT_NAME}_control src/control/cart_pendulum_controller.cpp src/control/lqr.cpp)
target_compile_options(${PROJECT_NAME}_control PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})

# ---- the URDF front end: a robot's URDF as a kinematic tree (urdfdom, Debian's liburdfdom-dev: no ROS headers) ------
# TinyXML2 (Debian's libtinyxml2-dev, as ROS's urdf uses it): a cycle of joints named where urdfdom names none.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 REQUIRED)
add_library(${PROJECT_NAME}_urdf src/urdf/urdf_robot.cpp)
target_include_directories(${PROJECT_NAME}_urdf SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(${PROJECT_NAME}_urdf ${PROJECT_NAME}_core ${urdfdom_LIBRARIES} tinyxml2::tinyxml2)
target_compile_options(${PROJECT_NAME}_urdf PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})

# ---- symbolic derivation (GiNaC): the same definitions instantiated with a symbolic scalar ---------------------
# yaml-cpp (Debian's libyaml-cpp-dev): system files, and the node's yaml config for the URDF writer (robot_description).
find_package(yaml-cpp REQUIRED)
add_library(${PROJECT_NAME}_symbolic src/symbolic/body_reader.cpp src/symbolic/expression_compiler.cpp
                                     src/symbolic/expression_parser.cpp src/symbolic/model_compiler.cpp
                                     src/symbolic/symbolic_derivation.cpp src/symbolic/system_file.cpp
                                     src/symbolic/system_file_reader.cpp src/symbolic/tree_equation_text.cpp
                                     src/symbolic/tree_reader.cpp src/symbolic/urdf_system_file.cpp)
target_include_directories(${PROJECT_NAME}_symbolic SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_symbolic ${PROJECT_NAME}_core ${PROJECT_NAME}_urdf ${GINAC_LIBRARIES}
                      ${YAML_CPP_LIBRARIES})
target_compile_options(${PROJECT_NAME}_symbolic PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})


# Every executable's target is lagrangian_sim_<name>, so that none collides with another package's target in a
# catkin_make workspace (one CMake project for all its packages); the file keeps the <name> that rosrun, the launch
# files and the .test files use.
macro(package_executable name)
  add_executable(${PROJECT_NAME}_${name} ${ARGN})
  set_target_properties(${PROJECT_NAME}_${name} PROPERTIES OUTPUT_NAME ${name})
  target_compile_options(${PROJECT_NAME}_${name} PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
endmacro()

package_executable(equations src/tools/equations.cpp)
target_link_libraries(${PROJECT_NAME}_equations ${PROJECT_NAME}_symbolic)
foreach(tool linearize stationary_point stationary_path)
  package_executable(${tool} src/tools/${tool}.cpp)
  target_link_libraries(${PROJECT_NAME}_${tool} ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic)
endforeach()
package_executable(system_info src/tools/system_info.cpp)
target_link_libraries(${PROJECT_NAME}_system_info ${PROJECT_NAME}_symbolic)
# The URDF writer (robot_description) reads the node's yaml config, so that both use one parameter set.
package_executable(robot_description src/tools/robot_description.cpp)
target_include_directories(${PROJECT_NAME}_robot_description SYSTEM PRIVATE ${YAML_CPP_INCLUDE_DIR})
target_link_libraries(${PROJECT_NAME}_robot_description ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic
                      ${YAML_CPP_LIBRARIES})

# ---- the ROS glue: one generic simulator node class, linking the engine ------------------------------------------
add_library(${PROJECT_NAME}_ros
  src/ros/frame_publisher.cpp
  src/ros/input_hold.cpp
  src/ros/marker_publisher.cpp
  src/ros/node_main.cpp
  src/ros/node_settings.cpp
  src/ros/parameter_reader.cpp
  src/ros/pull_markers.cpp
  src/ros/reconfigure_server.cpp
  src/ros/sample_messages.cpp
  src/ros/simulator_node.cpp
  src/ros/simulator_services.cpp
)
add_dependencies(${PROJECT_NAME}_ros ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_ros ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_ros PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})

# ---- one thin node per system, and the generic node for any system described by a file (system_files/*.yaml) -------
set(LAGRANGIAN_SIM_SYSTEMS atwood_machine cart_pendulum spring_pendulum)  # scripts/generate_launch reads this line
set(LAGRANGIAN_SIM_NODES)
foreach(system ${LAGRANGIAN_SIM_SYSTEMS} lagrangian)
  set(node ${system}_node)
  package_executable(${node} src/nodes/${node}.cpp)
  add_dependencies(${PROJECT_NAME}_${node} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
  target_link_libraries(${PROJECT_NAME}_${node} ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
  list(APPEND LAGRANGIAN_SIM_NODES ${PROJECT_NAME}_${node})
endforeach()

# ---- the cart pendulum's controller: a client of the simulator, on the control library, Eigen and roscpp only ------
package_executable(cart_pendulum_controller src/nodes/cart_pendulum_controller.cpp src/ros/parameter_reader.cpp)
add_dependencies(${PROJECT_NAME}_cart_pendulum_controller ${${PROJECT_NAME}_EXPORTED_TARGETS}
                 ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_cart_pendulum_controller ${PROJECT_NAME}_control ${catkin_LIBRARIES})
list(APPEND LAGRANGIAN_SIM_NODES ${PROJECT_NAME}_cart_pendulum_controller)

# ---- the same as nodelets (nodelet_plugins.xml): lagrangian_sim/Simulator and lagrangian_sim/CartPendulumController ---
add_library(${PROJECT_NAME}_nodelets src/nodelets/cart_pendulum_controller_nodelet.cpp
                                     src/nodelets/simulator_nodelet.cpp)
add_dependencies(${PROJECT_NAME}_nodelets ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
target_link_libraries(${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros ${PROJECT_NAME}_control ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_nodelets PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
if(TARGET pluginlib::pluginlib)
  # Debian's ROS 1 nodelet is built on ROS 2's pluginlib (a CMake target; plugins found through the ament index,
  # below), Noetic's on ROS 1's (in catkin_INCLUDE_DIRS; plugins found through package.xml's export).
  target_link_libraries(${PROJECT_NAME}_nodelets pluginlib::pluginlib)
endif()
# The ament index entries ROS 2's pluginlib reads, in the devel space and installed (ROS 1's ignores them).
set(LAGRANGIAN_SIM_AMENT_INDEX share/ament_index/resource_index)
file(WRITE ${CATKIN_DEVEL_PREFIX}/${LAGRANGIAN_SIM_AMENT_INDEX}/nodelet__pluginlib__plugin/${PROJECT_NAME}
     "share/${PROJECT_NAME}/nodelet_plugins.xml\n")
file(WRITE ${CATKIN_DEVEL_PREFIX}/${LAGRANGIAN_SIM_AMENT_INDEX}/packages/${PROJECT_NAME} "")
configure_file(nodelet_plugins.xml ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/nodelet_plugins.xml COPYONLY)
install(DIRECTORY ${CATKIN_DEVEL_PREFIX}/${LAGRANGIAN_SIM_AMENT_INDEX}/ DESTINATION ${LAGRANGIAN_SIM_AMENT_INDEX})
list(APPEND LAGRANGIAN_SIM_NODES ${PROJECT_NAME}_nodelets)

# ---- benchmarks (built, never run as tests) ---------------------------------------------------------------------
# Accuracy against cost of every integrator (bench/accuracy_cost.py runs it and plots).
add_executable(${PROJECT_NAME}_accuracy_cost bench/accuracy_cost.cpp)
target_link_libraries(${PROJECT_NAME}_accuracy_cost ${PROJECT_NAME}_symbolic)
target_compile_options(${PROJECT_NAME}_accuracy_cost PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
install(TARGETS ${PROJECT_NAME}_accuracy_cost RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The node benchmark's anchor: a roscpp node that only publishes a JointState at a fixed rate (ROS's own share).
add_executable(${PROJECT_NAME}_publisher_floor bench/publisher_floor.cpp)
target_link_libraries(${PROJECT_NAME}_publisher_floor ${catkin_LIBRARIES})
target_compile_options(${PROJECT_NAME}_publisher_floor PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
install(TARGETS ${PROJECT_NAME}_publisher_floor RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# KDL (liborocos-kdl-dev) and kdl_parser (libkdl-parser-dev): the tests' rigid-body reference, and an anchor of the
# robot benchmark.
find_package(orocos_kdl QUIET)
find_package(kdl_parser QUIET)
# Google Benchmark:
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(${PROJECT_NAME}_bench bench/engine_bench.cpp)
  # benchmark::Shutdown() is 1.5.5's (Ubuntu focal has 1.5.0).
  if(benchmark_VERSION VERSION_GREATER_EQUAL 1.5.5)
    target_compile_definitions(${PROJECT_NAME}_bench PRIVATE LAGRANGIAN_SIM_BENCHMARK_HAS_SHUTDOWN=1)
  endif()
  target_link_libraries(${PROJECT_NAME}_bench ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic benchmark::benchmark)
  # The dual-number engine (test/oracle/), measured beside the product's route.
  target_include_directories(${PROJECT_NAME}_bench PRIVATE test)
  target_compile_options(${PROJECT_NAME}_bench PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
  install(TARGETS ${PROJECT_NAME}_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  # How the derivation scales: n-link chains' start-up and q'' (bench/chain_bench.cpp writes the files it times).
  add_executable(${PROJECT_NAME}_chain_bench bench/chain_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_chain_bench ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic benchmark::benchmark)
  target_compile_options(${PROJECT_NAME}_chain_bench PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
  # MuJoCo's mj_forward on the same chains, the benchmark's anchor (Debian's libmujoco-dev; its rows left out without).
  # The header and library themselves: bookworm's mujocoConfig.cmake names an include directory it does not install.
  find_path(LAGRANGIAN_SIM_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(LAGRANGIAN_SIM_MUJOCO_LIBRARY mujoco)
  if(LAGRANGIAN_SIM_MUJOCO_INCLUDE_DIR AND LAGRANGIAN_SIM_MUJOCO_LIBRARY)
    target_include_directories(${PROJECT_NAME}_chain_bench SYSTEM PRIVATE ${LAGRANGIAN_SIM_MUJOCO_INCLUDE_DIR})
    target_link_libraries(${PROJECT_NAME}_chain_bench ${LAGRANGIAN_SIM_MUJOCO_LIBRARY})
    target_compile_definitions(${PROJECT_NAME}_chain_bench PRIVATE LAGRANGIAN_SIM_HAVE_MUJOCO=1)
  else()
    message(STATUS "MuJoCo (libmujoco-dev) not found: the chain benchmark runs without its rows")
  endif()
  install(TARGETS ${PROJECT_NAME}_chain_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  # A robot from its URDF against KDL (liborocos-kdl-dev with kdl_parser) and MuJoCo on the same file.
  add_executable(${PROJECT_NAME}_robot_bench bench/robot_bench.cpp)
  target_link_libraries(${PROJECT_NAME}_robot_bench ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic benchmark::benchmark)
  target_compile_options(${PROJECT_NAME}_robot_bench PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
  if(orocos_kdl_FOUND AND kdl_parser_FOUND)
    target_include_directories(${PROJECT_NAME}_robot_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS}
                               ${kdl_parser_INCLUDE_DIRS})
    target_link_libraries(${PROJECT_NAME}_robot_bench ${orocos_kdl_LIBRARIES} ${kdl_parser_LIBRARIES})
    target_compile_definitions(${PROJECT_NAME}_robot_bench PRIVATE LAGRANGIAN_SIM_HAVE_KDL=1)
  else()
    message(STATUS "KDL or kdl_parser not found: the robot benchmark runs without its KDL row")
  endif()
  if(LAGRANGIAN_SIM_MUJOCO_INCLUDE_DIR AND LAGRANGIAN_SIM_MUJOCO_LIBRARY)
    target_include_directories(${PROJECT_NAME}_robot_bench SYSTEM PRIVATE ${LAGRANGIAN_SIM_MUJOCO_INCLUDE_DIR})
    target_link_libraries(${PROJECT_NAME}_robot_bench ${LAGRANGIAN_SIM_MUJOCO_LIBRARY})
    target_compile_definitions(${PROJECT_NAME}_robot_bench PRIVATE LAGRANGIAN_SIM_HAVE_MUJOCO=1)
  endif()
  install(TARGETS ${PROJECT_NAME}_robot_bench RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
else()
  message(STATUS "Google Benchmark (libbenchmark-dev) not found: the bench target is not built")
endif()

# ---- install ---------------------------------------------------------------------------------------------------
install(TARGETS ${PROJECT_NAME}_control ${PROJECT_NAME}_core ${PROJECT_NAME}_nodelets ${PROJECT_NAME}_ros
                ${PROJECT_NAME}_symbolic ${PROJECT_NAME}_urdf
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS ${PROJECT_NAME}_atwood_machine_node ${PROJECT_NAME}_cart_pendulum_controller
                ${PROJECT_NAME}_cart_pendulum_node ${PROJECT_NAME}_equations ${PROJECT_NAME}_lagrangian_node
                ${PROJECT_NAME}_linearize ${PROJECT_NAME}_robot_description ${PROJECT_NAME}_spring_pendulum_node
                ${PROJECT_NAME}_stationary_path ${PROJECT_NAME}_stationary_point ${PROJECT_NAME}_system_info
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch system_files urdf DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# generate_messages() installs the devel space's Python messages with the bytecode Python left beside them, which
# names the devel space; Python writes its own for the install space. (DESTDIR, read when installing, as CMake's own
# install scripts do.)
#catkin_lint: ignore_once env_var
install(CODE "file(GLOB_RECURSE _pyc \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION}/*.pyc\")
if(_pyc)
  file(REMOVE \${_pyc})
endif()")
# scripts/ holds the developer commands (setup, build, test, run, ...) of a source checkout: not installed.
#catkin_lint: ignore uninstalled_script

# ---- tests (gtest, no ROS master) --------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  set(LAGRANGIAN_SIM_GTESTS
    test_built_in_bodies
    test_cart_pendulum_controller
    test_conformance
    test_conservation
    test_constrained_formulation
    test_dual
    test_engine_closed_form
    test_equilibrium
    test_events
    test_exact_solutions
    test_expression_compiler
    test_formulations
    test_frames
    test_integrators
    test_kinematic_trees
    test_linearization
    test_lqr
    test_parameters
    test_point_pull
    test_reconfiguration
    test_rigid_bodies
    test_spatial_bodies
    test_state_validity
    test_stationary_path
    test_stationary_point
    test_symbolic
    test_system_file
    test_unilateral
    test_urdf
    test_variational
    test_velocity_constraints
  )
  # Each test's target and file is lagrangian_sim_<name> (catkin_add_gtest runs the file of the target's name).
  set(LAGRANGIAN_SIM_GTEST_TARGETS)
  foreach(name ${LAGRANGIAN_SIM_GTESTS})
    catkin_add_gtest(${PROJECT_NAME}_${name} test/${name}.cpp)
    target_link_libraries(${PROJECT_NAME}_${name} ${PROJECT_NAME}_core ${PROJECT_NAME}_symbolic ${GTEST_MAIN_LIBRARIES})
    target_include_directories(${PROJECT_NAME}_${name} PRIVATE test)
    target_compile_options(${PROJECT_NAME}_${name} PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
    if(${PROJECT_NAME}_SANITIZE)
      # The test sources unoptimised (three times faster to build instrumented; ASan's reports only get better), the
      # libraries they exercise at the build type's -O1, where the tests spend their time.
      target_compile_options(${PROJECT_NAME}_${name} PRIVATE -O0)
    endif()
    list(APPEND LAGRANGIAN_SIM_GTEST_TARGETS ${PROJECT_NAME}_${name})
  endforeach()
  target_link_libraries(${PROJECT_NAME}_test_cart_pendulum_controller ${PROJECT_NAME}_control)
  target_link_libraries(${PROJECT_NAME}_test_lqr ${PROJECT_NAME}_control)
  # KDL (liborocos-kdl-dev): the independent reference for a kinematic tree's M, h and gravity terms
  if(NOT orocos_kdl_FOUND OR NOT kdl_parser_FOUND)
    message(FATAL_ERROR "${PROJECT_NAME}: the tests need KDL and kdl_parser: install liborocos-kdl-dev and "
                        "libkdl-parser-dev (scripts/setup does)")
  endif()
  target_include_directories(${PROJECT_NAME}_test_kinematic_trees SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_kinematic_trees ${orocos_kdl_LIBRARIES})
  # ... and, with kdl_parser (libkdl-parser-dev: ROS's own reading of a URDF into KDL), for the URDF front end's
  target_include_directories(${PROJECT_NAME}_test_urdf SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS} ${kdl_parser_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_urdf ${PROJECT_NAME}_urdf ${orocos_kdl_LIBRARIES} ${kdl_parser_LIBRARIES})
  # the Gauss-Legendre tableau, private to the core
  target_include_directories(${PROJECT_NAME}_test_variational PRIVATE src/integrators)
  # The plain gtests alone (scripts/test builds and runs them against other SUNDIALS versions and under the sanitizers).
  add_custom_target(${PROJECT_NAME}_engine_gtests)
  add_dependencies(${PROJECT_NAME}_engine_gtests ${LAGRANGIAN_SIM_GTEST_TARGETS})
  foreach(name test_built_in_bodies test_kinematic_trees test_rigid_bodies test_spatial_bodies test_symbolic
               test_point_pull test_system_file test_unilateral test_urdf test_velocity_constraints)
    add_dependencies(${PROJECT_NAME}_${name} ${PROJECT_NAME}_equations)
    target_compile_definitions(${PROJECT_NAME}_${name} PRIVATE LAGRANGIAN_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                               LAGRANGIAN_SIM_EQUATIONS_TOOL="$<TARGET_FILE:${PROJECT_NAME}_equations>")
  endforeach()

  # The URDFs parse (check_urdf), match the committed files, and bad parameters are refused.
  add_test(NAME urdf_files COMMAND ${PROJECT_SOURCE_DIR}/test/check_urdf.sh $<TARGET_FILE:${PROJECT_NAME}_robot_description> ${PROJECT_SOURCE_DIR})
  set_tests_properties(urdf_files PROPERTIES TIMEOUT 60)
  # config/<system>.yaml and docs/ros_interface.md's parameter table are what the parameter tables give.
  add_test(NAME generated_files COMMAND ${PROJECT_SOURCE_DIR}/test/check_generated.sh $<TARGET_FILE:${PROJECT_NAME}_system_info>
                                        ${PROJECT_SOURCE_DIR})
  set_tests_properties(generated_files PROPERTIES TIMEOUT 60)
  # The notes' constrained optimisation on the command line, good and bad inputs.
  add_test(NAME stationary_point_tool COMMAND ${PROJECT_SOURCE_DIR}/test/check_stationary_point.sh
                                              $<TARGET_FILE:${PROJECT_NAME}_stationary_point>)
  set_tests_properties(stationary_point_tool PROPERTIES TIMEOUT 60)
  add_test(NAME linearize_tool COMMAND ${PROJECT_SOURCE_DIR}/test/check_linearize.sh $<TARGET_FILE:${PROJECT_NAME}_linearize>)
  set_tests_properties(linearize_tool PROPERTIES TIMEOUT 60)
  add_test(NAME stationary_path_tool COMMAND ${PROJECT_SOURCE_DIR}/test/check_stationary_path.sh
                                              $<TARGET_FILE:${PROJECT_NAME}_stationary_path>)
  set_tests_properties(stationary_path_tool PROPERTIES TIMEOUT 60)

  # scripts/plot end to end (its own master; skipped without matplotlib)
  add_test(NAME plot_script COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/check_plot.py
    ${CATKIN_DEVEL_PREFIX}/setup.bash)
  set_tests_properties(plot_script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

  # scripts/screenshot end to end (Xvfb, rviz, its own master; skipped without scripts/setup --screenshot's packages)
  add_test(NAME screenshot_script COMMAND ${PROJECT_SOURCE_DIR}/test/check_screenshot.sh ${CATKIN_DEVEL_PREFIX})
  set_tests_properties(screenshot_script PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180)

  # rostest: the nodes through their ROS interface, each scenario with its own .test and time limit.
  find_package(rostest REQUIRED)
  find_package(roslaunch REQUIRED)
  roslaunch_add_file_check(launch)
  # Each test executable's target is lagrangian_sim_<name>, its file <name>, the type its .test files name.
  set(LAGRANGIAN_SIM_ROSTESTS)
  macro(package_rostest name test_file)
    add_rostest_gtest(${PROJECT_NAME}_${name} ${test_file} ${ARGN})
    set_target_properties(${PROJECT_NAME}_${name} PROPERTIES OUTPUT_NAME ${name})
    list(APPEND LAGRANGIAN_SIM_ROSTESTS ${PROJECT_NAME}_${name})
  endmacro()
  package_rostest(test_node_interface test/ros/cart_pendulum_interface.test test/ros/test_node_interface.cpp)
  add_rostest(test/ros/spring_pendulum_interface.test DEPENDENCIES ${PROJECT_NAME}_test_node_interface)
  add_rostest(test/ros/atwood_machine_interface.test DEPENDENCIES ${PROJECT_NAME}_test_node_interface)
  package_rostest(test_force_injection test/ros/force_injection.test test/ros/test_force_injection.cpp)
  add_rostest(test/ros/force_injection_constrained_variational.test
              DEPENDENCIES ${PROJECT_NAME}_test_force_injection)
  add_rostest(test/ros/force_injection_variational.test DEPENDENCIES ${PROJECT_NAME}_test_force_injection)
  package_rostest(test_node_services test/ros/node_services.test test/ros/test_node_services.cpp)
  package_rostest(test_bad_parameters test/ros/bad_parameters.test test/ros/test_bad_parameters.cpp)
  package_rostest(test_two_instances test/ros/two_instances.test test/ros/test_two_instances.cpp)
  package_rostest(test_fuzz test/ros/fuzz.test test/ros/test_fuzz.cpp)
  package_rostest(test_system_file_node test/ros/system_file_node.test test/ros/test_system_file_node.cpp)
  package_rostest(test_constraint_events test/ros/constraint_events.test test/ros/test_constraint_events.cpp)
  package_rostest(test_pull test/ros/pull.test test/ros/test_pull.cpp)
  foreach(variant constrained file robot)
    add_rostest(test/ros/pull_${variant}.test DEPENDENCIES ${PROJECT_NAME}_test_pull)
  endforeach()
  package_rostest(test_rigid_body_node test/ros/rigid_body_cart_pole.test test/ros/test_rigid_body_node.cpp)
  foreach(example physical_pendulum double_rod_pendulum ladder knife_edge chaplygin_sleigh rolling_disk heavy_top
                  tumbling_book tumbling_book_quaternion rod_pendulum_3d three_link_arm)
    add_rostest(test/ros/rigid_body_${example}.test DEPENDENCIES ${PROJECT_NAME}_test_rigid_body_node)
  endforeach()
  package_rostest(test_constrained_node test/ros/cart_pendulum_constrained.test
                         test/ros/test_constrained_node.cpp)
  add_rostest(test/ros/spring_pendulum_constrained.test DEPENDENCIES ${PROJECT_NAME}_test_constrained_node)
  add_rostest(test/ros/atwood_machine_constrained.test DEPENDENCIES ${PROJECT_NAME}_test_constrained_node)
  package_rostest(test_robot_state_publisher test/ros/robot_state_publisher.test
                         test/ros/test_robot_state_publisher.cpp)
  add_dependencies(${PROJECT_NAME}_test_robot_state_publisher ${PROJECT_NAME}_robot_description)
  package_rostest(test_live_node test/ros/live_node.test test/ros/test_live_node.cpp)
  add_rostest(test/ros/live_nodelet.test DEPENDENCIES ${PROJECT_NAME}_test_live_node)
  find_package(rosbag REQUIRED)
  find_package(topic_tools REQUIRED)
  package_rostest(test_rosbag test/ros/rosbag_round_trip.test test/ros/test_rosbag.cpp)
  target_include_directories(${PROJECT_NAME}_test_rosbag SYSTEM PRIVATE ${rosbag_INCLUDE_DIRS} ${topic_tools_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_rosbag ${rosbag_LIBRARIES} ${topic_tools_LIBRARIES})
  # The node on a robot's URDF; KDL (kdl_parser's tree) the oracle of its mass matrix, as in test_urdf.
  package_rostest(test_urdf_node test/ros/urdf_node.test test/ros/test_urdf_node.cpp)
  add_rostest(test/ros/urdf_frames.test DEPENDENCIES ${PROJECT_NAME}_test_urdf_node)
  add_rostest(test/ros/urdf_mimic.test DEPENDENCIES ${PROJECT_NAME}_test_urdf_node)
  target_include_directories(${PROJECT_NAME}_test_urdf_node SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS}
                             ${kdl_parser_INCLUDE_DIRS})
  target_link_libraries(${PROJECT_NAME}_test_urdf_node ${orocos_kdl_LIBRARIES} ${kdl_parser_LIBRARIES})
  package_rostest(test_controller test/ros/controller_balance.test test/ros/test_controller.cpp)
  add_rostest(test/ros/controller_swing_up.test DEPENDENCIES ${PROJECT_NAME}_test_controller)
  add_rostest(test/ros/controller_balance_nodelet.test DEPENDENCIES ${PROJECT_NAME}_test_controller)
  foreach(target ${LAGRANGIAN_SIM_ROSTESTS})
    add_dependencies(${target} ${LAGRANGIAN_SIM_NODES})
    target_link_libraries(${target} ${PROJECT_NAME}_ros ${catkin_LIBRARIES})
    target_include_directories(${target} PRIVATE test)
    target_compile_options(${target} PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
    if(${PROJECT_NAME}_SANITIZE)
      target_compile_options(${target} PRIVATE -O0)  # as the gtests above
    endif()
  endforeach()
endif()
