// Simulation::reconfigure, the core of a node's live parameter changes: going on with new parameters is exactly a
// simulation restarted at that instant with them (bit for bit, in every integrator and both formulations), the jump
// it makes in E is accounted for (E(t) - E(0) = W + reconfiguration work, to the integrator's tolerance), and a
// change the current state or the held input does not survive is refused with nothing changed.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::makeState;

namespace
{
Formulations formulationsWith(const std::string& system, std::map<std::string, std::string> values)
{
  TextParameters source(std::move(values));
  return makeFormulations(system, source);
}

IntegratorOptions optionsOf(IntegratorType type)
{
  IntegratorOptions o;
  o.type = type;
  return o;
}

struct Case
{
  const char* name;
  Formulation formulation;
  IntegratorType integrator;
};

class ReconfigureEveryIntegrator : public ::testing::TestWithParam<Case>
{
};

// The cart pendulum's bob made heavier at t = 1 s: the motion from there equals, to the last bit, a Simulation built
// at t = 1 s from the state there with the new mass; E jumps by exactly T(new) + U(new) - T(old) - U(old).
TEST_P(ReconfigureEveryIntegrator, EqualsASimulationRestartedThere)
{
  const Case c = GetParam();
  const Formulations before = formulationsWith("cart_pendulum", {});
  const Formulations after = formulationsWith("cart_pendulum", {{"bob_mass", "0.2"}, {"length", "0.7"}});
  const State initial = makeState({0.1, 2.5}, {0.3, -0.4});
  const IntegratorOptions options = optionsOf(c.integrator);
  const double dt = 0.01;
  Simulation sim(before, c.formulation, options, initial);
  for (int k = 1; k <= 100; ++k)
    sim.advanceTo(k * dt);
  const State at = sim.state();
  const double t = sim.time();
  const Dynamics old_dynamics = sim.dynamics();
  const double work = sim.inputWork(), action = sim.action();

  sim.reconfigure(after, options);
  EXPECT_EQ(sim.time(), t);
  EXPECT_EQ(sim.state().position, at.position);
  EXPECT_EQ(sim.state().velocity, at.velocity);
  EXPECT_EQ(sim.inputWork(), work);
  EXPECT_EQ(sim.action(), action);
  const Dynamics new_dynamics = sim.dynamics();
  EXPECT_EQ(sim.reconfigurationWork(), (new_dynamics.kinetic_energy + new_dynamics.potential_energy) -
                                           (old_dynamics.kinetic_energy + old_dynamics.potential_energy));
  EXPECT_NE(sim.reconfigurationWork(), 0.0);

  Simulation restarted(after, c.formulation, options, at, t);
  for (int k = 101; k <= 300; ++k)
  {
    sim.advanceTo(k * dt);
    restarted.advanceTo(k * dt);
    ASSERT_EQ(sim.state().position, restarted.state().position) << "t = " << k * dt;
    ASSERT_EQ(sim.state().velocity, restarted.state().velocity) << "t = " << k * dt;
  }
}

INSTANTIATE_TEST_SUITE_P(Simulation, ReconfigureEveryIntegrator,
                         ::testing::Values(Case{"cvode_adams", Formulation::kMinimal, IntegratorType::kCvodeAdams},
                                           Case{"cvode_bdf", Formulation::kMinimal, IntegratorType::kCvodeBdf},
                                           Case{"rk4", Formulation::kMinimal, IntegratorType::kRk4},
                                           Case{"variational", Formulation::kMinimal, IntegratorType::kVariational},
                                           Case{"ida_constrained", Formulation::kConstrained, IntegratorType::kIda},
                                           Case{"variational_constrained", Formulation::kConstrained,
                                                IntegratorType::kVariational}),
                         [](const auto& info) { return std::string(info.param.name); });

// The work ledger over several changes and a driving force: E(t) - E(0) = W(t) + the reconfiguration work, to 1e-8 J
// (CVODE at rel_tol 1e-12); a reset clears it.
TEST(Reconfigure, EnergyLedgerAccountsForEveryChange)
{
  IntegratorOptions options;
  options.rel_tol = 1e-12;
  options.abs_tol = 1e-14;
  Simulation sim(formulationsWith("spring_pendulum", {}), Formulation::kMinimal, options,
                 makeState({0.8, 0.5}, {0.0, 0.3}));
  const Dynamics start = sim.dynamics();
  const double e0 = start.kinetic_energy + start.potential_energy;
  sim.setInput(Input{Eigen::Vector2d(0.3, -0.1), Eigen::Vector2d::Zero()});
  const char* const masses[] = {"0.5", "2.0", "1.3"};
  const char* const stiffnesses[] = {"30", "45", "12"};
  for (int change = 0; change < 3; ++change)
  {
    for (int k = 1; k <= 100; ++k)
      sim.advanceTo(sim.time() + 0.01);
    sim.reconfigure(formulationsWith("spring_pendulum", {{"mass", masses[change]}, {"stiffness", stiffnesses[change]}}),
                    options);
  }
  for (int k = 1; k <= 100; ++k)
    sim.advanceTo(sim.time() + 0.01);
  const Dynamics end = sim.dynamics();
  const double e = end.kinetic_energy + end.potential_energy;
  EXPECT_NEAR(e - e0, sim.inputWork() + sim.reconfigurationWork(), 1e-8);
  EXPECT_GT(std::abs(sim.reconfigurationWork()), 0.1);
  sim.reset(makeState({0.8, 0.5}, {0.0, 0.3}));
  EXPECT_EQ(sim.reconfigurationWork(), 0.0);
}

// Atwood's machine with z = 1.2 m of rope on one side: a rope of 1 m cannot hold that state. Refused, with the
// reason, and the simulation goes on exactly as before.
TEST(Reconfigure, RefusesAStateTheNewParametersDoNotAllowAndChangesNothing)
{
  const Formulations models = formulationsWith("atwood_machine", {{"rope_length", "2.0"}});
  const State initial = makeState({1.2}, {0.1});
  Simulation sim(models, Formulation::kMinimal, IntegratorOptions{}, initial);
  Simulation untouched(models, Formulation::kMinimal, IntegratorOptions{}, initial);
  sim.advanceTo(0.1);
  untouched.advanceTo(0.1);
  try
  {
    sim.reconfigure(formulationsWith("atwood_machine", {{"rope_length", "1.0"}}), IntegratorOptions{});
    ADD_FAILURE() << "a rope shorter than z was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("0 <= z <= l"), std::string::npos) << e.what();
  }
  IntegratorOptions bad;
  bad.rel_tol = -1.0;
  EXPECT_THROW(sim.reconfigure(models, bad), std::invalid_argument);
  EXPECT_EQ(sim.model().description().parameters.front().value,
            untouched.model().description().parameters.front().value);
  EXPECT_EQ(sim.reconfigurationWork(), 0.0);
  sim.advanceTo(0.5);
  untouched.advanceTo(0.5);
  EXPECT_EQ(sim.state().position, untouched.state().position);
  EXPECT_EQ(sim.state().velocity, untouched.state().velocity);
}

// A changed integrator and tolerance at run time: the same as starting there with them.
TEST(Reconfigure, ChangesTheIntegratorAndTolerance)
{
  const Formulations models = formulationsWith("spring_pendulum", {});
  Simulation sim(models, Formulation::kMinimal, IntegratorOptions{}, makeState({0.9, 0.2}, {0.1, 0.0}));
  sim.advanceTo(0.5);
  IntegratorOptions bdf = optionsOf(IntegratorType::kCvodeBdf);
  bdf.rel_tol = 1e-8;
  const State at = sim.state();
  sim.reconfigure(models, bdf);
  EXPECT_EQ(sim.options().type, IntegratorType::kCvodeBdf);
  EXPECT_EQ(sim.options().rel_tol, 1e-8);
  Simulation restarted(models, Formulation::kMinimal, bdf, at, 0.5);
  sim.advanceTo(1.5);
  restarted.advanceTo(1.5);
  EXPECT_EQ(sim.state().position, restarted.state().position);
  EXPECT_EQ(sim.reconfigurationWork(), 0.0);
}

}  // namespace
