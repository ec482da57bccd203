// Equilibria and their stability against closed forms: the cart pendulum hanging (a minimum with the cart's x
// neutral) and upright (a maximum), the spring pendulum at rest (r = r_0 + m g / k) and tilted by a sideways force
// (tan(theta) = F_x / (m g)), in both spring formulations, and Atwood's machine, which has no equilibrium with unequal
// masses and a line of them (degenerate) under the balancing force. Positions to 1e-12, stiffnesses to 1e-10.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lagrangian_sim/analyses/equilibrium.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::vector;

namespace
{
TEST(Equilibrium, CartPendulumHangingIsAStableMinimumWithTheCartNeutral)
{
  const CartPendulum<> p;
  const auto compiled = compileBuiltIn(p);
  const Model& model = *compiled;
  const Equilibrium e = findEquilibrium(model, vector({0.7, 2.5}), model.zeroInput());
  ASSERT_TRUE(e.found) << e.message;
  EXPECT_NEAR(e.position[0], 0.7, 1e-12) << "x is neutral: Newton leaves it where it was";
  EXPECT_NEAR(e.position[1], M_PI, 1e-12);
  EXPECT_NEAR(e.potential, -p.bob_mass * p.gravity * p.length, 1e-12);
  EXPECT_EQ(e.kind, StationaryKind::kMinimum);
  EXPECT_EQ(e.neutral_directions, 1);
  EXPECT_TRUE(e.stable());
  // K = d2U/dtheta2 = -m_p g l cos(theta) = m_p g l at theta = pi, and 0 along x.
  ASSERT_EQ(e.stiffness_eigenvalues.size(), 2);
  EXPECT_NEAR(e.stiffness_eigenvalues[0], 0.0, 1e-10);
  EXPECT_NEAR(e.stiffness_eigenvalues[1], p.bob_mass * p.gravity * p.length, 1e-10);
}

TEST(Equilibrium, CartPendulumUprightIsAMaximum)
{
  const CartPendulum<> p;
  const auto compiled = compileBuiltIn(p);
  const Model& model = *compiled;
  const Equilibrium e = findEquilibrium(model, vector({0.0, 0.3}), model.zeroInput());
  ASSERT_TRUE(e.found) << e.message;
  EXPECT_NEAR(e.position[1], 0.0, 1e-12);
  EXPECT_EQ(e.kind, StationaryKind::kMaximum);
  EXPECT_EQ(e.neutral_directions, 1);
  EXPECT_FALSE(e.stable());
  EXPECT_NEAR(e.stiffness_eigenvalues[0], -p.bob_mass * p.gravity * p.length, 1e-10);
}

TEST(Equilibrium, SpringPendulumRestsStretchedAndTiltsUnderASideForce)
{
  for (const SpringModel spring : {SpringModel::kPotential, SpringModel::kAppliedForce})
  {
    SpringPendulum<> p;
    p.rest_length = 0.3;
    p.spring_model = spring;
    const auto compiled = compileBuiltIn(p);
    const Model& model = *compiled;
    const double mg = p.mass * p.gravity;
    const Equilibrium rest = findEquilibrium(model, vector({0.8, 0.3}), model.zeroInput());
    ASSERT_TRUE(rest.found) << rest.message;
    EXPECT_NEAR(rest.position[0], p.rest_length + mg / p.stiffness, 1e-12);
    EXPECT_NEAR(rest.position[1], 0.0, 1e-12);
    EXPECT_TRUE(rest.stable()) << rest.message;
    EXPECT_EQ(rest.neutral_directions, 0);
    // Stiffness k along r, m g r along theta (the pendulum's restoring torque per radian).
    EXPECT_NEAR(rest.stiffness_eigenvalues.maxCoeff(), std::max(p.stiffness, mg * rest.position[0]), 1e-10);
    EXPECT_NEAR(rest.stiffness_eigenvalues.minCoeff(), std::min(p.stiffness, mg * rest.position[0]), 1e-10);

    const double fx = 2.0;
    const Input side{vector({fx, 0.0}), Eigen::VectorXd()};
    const Equilibrium tilted = findEquilibrium(model, vector({0.8, 0.0}), side);
    ASSERT_TRUE(tilted.found) << tilted.message;
    EXPECT_NEAR(std::tan(tilted.position[1]), fx / mg, 1e-12);
    EXPECT_NEAR(tilted.position[0], p.rest_length + std::hypot(fx, mg) / p.stiffness, 1e-12);
    EXPECT_TRUE(tilted.stable());
  }
}

TEST(Equilibrium, AtwoodsMachineHasNoneWithUnequalMassesAndALineOfThemWhenBalanced)
{
  const AtwoodMachine<> p;  // m_1 = 1.05 kg, m_2 = 1 kg
  const auto compiled = compileBuiltIn(p);
  const Model& model = *compiled;
  const Equilibrium none = findEquilibrium(model, vector({1.5}), model.zeroInput());
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.message.find("no equilibrium"), std::string::npos) << none.message;
  // q'' = (m_1 - m_2) g / (m_1 + m_2) everywhere: the residual reached is that acceleration.
  EXPECT_NEAR(none.residual, (p.mass1 - p.mass2) * p.gravity / (p.mass1 + p.mass2), 1e-12);

