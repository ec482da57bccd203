// Accuracy against cost of every integrator on every system (not a test: the figures and the plot go in the README).
// For each system and integrator setting (CVODE Adams and BDF at several tolerances, RK4 and the variational
// integrator of both orders at several steps): the largest trajectory error over 10 s against CVODE Adams at 1e-14,
// the largest energy error |E - E0| over 1000 s (no input), and the wall time per simulated second of the 1000 s run.
// Output every 10 ms (the node's default), one CSV line per setting on stdout:
//   system,integrator,setting,trajectory_error,energy_error,wall_per_simulated_s
// bench/accuracy_cost.py runs it and draws docs/images/accuracy_cost.png.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"

using namespace lagrangian_sim;

namespace
{
constexpr double kOutput = 0.01;

struct Setting
{
  std::string integrator;
  std::string label;  // the tolerance or the step
  IntegratorOptions options;
};

std::vector<Setting> settings()
{
  std::vector<Setting> out;
  for (const char* name : {"cvode_adams", "cvode_bdf"})
    for (double tol : {1e-6, 1e-8, 1e-10, 1e-12})
    {
      IntegratorOptions o;
      o.type = parseIntegratorType(name);
      o.rel_tol = o.abs_tol = tol;
      o.max_steps = 10000000;
      char label[32];
      std::snprintf(label, sizeof label, "tol %.0e", tol);
      out.push_back({name, label, o});
    }
  for (double h : {1e-2, 3e-3, 1e-3, 3e-4})
  {
    IntegratorOptions o;
    o.type = IntegratorType::kRk4;
    o.rk4_step = h;
    char label[32];
    std::snprintf(label, sizeof label, "h %.0e", h);
    out.push_back({"rk4", label, o});
  }
  const std::map<long, std::vector<double>> steps{
      {2, {1e-2, 3e-3, 1e-3, 3e-4}}, {4, {1e-2, 5e-3, 2e-3, 1e-3}}, {6, {1e-2, 5e-3, 2.5e-3}}, {8, {1e-2, 5e-3}}};
  for (const auto& [order, hs] : steps)
    for (double h : hs)
    {
      IntegratorOptions o;
      o.type = IntegratorType::kVariational;
      o.variational_order = order;
      o.variational_step = h;
      char label[32];
      std::snprintf(label, sizeof label, "h %.0e", h);
      out.push_back({"variational" + std::to_string(order), label, o});
    }
  return out;
}

std::vector<Eigen::VectorXd> trajectory(const std::shared_ptr<const Model>& m, const IntegratorOptions& o,
                                        const State& s, double duration)
{
  Simulation sim(m, o, s);
  std::vector<Eigen::VectorXd> out;
  for (long k = 1; k <= std::lround(duration / kOutput); ++k)
  {
    sim.advanceTo(k * kOutput);
    out.push_back(sim.state().position);
  }
  return out;
}

double energyError(const std::shared_ptr<const Model>& m, const IntegratorOptions& o, const State& s, double duration,
                   double* wall_per_s)
{
  Simulation sim(m, o, s);
  const auto energy = [&]
  {
    const State x = sim.state();
    return m->kineticEnergy(x, 0.0) + m->potentialEnergy(x.position, 0.0);
  };
  const double e0 = energy();
  double worst = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 1; k <= std::lround(duration / kOutput); ++k)
  {
    sim.advanceTo(k * kOutput);
    worst = std::max(worst, std::abs(energy() - e0));
  }
  *wall_per_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / duration;
  return worst;
}
}  // namespace

int main(int argc, char** argv)
{
  const double long_run = argc > 1 ? std::atof(argv[1]) : 1000.0;  // shorter for a quick look
  struct Case
  {
    std::string system;
    State initial;
    std::map<std::string, std::string> parameters;
  };
  const std::vector<Case> cases{{"cart_pendulum", State{Eigen::Vector2d(0.0, 2.5), Eigen::Vector2d(0.3, 0.0)}, {}},
                                {"spring_pendulum", State{Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(0.0, 0.0)}, {}},
                                // A long rope, so that the masses stay below the pulley for the whole run.
                                {"atwood_machine",
                                 State{Eigen::VectorXd::Constant(1, 1.5), Eigen::VectorXd::Constant(1, 0.0)},
                                 {{"rope_length", "1e7"}}}};
  IntegratorOptions reference;
  reference.rel_tol = reference.abs_tol = 1e-14;
  reference.max_steps = 10000000;
  std::printf("system,integrator,setting,trajectory_error,energy_error,wall_per_simulated_s\n");
  for (const Case& c : cases)
  {
    TextParameters source(c.parameters);
    const std::shared_ptr<const Model> m = makeModel(c.system, source);
    const std::vector<Eigen::VectorXd> exact = trajectory(m, reference, c.initial, 10.0);
    for (const Setting& s : settings())
    {
      double error = 0.0;
      const std::vector<Eigen::VectorXd> run = trajectory(m, s.options, c.initial, 10.0);
      for (std::size_t k = 0; k < run.size(); ++k)
        error = std::max(error, (run[k] - exact[k]).lpNorm<Eigen::Infinity>());
      double wall = 0.0;
      const double energy = energyError(m, s.options, c.initial, long_run, &wall);
      std::printf("%s,%s,%s,%.3e,%.3e,%.3e\n", c.system.c_str(), s.integrator.c_str(), s.label.c_str(), error, energy,
                  wall);
      std::fflush(stdout);
    }
  }
  return 0;
}
