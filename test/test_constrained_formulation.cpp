// The constrained formulation of every built-in system (notes, "Lagrange multipliers") against its minimal one: the
// same physics. Integrated by IDA in the stabilised index-2 form, the motion mapped back to minimal coordinates
// follows the minimal one (CVODE) to 1e-8 over 10 s with and without an applied force, the constraints hold to
// |f| <= 1e-10 m and |G q'| <= 1e-9 m/s over 100 s, energy and the cart's momentum are conserved as in the minimal
// formulation, and the constraint forces come out as the textbook ones: the rope's tension 2 m1 m2 g / (m1 + m2), the
// rod's m_p g and the rail's (m_Q + m_p) g at rest, and in motion the same from either formulation.
#include <cmath>
#include <iomanip>
#include <sstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "lagrangian_sim/model/formulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
/// Parameters from a map, the rest at their defaults.
class MapSource final : public ParameterSource
{
public:
  explicit MapSource(std::map<std::string, double> numbers = {}, std::map<std::string, std::string> texts = {})
      : numbers_(std::move(numbers)), texts_(std::move(texts))
  {
  }
  double number(const std::string& name, double default_value, const std::string& /*unit*/) override
  {
    const auto it = numbers_.find(name);
    return it == numbers_.end() ? default_value : it->second;
  }
  std::string text(const std::string& name, const std::string& default_value) override
  {
    const auto it = texts_.find(name);
    return it == texts_.end() ? default_value : it->second;
  }

private:
  std::map<std::string, double> numbers_;
  std::map<std::string, std::string> texts_;
};

std::string sci(double v)
{
  std::ostringstream out;
  out << std::scientific << std::setprecision(2) << v;
  return out.str();
}

IntegratorOptions ida()
{
  IntegratorOptions o;
  o.type = IntegratorType::kIda;
  return o;
}

struct Case
{
  std::string system;
  std::map<std::string, double> parameters;
  std::map<std::string, std::string> options;
  State initial;
  Eigen::VectorXd force;  ///< a constant applied input, switched on at t = 2 s and off at t = 6 s
};

// States that stay inside each system's domain for 10 s: Atwood's machine nearly balanced, so that neither mass
// reaches the pulley.
std::vector<Case> cases()
{
  return {
      {"cart_pendulum", {}, {}, makeState({0.0, 2.5}, {0.0, 0.0}), vector({0.5})},
      {"cart_pendulum", {}, {}, makeState({0.3, 2.0}, {-0.4, 1.0}), vector({-1.0})},
      {"spring_pendulum", {}, {}, makeState({1.0, 0.5}, {0.0, 0.0}), vector({0.5, -0.3})},
      {"spring_pendulum",
       {},
       {{"spring_model", "applied_force"}},
       makeState({0.8, -1.0}, {0.5, 1.0}),
       vector({-0.5, 0.2})},
      {"atwood_machine", {{"mass1", 1.01}}, {}, makeState({1.5}, {-0.1}), vector({-0.1})},
  };
}

// Runs both formulations side by side under the force schedule and returns the largest deviation of q (minimal
// coordinates) and of the constraint forces over 10 s, every 10 ms.
// Well-conditioned motions: from near the upright position (the default 0.1 rad) each swing returns close to the
// unstable equilibrium, where errors grow like exp(4.6 t / s), and any two integrators part by 1e-8 within 10 s
// (CVODE at 1e-12 against 1e-14: 7e-9), whatever the formulation.
void compare(const Case& c, bool forced, double* position_error, double* force_error)
{
  MapSource source(c.parameters, c.options);
  const Formulations models = makeFormulations(c.system, source);
  Simulation minimal(models, Formulation::kMinimal, IntegratorOptions{}, c.initial);
  Simulation constrained(models, Formulation::kConstrained, ida(), c.initial);
  *position_error = 0.0;
  *force_error = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    const double t = 0.01 * i;
    if (forced && (i == 200 || i == 600))
    {
      const Eigen::VectorXd u = i == 200 ? c.force : Eigen::VectorXd::Zero(c.force.size());
      minimal.setInput(Input{u, Eigen::VectorXd()});
      constrained.setInput(Input{u, Eigen::VectorXd()});
    }
    minimal.advanceTo(t);
    constrained.advanceTo(t);
    *position_error =
        std::max(*position_error, (minimal.state().position - constrained.state().position).lpNorm<Eigen::Infinity>());
    const ConstrainedAcceleration a = minimal.constraintForces(), b = constrained.constraintForces();
    ASSERT_EQ(a.forces.size(), b.forces.size());
    if (a.forces.size() > 0)
    {
      // Relative to the largest force (the rail carries 10.8 N): the forces follow the velocities, which carry each
      // integrator's error.
      const double scale = std::max(1.0, a.forces.lpNorm<Eigen::Infinity>());
      *force_error = std::max(*force_error, (a.forces - b.forces).lpNorm<Eigen::Infinity>() / scale);
    }
  }
}