  // A downward force (m_2 - m_1) g on mass 1 balances it: every z is an equilibrium.
  const Input balance{vector({(p.mass2 - p.mass1) * p.gravity}), Eigen::VectorXd()};
  const Equilibrium line = findEquilibrium(model, vector({1.5}), balance);
  ASSERT_TRUE(line.found) << line.message;
  EXPECT_NEAR(line.position[0], 1.5, 1e-12);
  EXPECT_EQ(line.kind, StationaryKind::kDegenerate);
  EXPECT_EQ(line.neutral_directions, 1);
  EXPECT_FALSE(line.stable());
}

TEST(Equilibrium, BadGuessesAreRefused)
{
  const auto spring_model = compileBuiltIn(SpringPendulum<>());
  const Model& spring = *spring_model;
  EXPECT_THROW(findEquilibrium(spring, vector({1.0}), spring.zeroInput()), std::invalid_argument);
  EXPECT_THROW(findEquilibrium(spring, vector({-1.0, 0.0}), spring.zeroInput()), std::invalid_argument);
  EXPECT_THROW(findEquilibrium(spring, vector({1.0, 0.0}), Input{vector({1.0}), Eigen::VectorXd()}),
               std::invalid_argument);
}

// A refusal names the inputs: a guess where q'' overflows under them (Q_theta = r F . e_theta with F = (1.5e308,
// 1.5e308) N, though the state is good without them), and no equilibrium under a force.
TEST(Equilibrium, RefusalsNameTheInputs)
{
  const auto spring_model = compileBuiltIn(SpringPendulum<>());
  const Model& spring = *spring_model;
  try
  {
    findEquilibrium(spring, vector({1.0, 0.3}), Input{vector({1.5e308, 1.5e308}), Eigen::VectorXd()});
    ADD_FAILURE() << "a guess where q'' is not finite under the input was taken";
  }
  catch (const std::invalid_argument& err)
  {
    EXPECT_NE(std::string(err.what()).find("under the inputs F_x = 1.5e+308 N, F_y = 1.5e+308 N"), std::string::npos)
        << err.what();
  }
  const auto atwood_model = compileBuiltIn(AtwoodMachine<>());
  const Model& atwood = *atwood_model;
  const Equilibrium none = findEquilibrium(atwood, vector({1.0}), Input{vector({3.0}), Eigen::VectorXd()});
  EXPECT_FALSE(none.found);
  EXPECT_NE(none.message.find("under the inputs F = 3 N"), std::string::npos) << none.message;
}

}  // namespace
