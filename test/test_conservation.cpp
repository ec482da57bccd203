// A conservation law of one system: the cart pendulum's cyclic x and its momentum. Energy conservation and the
// work-energy balance of every system are in test_conformance.cpp.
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
using lagrangian_sim::testing::totalEnergy;

namespace
{
// x is cyclic in the cart pendulum (dL/dx = 0), so p_x = dL/dx' = (m_Q + m_p) x' + m_p l cos(theta) theta' is
// conserved with F = 0: to 1e-9 relative over 100 s (relative to the largest momentum term, m_p l |theta'|max, since
// p_x itself may be near zero).
TEST(Conservation, CartMomentumIsConservedWhenXIsCyclic)
{
  const CartPendulum<> p;
  const auto model = compileBuiltIn(p);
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

}  // namespace
