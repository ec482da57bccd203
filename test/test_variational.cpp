// The variational integrator (Marsden and West 2001) against the properties of a discretised Hamilton's principle:
// its order (2 for the midpoint rule, 4 for the triple jump), a bounded energy error over 10^6 steps with no secular
// drift, the cart's cyclic momentum p_x kept to Newton's tolerance at every step, Atwood's constant acceleration
// exactly, the work-energy balance to the order of the method under a force, and the discrete action stationary on
// the paths it produces (and not on others).
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include <gtest/gtest.h>

#include "lagrangian_sim/systems/registry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::string sci(double v)
{
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << v;
  return out.str();
}

IntegratorOptions variational(int order, double step)
{
  IntegratorOptions o;
  o.type = IntegratorType::kVariational;
  o.variational_order = order;
  o.variational_step = step;
  return o;
}

std::shared_ptr<const Model> model(const std::string& name)
{
  DefaultParameters defaults;
  return makeModel(name, defaults);
}

struct Case
{
  std::string system;
  State initial;
};

std::vector<Case> cases()
{
  return {{"cart_pendulum", makeState({0.0, 2.5}, {0.3, 0.0})},
          {"spring_pendulum", makeState({1.0, 0.5}, {0.0, 0.0})},
          {"atwood_machine", makeState({1.5}, {-0.8})}};
}

// q at t = 1 s.
Eigen::VectorXd endPoint(const std::shared_ptr<const Model>& m, const IntegratorOptions& o, const State& s)
{
  Simulation sim(m, o, s);
  sim.advanceTo(1.0);
  return sim.state().position;
}

// The observed order log2(e(h) / e(h / 2)) against CVODE at 1e-13.
TEST(Variational, ConvergesAtItsOrder)
{
  IntegratorOptions reference;
  reference.rel_tol = reference.abs_tol = 1e-13;
  for (const Case& c : cases())
  {
    if (c.system == "atwood_machine")
      continue;  // exact at every step (below)
    const auto m = model(c.system);
    const Eigen::VectorXd exact = endPoint(m, reference, c.initial);
    for (const auto& [order, h] : {std::make_pair(2, 0.01), std::make_pair(4, 0.02)})
    {
      const double e1 = (endPoint(m, variational(order, h), c.initial) - exact).lpNorm<Eigen::Infinity>();
      const double e2 = (endPoint(m, variational(order, h / 2), c.initial) - exact).lpNorm<Eigen::Infinity>();
      const double observed = std::log2(e1 / e2);
      EXPECT_NEAR(observed, order, 0.2) << c.system << " order " << order << ": e(h) = " << e1 << ", e(h/2) = " << e2;
      RecordProperty(c.system + "_order" + std::to_string(order), sci(observed));
    }
  }
}

// The midpoint rule is exact for a constant acceleration: Atwood's z(t) = z0 + v0 t + a t^2 / 2 at every step,
// under a constant force too.
TEST(Variational, AtwoodIsExact)
{
  const auto m = model("atwood_machine");
  const double m1 = 1.05, m2 = 1.0, g = 9.81, force = 0.3;
  for (int order : {2, 4})
  {
    Simulation sim(m, variational(order, 0.01), makeState({1.5}, {-0.8}));
    sim.setInput(Input{vector({force}), Eigen::VectorXd()});
    const double a = ((m1 - m2) * g + force) / (m1 + m2);
    for (int k = 1; k <= 300; ++k)
    {
      const double t = 0.01 * k;
      sim.advanceTo(t);
      ASSERT_NEAR(sim.state().position[0], 1.5 - 0.8 * t + a * t * t / 2, 1e-13) << "t = " << t;
      ASSERT_NEAR(sim.state().velocity[0], -0.8 + a * t, 1e-12) << "t = " << t;
    }
  }
}

// x is cyclic in the cart pendulum: p_x = dL/dx' is a discrete invariant of the midpoint scheme with F = 0.
TEST(Variational, CartMomentumIsKeptAtEveryStep)
{
  const auto m = model("cart_pendulum");
  Simulation sim(m, variational(2, 0.01), makeState({0.0, 2.5}, {0.3, 1.0}));
  const auto px = [&]
  {
    const State s = sim.state();
    return m->lagrangianPartials(s.position, s.velocity, sim.time()).dL_dqd[0];
  };
  const double p0 = px();
  double worst = 0.0;
  for (int k = 1; k <= 10000; ++k)
  {
    sim.advanceTo(0.01 * k);
    worst = std::max(worst, std::abs(px() - p0));
  }
  EXPECT_LE(worst, 1e-14);  // the rounding of reading p_x back from the published velocity
  RecordProperty("momentum_error", sci(worst));
}

