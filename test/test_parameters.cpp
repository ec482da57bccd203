// Every bad parameter, state, input and option is refused with std::invalid_argument whose message names it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/atwood_machine_geometry.h"
#include "lagrangian_sim/built_in_systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::expectInvalid;
using lagrangian_sim::testing::makeState;

namespace
{
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

TEST(Parameters, SpringModelNames)
{
  EXPECT_EQ(parseSpringModel("potential"), SpringModel::kPotential);
  EXPECT_EQ(parseSpringModel("applied_force"), SpringModel::kAppliedForce);
  expectInvalid([] { parseSpringModel("hooke"); }, {"spring_model", "hooke"});
}

TEST(Parameters, BadStatesAreRefused)
{
  const auto spring = compileBuiltIn(SpringPendulum<>());
  expectInvalid([&] { spring->checkState(makeState({0.0, 0.1}, {0, 0})); }, {"r = 0", "r > 0"});
  expectInvalid([&] { spring->checkState(makeState({-0.5, 0.1}, {0, 0})); }, {"r = -0.5"});
  expectInvalid([&] { spring->checkState(makeState({1.0}, {0, 0})); }, {"position", "1 entries", "expected 2"});
  expectInvalid([&] { spring->checkState(makeState({1.0, 0.0}, {0})); }, {"velocity", "expected 2"});
  expectInvalid([&] { spring->checkState(makeState({1.0, kNan}, {0, 0})); }, {"position", "theta", "nan"});
  expectInvalid([&] { spring->checkState(makeState({1.0, 0.0}, {kInf, 0})); }, {"velocity", "'r'", "inf"});
  expectInvalid([&] { Simulation(spring, IntegratorOptions{}, makeState({-1.0, 0.0}, {0, 0})); }, {"r = -1"});

  Simulation sim(spring, IntegratorOptions{}, makeState({1.0, 0.2}, {0.0, 0.0}));
  sim.advanceTo(0.5);
  const State before = sim.state();
  expectInvalid([&] { sim.setState(makeState({-1.0, 0.0}, {0, 0})); }, {"r = -1"});
  expectInvalid([&] { sim.reset(makeState({1.0, 0.0, 3.0}, {0, 0})); }, {"position", "3 entries"});
  EXPECT_EQ(sim.state().position, before.position) << "a refused state leaves the state untouched";
  EXPECT_EQ(sim.time(), 0.5);
}

TEST(Parameters, BadInputsAreRefusedAndTheOldInputStays)
{
  const auto cart = compileBuiltIn(CartPendulum<>());
  Simulation sim(cart, IntegratorOptions{}, makeState({0.0, 3.0}, {0.0, 0.0}));
  sim.setInput(Input{Eigen::Matrix<double, 1, 1>(2.0), Eigen::VectorXd()});
  expectInvalid(
      [&] {
        sim.setInput(Input{Eigen::Matrix<double, 1, 1>(kNan), Eigen::VectorXd()});
      },
      {"applied force input", "'F'", "nan"});
  expectInvalid(
      [&] {
        sim.setInput(Input{Eigen::Vector2d(1, 2), Eigen::VectorXd()});
      },
      {"applied force input", "2 entries", "expected 1"});
  expectInvalid(
      [&] {
        sim.setInput(Input{Eigen::Matrix<double, 1, 1>(1.0), Eigen::Vector3d(1, 2, 3)});
      },
      {"generalized force", "3 entries", "expected 2"});
  expectInvalid(
      [&] {
        sim.setInput(Input{Eigen::Matrix<double, 1, 1>(1.0), Eigen::Vector2d(0, kInf)});
      },
      {"generalized force", "Q_theta", "inf"});
  EXPECT_EQ(sim.input().applied[0], 2.0);
}

TEST(Parameters, BadIntegratorOptionsAreRefused)
{
  expectInvalid([] { parseIntegratorType("euler"); }, {"integrator", "euler", "cvode_adams"});
  const auto cart = compileBuiltIn(CartPendulum<>());
  const State s = makeState({0.0, 3.0}, {0.0, 0.0});
  IntegratorOptions o;
  o.rel_tol = -1.0;
  expectInvalid([&] { Simulation(cart, o, s); }, {"rel_tol", "-1"});
  o = IntegratorOptions{};
  o.abs_tol = kNan;
  expectInvalid([&] { Simulation(cart, o, s); }, {"abs_tol"});
  o = IntegratorOptions{};
  o.type = IntegratorType::kRk4;
  o.rk4_step = 0.0;
  expectInvalid([&] { Simulation(cart, o, s); }, {"rk4_step"});
  expectInvalid(
      [&]
      {
        Simulation sim(cart, IntegratorOptions{}, s);
        sim.advanceTo(-1.0);
      },
      {"before the current"});
}

}  // namespace