TEST(ConstrainedFormulation, DescribesTheSameSystemWithEveryConstraintKept)
{
  DefaultParameters defaults;
  const std::map<std::string, std::vector<std::string>> expected{
      {"cart_pendulum", {"rail", "rod"}},
      {"spring_pendulum", {}},
      {"atwood_machine", {"mass1_plumb", "mass2_plumb", "rope"}}};
  for (const auto& [name, constraints] : expected)
  {
    const Formulations models = makeFormulations(name, defaults);
    const SystemDescription& m = models.minimal->description();
    const SystemDescription& c = models.constrained->description();
    EXPECT_EQ(c.formulation, "constrained");
    EXPECT_EQ(m.formulation, "minimal");
    EXPECT_EQ(c.coordinateCount(), 2 * static_cast<int>(m.particles.size())) << name;
    ASSERT_EQ(models.constrained->constraintCount(), static_cast<int>(constraints.size())) << name;
    for (std::size_t k = 0; k < constraints.size(); ++k)
      EXPECT_EQ(c.constraints[k].name, constraints[k]);
    // The notes' count M = 2N - K_H - K_S is the same in both: K_H = eliminated + kept.
    EXPECT_EQ(m.eliminated_constraints, c.eliminated_constraints + models.constrained->constraintCount()) << name;
    // The default state is the minimal one's, mapped.
    const State s{Eigen::Map<const Eigen::VectorXd>(m.default_position.data(), m.default_position.size()),
                  Eigen::Map<const Eigen::VectorXd>(m.default_velocity.data(), m.default_velocity.size())};
    const State mapped = constrainedState(*models.minimal, s);
    for (int j = 0; j < c.coordinateCount(); ++j)
    {
      EXPECT_NEAR(c.default_position[j], mapped.position[j], 1e-15) << name;
      EXPECT_NEAR(c.default_velocity[j], mapped.velocity[j], 1e-15) << name;
    }
  }
}

// The maps between the formulations invert each other, and a mapped state satisfies the constraints to rounding.
TEST(ConstrainedFormulation, StateMapsRoundTrip)
{
  std::mt19937_64 rng(5);
  for (const Case& c : cases())
  {
    MapSource source(c.parameters, c.options);
    const Formulations models = makeFormulations(c.system, source);
    for (int i = 0; i < 50; ++i)
    {
      State s = c.initial;
      for (int j = 0; j < s.position.size(); ++j)
      {
        s.position[j] += uniform(rng, -0.2, 0.2);
        s.velocity[j] += uniform(rng, -1.0, 1.0);
      }
      const State cartesian = constrainedState(*models.minimal, s);
      const int m = models.constrained->constraintCount();
      Eigen::VectorXd f(m);
      Eigen::MatrixXd g(m, cartesian.position.size());
      models.constrained->constraints(cartesian.position.data(), nullptr, f.data(), g.data(), nullptr);
      if (m > 0)
      {
        EXPECT_LE(f.lpNorm<Eigen::Infinity>(), 1e-15) << c.system;
        EXPECT_LE((g * cartesian.velocity).lpNorm<Eigen::Infinity>(), 1e-14) << c.system;
      }
      const Eigen::VectorXd guess = s.position + Eigen::VectorXd::Constant(s.position.size(), 0.05);
      const State back = minimalState(*models.minimal, cartesian, guess);
      EXPECT_LE((back.position - s.position).lpNorm<Eigen::Infinity>(), 1e-13) << c.system;
      EXPECT_LE((back.velocity - s.velocity).lpNorm<Eigen::Infinity>(), 1e-13) << c.system;
    }
  }
  // A Cartesian state off the constraints is refused, not silently projected.
  DefaultParameters defaults;
  const Formulations cart = makeFormulations("cart_pendulum", defaults);
  EXPECT_THROW(minimalState(*cart.minimal, makeState({0.0, 0.1, 0.0, 0.5}, {0, 0, 0, 0}), vector({0.0, 0.0})),
               std::invalid_argument);
}

TEST(ConstrainedFormulation, FollowsTheMinimalMotionAndForcesWithAndWithoutInput)
{
  for (const Case& c : cases())
    for (bool forced : {false, true})
    {
      SCOPED_TRACE(c.system + (forced ? " forced" : " free"));
      double position_error = 0.0, force_error = 0.0;
      try
      {
        compare(c, forced, &position_error, &force_error);
      }
      catch (const std::exception& e)
      {
        ADD_FAILURE() << c.system << (forced ? " forced: " : " free: ") << e.what();
        continue;
      }
      EXPECT_LE(position_error, 1e-8) << c.system << (forced ? " forced" : " free");
      EXPECT_LE(force_error, 1e-8) << c.system << (forced ? " forced" : " free");
      RecordProperty(c.system + (forced ? "_forced" : "_free") + "_position_error", sci(position_error));
      RecordProperty(c.system + (forced ? "_forced" : "_free") + "_force_error", sci(force_error));
    }
}

