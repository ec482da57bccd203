// How the derivation scales: planar n-link chains from system files (point bobs of 1 kg on massless links of 0.5 m,
// each link's angle from the downward vertical a coordinate), written by this benchmark for n = 2, 5, 10 and 20, each
// timed for its start-up (read, validate, derive, compile: what lagrangian_node does before its first sample) and one
// q'' (Model::forwardDynamics on 1,024 pre-drawn states). Not a test: the goals (issue 35) live in
// docs/performance.md, beside the fitted exponents this prints.
//
// Run: build/devel/lib/lagrangian_sim/lagrangian_sim_chain_bench [--chain_files=DIR] [Google Benchmark flags]. The
// files go to DIR (default: a temporary folder, removed at the end). n = 50 and 100 are not run: the symbolic route's
// start-up grows as about n^2.8 (minutes at n = 100).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "lagrangian_sim/symbolic/system_file.h"

using namespace lagrangian_sim;

namespace
{
const std::vector<int> kLinks{2, 5, 10, 20};
constexpr int kStates = 1024;

// The chain's system file: bob k at l (sum_i<=k sin(theta_i), -sum_i<=k cos(theta_i)), U = m g sum_k y_k.
std::string chainFile(int n)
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

std::string chainPath(int n)
{
  return (chainDirectory / ("chain_" + std::to_string(n) + ".yaml")).string();
}

void startup(benchmark::State& state, int n)
{
  for (auto _ : state)
  {
    const auto model = compileSystemModel(readSystemFile(chainPath(n)));
    benchmark::DoNotOptimize(model.get());
  }
}

void acceleration(benchmark::State& state, int n)
{
  const auto model = compileSystemModel(readSystemFile(chainPath(n)));
  std::mt19937_64 rng(static_cast<unsigned>(n));
  std::uniform_real_distribution<double> angle(-1.0, 1.0), rate(-2.0, 2.0);
  std::vector<Eigen::VectorXd> q(kStates, Eigen::VectorXd(n)), qd(kStates, Eigen::VectorXd(n));
  for (int s = 0; s < kStates; ++s)
    for (int j = 0; j < n; ++j)
    {
      q[s][j] = angle(rng);
      qd[s][j] = rate(rng);
    }
  const auto workspace = model->makeWorkspace();
  Eigen::VectorXd qdd(n), force(n);
  double lagrangian = 0.0;
  int s = 0;
  for (auto _ : state)
  {
    model->forwardDynamics(*workspace, 0.0, q[s].data(), qd[s].data(), nullptr, nullptr, qdd.data(), force.data(),
                           &lagrangian);
    benchmark::DoNotOptimize(qdd.data());
    s = (s + 1) % kStates;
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
  std::filesystem::create_directories(chainDirectory);
  for (int n : kLinks)
    std::ofstream(chainPath(n)) << chainFile(n);

  for (int n : kLinks)
  {
    auto* row = benchmark::RegisterBenchmark(("chain_startup/" + std::to_string(n)).c_str(),
                                             [n](benchmark::State& s) { startup(s, n); });
    row->Unit(benchmark::kMillisecond);
    if (n >= 10)
      row->Iterations(3);
  }
  for (int n : kLinks)
    benchmark::RegisterBenchmark(("chain_qdd/" + std::to_string(n)).c_str(),
                                 [n](benchmark::State& s) { acceleration(s, n); });
  int count = static_cast<int>(rest.size());
  benchmark::Initialize(&count, rest.data());
  Collect reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  std::vector<std::pair<int, double>> startups, accelerations;
  std::printf("\n| links n | start-up (ms) | q'' (ns) |\n|---|---|---|\n");
  for (int n : kLinks)
  {
    const double up = reporter.get("chain_startup/" + std::to_string(n));
    const double qdd = reporter.get("chain_qdd/" + std::to_string(n));
    std::printf("| %d | %.1f | %.0f |\n", n, up, qdd);
    if (up > 0.0)
      startups.emplace_back(n, up);
    if (qdd > 0.0)
      accelerations.emplace_back(n, qdd);
  }
  if (startups.size() >= 2)
    std::printf("\nStart-up grows as n^%.2f", exponent(startups));
  if (accelerations.size() >= 2)
    std::printf(", q'' as n^%.2f", exponent(accelerations));
  std::printf(" (least squares over the rows run).\n");
  if (temporary)
    std::filesystem::remove_all(chainDirectory);
  return 0;
}
