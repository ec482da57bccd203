// How the equations scale: n-link chains, written by this benchmark as system files and timed for their start-up
// (read, validate, derive, compile: what lagrangian_node does before its first sample) and one q''
// (Model::forwardDynamics on 1,024 pre-drawn states), with MuJoCo's mj_forward on the same chains in the same run.
//   planar:   a tree file (tree:) of n rods of 1 kg and 0.5 m, each turning about y from its parent's end;
//   spatial:  the same with the axes alternating between y and x (a chain in 3-D);
//   symbolic: the symbolic route's chain (n point bobs of 1 kg on massless links of 0.5 m, each link's angle from the
//             downward vertical a coordinate, positions as sums of sines), for n up to 20 (its start-up grows as
//             about n^2.7: minutes at n = 100).
// MuJoCo's chains are the tree files' (URDF written beside them, which mj_loadXML reads; a rod's inertia about its
// own axis 1e-9 kg m^2, where MuJoCo needs it positive; no geometry, so no contacts); its start-up row is
// mj_loadXML, its q'' row mj_forward (every stage: kinematics, inertia, its factorisation, the accelerations).
// Not a test: the goals (issue 35) live in docs/performance.md, beside the fitted exponents this prints.
//
// Run: build/devel/lib/lagrangian_sim/lagrangian_sim_chain_bench [--chain_files=DIR] [Google Benchmark flags]. The
// files go to DIR (default: a temporary folder, removed at the end).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

#include "lagrangian_sim/symbolic/system_file.h"
#include "random_states.h"

using namespace lagrangian_sim;

namespace
{
const std::vector<int> kLinks{2, 5, 10, 20, 50, 100};
constexpr int kSymbolicLinks = 20;  // the largest symbolic-route chain timed
const std::vector<std::string> kKinds{"planar", "spatial", "symbolic"};

std::vector<int> linksOf(const std::string& kind)
{
  std::vector<int> out;
  for (int n : kLinks)
    if (kind != "symbolic" || n <= kSymbolicLinks)
      out.push_back(n);
  return out;
}

// Joint k's axis: about y throughout the plane's chain; y and x in turn in space.
const char* axis(bool spatial, int k)
{
  return spatial && k % 2 == 0 ? "[1, 0, 0]" : "[0, 1, 0]";
}

std::string treeFile(int n, bool spatial)
{
  std::ostringstream f;
  f << "# A chain of " << n << " rods in " << (spatial ? "space" : "a plane")
    << ", written by lagrangian_sim_chain_bench.\n"
    << "name: chain_" << n << "\nparameters: {m: {value: 1.0, unit: kg}, L: {value: 0.5, unit: m}}\ntree:\n";
  for (int k = 1; k <= n; ++k)
    f << "  - {joint: q_" << k << ", link: rod_" << k << (k > 1 ? ", parent: rod_" + std::to_string(k - 1) : "")
      << (k > 1 ? ", origin: {xyz: [0, 0, -L]}" : "") << ", axis: " << axis(spatial, k)
      << ", mass: m, center: [0, 0, -L/2], shape: {rod: L}}\n";
  f << "initial_position: [";
  for (int k = 1; k <= n; ++k)
    f << (k > 1 ? ", " : "") << 0.1 * k / n;
  f << "]\n";
  return f.str();
}

// The same chain as URDF, which MuJoCo loads as it loads MJCF: flat (MJCF nests a body in its parent, and MuJoCo's
// XML parser refuses nesting deeper than 100).
std::string mujocoFile(int n, bool spatial)
{
  std::ostringstream f;
  f.precision(17);
  f << "<robot name=\"chain_" << n << "\">\n  <link name=\"anchor\"/>\n";
  const double inertia = 1.0 * 0.5 * 0.5 / 12.0;
  for (int k = 1; k <= n; ++k)
  {
    std::string a = axis(spatial, k);
    a = a.substr(1, a.size() - 2);
    for (char& c : a)
      if (c == ',')
        c = ' ';
    f << "  <link name=\"rod_" << k << "\"><inertial><origin xyz=\"0 0 -0.25\"/><mass value=\"1\"/><inertia ixx=\""
      << inertia << "\" iyy=\"" << inertia << "\" izz=\"1e-9\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
      << "  <joint name=\"q_" << k << "\" type=\"continuous\"><parent link=\""
      << (k > 1 ? "rod_" + std::to_string(k - 1) : std::string("anchor")) << "\"/><child link=\"rod_" << k
      << "\"/><origin xyz=\"0 0 " << (k > 1 ? -0.5 : 0.0) << "\"/><axis xyz=\"" << a << "\"/></joint>\n";
  }
  f << "</robot>\n";
  return f.str();
}

// The symbolic route's chain: bob k at l (sum_i<=k sin(theta_i), -sum_i<=k cos(theta_i)), U = m g sum_k y_k.
std::string symbolicFile(int n)
{
  std::ostringstream f;
  f << "# A planar chain of " << n << " point bobs on massless links, written by lagrangian_sim_chain_bench.\n"
    << "name: chain_" << n << "\n"
    << "parameters: {m: {value: 1.0, unit: kg}, l: {value: 0.5, unit: m}, g: {value: 9.81, unit: m/s^2}}\n"
    << "coordinates:\n";
  for (int i = 1; i <= n; ++i)
    f << "  - {name: theta_" << i << ", unit: rad}\n";
  f << "particles:\n";
  std::string x, y;
  for (int k = 1; k <= n; ++k)
  {
    x += (k > 1 ? " + " : "") + std::string("l*sin(theta_") + std::to_string(k) + ")";
    y += (k > 1 ? " - " : "-") + std::string("l*cos(theta_") + std::to_string(k) + ")";
    f << "  - {name: bob_" << k << ", mass: m, position: [" << x << ", " << y << "]}\n";
  }
  f << "potential: -m*g*l*(";
  for (int i = 1; i <= n; ++i)
    f << (i > 1 ? " + " : "") << n - i + 1 << "*cos(theta_" << i << ")";
  f << ")\ninitial_position: [";
  for (int i = 1; i <= n; ++i)
    f << (i > 1 ? ", " : "") << 0.1 * i / n;
  f << "]\n";
  return f.str();
}

std::filesystem::path chainDirectory;

std::string chainPath(const std::string& kind, int n, const char* extension = ".yaml")
{
  return (chainDirectory / ("chain_" + kind + "_" + std::to_string(n) + extension)).string();
}

void writeChains()
{
  std::filesystem::create_directories(chainDirectory);
  for (const std::string& kind : kKinds)
    for (int n : linksOf(kind))
    {
      std::ofstream(chainPath(kind, n)) << (kind == "symbolic" ? symbolicFile(n) : treeFile(n, kind == "spatial"));
      if (kind != "symbolic")
        std::ofstream(chainPath(kind, n, ".urdf")) << mujocoFile(n, kind == "spatial");
    }
}

void startup(benchmark::State& state, const std::string& path)
{
  for (auto _ : state)
  {
    const auto model = compileSystemModel(readSystemFile(path));
    benchmark::DoNotOptimize(model.get());
  }
}

void acceleration(benchmark::State& state, const std::string& path)
{
  bench::timeForwardDynamics(state, *compileSystemModel(readSystemFile(path)));
}

#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
// The model, or null with the row skipped and MuJoCo's message.
mjModel* loadMujoco(benchmark::State& state, const std::string& path)
{
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m)
    state.SkipWithError(("mj_loadXML " + path + ": " + error).c_str());
  return m;
}

