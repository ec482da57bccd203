// A robot from its URDF (issue 36): the package's URDF front end against the rigid-body libraries on the same file,
// in one run. Rows: start-up (urdfdom's reading, the tree, its programs' trace and machine code: readUrdfFile and
// treeModel), q'' (Model::forwardDynamics on 1,024 pre-drawn states); KDL's route to q'' (kdl_parser's chain from the
// root to the tip: ChainDynParam's M, C q' and G, then an LDLT solve; the chain leaves out links off the path to the
// tip, such as the arm's camera, and no damping); MuJoCo's mj_loadXML and mj_forward (every stage, with the URDF's
// damping, as the package's model has it). Not a test: the goals live in docs/performance.md.
//
// Run: build/devel/lib/lagrangian_sim/lagrangian_sim_robot_bench [--urdf=PATH] [--tip=LINK] [Google Benchmark flags]
// (default: urdf/seven_joint_arm.urdf of the lagrangian_sim package found on ROS_PACKAGE_PATH, tip gripper).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#ifdef LAGRANGIAN_SIM_HAVE_KDL
#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif
#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include "lagrangian_sim/model/tree_programs.h"
#include "lagrangian_sim/urdf/urdf_robot.h"
#include "random_states.h"

using namespace lagrangian_sim;

namespace
{
std::string urdf_path;
std::string tip = "gripper";

// The package's example arm on ROS_PACKAGE_PATH (a source folder, or an install space's share/), or empty.
std::string exampleArm()
{
  const char* path = std::getenv("ROS_PACKAGE_PATH");
  std::stringstream folders(path ? path : "");
  for (std::string folder; std::getline(folders, folder, ':');)
    for (const char* under : {"/urdf/seven_joint_arm.urdf", "/lagrangian_sim/urdf/seven_joint_arm.urdf"})
      if (std::ifstream(folder + under))
        return folder + under;
  return "";
}

void startup(benchmark::State& state)
{
  for (auto _ : state)
  {
    const auto model = treeModel(readUrdfFile(urdf_path).tree);
    benchmark::DoNotOptimize(model.get());
  }
}

void acceleration(benchmark::State& state)
{
  bench::timeForwardDynamics(state, *treeModel(readUrdfFile(urdf_path).tree));
}

#ifdef LAGRANGIAN_SIM_HAVE_KDL
void kdlAcceleration(benchmark::State& state)
{
  std::ifstream in(urdf_path);
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  KDL::Tree tree;
  KDL::Chain chain;
  if (!kdl_parser::treeFromString(xml, tree) || !tree.getChain(readUrdfFile(urdf_path).root, tip, chain))
  {
    state.SkipWithError(("kdl_parser: no chain to " + tip).c_str());
    return;
  }
  const int n = static_cast<int>(chain.getNrOfJoints());
  KDL::ChainDynParam parameters(chain, KDL::Vector(0, 0, -9.81));
  const bench::RandomStates states(n);
  KDL::JntArray q(n), qd(n), coriolis(n), gravity(n);
  KDL::JntSpaceInertiaMatrix mass(n);
  Eigen::VectorXd qdd(n);
  int s = 0;
  for (auto _ : state)
  {
    q.data = states.q[s];
    qd.data = states.qd[s];
    parameters.JntToMass(q, mass);
    parameters.JntToCoriolis(q, qd, coriolis);
    parameters.JntToGravity(q, gravity);
    qdd = mass.data.ldlt().solve(-(coriolis.data + gravity.data));
    benchmark::DoNotOptimize(qdd.data());
    s = (s + 1) % bench::kStates;
  }
}
#endif

#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
void mujocoStartup(benchmark::State& state)
{
  char error[1000] = "";
  for (auto _ : state)
  {
    mjModel* m = mj_loadXML(urdf_path.c_str(), nullptr, error, sizeof error);
    if (!m)
    {
      state.SkipWithError(error);
      break;
    }
    mj_deleteModel(m);
  }
}

void mujocoForward(benchmark::State& state)
{
  char error[1000] = "";
  mjModel* m = mj_loadXML(urdf_path.c_str(), nullptr, error, sizeof error);
  if (!m)
  {
    state.SkipWithError(error);
    return;
  }
  bench::timeMujocoForward(state, m);
}
#endif
}  // namespace

int main(int argc, char** argv)
{
  urdf_path = exampleArm();
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--urdf=", 7) == 0)
      urdf_path = argv[i] + 7;
    else if (std::strncmp(argv[i], "--tip=", 6) == 0)
      tip = argv[i] + 6;
    else
      rest.push_back(argv[i]);
  if (urdf_path.empty())
  {
    std::fprintf(stderr,
                 "lagrangian_sim_robot_bench: give --urdf=PATH, or source the workspace's setup.bash so that "
                 "ROS_PACKAGE_PATH has lagrangian_sim (its urdf/seven_joint_arm.urdf)\n");
    return 2;
  }
  benchmark::RegisterBenchmark("startup/urdf", startup)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("qdd/urdf", acceleration);
#ifdef LAGRANGIAN_SIM_HAVE_KDL
  benchmark::RegisterBenchmark("qdd/kdl", kdlAcceleration);
#endif
#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
  benchmark::RegisterBenchmark("startup/mujoco", mujocoStartup)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("qdd/mujoco", mujocoForward);
#endif
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
