// Conservation laws and the work-energy balance, over long runs at the default tolerances.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lagrangian_sim/lagrangian_engine.h"
#include "lagrangian_sim/simulation.h"
#include "lagrangian_sim/systems/atwood_machine_geometry.h"
#include "lagrangian_sim/systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::makeState;
using lagrangian_sim::testing::totalEnergy;

namespace
{
// |E(t) - E0| <= 1e-8 max(|E0|, 1 J) over 100 s with no input, sampled at 100 Hz.
void expectEnergyConserved(const std::shared_ptr<const Model>& model, const State& initial)
{
  Simulation sim(model, IntegratorOptions{}, initial);
  const double e0 = totalEnergy(sim);
  const double tol = 1e-8 * std::max(std::abs(e0), 1.0);
  double worst = 0.0;
  for (int i = 1; i <= 10000; ++i)
  {
    sim.advanceTo(0.01 * i);
    worst = std::max(worst, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(worst, tol) << model->description().name << ": E0 = " << e0 << " J";
  // The work of the (absent) applied forces stays zero.
  EXPECT_EQ(sim.inputWork(), 0.0);
}

TEST(Conservation, EnergyCartPendulum)
{
  // A large swing through the inverted position and back: theta from 2.5 rad with a push.
  expectEnergyConserved(std::make_shared<LagrangianEngine<CartPendulum<>>>(CartPendulum<>()),
                        makeState({0.0, 2.5}, {0.3, 4.0}));
}

TEST(Conservation, EnergySpringPendulum)
{
  expectEnergyConserved(std::make_shared<LagrangianEngine<SpringPendulum<>>>(SpringPendulum<>()),
                        makeState({0.8, 0.9}, {0.0, 1.0}));
}

TEST(Conservation, EnergyAtwoodMachine)
{
  AtwoodMachine<> p;
  p.rope_length = 1e4;  // mass 1 falls about 4.5 km in 100 s with the default masses (a = 0.89 m/s^2)
  expectEnergyConserved(std::make_shared<LagrangianEngine<AtwoodMachine<>>>(p), makeState({1.0}, {0.0}));
}

// x is cyclic in the cart pendulum (dL/dx = 0), so p_x = dL/dx' = (m_Q + m_p) x' + m_p l cos(theta) theta' is
// conserved with F = 0: to 1e-9 relative over 100 s (relative to the largest momentum term, m_p l |theta'|max, since
// p_x itself may be near zero).
TEST(Conservation, CartMomentumIsConservedWhenXIsCyclic)
{
  const CartPendulum<> p;
  const auto model = std::make_shared<LagrangianEngine<CartPendulum<>>>(p);
  Simulation sim(model, IntegratorOptions{}, makeState({0.0, 2.0}, {0.7, -3.0}));
  const auto momentum = [&](const State& s)
  {
    return (p.cart_mass + p.bob_mass) * s.velocity[0] + p.bob_mass * p.length * std::cos(s.position[1]) * s.velocity[1];
  };
  const double p0 = momentum(sim.state());
  double worst = 0.0, scale = std::abs(p0);
  for (int i = 1; i <= 10000; ++i)
  {
    sim.advanceTo(0.01 * i);
    const State s = sim.state();
    scale = std::max(scale, p.bob_mass * p.length * std::abs(s.velocity[1]));
    worst = std::max(worst, std::abs(momentum(s) - p0));
    // The engine's own generalised momentum dL/dx' is the same quantity.
    ASSERT_NEAR(model->lagrangianPartials(s.position, s.velocity, sim.time()).dL_dqd[0], momentum(s), 1e-14);
  }
  EXPECT_LE(worst, 1e-9 * scale) << "p0 = " << p0 << " kg m/s";
}

// Under a piecewise-constant force schedule, E(t) - E0 equals the work done by the applied forces, which the
// simulation integrates as W' = Q . q' alongside the state: to 1e-8 J over each run (energies O(1-10) J).
template <class System>
void expectWorkEnergyBalance(const System& system, const State& initial, const std::vector<Input>& schedule,
                             double segment)
{
  const auto model = std::make_shared<LagrangianEngine<System>>(system);
  Simulation sim(model, IntegratorOptions{}, initial);
  const double e0 = totalEnergy(sim);
  double t = 0.0;
  double worst = 0.0;
  for (const Input& input : schedule)
  {
    sim.setInput(input);
    for (int i = 1; i <= 100; ++i)
    {
      sim.advanceTo(t + segment * i / 100.0);
      worst = std::max(worst, std::abs(totalEnergy(sim) - e0 - sim.inputWork()));
    }
    t += segment;
  }
  EXPECT_GT(std::abs(sim.inputWork()), 0.1) << "the schedule must do real work";
  EXPECT_LE(worst, 1e-8) << System::kName;
}

Input applied(std::initializer_list<double> u, std::initializer_list<double> q = {})
{
  return Input{lagrangian_sim::testing::vector(u), lagrangian_sim::testing::vector(q)};
}

TEST(Conservation, WorkEnergyBalanceCartPendulum)
{
  expectWorkEnergyBalance(CartPendulum<>(), makeState({0.0, 3.0}, {0.0, 0.0}),
                          {applied({2.0}), applied({-3.5}), applied({0.0}), applied({1.0}, {0.0, 0.05})}, 2.5);
}

TEST(Conservation, WorkEnergyBalanceSpringPendulum)
{
  expectWorkEnergyBalance(SpringPendulum<>(), makeState({0.7, 0.2}, {0.0, 0.0}),
                          {applied({1.5, 0.0}), applied({-0.5, 2.0}), applied({0.0, 0.0}, {0.3, -0.1})}, 3.0);
}

TEST(Conservation, WorkEnergyBalanceAtwoodMachine)
{
  AtwoodMachine<> p;
  p.rope_length = 100.0;
  expectWorkEnergyBalance(p, makeState({50.0}, {0.0}), {applied({-5.0}), applied({3.0}), applied({0.0}, {-1.0})}, 2.0);
}

}  // namespace