// The largest |E - E0| over the first and the last tenth of `steps` output steps of h.
std::pair<double, double> energyErrorTenths(Simulation& sim, double h, long steps)
{
  const double e0 = totalEnergy(sim);
  const long tenth = steps / 10;
  double first = 0.0, last = 0.0;
  for (long k = 1; k <= steps; ++k)
  {
    sim.advanceTo(h * static_cast<double>(k));
    if (k <= tenth)
      first = std::max(first, std::abs(totalEnergy(sim) - e0));
    else if (k > steps - tenth)
      last = std::max(last, std::abs(totalEnergy(sim) - e0));
  }
  return {first, last};
}

// No secular drift: over 10^6 steps of 10 ms the largest |E - E0| in the last tenth is at most 1.5 times that in
// the first (measured: cart 3.2e-6 J in both, spring 1.3e-3 J and 1.7e-3 J). CVODE's Adams over the same 10^4 s at
// rel_tol = abs_tol = 1e-6 (cheaper per simulated second here: bench/ compares the costs) drifts instead: recorded
// beside, not asserted (measured: cart 5.0e-5 J in the first tenth, 1.1e-4 J in the last; spring 3.7e-3 J, 4.5e-2 J).
// Under the sanitizers (LAGRANGIAN_SIM_SANITIZED) the run is 10^4 steps: the same code, a hundredth of the time.
TEST(Variational, EnergyErrorStaysBoundedOver1e6Steps)
{
  const long steps = std::getenv("LAGRANGIAN_SIM_SANITIZED") ? 10000 : 1000000;
  for (const Case& c : cases())
  {
    if (c.system == "atwood_machine")
      continue;
    const auto m = model(c.system);
    const double h = 0.01;
    Simulation sim(m, variational(2, h), c.initial);
    const double e0 = totalEnergy(sim);
    const auto [first, last] = energyErrorTenths(sim, h, steps);
    EXPECT_LE(last, 1.5 * first) << c.system;
    EXPECT_LE(first, 1e-2 * std::abs(e0) + 1e-3) << c.system;
    RecordProperty(c.system + "_energy_first_tenth", sci(first));
    RecordProperty(c.system + "_energy_last_tenth", sci(last));
    RecordProperty(c.system + "_evaluations", std::to_string(sim.rhsEvaluations()));
    IntegratorOptions adams;
    adams.rel_tol = adams.abs_tol = 1e-6;
    Simulation cvode(m, adams, c.initial);
    const auto [cvode_first, cvode_last] = energyErrorTenths(cvode, h, steps);
    RecordProperty(c.system + "_cvode_1e-6_energy_first_tenth", sci(cvode_first));
    RecordProperty(c.system + "_cvode_1e-6_energy_last_tenth", sci(cvode_last));
  }
}

// Under a force schedule E - E0 = W, with the discrete work of the midpoint rule, to the order of the method.
TEST(Variational, WorkEnergyBalanceToTheOrderOfTheMethod)
{
  const auto m = model("spring_pendulum");
  double previous = 0.0;
  for (double h : {0.01, 0.005})
  {
    Simulation sim(m, variational(2, h), makeState({1.0, 0.5}, {0.0, 0.0}));
    const double e0 = totalEnergy(sim);
    sim.setInput(Input{vector({1.0, -0.5}), Eigen::VectorXd()});
    double worst = 0.0;
    for (int k = 1; k <= 500; ++k)
    {
      sim.advanceTo(0.01 * k);
      worst = std::max(worst, std::abs(totalEnergy(sim) - e0 - sim.inputWork()));
    }
    EXPECT_LE(worst, 5e-3) << h;
    if (previous > 0.0)
    {
      EXPECT_NEAR(std::log2(previous / worst), 2.0, 0.3);
    }
    previous = worst;
  }
}

