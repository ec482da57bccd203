// Different formulations of the same physics give the same motion: the spring as a potential or as an applied
// force (notes, docs/errata.md item 6); L and L + dG/dt (notes, non-uniqueness, docs/errata.md item 8); and the
// engine's two derivations. Trajectories agree to 1e-10 over 10 s, sampled at 100 Hz. Both runs of a pair use the same
// fixed-step RK4 (h = 1 ms), so that their step sequences are identical and any difference comes from the equations
// themselves; an adaptive integrator would add differences at its own tolerance from diverging step choices.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "lagrangian_sim/gauge_term.h"
#include "lagrangian_sim/lagrangian_engine.h"
#include "lagrangian_sim/simulation.h"
#include "lagrangian_sim/systems/atwood_machine_geometry.h"
#include "lagrangian_sim/systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::makeState;
using lagrangian_sim::testing::maxDeviation;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::trajectory;
using lagrangian_sim::testing::uniform;

namespace
{
constexpr double kTrajectoryTol = 1e-10;

IntegratorOptions fixedStep()
{
  IntegratorOptions o;
  o.type = IntegratorType::kRk4;
  o.rk4_step = 1e-3;
  return o;
}

std::vector<Eigen::VectorXd> run(const std::shared_ptr<const Model>& model, const State& initial, const Input& input)
{
  Simulation sim(model, fixedStep(), initial);
  sim.setInput(input);
  return trajectory(sim, 10.0, 0.01);
}

TEST(Formulations, SpringAsPotentialOrAppliedForceGiveTheSameMotion)
{
  SpringPendulum<> p;
  p.rest_length = 0.3;
  const State initial = makeState({0.9, 1.0}, {0.4, -0.5});
  const Input input{Eigen::Vector2d(0.4, -0.2), Eigen::Vector2d::Zero()};
  p.spring_model = SpringModel::kPotential;
  const auto in_u = std::make_shared<LagrangianEngine<SpringPendulum<>>>(p);
  p.spring_model = SpringModel::kAppliedForce;
  const auto as_q = std::make_shared<LagrangianEngine<SpringPendulum<>>>(p);

  // Different L and Q ...
  const Dynamics du = in_u->dynamics(initial, 0.0, input);
  const Dynamics dq = as_q->dynamics(initial, 0.0, input);
  const double spring_energy = 0.5 * p.stiffness * (0.9 - 0.3) * (0.9 - 0.3);
  EXPECT_NEAR(du.potential_energy - dq.potential_energy, spring_energy, 1e-14);
  EXPECT_NEAR(dq.generalized_force[0] - du.generalized_force[0], -p.stiffness * (0.9 - 0.3), 1e-14);
  // ... the same equations and the same motion.
  EXPECT_LE(relativeError(du.acceleration, dq.acceleration), 1e-14);
  EXPECT_LE(maxDeviation(run(in_u, initial, input), run(as_q, initial, input)), kTrajectoryTol);
  // The same holds with CVODE at its default tolerances (here the runs' step choices happen to coincide closely).
  const auto cvode = [&](const std::shared_ptr<const Model>& m)
  {
    Simulation sim(m, IntegratorOptions{}, initial);
    sim.setInput(input);
    return trajectory(sim, 10.0, 0.01);
  };
  EXPECT_LE(maxDeviation(cvode(in_u), cvode(as_q)), kTrajectoryTol);
}

// Several gauge functions G(q): polynomial, trigonometric, mixed. Each adds dG/dt = (dG/dq) q' to L.
struct PolynomialGauge
{
  template <class S>
  S operator()(const std::array<S, 2>& q) const
  {
    return 3.0 * q[0] * q[0] * q[1] - q[1] * q[1] * q[1] + 0.5 * q[0];
  }
};
struct TrigonometricGauge
{
  template <class S>
  S operator()(const std::array<S, 2>& q) const
  {
    using std::cos;
    using std::sin;
    return 2.0 * sin(q[1]) * cos(q[1]) + cos(3.0 * q[1]);
  }
};
struct MixedGauge
{
  template <class S>
  S operator()(const std::array<S, 2>& q) const
  {
    using std::exp;
    using std::sin;
    return q[0] * sin(q[1]) + exp(0.1 * q[0]) * q[1] * q[1];
  }
};
struct AtwoodGauge
{
  template <class S>
  S operator()(const std::array<S, 1>& q) const
  {
    using std::sin;
    return q[0] * q[0] * q[0] + sin(q[0]);
  }
};

template <class System, class G>
void expectGaugeInvariance(const System& system, G gauge, const State& initial, const Input& input)
{
  const auto plain = std::make_shared<LagrangianEngine<System>>(system);
  const auto gauged = std::make_shared<LagrangianEngine<WithGaugeTerm<System, G>>>(withGaugeTerm(system, gauge));
  // L changes by dG/dt ...
  const Dynamics a = plain->dynamics(initial, 0.0, input);
  const Dynamics b = gauged->dynamics(initial, 0.0, input);
  EXPECT_GT(std::abs(b.lagrangian - a.lagrangian), 1e-3) << "the gauge term must change L";
  // ... the momenta change by dG/dq ...
  const auto pa = plain->lagrangianPartials(initial.position, initial.velocity, 0.0);
  const auto pb = gauged->lagrangianPartials(initial.position, initial.velocity, 0.0);
  EXPECT_GT((pb.dL_dqd - pa.dL_dqd).norm(), 1e-3);
  // ... and the equations do not: same q'' at random states, same trajectory.
  std::mt19937_64 rng(11);
  for (int i = 0; i < 100; ++i)
  {
    State s = initial;
    for (int j = 0; j < s.position.size(); ++j)
    {
      s.position[j] += uniform(rng, -0.5, 0.5);
      s.velocity[j] += uniform(rng, -2.0, 2.0);
    }
    EXPECT_LE(relativeError(gauged->dynamics(s, 0.0, input).acceleration, plain->dynamics(s, 0.0, input).acceleration),
              1e-12);
  }
  EXPECT_LE(maxDeviation(run(plain, initial, input), run(gauged, initial, input)), kTrajectoryTol);
}

TEST(Formulations, GaugeTermLeavesTheCartPendulumUnchanged)
{
  const State s = makeState({0.1, 2.8}, {0.5, 1.0});
  const Input u{Eigen::Matrix<double, 1, 1>(0.8), Eigen::Vector2d::Zero()};
  expectGaugeInvariance(CartPendulum<>(), PolynomialGauge{}, s, u);
  expectGaugeInvariance(CartPendulum<>(), TrigonometricGauge{}, s, u);
  expectGaugeInvariance(CartPendulum<>(), MixedGauge{}, s, u);
}

TEST(Formulations, GaugeTermLeavesTheSpringPendulumUnchanged)
{
  const State s = makeState({1.1, 0.5}, {0.1, -0.7});
  const Input u{Eigen::Vector2d(0.1, 0.3), Eigen::Vector2d::Zero()};
  expectGaugeInvariance(SpringPendulum<>(), PolynomialGauge{}, s, u);
  expectGaugeInvariance(SpringPendulum<>(), MixedGauge{}, s, u);
}

TEST(Formulations, GaugeTermLeavesAtwoodsMachineUnchanged)
{
  AtwoodMachine<> p;
  p.rope_length = 100.0;
  expectGaugeInvariance(p, AtwoodGauge{}, makeState({1.0}, {0.2}),
                        Input{Eigen::Matrix<double, 1, 1>(0.5), Eigen::Matrix<double, 1, 1>::Zero()});
}

TEST(Formulations, BothDerivationsGiveTheSameTrajectory)
{
  const CartPendulum<> p;
  const State s = makeState({0.0, 2.9}, {0.0, 0.5});
  const Input u{Eigen::Matrix<double, 1, 1>(0.3), Eigen::Vector2d::Zero()};
  EXPECT_LE(
      maxDeviation(run(std::make_shared<LagrangianEngine<CartPendulum<>>>(p, Derivation::kParticleKinematics), s, u),
                   run(std::make_shared<LagrangianEngine<CartPendulum<>>>(p, Derivation::kLagrangianHessian), s, u)),
      kTrajectoryTol);
}

}  // namespace
