// The integrators themselves: RK4's order, CVODE's methods against each other, restarts at input changes, and
// failures that leave the last good state in place.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/atwood_machine_geometry.h"
#include "lagrangian_sim/built_in_systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::makeState;
using lagrangian_sim::testing::maxDeviation;
using lagrangian_sim::testing::trajectory;

namespace
{
std::shared_ptr<const Model> cartModel()
{
  return compileBuiltIn(CartPendulum<>());
}

IntegratorOptions withType(IntegratorType type, double tol = 1e-12)
{
  IntegratorOptions o;
  o.type = type;
  o.rel_tol = tol;
  o.abs_tol = tol;
  return o;
}

// Classic RK4 is fourth order: the observed order log2(e(h) / e(h/2)) of the global error is 4 (accepted: 4 +- 0.2;
// it approaches 4 from above as h shrinks: 4.3 at h = 0.02 s, 4.18 at 0.01 s).
TEST(Integrators, Rk4IsFourthOrder)
{
  const State s = makeState({0.0, 2.5}, {0.0, 1.0});
  Simulation reference(cartModel(), withType(IntegratorType::kCvodeAdams, 1e-13), s);
  reference.advanceTo(2.0);
  double errors[2];
  const double steps[2] = {0.004, 0.002};
  for (int i = 0; i < 2; ++i)
  {
    IntegratorOptions o = withType(IntegratorType::kRk4);
    o.rk4_step = steps[i];
    Simulation sim(cartModel(), o, s);
    sim.advanceTo(2.0);
    errors[i] = (sim.state().position - reference.state().position).norm();
  }
  const double order = std::log2(errors[0] / errors[1]);
  EXPECT_NEAR(order, 4.0, 0.2) << "errors " << errors[0] << ", " << errors[1];
  EXPECT_GT(errors[1], 1e-11) << "the reference must be much more accurate than the RK4 runs";
}

// Adams, BDF and small-step RK4 agree on a chaotic-looking but short run: 1e-8 rad/m over 5 s.
TEST(Integrators, AllMethodsAgree)
{
  const State s = makeState({0.0, 2.0}, {0.5, -1.0});
  Simulation adams(cartModel(), withType(IntegratorType::kCvodeAdams), s);
  Simulation bdf(cartModel(), withType(IntegratorType::kCvodeBdf), s);
  IntegratorOptions rk = withType(IntegratorType::kRk4);
  rk.rk4_step = 1e-3;
  Simulation rk4(cartModel(), rk, s);
  const auto a = trajectory(adams, 5.0, 0.01);
  EXPECT_LE(maxDeviation(a, trajectory(bdf, 5.0, 0.01)), 1e-8);
  EXPECT_LE(maxDeviation(a, trajectory(rk4, 5.0, 0.01)), 1e-8);
}

// Atwood's machine under a piecewise-constant force has a piecewise-parabolic exact solution. Restarting the
// integrator at each change keeps the error at the tolerance level (1e-10 m); the schedule changes at output times.
TEST(Integrators, InputChangesRestartTheIntegratorExactly)
{
  AtwoodMachine<> p;
  p.rope_length = 1000.0;
  const auto model = compileBuiltIn(p);
  for (IntegratorType type : {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf, IntegratorType::kRk4})
  {
    Simulation sim(model, withType(type), makeState({1.0}, {0.0}));
    double z = 1.0, v = 0.0, t = 0.0;
    const double forces[] = {4.0, -10.0, 0.0, 25.0, -3.0};
    for (double force : forces)
    {
      sim.setInput(Input{Eigen::Matrix<double, 1, 1>(force), Eigen::VectorXd()});
      const double a = ((p.mass1 - p.mass2) * p.gravity + force) / (p.mass1 + p.mass2);
      for (int i = 1; i <= 73; ++i)  // 0.73 s segments: not a multiple of any internal step
      {
        sim.advanceTo(t + 0.01 * i);
        const double tau = 0.01 * i;
        ASSERT_NEAR(sim.state().position[0], z + v * tau + 0.5 * a * tau * tau, 1e-10) << toString(type);
      }
      z += v * 0.73 + 0.5 * a * 0.73 * 0.73;
      v += a * 0.73;
      t += 0.73;
    }
  }
}

// Re-sending the same input before every output step costs no restart: bit-identical to holding it.
TEST(Integrators, UnchangedInputDoesNotRestart)
{
  const State s = makeState({0.0, 2.5}, {0.0, 0.0});
  const Input u{Eigen::Matrix<double, 1, 1>(1.0), Eigen::VectorXd()};
  Simulation held(cartModel(), IntegratorOptions{}, s);
  Simulation resent(cartModel(), IntegratorOptions{}, s);
  held.setInput(u);
  for (int i = 1; i <= 200; ++i)
  {
    resent.setInput(u);
    resent.advanceTo(0.01 * i);
    held.advanceTo(0.01 * i);
  }
  EXPECT_EQ(held.state().position, resent.state().position);
  EXPECT_EQ(held.rhsEvaluations(), resent.rhsEvaluations());
}

// A force so large that CVODE cannot meet its tolerance within max_steps: IntegrationError with the solver's
// message, the last good state kept, and the simulation usable again after a reset.
TEST(Integrators, FailureKeepsTheLastGoodStateAndRecovers)
{
  IntegratorOptions o;
  o.max_steps = 50;
  Simulation sim(cartModel(), o, makeState({0.0, 3.0}, {0.0, 0.0}));
  sim.advanceTo(0.1);
  const State good = sim.state();
  sim.setInput(Input{Eigen::Matrix<double, 1, 1>(1e12), Eigen::VectorXd()});
  try
  {
    sim.advanceTo(10.0);
    FAIL() << "expected IntegrationError";
  }
  catch (const IntegrationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << e.what();
  }
  EXPECT_EQ(sim.time(), 0.1);
  EXPECT_EQ(sim.state().position, good.position);
  sim.reset(makeState({0.0, 3.0}, {0.0, 0.0}));
  EXPECT_EQ(sim.time(), 0.0);
  EXPECT_EQ(sim.input().applied[0], 0.0) << "reset clears the input";
  for (int i = 1; i <= 100; ++i)
    sim.advanceTo(0.01 * i);
  EXPECT_TRUE(sim.state().position.allFinite());
  EXPECT_EQ(sim.inputWork(), 0.0);
}

// Leaving the coordinates' domain is reported, not integrated through: purely radial motion of the spring pendulum
// with zero rest length and no gravity reaches r = 0 at t = atan(w r0 / v0) / w ~ 0.11 s, a point where no
// evaluation is singular (theta' = 0), so only the domain check can catch it. The last good state (r > 0) stays.
TEST(Integrators, LeavingTheDomainIsReported)
{
  SpringPendulum<> p;
  p.gravity = 0.0;
  const auto model = compileBuiltIn(p);
  Simulation sim(model, IntegratorOptions{}, makeState({0.5, 0.0}, {-5.0, 0.0}));
  double t = 0.0;
  try
  {
    for (int i = 1; i <= 100; ++i)
    {
      sim.advanceTo(0.01 * i);
      t = sim.time();
    }
    FAIL() << "expected IntegrationError";
  }
  catch (const IntegrationError& e)
  {
    EXPECT_NE(std::string(e.what()).find("r > 0"), std::string::npos) << e.what();
  }
  const double w = std::sqrt(p.stiffness / p.mass);
  EXPECT_NEAR(t, std::floor(100 * std::atan(w * 0.5 / 5.0) / w) / 100, 1e-12);
  EXPECT_GT(sim.state().position[0], 0.0);
  EXPECT_EQ(sim.time(), t);
}

}  // namespace
