// The variational integrator (Marsden and West 2001) against the properties of a discretised Hamilton's principle:
// its order (2s for the Gauss-Legendre Galerkin discrete Lagrangian of s stages, the midpoint rule for s = 1), a
// bounded energy error over 10^6 steps with no secular drift, the cart's cyclic momentum p_x kept to Newton's
// tolerance at every step, Atwood's constant acceleration exactly, the work-energy balance to the order of the method
// under a force, and the discrete action stationary on the paths it produces (and not on others). The constrained
// formulation's RATTLE step: the constraints held at every step, its order 2 and 4, its energy bounded, the cart's
// momentum kept, and its constraint forces those of IDA.
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include <gtest/gtest.h>

#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"
#include "variational_integrator.h"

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
    for (const auto& [order, h] : {std::make_pair(2, 0.01), std::make_pair(4, 0.01), std::make_pair(6, 0.05)})
    {
      const double e1 = (endPoint(m, variational(order, h), c.initial) - exact).lpNorm<Eigen::Infinity>();
      const double e2 = (endPoint(m, variational(order, h / 2), c.initial) - exact).lpNorm<Eigen::Infinity>();
      const double observed = std::log2(e1 / e2);
      EXPECT_NEAR(observed, order, 0.2) << c.system << " order " << order << ": e(h) = " << e1 << ", e(h/2) = " << e2;
      RecordProperty(c.system + "_order" + std::to_string(order), sci(observed));
    }
  }
}