// Hamilton's principle itself: the discrete action S = sum_k L_d(q_k, q_k+1) of the path the integrator produced is
// stationary under variations of the interior points with the ends fixed; a path that is not a solution is not.
TEST(Variational, DiscreteActionIsStationaryOnItsPaths)
{
  for (const Case& c : cases())
  {
    const auto m = model(c.system);
    const double h = 0.01;
    const int steps = 100;
    Simulation sim(m, variational(2, h), c.initial);
    std::vector<Eigen::VectorXd> path{sim.state().position};
    for (int k = 1; k <= steps; ++k)
    {
      sim.advanceTo(h * k);
      path.push_back(sim.state().position);
    }
    const auto action = [&](const std::vector<Eigen::VectorXd>& q)
    {
      double s = 0.0;
      for (int k = 0; k < steps; ++k)
        s += h * m->lagrangianPartials((q[k] + q[k + 1]) / 2, (q[k + 1] - q[k]) / h, h * (k + 0.5)).lagrangian;
      return s;
    };
    std::mt19937_64 rng(7);
    std::vector<Eigen::VectorXd> variation(path.size(), Eigen::VectorXd::Zero(m->dof()));
    for (int k = 1; k < steps; ++k)
      for (int j = 0; j < m->dof(); ++j)
        variation[k][j] = uniform(rng, -1.0, 1.0);
    const auto firstVariation = [&](const std::vector<Eigen::VectorXd>& q)
    {
      const double eps = 1e-5;
      std::vector<Eigen::VectorXd> plus = q, minus = q;
      for (int k = 0; k <= steps; ++k)
      {
        plus[k] += eps * variation[k];
        minus[k] -= eps * variation[k];
      }
      return (action(plus) - action(minus)) / (2 * eps);
    };
    // The scale of a first variation: the same derivative of the kinetic part alone, |sum_k p_k . (dq_k+1 - dq_k)|.
    double scale = 0.0;
    for (int k = 0; k < steps; ++k)
    {
      const Eigen::VectorXd p =
          m->lagrangianPartials((path[k] + path[k + 1]) / 2, (path[k + 1] - path[k]) / h, h * (k + 0.5)).dL_dqd;
      scale += std::abs(p.dot(variation[k + 1] - variation[k]));
    }
    const double stationary = std::abs(firstVariation(path));
    EXPECT_LE(stationary, 1e-10 * scale) << c.system;
    // Bend the path by a smooth bump with the ends still fixed: no longer stationary.
    std::vector<Eigen::VectorXd> bent = path;
    for (int k = 1; k < steps; ++k)
      bent[k] += Eigen::VectorXd::Constant(m->dof(), 1e-3 * std::sin(M_PI * k / steps));
    EXPECT_GE(std::abs(firstVariation(bent)), 1e-6 * scale) << c.system;
    RecordProperty(c.system + "_first_variation", sci(stationary / scale));
  }
}

// The discrete action sum_k L_d agrees with the integral of L along the true path (CVODE's quadrature at 1e-13) to
// the order of the method: the error falls by 4 when h halves.
TEST(Variational, DiscreteActionConvergesToTheActionIntegral)
{
  IntegratorOptions reference;
  reference.rel_tol = reference.abs_tol = 1e-13;
  for (const Case& c : cases())
  {
    const auto m = model(c.system);
    Simulation exact(m, reference, c.initial);
    exact.advanceTo(1.0);
    double previous = 0.0;
    for (double h : {0.01, 0.005})
    {
      Simulation sim(m, variational(2, h), c.initial);
      sim.advanceTo(1.0);
      const double error = std::abs(sim.action() - exact.action());
      EXPECT_LE(error, 1e-3 * std::max(1.0, std::abs(exact.action()))) << c.system;
      if (previous > 1e-13)
      {
        EXPECT_NEAR(std::log2(previous / error), 2.0, 0.3) << c.system;
      }
      previous = error;
    }
  }
}

TEST(Variational, OptionsAreValidated)
{
  const auto m = model("cart_pendulum");
  EXPECT_THROW(Simulation(m, variational(3, 0.01), makeState({0.0, 2.5}, {0.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(Simulation(m, variational(2, 0.0), makeState({0.0, 2.5}, {0.0, 0.0})), std::invalid_argument);
  EXPECT_EQ(parseIntegratorType("variational"), IntegratorType::kVariational);
}

}  // namespace
