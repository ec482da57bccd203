// Integrated trajectories against exact solutions of the equations of motion.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/built_in_systems/atwood_machine_geometry.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::makeState;

namespace
{
// Atwood: z(t) = z0 + v0 t + a t^2 / 2 with a = (m1 - m2) g / (m1 + m2). Tolerance 1e-10 relative to |z| over 10 s.
// Checked for every integrator; RK4 is exact on a quadratic (up to rounding), CVODE to its tolerance.
TEST(ExactSolutions, AtwoodMachineIsUniformlyAccelerated)
{
  AtwoodMachine<> p;
  p.mass1 = 1.5;
  p.mass2 = 1.0;
  p.rope_length = 1000.0;  // long enough that mass 1 never reaches the end of the rope in 10 s
  const auto model = compileBuiltIn(p);
  const double a = (p.mass1 - p.mass2) * p.gravity / (p.mass1 + p.mass2);
  const double z0 = 0.4, v0 = -0.3;
  for (IntegratorType type : {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf, IntegratorType::kRk4})
  {
    IntegratorOptions options;
    options.type = type;
    options.rel_tol = 1e-12;
    options.abs_tol = 1e-12;
    Simulation sim(model, options, makeState({z0}, {v0}));
    double worst = 0.0;
    for (int i = 1; i <= 1000; ++i)
    {
      const double t = 0.01 * i;
      sim.advanceTo(t);
      const double exact = z0 + v0 * t + 0.5 * a * t * t;
      worst = std::max(worst, std::abs(sim.state().position[0] - exact) / std::max(std::abs(exact), 1.0));
      ASSERT_NEAR(sim.state().velocity[0], v0 + a * t, 1e-10 * std::max(std::abs(v0 + a * t), 1.0));
    }
    EXPECT_LE(worst, 1e-10) << toString(type);
  }
}

// Spring pendulum with r0 = 0: U = k |r|^2 / 2 + m g y, so in Cartesian coordinates the bead is an isotropic
// harmonic oscillator about (0, -m g / k): X(t) = X0 cos(w t) + V0 sin(w t) / w, w = sqrt(k / m). The polar
// trajectory mapped to Cartesian must follow it to 1e-8 m over 20 s, on an elliptic orbit that stays well away from
// r = 0 (the polar singularity). Tolerances 1e-12 as stated.
TEST(ExactSolutions, ZeroRestLengthSpringPendulumIsAnIsotropicOscillator)
{
  SpringPendulum<> p;
  p.mass = 0.8;
  p.stiffness = 12.0;
  p.rest_length = 0.0;
  for (SpringModel model : {SpringModel::kPotential, SpringModel::kAppliedForce})
  {
    p.spring_model = model;
    const auto engine = compileBuiltIn(p);
    const double w = std::sqrt(p.stiffness / p.mass);
    const Eigen::Vector2d centre(0.0, -p.mass * p.gravity / p.stiffness);
    // Start at r = 1, theta = 0.6 with a velocity that makes the orbit an ellipse about the centre.
    const double r0 = 1.0, th0 = 0.6, rd0 = 0.2, thd0 = 1.5;
    const Eigen::Vector2d x0(r0 * std::sin(th0), -r0 * std::cos(th0));
    const Eigen::Vector2d v0(rd0 * std::sin(th0) + r0 * thd0 * std::cos(th0),
                             -rd0 * std::cos(th0) + r0 * thd0 * std::sin(th0));
    IntegratorOptions options;
    options.rel_tol = 1e-12;
    options.abs_tol = 1e-12;
    Simulation sim(engine, options, makeState({r0, th0}, {rd0, thd0}));
    double worst = 0.0, min_r = INFINITY;
    for (int i = 1; i <= 2000; ++i)
    {
      const double t = 0.01 * i;
      sim.advanceTo(t);
      const Eigen::Vector2d exact = centre + (x0 - centre) * std::cos(w * t) + v0 * std::sin(w * t) / w;
      const auto r = engine->particlePositions(sim.state().position)[0];
      worst = std::max(worst, (Eigen::Vector2d(r.x, r.y) - exact).norm());
      min_r = std::min(min_r, sim.state().position[0]);
    }
    EXPECT_GT(min_r, 0.2) << "the orbit must stay away from r = 0";
    EXPECT_LE(worst, 1e-8) << toString(model);
  }
}

}  // namespace
