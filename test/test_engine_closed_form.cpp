// The dual-number oracle's q'' (test/oracle/: derived by automatic differentiation from the system definitions) and
// the product's compiled model against the closed-form equations of docs/errata.md, at 1,000 random states, inputs
// and parameter sets per system (for both of the oracle's derivations).
// Tolerance: norm-wise relative error 1e-12, i.e. agreement to rounding (a few hundred ulps on O(10) terms).
#include <gtest/gtest.h>

#include <random>

#include "closed_form.h"
#include "lagrangian_sim/integrators/constrained_dynamics.h"
#include "oracle/lagrangian_engine.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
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

// The product's one evaluator (compileBuiltIn: the symbolic derivation of the same definitions, compiled) against the
// same closed forms: 50 random parameter sets of 20 random states and inputs each, per system, to the same 1e-12.
template <class System, class Draw, class Expected>
void expectCompiledClosedForm(std::mt19937_64& rng, Draw draw_parameters, Expected expected_of)
{
  constexpr int n = System::kDof, m = System::kInputs;
  double worst = 0.0;
  for (int set = 0; set < 50; ++set)
  {
    const System p = draw_parameters(rng);
    const auto model = compileBuiltIn(p);
    for (int i = 0; i < 20; ++i)
    {
      Eigen::Matrix<double, n, 1> q, qd;
      Eigen::Matrix<double, m, 1> u;
      for (int j = 0; j < n; ++j)
      {
        q[j] = j == 0 && n == 2 ? uniform(rng, 0.2, 3.0) : uniform(rng, -M_PI, M_PI);
        qd[j] = uniform(rng, -5, 5);
      }
      if constexpr (n == 1)
        q[0] = uniform(rng, 0.0, 0.5);
      for (int k = 0; k < m; ++k)
        u[k] = uniform(rng, -50, 50);
      Eigen::Matrix<double, n, 1> qdd, force;
      double lagrangian = 0.0;
      model->forwardDynamics(q.data(), qd.data(), 0.0, u.data(), nullptr, qdd.data(), force.data(), &lagrangian);
      const double err = relativeError(qdd, expected_of(p, q, qd, u));
      worst = std::max(worst, err);
      ASSERT_LE(err, kRelTol) << System::kName << " set " << set << " q = " << q.transpose();
    }
  }
  ::testing::Test::RecordProperty(std::string(System::kName) + "_worst_relative_error", std::to_string(worst));
}

TEST(CompiledModelClosedForm, EveryBuiltInSystem)
{
  std::mt19937_64 rng(20261218);
  expectCompiledClosedForm<CartPendulum<>>(
      rng,
      [](std::mt19937_64& r)
      {
        CartPendulum<> p;
        p.cart_mass = uniform(r, 0.1, 10.0);
        p.bob_mass = uniform(r, 0.01, 5.0);
        p.length = uniform(r, 0.1, 3.0);
        p.gravity = uniform(r, 0.0, 20.0);
        return p;
      },
      [](const CartPendulum<>& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd,
         const Eigen::Matrix<double, 1, 1>& u) { return closed_form::cartPendulum(p, q, qd, u[0]); });
  for (SpringModel spring_model : {SpringModel::kPotential, SpringModel::kAppliedForce})
    expectCompiledClosedForm<SpringPendulum<>>(
        rng,
        [&](std::mt19937_64& r)
        {
          SpringPendulum<> p;
          p.mass = uniform(r, 0.1, 10.0);
          p.stiffness = uniform(r, 1.0, 200.0);
          p.rest_length = uniform(r, 0.0, 1.0);
          p.gravity = uniform(r, 0.0, 20.0);
          p.spring_model = spring_model;
          return p;
        },
        [](const SpringPendulum<>& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd, const Eigen::Vector2d& u)
        { return closed_form::springPendulum(p, q, qd, u[0], u[1]); });
  expectCompiledClosedForm<AtwoodMachine<>>(
      rng,
      [](std::mt19937_64& r)
      {
        AtwoodMachine<> p;
        p.mass1 = uniform(r, 0.1, 10.0);
        p.mass2 = uniform(r, 0.1, 10.0);
        p.rope_length = uniform(r, 0.5, 5.0);
        p.gravity = uniform(r, 0.0, 20.0);
        return p;
      },
      [](const AtwoodMachine<>& p, const Eigen::Matrix<double, 1, 1>&, const Eigen::Matrix<double, 1, 1>&,
         const Eigen::Matrix<double, 1, 1>& u)
      { return Eigen::Matrix<double, 1, 1>(closed_form::atwoodMachine(p, u[0])); });
}

