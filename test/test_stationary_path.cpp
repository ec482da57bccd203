// Hamilton's principle as a boundary-value problem (stationary_path.h): the stationary path between two
// configurations is the one the variational integrator produces from the velocity it reports, and a simulation
// started with that velocity reaches the end configuration within the discretisation error; a boundary-value problem
// with two stationary paths gives both from two guesses; the second variation counts one negative eigenvalue past the
// first conjugate point (Jacobi) and none before it; bad inputs are refused by name and non-convergence reported.
#include <cmath>

#include <gtest/gtest.h>

#include "lagrangian_sim/analyses/stationary_path.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::shared_ptr<const Model> model(const std::string& name)
{
  DefaultParameters defaults;
  return makeModel(name, defaults);
}

IntegratorOptions variational(double step)
{
  IntegratorOptions o;
  o.type = IntegratorType::kVariational;
  o.variational_step = step;
  return o;
}

struct Case
{
  std::string system;
  State initial;
  double T;
};

// From (q0, v0) over T the variational integrator gives q1; the stationary path from q0 to q1 must give v0 back and
// the same discrete path, and CVODE from (q0, v0) must reach q1 to the method's O(h^2).
TEST(StationaryPath, IsTheIntegratorsPathAndItsVelocityReachesTheEnd)
{
  const std::vector<Case> cases{{"cart_pendulum", makeState({0.0, 2.5}, {0.3, 1.0}), 1.0},
                                {"spring_pendulum", makeState({1.0, 0.5}, {0.2, 0.0}), 1.0},
                                {"atwood_machine", makeState({1.5}, {-0.8}), 2.0}};
  for (const Case& c : cases)
  {
    const auto m = model(c.system);
    const int steps = 1000;
    const double h = c.T / steps;
    Simulation sim(m, variational(h), c.initial);
    std::vector<Eigen::VectorXd> discrete{c.initial.position};
    for (int k = 1; k <= steps; ++k)
    {
      sim.advanceTo(h * k);
      discrete.push_back(sim.state().position);
    }
    StationaryPathOptions options;
    options.steps = steps;
    const StationaryPath p = findStationaryPath(*m, c.initial.position, discrete.back(), c.T, {}, options);
    ASSERT_TRUE(p.converged) << c.system << ": " << p.message;
    EXPECT_LE((p.initial_velocity - c.initial.velocity).lpNorm<Eigen::Infinity>(), 1e-8) << c.system;
    EXPECT_LE((p.final_velocity - sim.state().velocity).lpNorm<Eigen::Infinity>(), 1e-8) << c.system;
    double worst = 0.0;
    for (int k = 0; k <= steps; ++k)
      worst = std::max(worst, (p.path[k] - discrete[k]).lpNorm<Eigen::Infinity>());
    EXPECT_LE(worst, 1e-9) << c.system;
    EXPECT_NEAR(p.action, sim.action(), 1e-9 * std::max(1.0, std::abs(p.action))) << c.system;
    // The velocity fed to an accurate integrator (what set_state does) reaches q1 within the discretisation error.
    Simulation cvode(m, IntegratorOptions{}, State{c.initial.position, p.initial_velocity});
    cvode.advanceTo(c.T);
    EXPECT_LE((cvode.state().position - discrete.back()).lpNorm<Eigen::Infinity>(), 1e-4) << c.system;
  }
}

