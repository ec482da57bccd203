cmake_minimum_required(VERSION 3.16)
project(lagrangian_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED)
find_package(Eigen3 REQUIRED)
# SUNDIALS 6 (Debian's libsundials-dev): CVODE on serial vectors, dense matrices and solvers, fixed-point iteration.
# Found by path so that catkin can export plain include directories and libraries to downstream packages.
find_path(SUNDIALS_INCLUDE_DIRS cvode/cvode.h)
file(STRINGS "${SUNDIALS_INCLUDE_DIRS}/sundials/sundials_config.h" _sundials_major
  REGEX "#define SUNDIALS_VERSION_MAJOR")
if(NOT _sundials_major MATCHES "SUNDIALS_VERSION_MAJOR 6")
  message(FATAL_ERROR "lagrangian_sim needs SUNDIALS 6.x (Debian bookworm's libsundials-dev), found: ${_sundials_major}")
endif()
set(SUNDIALS_LIBRARIES)
foreach(lib sundials_cvode sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense
    sundials_sunnonlinsolfixedpoint)
  find_library(${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND SUNDIALS_LIBRARIES ${${lib}_LIBRARY})
endforeach()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES lagrangian_sim_core
  DEPENDS EIGEN3 SUNDIALS
)

# Warnings are errors in our own targets only (not in ROS, Eigen or SUNDIALS headers, which are -isystem).
# -fno-math-errno lets the compiler merge sin/cos of one angle into one sincos call; nothing here reads errno.
set(LAGRANGIAN_SIM_CXX_FLAGS -Wall -Wextra -Werror -fno-math-errno)

# ---- the engine: plain C++ on Eigen and SUNDIALS, no ROS -------------------------------------------------------
add_library(lagrangian_sim_core
  src/core/model.cpp
  src/core/integrator.cpp
  src/core/cvode_integrator.cpp
  src/core/rk4_integrator.cpp
  src/core/simulation.cpp
)
target_include_directories(lagrangian_sim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CATKIN_GLOBAL_INCLUDE_DESTINATION}>)
target_include_directories(lagrangian_sim_core SYSTEM PUBLIC ${SUNDIALS_INCLUDE_DIRS})
target_link_libraries(lagrangian_sim_core PUBLIC Eigen3::Eigen ${SUNDIALS_LIBRARIES})
target_compile_options(lagrangian_sim_core PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})

# ---- install ---------------------------------------------------------------------------------------------------
install(TARGETS lagrangian_sim_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/
  DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

# ---- tests (gtest, no ROS master) --------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  set(LAGRANGIAN_SIM_GTESTS
    test_dual
    test_engine_closed_form
    test_exact_solutions
    test_conservation
    test_formulations
    test_parameters
    test_integrators
  )
  foreach(name ${LAGRANGIAN_SIM_GTESTS})
    catkin_add_gtest(${name} test/${name}.cpp)
    target_link_libraries(${name} lagrangian_sim_core ${GTEST_MAIN_LIBRARIES})
    target_include_directories(${name} PRIVATE test)
    target_compile_options(${name} PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
  endforeach()
endif()

# ---- benchmarks (Google Benchmark; built, never run as tests) --------------------------------------------------
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(lagrangian_sim_bench bench/engine_bench.cpp)
  target_link_libraries(lagrangian_sim_bench lagrangian_sim_core benchmark::benchmark)
  target_include_directories(lagrangian_sim_bench PRIVATE test)
  target_compile_options(lagrangian_sim_bench PRIVATE ${LAGRANGIAN_SIM_CXX_FLAGS})
else()
  message(STATUS "Google Benchmark (libbenchmark-dev) not found: the bench target is not built")
endif()
