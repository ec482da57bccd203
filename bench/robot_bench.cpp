// Robots from their URDFs (issue 36): the package's URDF front end against the rigid-body libraries on the same files,
// in one run: the shipped seven-joint arm (a chain), quadruped (12 joints, four branches) and humanoid (30 joints).
// Rows per robot: start-up (urdfdom's reading, the tree, its programs' trace and machine code: readUrdfFile and
// treeModel); q'' (Model::forwardDynamics on 1,024 pre-drawn states); KDL's route to q'' (kdl_parser's tree: for a
// chain, ChainDynParam's M, C q' and G, then an LDLT solve; for a tree, which ChainDynParam cannot take, M from n
// Newton-Euler passes of TreeIdSolver_RNE with unit accelerations and h from one more, then LDLT; no damping);
// MuJoCo's mj_loadXML and mj_forward (every stage, with the URDF's damping, as the package's model has it; a URDF's
// meshes stripped for it). Not a test: the goals live in docs/performance.md.
//
// Run: build/devel/lib/lagrangian_sim/lagrangian_sim_robot_bench [--urdf=PATH ...] [Google Benchmark flags]
// (default: the three URDFs in urdf/ of the lagrangian_sim package, found along ROS_PACKAGE_PATH or
// CMAKE_PREFIX_PATH).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#ifdef LAGRANGIAN_SIM_HAVE_KDL
#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>
#endif
#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include "lagrangian_sim/model/tree_programs.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/urdf/urdf_robot.h"
#include "random_states.h"

using namespace lagrangian_sim;

namespace
{
void startup(benchmark::State& state, const std::string& urdf_path)
{
  for (auto _ : state)
  {
    const auto model = treeModel(readUrdfFile(urdf_path).tree);
    benchmark::DoNotOptimize(model.get());
  }
}

void acceleration(benchmark::State& state, const std::string& urdf_path)
{
  bench::timeForwardDynamics(state, *treeModel(readUrdfFile(urdf_path).tree));
}

#ifdef LAGRANGIAN_SIM_HAVE_KDL
// A chain from the root through every joint (the arm), if the tree is one.
bool wholeChain(const KDL::Tree& tree, KDL::Chain& chain)
{
  for (const auto& [name, element] : tree.getSegments())
    if (GetTreeElementChildren(element).empty() &&
        tree.getChain(GetTreeElementSegment(tree.getRootSegment()->second).getName(), name, chain) &&
        chain.getNrOfJoints() == tree.getNrOfJoints())
      return true;
  return false;
}

void kdlChainAcceleration(benchmark::State& state, const KDL::Chain& chain)
{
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

void kdlTreeAcceleration(benchmark::State& state, const KDL::Tree& tree)
{
  const int n = static_cast<int>(tree.getNrOfJoints());
  KDL::TreeIdSolver_RNE bias(tree, KDL::Vector(0, 0, -9.81)), inertia(tree, KDL::Vector::Zero());
  const bench::RandomStates states(n);
  KDL::JntArray q(n), qd(n), zero(n), unit(n), column(n), h(n);
  Eigen::MatrixXd mass(n, n);
  Eigen::VectorXd qdd(n);
  int s = 0;
  for (auto _ : state)
  {
    q.data = states.q[s];
    qd.data = states.qd[s];
    bias.CartToJnt(q, qd, zero, KDL::WrenchMap(), h);
    for (int k = 0; k < n; ++k)
    {
      SetToZero(unit);
      unit(k) = 1.0;
      inertia.CartToJnt(q, zero, unit, KDL::WrenchMap(), column);
      mass.col(k) = column.data;
    }
    qdd = mass.ldlt().solve(-h.data);
    benchmark::DoNotOptimize(qdd.data());
    s = (s + 1) % bench::kStates;
  }
}

void kdlAcceleration(benchmark::State& state, const std::string& urdf_path)
{
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(readFileText(urdf_path, 16 << 20, "a URDF"), tree))
  {
    state.SkipWithError("kdl_parser could not read the URDF");
    return;
  }
  KDL::Chain chain;
  if (wholeChain(tree, chain))
    kdlChainAcceleration(state, chain);
  else
    kdlTreeAcceleration(state, tree);
}
#endif

#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
// The URDF as MuJoCo can load it: without the <visual> and <collision> elements that draw meshes (package:// URLs
// and files MuJoCo cannot open; the dynamics are the <inertial>s'), written beside the temporary directory's other
// files; the path itself where there is no mesh.
std::string withoutMeshes(const std::string& path, const std::string& robot)
{
  const std::string text = readFileText(path, 64 << 20, "a URDF");
  if (text.find("<mesh") == std::string::npos)
    return path;
  static const std::regex drawn(R"(<(visual|collision)\b[^>]*>((?!</\1>)[\s\S])*?<mesh\b[\s\S]*?</\1>)");
  const std::string stripped =
      (std::filesystem::temp_directory_path() / ("lagrangian_sim_robot_bench_" + robot + ".urdf")).string();
  std::ofstream(stripped) << std::regex_replace(text, drawn, "");
  return stripped;
}

void mujocoStartup(benchmark::State& state, const std::string& urdf_path)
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

void mujocoForward(benchmark::State& state, const std::string& urdf_path)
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
  std::vector<std::string> robots;
  std::vector<char*> rest{argv[0]};
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--urdf=", 7) == 0)
      robots.push_back(argv[i] + 7);
    else
      rest.push_back(argv[i]);
  try
  {
    if (robots.empty())  // the package's own, found as rospack finds it
      for (const char* file : {"seven_joint_arm.urdf", "quadruped.urdf", "humanoid.urdf"})
        robots.push_back(resolvePackageUrl(std::string("package://lagrangian_sim/urdf/") + file));
  }
  catch (const std::invalid_argument& e)
  {
    std::fprintf(stderr,
                 "lagrangian_sim_robot_bench: %s; give --urdf=PATH, or source the workspace's setup.bash so that "
                 "ROS_PACKAGE_PATH has lagrangian_sim\n",
                 e.what());
    return 2;
  }
  for (const std::string& path : robots)
  {
    const std::string robot = readUrdfFile(path).tree.name;
    benchmark::RegisterBenchmark(("startup/urdf/" + robot).c_str(), startup, path)->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("qdd/urdf/" + robot).c_str(), acceleration, path);
#ifdef LAGRANGIAN_SIM_HAVE_KDL
    benchmark::RegisterBenchmark(("qdd/kdl/" + robot).c_str(), kdlAcceleration, path);
#endif
#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
    const std::string mujoco_path = withoutMeshes(path, robot);
    benchmark::RegisterBenchmark(("startup/mujoco/" + robot).c_str(), mujocoStartup, mujoco_path)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("qdd/mujoco/" + robot).c_str(), mujocoForward, mujoco_path);
#endif
  }
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
