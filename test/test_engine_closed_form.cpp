// The engine's q'' (derived by automatic differentiation from the system definitions) against the closed-form
// equations of docs/errata.md, at 1,000 random states, inputs and parameter sets per system, for both derivations.
// Tolerance: norm-wise relative error 1e-12, i.e. agreement to rounding (a few hundred ulps on O(10) terms).
#include <gtest/gtest.h>

#include <random>

#include "closed_form.h"
#include "lagrangian_sim/lagrangian_engine.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::uniform;

namespace
{
constexpr int kSamples = 1000;
constexpr double kRelTol = 1e-12;
const Derivation kDerivations[] = {Derivation::kParticleKinematics, Derivation::kLagrangianHessian};

TEST(EngineClosedForm, CartPendulum)
{
  std::mt19937_64 rng(20261212);
  double worst = 0.0;
  for (int i = 0; i < kSamples; ++i)
  {
    CartPendulum<> p;
    p.cart_mass = uniform(rng, 0.1, 10.0);
    p.bob_mass = uniform(rng, 0.01, 5.0);
    p.length = uniform(rng, 0.1, 3.0);
    p.gravity = uniform(rng, 0.0, 20.0);
    const Eigen::Vector2d q(uniform(rng, -5, 5), uniform(rng, -M_PI, M_PI));
    const Eigen::Vector2d qd(uniform(rng, -5, 5), uniform(rng, -10, 10));
    const double force = uniform(rng, -50, 50);
    const Eigen::Vector2d expected = closed_form::cartPendulum(p, q, qd, force);
    for (Derivation d : kDerivations)
    {
      const LagrangianEngine<CartPendulum<>> engine(p, d);
      const double err = relativeError(engine.acceleration(q, qd, 0.0, Eigen::Matrix<double, 1, 1>(force)), expected);
      worst = std::max(worst, err);
      ASSERT_LE(err, kRelTol) << "sample " << i << " q = " << q.transpose() << " qd = " << qd.transpose();
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(EngineClosedForm, SpringPendulumBothSpringModels)
{
  std::mt19937_64 rng(42);
  for (SpringModel model : {SpringModel::kPotential, SpringModel::kAppliedForce})
  {
    for (int i = 0; i < kSamples; ++i)
    {
      SpringPendulum<> p;
      p.mass = uniform(rng, 0.1, 10.0);
      p.stiffness = uniform(rng, 1.0, 200.0);
      p.rest_length = uniform(rng, 0.0, 1.0);
      p.gravity = uniform(rng, 0.0, 20.0);
      p.spring_model = model;
      const Eigen::Vector2d q(uniform(rng, 0.2, 3.0), uniform(rng, -M_PI, M_PI));
      const Eigen::Vector2d qd(uniform(rng, -5, 5), uniform(rng, -10, 10));
      const Eigen::Vector2d force(uniform(rng, -50, 50), uniform(rng, -50, 50));
      const Eigen::Vector2d expected = closed_form::springPendulum(p, q, qd, force[0], force[1]);
      for (Derivation d : kDerivations)
      {
        const LagrangianEngine<SpringPendulum<>> engine(p, d);
        ASSERT_LE(relativeError(engine.acceleration(q, qd, 0.0, force), expected), kRelTol)
            << "sample " << i << " spring_model " << toString(model);
      }
    }
  }
}

TEST(EngineClosedForm, AtwoodMachine)
{
  std::mt19937_64 rng(7);
  for (int i = 0; i < kSamples; ++i)
  {
    AtwoodMachine<> p;
    p.mass1 = uniform(rng, 0.1, 10.0);
    p.mass2 = uniform(rng, 0.1, 10.0);
    p.rope_length = uniform(rng, 0.5, 5.0);
    p.gravity = uniform(rng, 0.0, 20.0);
    const Eigen::Matrix<double, 1, 1> q(uniform(rng, 0.0, p.rope_length));
    const Eigen::Matrix<double, 1, 1> qd(uniform(rng, -5, 5));
    const double force = uniform(rng, -50, 50);
    const Eigen::Matrix<double, 1, 1> expected(closed_form::atwoodMachine(p, force));
    for (Derivation d : kDerivations)
    {
      const LagrangianEngine<AtwoodMachine<>> engine(p, d);
      ASSERT_LE(relativeError(engine.acceleration(q, qd, 0.0, Eigen::Matrix<double, 1, 1>(force)), expected), kRelTol)
          << "sample " << i;
    }
  }
}

// The intermediate lines the notes get wrong, checked on the engine's own partial derivatives (docs/errata.md items 2,
// 5, 7): dL/dtheta' = m_p (x' l cos(theta) + l^2 theta'), dL/dr' = m r', dL/dtheta' = m r^2 theta', dL/dz' = (m1 + m2)
// z'.
TEST(EngineClosedForm, MomentaMatchTheCorrectedNotes)
{
  const CartPendulum<> cp;
  const LagrangianEngine<CartPendulum<>> cart(cp);
  const Eigen::Vector2d q(0.3, 0.7), qd(-1.1, 2.3);
  const auto pc = cart.lagrangianPartials(q, qd, 0.0);
  EXPECT_NEAR(pc.dL_dqd[0], (cp.bob_mass + cp.cart_mass) * qd[0] + cp.bob_mass * cp.length * std::cos(q[1]) * qd[1],
              1e-14);
  EXPECT_NEAR(pc.dL_dqd[1], cp.bob_mass * (qd[0] * cp.length * std::cos(q[1]) + cp.length * cp.length * qd[1]), 1e-14);
  EXPECT_NEAR(pc.dL_dq[0], 0.0, 1e-15) << "x is cyclic";
  EXPECT_NEAR(pc.dL_dq[1],
              cp.bob_mass * (-qd[0] * cp.length * std::sin(q[1]) * qd[1] + cp.gravity * cp.length * std::sin(q[1])),
              1e-14);

  const SpringPendulum<> sp;
  const LagrangianEngine<SpringPendulum<>> spring(sp);
  const Eigen::Vector2d qs(1.3, 0.4), qsd(0.5, -0.8);
  const auto ps = spring.lagrangianPartials(qs, qsd, 0.0);
  EXPECT_NEAR(ps.dL_dqd[0], sp.mass * qsd[0], 1e-14);
  EXPECT_NEAR(ps.dL_dqd[1], sp.mass * qs[0] * qs[0] * qsd[1], 1e-14);

  const AtwoodMachine<> ap;
  const LagrangianEngine<AtwoodMachine<>> atwood(ap);
  const auto pa = atwood.lagrangianPartials(Eigen::Matrix<double, 1, 1>(0.5), Eigen::Matrix<double, 1, 1>(0.7), 0.0);
  EXPECT_NEAR(pa.dL_dqd[0], (ap.mass1 + ap.mass2) * 0.7, 1e-14);
  EXPECT_NEAR(pa.dL_dq[0], (ap.mass1 - ap.mass2) * ap.gravity, 1e-13);
}

// M, h and Q of both derivations agree, and M = d2L/dq'2 is the closed-form mass matrix.
TEST(EngineClosedForm, MassMatrixBiasAndForcesAgreeAcrossDerivations)
{
  const CartPendulum<> p;
  const LagrangianEngine<CartPendulum<>> fast(p, Derivation::kParticleKinematics);
  const LagrangianEngine<CartPendulum<>> general(p, Derivation::kLagrangianHessian);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100; ++i)
  {
    State s{Eigen::Vector2d(uniform(rng, -1, 1), uniform(rng, -3, 3)),
            Eigen::Vector2d(uniform(rng, -2, 2), uniform(rng, -5, 5))};
    Input u{Eigen::Matrix<double, 1, 1>(uniform(rng, -10, 10)), Eigen::Vector2d(0.5, -0.25)};
    const Dynamics a = fast.dynamics(s, 0.0, u);
    const Dynamics b = general.dynamics(s, 0.0, u);
    const double c = std::cos(s.position[1]);
    Eigen::Matrix2d m_expected;
    m_expected << p.cart_mass + p.bob_mass, p.bob_mass * p.length * c, p.bob_mass * p.length * c,
        p.bob_mass * p.length * p.length;
    EXPECT_LE((a.mass_matrix - m_expected).norm(), 1e-14);
    EXPECT_LE((b.mass_matrix - m_expected).norm(), 1e-14);
    EXPECT_LE((a.bias - b.bias).norm(), 1e-13);
    EXPECT_LE((a.generalized_force - b.generalized_force).norm(), 1e-14);
    // Q_x = F + the direct generalised force, Q_theta = the direct one only (notes: Q_theta = 0 from F).
    EXPECT_NEAR(a.generalized_force[0], u.applied[0] + 0.5, 1e-14);
    EXPECT_NEAR(a.generalized_force[1], -0.25, 1e-15);
    EXPECT_NEAR(a.kinetic_energy, b.kinetic_energy, 1e-14);
    EXPECT_NEAR(a.lagrangian, a.kinetic_energy - a.potential_energy, 1e-14);
  }
}

// The state Jacobian used by BDF (AD through the whole engine) against central differences of stateDerivative.
// Only the test uses differences; 1e-6 is the truncation error of a step of 1e-5 on O(10) second derivatives.
TEST(EngineClosedForm, StateJacobianMatchesDifferences)
{
  const LagrangianEngine<SpringPendulum<>> engine{SpringPendulum<>()};
  const int n = engine.stateSize();
  Eigen::VectorXd x(n);
  x << 1.2, 0.5, -0.3, 0.9, 0.0, 0.0;
  const double u[2] = {0.7, -1.5};
  Eigen::MatrixXd jac(n, n);
  engine.stateJacobian(0.0, x.data(), u, nullptr, jac.data());
  const double h = 1e-5;
  for (int c = 0; c < n; ++c)
  {
    Eigen::VectorXd xp = x, xm = x, fp(n), fm(n);
    xp[c] += h;
    xm[c] -= h;
    engine.stateDerivative(0.0, xp.data(), u, nullptr, fp.data());
    engine.stateDerivative(0.0, xm.data(), u, nullptr, fm.data());
    EXPECT_LE(((fp - fm) / (2 * h) - jac.col(c)).lpNorm<Eigen::Infinity>(), 1e-6) << "column " << c;
  }
}

}  // namespace
