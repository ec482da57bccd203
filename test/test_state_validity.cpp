// Where the equations of motion are defined, judged on the equations themselves (Model::stateViolation): the mass
// matrix must be finite and solvable to kSolveDigits digits, T, U, L, h and q'' finite. A state that fails is refused
// where it enters (checkState, Simulation::setState) and a step that reaches one is refused; an input that makes the
// right-hand side overflow is named in the integrator's error.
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
using lagrangian_sim::testing::makeState;

namespace
{
const std::vector<CoordinateInfo> kNames = {{"a", "", ""}, {"b", "", ""}, {"c", "", ""}};

// massMatrixViolation of a row-major matrix of N rows, for the tables below.
template <int N>
std::string violation(const std::vector<double>& m)
{
  return massMatrixViolation(m.data(), N, kNames, 6);
}

template <class F>
std::string refusal(F&& f)
{
  try
  {
    f();
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return {};
}

TEST(MassMatrixViolation, DiagonalMatricesAreSolvedExactlyHoweverTheirScales)
{
  // diag(m, m r^2) for r = 1e-150: cond(M) = 1e300, but the scaled matrix is the identity.
  EXPECT_EQ(violation<2>({1.0, 0.0, 0.0, 1e-300}), "");
  EXPECT_EQ(violation<1>({1e-300}), "");
}

TEST(MassMatrixViolation, SubnormalZeroAndNonFiniteDiagonalsAreSingular)
{
  EXPECT_NE(violation<2>({1.0, 0.0, 0.0, 0.0}).find("M(b, b) = 0"), std::string::npos);
  EXPECT_NE(violation<2>({1.0, 0.0, 0.0, 1e-320}).find("positive normal"), std::string::npos);
  EXPECT_NE(violation<2>({1.0, 0.0, 0.0, INFINITY}).find("M(b, b) is inf"), std::string::npos);
  EXPECT_NE(violation<1>({-1.0}).find("M(a, a) = -1"), std::string::npos);
}

TEST(MassMatrixViolation, NearlyDependentRowsAreIllConditioned)
{
  // [[1, c], [c, 1]]: cond = (1 + c) / (1 - c). At c = 1 - 1e-8 that is 2e8, and 2e8 eps = 4.4e-8 <= 1e-6: more
  // than 6 digits are left. At c = 1 - 1e-12, cond = 2e12 leaves about 3: refused.
  EXPECT_EQ(violation<2>({1.0, 1.0 - 1e-8, 1.0 - 1e-8, 1.0}), "");
  EXPECT_NE(violation<2>({1.0, 1.0 - 1e-12, 1.0 - 1e-12, 1.0}).find("ill-conditioned"), std::string::npos);
  EXPECT_NE(violation<2>({1.0, 2.0, 2.0, 1.0}).find("not positive definite"), std::string::npos);
  // The general path (N > 2) agrees: a rank-deficient 3x3 and a well-conditioned one.
  EXPECT_NE(violation<3>({1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0}), "");
  EXPECT_EQ(violation<3>({2.0, 0.5, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0, 1e200}), "");
}

TEST(StateValidity, SpringPendulumNearThePivot)
{
  const auto spring = compileBuiltIn(SpringPendulum<>{});
  // r^2 underflows to 0 (1e-170) or the pivot is subnormal (5e-324, 1e-160): refused, naming the mass matrix.
  for (double r : {1e-170, 5e-324, 1e-160})
  {
    const std::string why = refusal([&] { spring->checkState(makeState({r, 0.5}, {0, 0})); });
    EXPECT_NE(why.find("mass matrix"), std::string::npos) << "r = " << r << ": '" << why << "'";
  }
  // r = 1e-150: M = diag(1, 1e-300) is exact to solve, so the state is accepted and q'' is finite (about 1e150).
  EXPECT_EQ(refusal([&] { spring->checkState(makeState({1e-150, 0.5}, {0, 0})); }), "");
  const Dynamics d = spring->dynamics(makeState({1e-150, 0.5}, {0, 0}), 0.0, spring->zeroInput());
  EXPECT_TRUE(d.acceleration.allFinite());
  // Far out, r^2 overflows.
  EXPECT_NE(refusal(
                [&] {
                  spring->checkState(makeState({1e200, 0.5}, {0, 0}));
                })
                .find("M(theta, theta) is inf"),
            std::string::npos);
  // A finite velocity whose kinetic energy is not.
  EXPECT_NE(refusal(
                [&] {
                  spring->checkState(makeState({1.0, 0.5}, {1e200, 0}));
                })
                .find("kinetic energy T"),
            std::string::npos);
  EXPECT_NE(refusal(
                [&] {
                  spring->checkState(makeState({1.0, 0.5}, {0, 1e200}));
                })
                .find("kinetic energy T"),
            std::string::npos);
}

TEST(StateValidity, CartPendulumWithANearlyMasslessCart)
{
  // M = [[m_p + m_Q, m_p l cos], [m_p l cos, m_p l^2]]: scaled off-diagonal c^2 = m_p cos^2 / (m_p + m_Q). With
  // m_Q = 1e-14 m_p the upright pole (cos = 1) leaves about 2 digits; with the pole horizontal c = 0.
  CartPendulum<> system;
  system.bob_mass = 1.0;
  system.cart_mass = 1e-14;
  const auto cart = compileBuiltIn(system);
  EXPECT_NE(refusal(
                [&] {
                  cart->checkState(makeState({0.0, 0.0}, {0, 0}));
                })
                .find("ill-conditioned"),
            std::string::npos);
  EXPECT_EQ(refusal([&] { cart->checkState(makeState({0.0, M_PI / 2}, {0, 0})); }), "");
  // The default cart is fine everywhere.
  const auto normal = compileBuiltIn(CartPendulum<>{});
  for (double theta = -4.0; theta < 4.0; theta += 0.01)
    EXPECT_EQ(refusal([&] { normal->checkState(makeState({0.3, theta}, {1.0, -2.0})); }), "") << theta;
}

TEST(StateValidity, RefusedStatesLeaveTheSimulationUntouched)
{
  const auto spring = compileBuiltIn(SpringPendulum<>{});
  Simulation sim(spring, IntegratorOptions{}, makeState({1.0, 0.5}, {0.1, 0.0}));
  sim.advanceTo(0.25);
  const State before = sim.state();
  EXPECT_THROW(sim.setState(makeState({1e-170, 0.5}, {0, 0})), std::invalid_argument);
  EXPECT_THROW(sim.setState(makeState({1.0, 0.5}, {1e200, 0})), std::invalid_argument);
  EXPECT_EQ(sim.state().position, before.position);
  EXPECT_EQ(sim.state().velocity, before.velocity);
  EXPECT_EQ(sim.time(), 0.25);
  sim.advanceTo(0.5);  // and it goes on
  EXPECT_TRUE(sim.state().position.allFinite());

  // A state is judged under the inputs held: F_x = 1e305 N gives a finite Q at r = 1 m, but Q_theta = r F cos(theta)
  // overflows at r = 1e5 m.
  sim.setInput(Input{Eigen::Vector2d(1e305, 0.0), Eigen::VectorXd()});
  const State held = sim.state();
  const std::string why = refusal([&] { sim.setState(makeState({1e5, 0.5}, {0, 0})); });
  EXPECT_NE(why.find("under the inputs held"), std::string::npos) << why;
  EXPECT_NE(why.find("Q_theta is inf"), std::string::npos) << why;
  EXPECT_EQ(sim.state().position, held.position);
}

// 1e308 N is finite, but it overflows: q'' at the state where it is applied (refused by setInput), or the right-hand
// side as the state moves on (an integration error). Either way the error names the input, and the state stays at
// the last good one. With the pendulum upright q'' is finite at the start (x'' ~ 1e308 / 1.1), so each integrator
// meets it; tilted, setInput does.
TEST(StateValidity, AnOverflowingInputIsNamedByEveryIntegrator)
{
  for (double theta : {0.0, 0.1})
    for (IntegratorType type : {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf, IntegratorType::kRk4})
    {
      const auto cart = compileBuiltIn(CartPendulum<>{});
      IntegratorOptions options;
      options.type = type;
      Simulation sim(cart, options, makeState({0.0, theta}, {0.0, 0.0}));
      std::string message;
      try
      {
        sim.setInput(Input{Eigen::VectorXd::Constant(1, 1e308), Eigen::VectorXd()});
        sim.advanceTo(0.01);
      }
      catch (const std::exception& e)
      {
        message = e.what();
      }
      EXPECT_NE(message.find("F = 1e+308 N"), std::string::npos)
          << toString(type) << " at theta = " << theta << ": '" << message << "'";
      EXPECT_EQ(message.find("too far back"), std::string::npos) << toString(type) << ": '" << message << "'";
      EXPECT_EQ(sim.time(), 0.0);
      EXPECT_TRUE(sim.state().position.allFinite());
    }
}

}  // namespace