void mujocoStartup(benchmark::State& state, const std::string& path)
{
  for (auto _ : state)
  {
    mjModel* m = loadMujoco(state, path);
    if (!m)
      break;
    benchmark::DoNotOptimize(m);
    mj_deleteModel(m);
  }
}

void mujocoForward(benchmark::State& state, const std::string& path, int n)
{
  mjModel* m = loadMujoco(state, path);
  if (!m)
  {
    for (auto _ : state)
      break;
    return;
  }
  if (m->nv != n)
  {
    state.SkipWithError(("MuJoCo's " + path + " has " + std::to_string(m->nv) + " degrees of freedom").c_str());
    mj_deleteModel(m);
    for (auto _ : state)
      break;
    return;
  }
  bench::timeMujocoForward(state, m);
}
// The largest |q'' - MuJoCo's qacc| relative to |qacc| over 64 of the states: that both time the same physics (to
// the 1e-9 kg m^2 MuJoCo gives a rod about its axis).
double mujocoAgreement(const std::string& kind, int n)
{
  char error[1000] = "";
  mjModel* m = mj_loadXML(chainPath(kind, n, ".urdf").c_str(), nullptr, error, sizeof error);
  if (!m || m->nv != n)
  {
    if (m)
      mj_deleteModel(m);
    return std::nan("");
  }
  mjData* d = mj_makeData(m);
  const auto model = compileSystemModel(readSystemFile(chainPath(kind, n)));
  const bench::RandomStates states(n);
  Eigen::VectorXd qdd(n), force(n);
  double lagrangian = 0.0, worst = 0.0;
  for (int s = 0; s < 64; ++s)
  {
    for (int j = 0; j < n; ++j)
    {
      d->qpos[j] = states.q[s][j];
      d->qvel[j] = states.qd[s][j];
    }
    mj_forward(m, d);
    model->forwardDynamics(states.q[s].data(), states.qd[s].data(), 0.0, nullptr, nullptr, qdd.data(), force.data(),
                           &lagrangian);
    const Eigen::Map<const Eigen::VectorXd> qacc(d->qacc, n);
    worst = std::max(worst, (qdd - qacc).lpNorm<Eigen::Infinity>() / qacc.lpNorm<Eigen::Infinity>());
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  return worst;
}
#endif

void registerRows()
{
  for (const std::string& kind : kKinds)
    for (int n : linksOf(kind))
    {
      const std::string path = chainPath(kind, n), row = kind + "/" + std::to_string(n);
      auto* up =
          benchmark::RegisterBenchmark(("startup/" + row).c_str(), [path](benchmark::State& s) { startup(s, path); });
      up->Unit(benchmark::kMillisecond);
      if (n >= 10)
        up->Iterations(3);
      benchmark::RegisterBenchmark(("qdd/" + row).c_str(), [path](benchmark::State& s) { acceleration(s, path); });
#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
      if (kind == "symbolic")
        continue;
      const std::string xml = chainPath(kind, n, ".urdf");
      benchmark::RegisterBenchmark(("mujoco_startup/" + row).c_str(),
                                   [xml](benchmark::State& s) { mujocoStartup(s, xml); })
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("mujoco_forward/" + row).c_str(),
                                   [xml, n](benchmark::State& s) { mujocoForward(s, xml, n); });
#endif
    }
}