// The s-stage tableau: s = 2 and 3 against their closed forms; for every s the quadrature exact to degree 2s - 1,
// and b_i a_ij + b_j a_ji = b_i b_j, the condition under which the partitioned Runge-Kutta method with the same a for
// positions and momenta is symplectic (Sanz-Serna, BIT 28, 1988), which the Galerkin construction guarantees.
TEST(Variational, GaussLegendreCoefficients)
{
  const double r3 = std::sqrt(3.0), r15 = std::sqrt(15.0);
  const GaussLegendre two = gaussLegendre(2);
  Eigen::Matrix2d a2;
  a2 << 0.25, 0.25 - r3 / 6, 0.25 + r3 / 6, 0.25;
  EXPECT_LE((two.c - Eigen::Vector2d(0.5 - r3 / 6, 0.5 + r3 / 6)).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LE((two.b - Eigen::Vector2d(0.5, 0.5)).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LE((two.a - a2).lpNorm<Eigen::Infinity>(), 1e-15);
  const GaussLegendre three = gaussLegendre(3);
  Eigen::Matrix3d a3;
  a3 << 5.0 / 36, 2.0 / 9 - r15 / 15, 5.0 / 36 - r15 / 30, 5.0 / 36 + r15 / 24, 2.0 / 9, 5.0 / 36 - r15 / 24,
      5.0 / 36 + r15 / 30, 2.0 / 9 + r15 / 15, 5.0 / 36;
  EXPECT_LE((three.b - Eigen::Vector3d(5.0 / 18, 4.0 / 9, 5.0 / 18)).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_LE((three.a - a3).lpNorm<Eigen::Infinity>(), 2e-15);
  for (int s = 1; s <= 4; ++s)
  {
    const GaussLegendre g = gaussLegendre(s);
    for (int k = 0; k < 2 * s; ++k)
      EXPECT_NEAR(g.b.dot(g.c.array().pow(k).matrix()), 1.0 / (k + 1), 1e-15) << "s = " << s << ", degree " << k;
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < s; ++j)
        EXPECT_NEAR(g.b[i] * g.a(i, j) + g.b[j] * g.a(j, i), g.b[i] * g.b[j], 1e-15) << "s = " << s;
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
    std::vector<Eigen::VectorXd> variation(path.size(), Eigen::VectorXd::Zero(m->coordinateCount()));
    for (int k = 1; k < steps; ++k)
      for (int j = 0; j < m->coordinateCount(); ++j)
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
      bent[k] += Eigen::VectorXd::Constant(m->coordinateCount(), 1e-3 * std::sin(M_PI * k / steps));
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

// ---- the constrained formulation: RATTLE -------------------------------------------------------------------------

Simulation constrainedSimulation(const std::string& system, const IntegratorOptions& o, const State& initial)
{
  DefaultParameters defaults;
  return Simulation(makeFormulations(system, defaults), Formulation::kConstrained, o, initial);
}

// f(q_k) = 0 and G q'_k = 0 at every step, to Newton's tolerance (measured: 4.4e-16 m and 1.7e-16 m/s), where IDA
// holds them to its error test (3e-12 m).
TEST(Variational, ConstrainedStepHoldsTheConstraints)
{
  for (const Case& c : cases())
  {
    if (c.system == "spring_pendulum")
      continue;  // no constraint: the Gauss-Legendre step
    for (int order : {2, 4})
    {
      Simulation sim = constrainedSimulation(c.system, variational(order, 1e-3), c.initial);
      double position = 0.0, velocity = 0.0;
      for (int k = 1; k <= 300; ++k)  // 3 s: Atwood's masses stay off the pulley
      {
        sim.advanceTo(0.01 * k);
        const ConstrainedAcceleration a = sim.constraintForces();
        position = std::max(position, a.residuals.lpNorm<Eigen::Infinity>());
        velocity = std::max(velocity, a.velocity_residuals.lpNorm<Eigen::Infinity>());
      }
      EXPECT_LE(position, 1e-13) << c.system << " order " << order;
      EXPECT_LE(velocity, 1e-12) << c.system << " order " << order;
      RecordProperty(c.system + "_order" + std::to_string(order) + "_constraint", sci(position));
      RecordProperty(c.system + "_order" + std::to_string(order) + "_velocity_constraint", sci(velocity));
    }
  }
}

// Mapped back to minimal coordinates, the constrained step converges to the minimal formulation's exact path (CVODE
// at 1e-13) at order 2, and its triple jump at order 4.
TEST(Variational, ConstrainedStepConvergesAtItsOrder)
{
  IntegratorOptions reference;
  reference.rel_tol = reference.abs_tol = 1e-13;
  const Case c = cases()[0];
  const Eigen::VectorXd exact = endPoint(model(c.system), reference, c.initial);
  for (const auto& [order, h] : {std::make_pair(2, 0.01), std::make_pair(4, 0.01)})
  {
    double e[2];
    for (int i = 0; i < 2; ++i)
    {
      Simulation sim = constrainedSimulation(c.system, variational(order, h / (1 << i)), c.initial);
      sim.advanceTo(1.0);
      e[i] = (sim.state().position - exact).lpNorm<Eigen::Infinity>();
    }
    const double observed = std::log2(e[0] / e[1]);
    EXPECT_NEAR(observed, order, 0.2) << "order " << order << ": e(h) = " << e[0] << ", e(h/2) = " << e[1];
    RecordProperty("cart_constrained_order" + std::to_string(order), sci(observed));
  }
}

// Symplectic on the constraint manifold: no energy drift over 10^5 steps of 10 ms, and the cart's horizontal
// momentum m_Q x_Q' + m_P x_P' kept to rounding (the rod's impulses cancel in it; the rail's is vertical).
TEST(Variational, ConstrainedStepKeepsEnergyAndMomentum)
{
  const long steps = std::getenv("LAGRANGIAN_SIM_SANITIZED") ? 10000 : 100000;
  DefaultParameters defaults;
  const Formulations models = makeFormulations("cart_pendulum", defaults);
  const double h = 0.01;
  Simulation sim(models, Formulation::kConstrained, variational(2, h), makeState({0.0, 2.5}, {0.3, 0.0}));
  const auto momentum = [&]
  {
    const State s = sim.integratedState();
    const Eigen::VectorXd p = models.constrained->lagrangianPartials(s.position, s.velocity, sim.time()).dL_dqd;
    return p[0] + p[2];
  };
  const double p0 = momentum();
  const double e0 = totalEnergy(sim);
  const long tenth = steps / 10;
  double first = 0.0, last = 0.0, drift = 0.0;
  for (long k = 1; k <= steps; ++k)
  {
    sim.advanceTo(h * static_cast<double>(k));
    const double e = std::abs(totalEnergy(sim) - e0);
    if (k <= tenth)
      first = std::max(first, e);
    else if (k > steps - tenth)
      last = std::max(last, e);
    drift = std::max(drift, std::abs(momentum() - p0));
  }
  EXPECT_LE(last, 1.5 * first);
  EXPECT_LE(first, 1e-2 * std::abs(e0) + 1e-3);
  EXPECT_LE(drift, 1e-13);  // measured 6.2e-15
  RecordProperty("energy_first_tenth", sci(first));
  RecordProperty("energy_last_tenth", sci(last));
  RecordProperty("momentum_error", sci(drift));
}

// The constraint forces (the rod's tension, the rail's normal force, the rope's tension) along the RATTLE path are
// those of IDA's along its own, to the order-4 method's error at 1 ms.
TEST(Variational, ConstrainedStepConstraintForcesMatchIda)
{
  IntegratorOptions ida;
  ida.type = IntegratorType::kIda;
  for (const Case& c : cases())
  {
    if (c.system == "spring_pendulum")
      continue;
    Simulation rattle = constrainedSimulation(c.system, variational(4, 1e-3), c.initial);
    Simulation dae = constrainedSimulation(c.system, ida, c.initial);
    double worst = 0.0, largest = 0.0;
    for (int k = 1; k <= 300; ++k)
    {
      rattle.advanceTo(0.01 * k);
      dae.advanceTo(0.01 * k);
      const Eigen::VectorXd f = rattle.constraintForces().forces, g = dae.constraintForces().forces;
      worst = std::max(worst, (f - g).lpNorm<Eigen::Infinity>());
      largest = std::max(largest, g.lpNorm<Eigen::Infinity>());
    }
    EXPECT_LE(worst, 1e-8 * largest) << c.system;
    RecordProperty(c.system + "_force_difference", sci(worst / largest));
  }
}

TEST(Variational, OptionsAreValidated)
{
  const auto m = model("cart_pendulum");
  EXPECT_THROW(Simulation(m, variational(3, 0.01), makeState({0.0, 2.5}, {0.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(Simulation(m, variational(10, 0.01), makeState({0.0, 2.5}, {0.0, 0.0})), std::invalid_argument);
  EXPECT_THROW(constrainedSimulation("cart_pendulum", variational(6, 0.01), makeState({0.0, 2.5}, {0.0, 0.0})),
               std::invalid_argument);
  EXPECT_NO_THROW(constrainedSimulation("spring_pendulum", variational(6, 0.01), makeState({1.0, 0.5}, {0.0, 0.0})));
  EXPECT_THROW(Simulation(m, variational(2, 0.0), makeState({0.0, 2.5}, {0.0, 0.0})), std::invalid_argument);
  EXPECT_EQ(parseIntegratorType("variational"), IntegratorType::kVariational);
}

}  // namespace