// The intermediate lines the notes get wrong, checked on the engine's own partial derivatives (docs/errata.md items 2,
// 5, 7): dL/dtheta' = m_p (x' l cos(theta) + l^2 theta'), dL/dr' = m r', dL/dtheta' = m r^2 theta', dL/dz' = (m1 + m2)
// z'.
TEST(EngineClosedForm, MomentaMatchTheCorrectedNotes)
{
  // The oracle's and the compiled model's alike.
  const auto both = [](const auto& system) -> std::vector<std::shared_ptr<const Model>>
  {
    using System = std::decay_t<decltype(system)>;
    return {std::make_shared<LagrangianEngine<System>>(system), compileBuiltIn(system)};
  };
  const CartPendulum<> cp;
  for (const auto& model : both(cp))
  {
    const Model& cart = *model;
    const Eigen::Vector2d q(0.3, 0.7), qd(-1.1, 2.3);
    const auto pc = cart.lagrangianPartials(q, qd, 0.0);
    EXPECT_NEAR(pc.dL_dqd[0], (cp.bob_mass + cp.cart_mass) * qd[0] + cp.bob_mass * cp.length * std::cos(q[1]) * qd[1],
                1e-14);
    EXPECT_NEAR(pc.dL_dqd[1], cp.bob_mass * (qd[0] * cp.length * std::cos(q[1]) + cp.length * cp.length * qd[1]),
                1e-14);
    EXPECT_NEAR(pc.dL_dq[0], 0.0, 1e-15) << "x is cyclic";
    EXPECT_NEAR(pc.dL_dq[1],
                cp.bob_mass * (-qd[0] * cp.length * std::sin(q[1]) * qd[1] + cp.gravity * cp.length * std::sin(q[1])),
                1e-14);
  }
  const SpringPendulum<> sp;
  for (const auto& model : both(sp))
  {
    const Model& spring = *model;
    const Eigen::Vector2d qs(1.3, 0.4), qsd(0.5, -0.8);
    const auto ps = spring.lagrangianPartials(qs, qsd, 0.0);
    EXPECT_NEAR(ps.dL_dqd[0], sp.mass * qsd[0], 1e-14);
    EXPECT_NEAR(ps.dL_dqd[1], sp.mass * qs[0] * qs[0] * qsd[1], 1e-14);
  }
  const AtwoodMachine<> ap;
  for (const auto& model : both(ap))
  {
    const Model& atwood = *model;
    const auto pa = atwood.lagrangianPartials(Eigen::Matrix<double, 1, 1>(0.5), Eigen::Matrix<double, 1, 1>(0.7), 0.0);
    EXPECT_NEAR(pa.dL_dqd[0], (ap.mass1 + ap.mass2) * 0.7, 1e-14);
    EXPECT_NEAR(pa.dL_dq[0], (ap.mass1 - ap.mass2) * ap.gravity, 1e-13);
  }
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

// The derivatives of the forward dynamics (BDF's Jacobian, and linearisation's df/dx and df/du: AD through the whole
// engine) against central differences of forwardDynamics, in q, q' and u. Only the test uses differences; 1e-6 is
// the truncation error of a step of 1e-5 on O(10) second derivatives.
TEST(EngineClosedForm, ForwardDynamicsDerivativesMatchDifferences)
{
  const LagrangianEngine<SpringPendulum<>> engine{SpringPendulum<>()};
  const int n = engine.coordinateCount(), m = engine.inputCount();
  Eigen::VectorXd z(2 * n + m);
  z << 1.2, 0.5, -0.3, 0.9, 0.7, -1.5;  // q, q', u
  const auto evaluate = [&](const Eigen::VectorXd& at)
  {
    Eigen::VectorXd out(2 * n + 1);  // q'', Q, L
    engine.forwardDynamics(at.data(), at.data() + n, 0.0, at.data() + 2 * n, nullptr, out.data(), out.data() + n,
                           out.data() + 2 * n);
    return out;
  };
  ForwardDynamicsDerivatives d;
  engine.forwardDynamicsDerivatives(z.data(), z.data() + n, 0.0, z.data() + 2 * n, nullptr, d);
  ASSERT_EQ(d.acceleration.cols(), 2 * n + m);
  // The value part of the same evaluation is Q itself.
  EXPECT_LE((d.generalized_force_value - evaluate(z).segment(n, n)).lpNorm<Eigen::Infinity>(), 1e-15);
  const double h = 1e-5;
  for (int c = 0; c < 2 * n + m; ++c)
  {
    Eigen::VectorXd zp = z, zm = z;
    zp[c] += h;
    zm[c] -= h;
    const Eigen::VectorXd diff = (evaluate(zp) - evaluate(zm)) / (2 * h);
    Eigen::VectorXd ad(2 * n + 1);
    ad << d.acceleration.col(c), d.generalized_force.col(c), d.lagrangian[c];
    EXPECT_LE((diff - ad).lpNorm<Eigen::Infinity>(), 1e-6) << "column " << c;
  }
  // The input map dQ/du of the spring pendulum, r = r (sin(theta), -cos(theta)) with u = (F_x, F_y):
  // Q_r = F_x sin(theta) - F_y cos(theta), Q_theta = r (F_x cos(theta) + F_y sin(theta)).
  const double r = z[0], theta = z[1];
  EXPECT_NEAR(d.generalized_force(0, 2 * n), std::sin(theta), 1e-15);
  EXPECT_NEAR(d.generalized_force(0, 2 * n + 1), -std::cos(theta), 1e-15);
  EXPECT_NEAR(d.generalized_force(1, 2 * n), r * std::cos(theta), 1e-15);
  EXPECT_NEAR(d.generalized_force(1, 2 * n + 1), r * std::sin(theta), 1e-15);
}

// d2L/dq2, the one second partial the equations of motion do not use (a discrete Lagrangian's Jacobian does),
// against the cart pendulum's closed form: L = (m_Q + m_p) x'^2 / 2 + m_p l x' theta' cos(theta) + m_p l^2 theta'^2 / 2
// - m_p g l cos(theta), so d2L/dtheta2 = -m_p l x' theta' cos(theta) + m_p g l cos(theta) and the x row and column
// are zero.
TEST(EngineClosedForm, LagrangianPositionHessianMatchesClosedForm)
{
  const CartPendulum<> cp;
  const LagrangianEngine<CartPendulum<>> cart(cp);
  const Eigen::Vector2d q(0.3, 0.7), qd(-1.1, 2.3);
  const LagrangianPartials p = cart.lagrangianPartials(q, qd, 0.0);
  const double ml = cp.bob_mass * cp.length;
  EXPECT_NEAR(p.d2L_dq2(1, 1), -ml * qd[0] * qd[1] * std::cos(q[1]) + ml * cp.gravity * std::cos(q[1]), 1e-13);
  EXPECT_NEAR(p.d2L_dq2(0, 0), 0.0, 1e-15);
  EXPECT_NEAR(p.d2L_dq2(0, 1), 0.0, 1e-15);
  EXPECT_NEAR(p.d2L_dq2(1, 0), 0.0, 1e-15);
  // The mass matrix is d2L/dq'2: M_x_theta = m_p l cos(theta).
  EXPECT_NEAR(p.d2L_dqd2(0, 1), ml * std::cos(q[1]), 1e-15);
}

// A pendulum written in the Cartesian coordinates of its bob, keeping the constraint f = (x^2 + y^2 - l^2) / 2 = 0
// instead of eliminating it: the constraint interface (f, G = df/dq, G' q' = (d2f/dq2)[q', q']) against its closed
// form G = (x, y), G' q' = x'^2 + y'^2. A test system only: none of the notes' systems keeps a constraint yet.
template <class P = double, int kSign = 1>
struct CartesianPendulum
{
  static constexpr const char* kName = "cartesian_pendulum";
  static constexpr const char* kTitle = "Pendulum in Cartesian coordinates";
  static constexpr int kDof = 2;
  static constexpr int kParticles = 1;
  static constexpr int kInputs = 0;
  static constexpr int kConstraints = 1;
  static constexpr int kEliminatedConstraints = 0;
  static constexpr const char* kDefaultStateDescription = "hanging at rest";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.0, -1.0}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0, 0.0}};
  P length;
  CartesianPendulum() { applyDefaults(*this); }
  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"x", "m", "bob x"}, {"y", "m", "bob y"}}};
    return c;
  }
  static const std::array<ParticleInfo, kParticles>& particles()
  {
    static const std::array<ParticleInfo, kParticles> p{{{"bob", "the bob"}}};
    return p;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{};
    return u;
  }
  static const std::array<ParameterInfo<CartesianPendulum, P>, 1>& parameters()
  {
    static const std::array<ParameterInfo<CartesianPendulum, P>, 1> t{
        {{"length", "l", "m", 1.0, ParameterDomain::kPositive, "rod length", &CartesianPendulum::length}}};
    return t;
  }
  std::array<P, kParticles> masses() const { return {P(1.0)}; }
  template <class S>
  std::array<Vec2<S>, kParticles> positions(const std::array<S, kDof>& q) const
  {
    return {{{q[0], q[1]}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    return S(9.81) * q[1];
  }
  template <class S>
  std::array<Vec2<S>, kParticles> appliedForces(const std::array<S, kDof>&, const std::array<S, kDof>&,
                                                const std::array<S, kInputs>&) const
  {
    return {{{S(0), S(0)}}};
  }
  template <class S>
  std::array<S, kConstraints> constraints(const std::array<S, kDof>& q) const
  {
    return {{S(kSign) * (q[0] * q[0] + q[1] * q[1] - length * length) / 2}};
  }
  static const std::array<ConstraintInfo, kConstraints>& constraintInfo()
  {
    static const std::array<ConstraintInfo, kConstraints> c{{{"rod", "|r| = l", "the rod's tension, N"}}};
    return c;
  }
  // The tension pulls the bob toward the pivot.
  static std::array<std::array<double, kDof>, kConstraints> constraintForceDirections(const std::array<double, kDof>& q)
  {
    const double r = std::hypot(q[0], q[1]);
    return {{{-q[0] / r, -q[1] / r}}};
  }
  void validate() const { validateParameters(*this); }
  static std::string domainViolation(const std::array<double, kDof>&) { return {}; }
};

}  // namespace