// Least squares of log(time) against log(n): the exponent p of time ~ n^p.
double exponent(const std::vector<std::pair<int, double>>& points)
{
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [n, t] : points)
  {
    const double x = std::log(n), y = std::log(t);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double k = static_cast<double>(points.size());
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

// Collects each row's time (in its unit) for the summary.
class Collect : public benchmark::ConsoleReporter
{
public:
  void ReportRuns(const std::vector<Run>& runs) override
  {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs)
    {
      std::string name = r.benchmark_name();
      name = name.substr(0, name.find("/iterations:"));
      time_[name] = r.GetAdjustedRealTime();
    }
  }
  double get(const std::string& name) const
  {
    const auto it = time_.find(name);
    return it == time_.end() ? 0.0 : it->second;
  }

private:
  std::map<std::string, double> time_;
};

void summarise(const Collect& reporter)
{
  for (const std::string& kind : kKinds)
  {
    std::printf(
        "\n%s chains\n\n| links n | start-up (ms) | q'' (ns) | MuJoCo mj_loadXML (ms) | MuJoCo mj_forward (ns) | "
        "q'' against MuJoCo's qacc |\n|---|---|---|---|---|---|\n",
        kind.c_str());
    std::map<std::string, std::vector<std::pair<int, double>>> fits;
    for (int n : linksOf(kind))
    {
      const std::string row = kind + "/" + std::to_string(n);
      double values[4];
      const char* rows[4] = {"startup/", "qdd/", "mujoco_startup/", "mujoco_forward/"};
      for (int k = 0; k < 4; ++k)
      {
        values[k] = reporter.get(rows[k] + row);
        if (values[k] > 0.0)
          fits[rows[k]].emplace_back(n, values[k]);
      }
      std::string agreement = "-";
#ifdef LAGRANGIAN_SIM_HAVE_MUJOCO
      if (kind != "symbolic")
      {
        char text[32];
        std::snprintf(text, sizeof text, "%.1e", mujocoAgreement(kind, n));
        agreement = text;
      }
#endif
      std::printf("| %d | %.1f | %.0f | %s | %s | %s |\n", n, values[0], values[1],
                  values[2] > 0.0 ? std::to_string(values[2]).substr(0, 5).c_str() : "-",
                  values[3] > 0.0 ? std::to_string(static_cast<long>(values[3])).c_str() : "-", agreement.c_str());
    }
    std::printf("\nFitted exponents (time ~ n^p, least squares over the rows run):");
    for (const auto& [row, points] : fits)
      if (points.size() >= 2)
        std::printf(" %s n^%.2f;", row.substr(0, row.size() - 1).c_str(), exponent(points));
    std::printf("\n");
  }
}
}  // namespace

int main(int argc, char** argv)
{
  std::string directory;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i)
    if (std::strncmp(argv[i], "--chain_files=", 14) == 0)
      directory = argv[i] + 14;
    else
      rest.push_back(argv[i]);
  const bool temporary = directory.empty();
  chainDirectory = temporary ? std::filesystem::temp_directory_path() /
                                   ("lagrangian_sim_chains_" + std::to_string(std::random_device()()))
                             : std::filesystem::path(directory);
  writeChains();
  registerRows();
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  Collect reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  summarise(reporter);
  if (temporary)
    std::filesystem::remove_all(chainDirectory);
  return 0;
}
