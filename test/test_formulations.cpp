// Different formulations of the same physics give the same motion: the spring as a potential or as an applied
// force (notes, docs/errata.md item 6). Trajectories agree to 1e-10 over 10 s, sampled at 100 Hz, both runs with the
// same fixed-step RK4 (runFixedStep). L and L + dG/dt, and the engine's two derivations, are checked for every system
// in test_conformance.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "oracle/gauge_term.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/atwood_machine_geometry.h"
#include "lagrangian_sim/built_in_systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::makeState;
using lagrangian_sim::testing::maxDeviation;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::runFixedStep;
using lagrangian_sim::testing::trajectory;
using lagrangian_sim::testing::uniform;

namespace
{
constexpr double kTrajectoryTol = 1e-10;

TEST(Formulations, SpringAsPotentialOrAppliedForceGiveTheSameMotion)
{
  SpringPendulum<> p;
  p.rest_length = 0.3;
  const State initial = makeState({0.9, 1.0}, {0.4, -0.5});
  const Input input{Eigen::Vector2d(0.4, -0.2), Eigen::Vector2d::Zero()};
  p.spring_model = SpringModel::kPotential;
  const auto in_u = compileBuiltIn(p);
  p.spring_model = SpringModel::kAppliedForce;
  const auto as_q = compileBuiltIn(p);

  // Different L and Q ...
  const Dynamics du = in_u->dynamics(initial, 0.0, input);
  const Dynamics dq = as_q->dynamics(initial, 0.0, input);
  const double spring_energy = 0.5 * p.stiffness * (0.9 - 0.3) * (0.9 - 0.3);
  EXPECT_NEAR(du.potential_energy - dq.potential_energy, spring_energy, 1e-14);
  EXPECT_NEAR(dq.generalized_force[0] - du.generalized_force[0], -p.stiffness * (0.9 - 0.3), 1e-14);
  // ... the same equations and the same motion.
  EXPECT_LE(relativeError(du.acceleration, dq.acceleration), 1e-14);
  EXPECT_LE(maxDeviation(runFixedStep(in_u, initial, input), runFixedStep(as_q, initial, input)), kTrajectoryTol);
  // The same holds with CVODE at its default tolerances (here the runs' step choices happen to coincide closely).
  const auto cvode = [&](const std::shared_ptr<const Model>& m)
  {
    Simulation sim(m, IntegratorOptions{}, initial);
    sim.setInput(input);
    return trajectory(sim, 10.0, 0.01);
  };
  EXPECT_LE(maxDeviation(cvode(in_u), cvode(as_q)), kTrajectoryTol);
}

}  // namespace