// No frames or shapes: the test draws nothing.
template <int kSign>
struct lagrangian_sim::SystemGeometry<CartesianPendulum<double, kSign>>
{
  static std::vector<FrameInfo> frames(const CartesianPendulum<double, kSign>& /*s*/) { return {}; }
  static std::vector<VisualInfo> visuals(const CartesianPendulum<double, kSign>& /*s*/, double /*density*/)
  {
    return {};
  }
};

namespace
{
TEST(EngineClosedForm, ConstraintsAndTheirDerivativesMatchClosedForm)
{
  const LagrangianEngine<CartesianPendulum<>> engine{CartesianPendulum<>()};
  ASSERT_EQ(engine.constraintCount(), 1);
  const double q[2] = {0.6, -0.9}, qd[2] = {1.5, -0.4};
  double f = 0.0, g[2] = {0.0, 0.0}, gamma = 0.0;
  engine.constraints(q, qd, &f, g, &gamma);
  EXPECT_NEAR(f, (0.36 + 0.81 - 1.0) / 2, 1e-15);
  EXPECT_NEAR(g[0], q[0], 1e-15);
  EXPECT_NEAR(g[1], q[1], 1e-15);
  EXPECT_NEAR(gamma, qd[0] * qd[0] + qd[1] * qd[1], 1e-15);
  // The unconstrained systems keep none, and a simulation refuses a model whose constraints its ODE integrators
  // could not hold rather than integrating the wrong equations.
  EXPECT_EQ(LagrangianEngine<CartPendulum<>>(CartPendulum<>()).constraintCount(), 0);
  State s{Eigen::Vector2d(0.0, -1.0), Eigen::Vector2d::Zero()};
  try
  {
    Simulation sim(std::make_shared<LagrangianEngine<CartesianPendulum<>>>(CartesianPendulum<>()), IntegratorOptions{},
                   s);
    ADD_FAILURE() << "a constrained model was accepted by an ODE simulation";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("holonomic constraints"), std::string::npos) << e.what();
  }
}