// Over 100 s the stabilised form keeps the motion on f = 0 and G q' = 0, and conserves what the minimal formulation
// conserves.
TEST(ConstrainedFormulation, ConstraintsHoldAndEnergyAndMomentumAreConservedOver100s)
{
  for (const Case& c : cases())
  {
    SCOPED_TRACE(c.system);
    MapSource source(c.parameters, c.options);
    const Formulations models = makeFormulations(c.system, source);
    const double duration = c.system == "atwood_machine" ? 10.0 : 100.0;  // a mass reaches the pulley after that
    Simulation sim(models, Formulation::kConstrained, ida(), c.initial);
    const double e0 = totalEnergy(sim);
    // p_x = m_Q x_Q' + m_p x_P' of the cart pendulum (default masses 1 and 0.1 kg): no horizontal force acts.
    const auto momentum = [&]
    {
      const Eigen::VectorXd v = sim.integratedState().velocity;
      return 1.0 * v[0] + 0.1 * v[2];
    };
    const double p0 = c.system == "cart_pendulum" ? momentum() : 0.0;
    double worst_f = 0.0, worst_gv = 0.0, worst_e = 0.0, worst_p = 0.0;
    for (int i = 1; i <= std::lround(duration * 10); ++i)
    {
      try
      {
        sim.advanceTo(0.1 * i);
      }
      catch (const std::exception& e)
      {
        ADD_FAILURE() << c.system << ": " << e.what();
        break;
      }
      const ConstrainedAcceleration a = sim.constraintForces();
      if (a.residuals.size() > 0)
      {
        worst_f = std::max(worst_f, a.residuals.lpNorm<Eigen::Infinity>());
        worst_gv = std::max(worst_gv, a.velocity_residuals.lpNorm<Eigen::Infinity>());
      }
      // The work-energy balance E - E0 = W: conservation, or the spring's work when it is an applied force.
      worst_e = std::max(worst_e, std::abs(totalEnergy(sim) - e0 - sim.inputWork()));
      if (c.system == "cart_pendulum")
        worst_p = std::max(worst_p, std::abs(momentum() - p0));
    }
    EXPECT_LE(worst_f, 1e-10) << c.system;
    EXPECT_LE(worst_gv, 1e-9) << c.system;
    // IDA's BDF at 1e-12 keeps E within 3e-8 of E0 + W over 100 s (CVODE's Adams: 1e-9).
    EXPECT_LE(worst_e, 1e-7 * std::max(1.0, std::abs(e0))) << c.system;
    RecordProperty(c.system + "_energy_error", sci(worst_e));
    EXPECT_LE(worst_p, 1e-10) << c.system;  // zero for the others
    RecordProperty(c.system + "_constraint_residual", sci(worst_f));
    RecordProperty(c.system + "_velocity_residual", sci(worst_gv));
  }
}

// Atwood's machine: T = 2 m1 m2 g / (m1 + m2) with no input; under a constant downward force F on mass 1, mass 2
// rises with a = ((m1 - m2) g + F) / (m1 + m2) and T = m2 (g + a). The plumb lines carry nothing.
TEST(ConstrainedFormulation, AtwoodRopeTension)
{
  const double m1 = 1.05, m2 = 1.0, g = 9.81;
  DefaultParameters defaults;
  const Formulations models = makeFormulations("atwood_machine", defaults);
  for (const Formulation which : {Formulation::kMinimal, Formulation::kConstrained})
    for (const double force : {0.0, 2.5})
    {
      Simulation sim(models, which, which == Formulation::kConstrained ? ida() : IntegratorOptions{},
                     makeState({1.5}, {-0.8}));
      sim.setInput(Input{vector({force}), Eigen::VectorXd()});
      const double a = ((m1 - m2) * g + force) / (m1 + m2);
      const double tension = force == 0.0 ? 2 * m1 * m2 * g / (m1 + m2) : m2 * (g + a);
      for (double t : {0.0, 0.5, 1.0})
      {
        sim.advanceTo(t);
        const ConstrainedAcceleration c = sim.constraintForces();
        ASSERT_EQ(c.forces.size(), 3);
        EXPECT_NEAR(c.forces[2], tension, 1e-10 * tension) << toString(which) << " F = " << force;
        EXPECT_NEAR(c.forces[0], 0.0, 1e-12);
        EXPECT_NEAR(c.forces[1], 0.0, 1e-12);
        // The rope's multiplier: f = -y1 - y2 - l, so G^T lambda on mass 1 is -lambda e_y: lambda = -T.
        EXPECT_NEAR(c.multipliers[2], -tension, 1e-10 * tension);
      }
    }
}