// Hanging at rest at both ends, one second apart: staying there is stationary (the straight guess finds it; past
// the conjugate point at 0.68 s it is a saddle), and so is a swing out to 2.2 rad and back, found from a guess bent
// that way, which is a minimum (measured: 3.1 rad out and back for T = 2 s).
TEST(StationaryPath, TwoStationaryPathsFromTwoGuesses)
{
  const auto m = model("cart_pendulum");
  const Eigen::VectorXd rest = vector({0.0, M_PI});
  const double T = 1.0;
  StationaryPathOptions options;
  options.steps = 400;
  const StationaryPath still = findStationaryPath(*m, rest, rest, T, {}, options);
  ASSERT_TRUE(still.converged) << still.message;
  std::vector<Eigen::VectorXd> bent;
  for (int k = 0; k <= options.steps; ++k)
    bent.push_back(rest + vector({0.0, 2.0 * std::sin(M_PI * k / options.steps)}));
  const StationaryPath swing = findStationaryPath(*m, rest, rest, T, bent, options);
  ASSERT_TRUE(swing.converged) << swing.message;
  double still_out = 0.0, swing_out = 0.0;
  for (int k = 0; k <= options.steps; ++k)
  {
    still_out = std::max(still_out, std::abs(still.path[k][1] - M_PI));
    swing_out = std::max(swing_out, std::abs(swing.path[k][1] - M_PI));
  }
  EXPECT_LE(still_out, 1e-12);
  EXPECT_GE(swing_out, 2.0);
  EXPECT_GE(std::abs(swing.initial_velocity[1]), 5.0);
  EXPECT_EQ(still.negative_eigenvalues, 1);
  EXPECT_EQ(swing.negative_eigenvalues, 0);
  // The swing's own initial velocity brings an accurate simulation back to rest position at T.
  Simulation cvode(m, IntegratorOptions{}, State{rest, swing.initial_velocity});
  cvode.advanceTo(T);
  EXPECT_LE((cvode.state().position - rest).lpNorm<Eigen::Infinity>(), 1e-3);
}

// At rest hanging, q0 = q1 = (0, pi): the path that stays there is stationary for every T. Its second variation has
// no negative eigenvalue before the first conjugate point T = pi / omega (omega^2 = g (m_Q + m_p) / (m_Q l), the
// swing's frequency with the cart free) and one after it; the cart's x adds none (no stiffness, positive mass).
TEST(StationaryPath, SecondVariationTurnsNegativePastTheConjugatePoint)
{
  const auto m = model("cart_pendulum");
  const double omega = std::sqrt(9.81 * 1.1 / (1.0 * 0.5));
  const Eigen::VectorXd rest = vector({0.0, M_PI});
  StationaryPathOptions options;
  options.steps = 200;
  const StationaryPath before = findStationaryPath(*m, rest, rest, 0.8 * M_PI / omega, {}, options);
  ASSERT_TRUE(before.converged) << before.message;
  EXPECT_EQ(before.negative_eigenvalues, 0);
  EXPECT_NE(before.message.find("least action"), std::string::npos) << before.message;
  const StationaryPath after = findStationaryPath(*m, rest, rest, 1.3 * M_PI / omega, {}, options);
  ASSERT_TRUE(after.converged) << after.message;
  EXPECT_EQ(after.negative_eigenvalues, 1);
  const StationaryPath twice = findStationaryPath(*m, rest, rest, 2.3 * M_PI / omega, {}, options);
  EXPECT_EQ(twice.negative_eigenvalues, 2);
}

TEST(StationaryPath, BadInputsAreRefusedAndNonConvergenceReported)
{
  const auto cart = model("cart_pendulum");
  const auto spring = model("spring_pendulum");
  const Eigen::VectorXd a = vector({0.0, 3.0}), b = vector({0.5, 3.5});
  const auto refused = [](const auto& call, const std::string& words)
  {
    try
    {
      call();
      ADD_FAILURE() << "accepted; expected a message with '" << words << "'";
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused([&] { findStationaryPath(*cart, a, b, 0.0); }, "T must be positive");
  refused([&] { findStationaryPath(*cart, a, b, -1.0); }, "T must be positive");
  StationaryPathOptions one;
  one.steps = 1;
  refused([&] { findStationaryPath(*cart, a, b, 1.0, {}, one); }, "at least 2");
  refused([&] { findStationaryPath(*cart, vector({0.0}), b, 1.0); }, "coordinates");
  refused([&] { findStationaryPath(*spring, vector({-1.0, 0.0}), vector({1.0, 0.0}), 1.0); }, "q(0)");
  StationaryPathOptions capped;
  capped.max_iterations = 1;
  const StationaryPath p = findStationaryPath(*cart, a, vector({3.0, 9.0}), 0.5, {}, capped);
  EXPECT_FALSE(p.converged);
  EXPECT_NE(p.message.find("residual"), std::string::npos) << p.message;
  EXPECT_TRUE(std::isfinite(p.residual));
}

}  // namespace