// The constrained equations of the Cartesian pendulum (m = 1 kg, l = 1 m, g = 9.81 m/s^2) against the minimal ones
// at angle phi from the downward vertical: the bob moves on the circle with phi'' = -(g / l) sin(phi), and the rod
// pulls it toward the pivot with the tension T = m (l phi'^2 + g cos(phi)). With f = (|r|^2 - l^2) / 2 the force
// G^T lambda = lambda r, so lambda = -T / l. Writing the constraint as -f flips lambda and leaves q'', G^T lambda and
// the reported tension.
TEST(EngineClosedForm, ConstrainedDynamicsGiveTheRodTensionAndTheMinimalMotion)
{
  const double g = 9.81, l = 1.0;
  const LagrangianEngine<CartesianPendulum<>> engine{CartesianPendulum<>()};
  const LagrangianEngine<CartesianPendulum<double, -1>> flipped{CartesianPendulum<double, -1>()};
  std::mt19937_64 rng(21);
  for (int i = 0; i < 100; ++i)
  {
    const double phi = uniform(rng, -3.0, 3.0), w = uniform(rng, -4.0, 4.0);
    const State s{Eigen::Vector2d(l * std::sin(phi), -l * std::cos(phi)),
                  Eigen::Vector2d(l * w * std::cos(phi), l * w * std::sin(phi))};
    const ConstrainedAcceleration c = constrainedDynamics(engine, 0.0, s, engine.zeroInput());
    const double phi_dd = -(g / l) * std::sin(phi);
    const Eigen::Vector2d expected = l * phi_dd * Eigen::Vector2d(std::cos(phi), std::sin(phi)) +
                                     l * w * w * Eigen::Vector2d(-std::sin(phi), std::cos(phi));
    ASSERT_LE((c.acceleration - expected).lpNorm<Eigen::Infinity>(), 1e-12) << "phi = " << phi;
    const double tension = l * w * w + g * std::cos(phi);
    ASSERT_NEAR(c.multipliers[0], -tension / l, 1e-12);
    EXPECT_NEAR(c.residuals[0], 0.0, 1e-15);
    EXPECT_NEAR(c.velocity_residuals[0], 0.0, 1e-15);
    const ConstrainedAcceleration f = constrainedDynamics(flipped, 0.0, s, flipped.zeroInput());
    ASSERT_NEAR(f.multipliers[0], -c.multipliers[0], 1e-12);
    ASSERT_LE((f.acceleration - c.acceleration).lpNorm<Eigen::Infinity>(), 1e-12);
    ASSERT_LE((f.constraint_force - c.constraint_force).lpNorm<Eigen::Infinity>(), 1e-12);
    // The physical force, the rod's tension, is the same however the constraint is written.
    ASSERT_NEAR(c.forces[0], tension, 1e-12);
    ASSERT_NEAR(f.forces[0], tension, 1e-12);
  }
  // Hanging at rest the rod carries the weight: T = m g.
  const State rest{Eigen::Vector2d(0.0, -l), Eigen::Vector2d::Zero()};
  EXPECT_NEAR(constrainedDynamics(engine, 0.0, rest, engine.zeroInput()).multipliers[0], -g / l, 1e-12);
  // The unconstrained systems: lambda is empty and q'' is the minimal one.
  const LagrangianEngine<CartPendulum<>> cart{CartPendulum<>()};
  const State cs{Eigen::Vector2d(0.1, 0.4), Eigen::Vector2d(0.3, -1.0)};
  const ConstrainedAcceleration none = constrainedDynamics(cart, 0.0, cs, cart.zeroInput());
  EXPECT_EQ(none.multipliers.size(), 0);
  EXPECT_LE((none.acceleration - cart.dynamics(cs, 0.0, cart.zeroInput()).acceleration).norm(), 1e-15);
}

}  // namespace