// The cart pendulum hanging at rest: the rod carries the bob's weight, the rail both.
TEST(ConstrainedFormulation, CartPendulumRodAndRailAtRest)
{
  DefaultParameters defaults;
  const Formulations models = makeFormulations("cart_pendulum", defaults);
  const double m_q = 1.0, m_p = 0.1, g = 9.81;
  for (const Formulation which : {Formulation::kMinimal, Formulation::kConstrained})
  {
    Simulation sim(models, which, which == Formulation::kConstrained ? ida() : IntegratorOptions{},
                   makeState({0.2, M_PI}, {0.0, 0.0}));
    sim.advanceTo(5.0);
    const ConstrainedAcceleration c = sim.constraintForces();
    ASSERT_EQ(c.forces.size(), 2);
    EXPECT_NEAR(c.forces[0], (m_q + m_p) * g, 1e-10) << toString(which);
    EXPECT_NEAR(c.forces[1], m_p * g, 1e-10) << toString(which);
    EXPECT_NEAR(sim.state().position[1], M_PI, 1e-10);
  }
}

// The spring pendulum keeps no constraint: every output works and is empty.
TEST(ConstrainedFormulation, SpringPendulumHasNoMultiplier)
{
  DefaultParameters defaults;
  const Formulations models = makeFormulations("spring_pendulum", defaults);
  Simulation sim(models, Formulation::kConstrained, ida(), makeState({1.0, 0.5}, {0.0, 0.0}));
  sim.advanceTo(1.0);
  const ConstrainedAcceleration c = sim.constraintForces();
  EXPECT_EQ(c.multipliers.size(), 0);
  EXPECT_EQ(c.forces.size(), 0);
  EXPECT_EQ(c.acceleration.size(), 2);
  EXPECT_TRUE(sim.constraints().empty());
}

// Setting and resetting take minimal states in either formulation; an ODE integrator is refused for the DAE.
TEST(ConstrainedFormulation, SetStateResetAndIntegratorChoice)
{
  DefaultParameters defaults;
  const Formulations models = makeFormulations("cart_pendulum", defaults);
  Simulation sim(models, Formulation::kConstrained, ida(), makeState({0.0, 0.1}, {0.0, 0.0}));
  sim.advanceTo(1.0);
  sim.setState(makeState({0.5, 3.0}, {0.1, -0.2}));
  EXPECT_LE((sim.state().position - vector({0.5, 3.0})).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_NEAR(sim.time(), 1.0, 0.0);
  sim.advanceTo(2.0);
  sim.reset(makeState({0.0, 0.1}, {0.0, 0.0}));
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_EQ(sim.inputWork(), 0.0);
  EXPECT_THROW(Simulation(models, Formulation::kConstrained, IntegratorOptions{}, makeState({0.0, 0.1}, {0.0, 0.0})),
               std::invalid_argument);
  EXPECT_THROW(parseFormulation("cartesian"), std::invalid_argument);
}

// Mass 1 reaching the pulley ends the constrained run as it ends the minimal one: an integration failure naming the
// domain, the last good state kept (the node then pauses with that message). The default machine (m_1 > m_2) from
// rest 0.3 m below the pulley, pulled up by 20 N: z = 0 within 0.2 s.
TEST(ConstrainedFormulation, MassReachingThePulleyStopsTheRun)
{
  DefaultParameters defaults;
  const Formulations models = makeFormulations("atwood_machine", defaults);
  for (const IntegratorType type : {IntegratorType::kIda, IntegratorType::kVariational})
  {
    IntegratorOptions options = ida();
    options.type = type;
    Simulation sim(models, Formulation::kConstrained, options, makeState({0.3}, {0.0}));
    sim.setInput(Input{vector({-20.0}), Eigen::VectorXd::Zero(4)});  // F > 0 pulls mass 1 down
    bool failed = false;
    for (int k = 1; k <= 100 && !failed; ++k)
    {
      const State before = sim.state();
      try
      {
        sim.advanceTo(0.01 * k);
      }
      catch (const IntegrationError& e)
      {
        failed = true;
        EXPECT_NE(std::string(e.what()).find("0 <= z <= l"), std::string::npos) << e.what();
        EXPECT_EQ(sim.state().position, before.position) << "the last good state is kept";
        EXPECT_GE(sim.state().position[0], 0.0);
      }
    }
    EXPECT_TRUE(failed) << toString(type) << ": mass 1 was pulled through the pulley without a failure";
  }
}

}  // namespace
