// Helpers shared by the gtests: random states and parameters, norm-wise relative errors, trajectory runs.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "lagrangian_sim/integrators/simulation.h"

namespace lagrangian_sim
{
namespace testing
{
/// ||a - b||_inf / ||b||_inf: the norm-wise relative error (as in LAPACK's error bounds), which stays meaningful
/// when one component of b happens to be near zero.
inline double relativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b)
{
  const double scale = b.lpNorm<Eigen::Infinity>();
  return (a - b).lpNorm<Eigen::Infinity>() / (scale > 0.0 ? scale : 1.0);
}

inline double uniform(std::mt19937_64& rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

inline Eigen::VectorXd vector(std::initializer_list<double> values)
{
  // A plain loop: GCC 12 mis-warns (-Warray-bounds) on Eigen's packet copy from a one-element Map.
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double x : values)
    v[i++] = x;
  return v;
}

inline Eigen::VectorXd toEigen(const std::vector<double>& v)
{
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

inline State makeState(std::initializer_list<double> q, std::initializer_list<double> qd)
{
  return State{vector(q), vector(qd)};
}

/// E = T + U at the simulation's current state.
inline double totalEnergy(const Simulation& sim)
{
  const State s = sim.state();
  return sim.model().kineticEnergy(s, sim.time()) + sim.model().potentialEnergy(s.position, sim.time());
}

/// Positions q sampled every `dt` seconds up to `duration` (the first sample is the initial state).
inline std::vector<Eigen::VectorXd> trajectory(Simulation& sim, double duration, double dt)
{
  std::vector<Eigen::VectorXd> out{sim.state().position};
  const long steps = std::lround(duration / dt);
  for (long i = 1; i <= steps; ++i)
  {
    sim.advanceTo(static_cast<double>(i) * dt);
    out.push_back(sim.state().position);
  }
  return out;
}

/// The largest |a_i - b_i| over two trajectories of equal length.
inline double maxDeviation(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b)
{
  double worst = 0.0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, (a[i] - b[i]).lpNorm<Eigen::Infinity>());
  return a.size() == b.size() ? worst : INFINITY;
}

/// q every 10 ms over 10 s from `initial` under `input`, with fixed-step RK4 at h = 1 ms: two runs compared this way
/// take identical steps, so any difference between them comes from the equations themselves (an adaptive integrator
/// would add differences at its own tolerance from diverging step choices).
inline std::vector<Eigen::VectorXd> runFixedStep(const std::shared_ptr<const Model>& model, const State& initial,
                                                 const Input& input)
{
  IntegratorOptions o;
  o.type = IntegratorType::kRk4;
  o.rk4_step = 1e-3;
  Simulation sim(model, o, initial);
  sim.setInput(input);
  return trajectory(sim, 10.0, 0.01);
}

/// f() throws std::invalid_argument whose message contains every one of `words`.
template <class F>
void expectInvalid(F&& f, std::initializer_list<std::string> words)
{
  try
  {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning " << *words.begin();
  }
  catch (const std::invalid_argument& e)
  {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << "'" << e.what() << "' does not mention " << w;
  }
}

}  // namespace testing
}  // namespace lagrangian_sim
