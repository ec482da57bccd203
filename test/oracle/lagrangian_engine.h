// The test oracle: a second, independent implementation of Model from the same C++ definitions, by automatic
// differentiation in dual numbers instead of the product's symbolic derivation and compiled programs. The tests check
// the product's CompiledModel against it (and both against the closed forms); nothing in the product uses it.
//
// The Euler-Lagrange equations d/dt(dL/dq') - dL/dq = Q (notes, docs/errata.md item 9) expand, by the chain rule, to
//   M q'' + h = Q,   M = d2L/dq'2,   h = d2L/dq'dq q' + d2L/dq'dt - dL/dq,
// with Q_j = sum_i F_i . dr_i/dq_j over the particles (docs/errata.md item 4). Two derivations are provided:
//   kLagrangianHessian: differentiate any L(q, q', t) twice with nested dual numbers. Works for every Lagrangian,
//     including L + dG/dt (the notes' non-uniqueness) and the optional extraLagrangian term of a system.
//   kParticleKinematics (default): for L = sum_i m_i |r_i'|^2 / 2 - U(q) (+ extraLagrangian), the same equations in
//     the form sum_i m_i (dr_i/dq)^T r_i'' = Q - dU/dq with r_i'' = J_i q'' + (d2r_i/dq2)[q', q'] (Lagrange's form of
//     d'Alembert's principle). It needs only r_i, J_i = dr_i/dq and one second directional derivative per
//     particle, so it is several times cheaper; the tests check that it equals the Hessian derivation to rounding.
#pragma once

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Dense>

#include "oracle/dual.h"
#include "lagrangian_sim/model/model.h"
#include "oracle/small_linear_algebra.h"
#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
enum class Derivation
{
  kParticleKinematics,
  kLagrangianHessian,
};

template <class System>
class LagrangianEngine final : public Model
{
public:
  /// n generalised coordinates, N particles, m holonomic constraints kept (notes' names).
  static constexpr int kDof = System::kDof;
  static constexpr int kParticles = System::kParticles;
  static constexpr int kInputs = System::kInputs;
  static constexpr int kConstraints = ConstraintCount<System>::value;
  static_assert(BodyCount<System>::value == 0 && VelocityConstraintCount<System>::value == 0,
                "the oracle knows particles and holonomic constraints, not rigid bodies or velocity constraints");
  using Vector = Eigen::Matrix<double, kDof, 1>;
  using Matrix = Eigen::Matrix<double, kDof, kDof>;
  using InputVector = Eigen::Matrix<double, kInputs, 1>;

  /// The terms of M q'' + h = Q, and T, U, L, at one state, in scalar type B (double, or a dual for Jacobians).
  template <class B>
  struct Terms
  {
    Mat<B, kDof> mass_matrix;
    Vec<B, kDof> bias;
    Vec<B, kDof> generalized_force;
    Vec<B, kDof> acceleration;
    B kinetic_energy;
    B potential_energy;
    B lagrangian;
  };

  /// Validates the system's parameters (std::invalid_argument naming the bad one).
  explicit LagrangianEngine(const System& system, Derivation derivation = Derivation::kParticleKinematics)
      : system_(system), derivation_(derivation)
  {
    system_.validate();
    description_.name = System::kName;
    description_.title = System::kTitle;
    description_.coordinates.assign(System::coordinates().begin(), System::coordinates().end());
    description_.particles.assign(System::particles().begin(), System::particles().end());
    description_.inputs.assign(System::inputs().begin(), System::inputs().end());
    description_.eliminated_constraints = System::kEliminatedConstraints;
    if constexpr (kConstraints > 0 || IsConstrainedFormulation<System>::value)
      description_.constraints.assign(System::constraintInfo().begin(), System::constraintInfo().end());
    if constexpr (IsConstrainedFormulation<System>::value)
    {
      // The minimal formulation's default state, in these coordinates (r_i and J q'); no frames or shapes of its
      // own: a node draws and publishes the minimal formulation's.
      description_.formulation = "constrained";
      const LagrangianEngine<typename System::Minimal> minimal(system_);
      const auto& q0 = System::Minimal::kDefaultPosition;
      const auto& v0 = System::Minimal::kDefaultVelocity;
      const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q0.data(), q0.size());
      const Eigen::VectorXd qd = Eigen::Map<const Eigen::VectorXd>(v0.data(), v0.size());
      for (const Vec2<double>& r : minimal.particlePositions(q))
        description_.default_position.insert(description_.default_position.end(), {r.x, r.y});
      const Eigen::VectorXd v = minimal.particleJacobian(q) * qd;
      description_.default_velocity.assign(v.data(), v.data() + v.size());
    }
    else
    {
      description_.frames = SystemGeometry<System>::frames(system_);
      description_.default_position.assign(System::kDefaultPosition.begin(), System::kDefaultPosition.end());
      description_.default_velocity.assign(System::kDefaultVelocity.begin(), System::kDefaultVelocity.end());
    }
    description_.default_state_description = System::kDefaultStateDescription;
    for (const auto& p : System::parameters())
      description_.parameters.push_back(
          {p.name, p.symbol, p.unit, p.default_value, p.domain, p.description, system_.*(p.member)});
    if constexpr (HasOptions<System>::value)
      for (const auto& o : System::options())
        description_.options.push_back({o.name, o.get(system_), o.default_value, o.allowed, o.description});
  }

  const System& system() const { return system_; }
  Derivation derivation() const { return derivation_; }

  // ---- the energies, in any scalar type ------------------------------------------------------------------------
  /// T = sum_i m_i |r_i'|^2 / 2 with r_i' = (dr_i/dq) q', the directional derivative of r_i(q) along q'.
  template <class S>
  S kineticEnergyOf(const Vec<S, kDof>& q, const Vec<S, kDof>& qd) const
  {
    using V = Dual<S, 1>;
    Vec<V, kDof> qv;
    for (int j = 0; j < kDof; ++j)
    {
      qv[j] = V(q[j]);
      qv[j].d[0] = qd[j];
    }
    const auto r = system_.positions(qv);
    const auto m = system_.masses();
    S t(0.0);
    for (int i = 0; i < kParticles; ++i)
      t += m[i] * (r[i].x.d[0] * r[i].x.d[0] + r[i].y.d[0] * r[i].y.d[0]) / 2.0;
    return t;
  }

  /// L = T - U, plus the system's extraLagrangian term if it has one.
  template <class S>
  S lagrangianOf(const Vec<S, kDof>& q, const Vec<S, kDof>& qd, const S& t) const
  {
    S l = kineticEnergyOf(q, qd) - system_.potential(q);
    if constexpr (HasExtraLagrangian<System, S>::value)
      l += system_.extraLagrangian(q, qd, t);
    (void)t;
    return l;
  }

  // ---- the equations of motion -----------------------------------------------------------------------------------
  /// M, h, Q, q'', T, U, L at (q, q', t) with inputs u and direct generalised forces q_direct.
  /// Flattened: the system's positions, potential and forces are inlined into one body, so that the compiler shares
  /// the work they have in common (one sincos per angle) and keeps the dual numbers in registers.
  template <class B>
  LAGRANGIAN_SIM_FLATTEN Terms<B> evaluate(const Vec<B, kDof>& q, const Vec<B, kDof>& qd, const B& t,
                                           const Vec<B, kInputs>& u, const Vec<B, kDof>& q_direct) const
  {
    Terms<B> out;
    out.generalized_force = q_direct;
    if (derivation_ == Derivation::kParticleKinematics)
    {
      particleTerms(q, qd, u, out);
      if constexpr (HasExtraLagrangian<System, B>::value)
        addHessianTerms([this](const auto& a, const auto& b, const auto& c)
                        { return system_.extraLagrangian(a, b, c); },
                        q, qd, t, out);
      out.lagrangian = out.kinetic_energy - out.potential_energy;
      if constexpr (HasExtraLagrangian<System, B>::value)
        out.lagrangian += system_.extraLagrangian(q, qd, t);
    }
    else
    {
      out.mass_matrix = zeroMat<B, kDof>();
      out.bias = zeroVec<B, kDof>();
      addHessianTerms([this](const auto& a, const auto& b, const auto& c) { return this->lagrangianOf(a, b, c); }, q,
                      qd, t, out);
      addAppliedForces(q, qd, u, out.generalized_force);
      out.kinetic_energy = kineticEnergyOf(q, qd);
      out.potential_energy = system_.potential(q);
      out.lagrangian = lagrangianOf(q, qd, t);
    }
    Vec<B, kDof> rhs;
    for (int j = 0; j < kDof; ++j)
      rhs[j] = out.generalized_force[j] - out.bias[j];
    out.acceleration = solveSymmetricPositiveDefinite<B, kDof>(out.mass_matrix, rhs);
    return out;
  }

  /// q'' at (q, q', t) under inputs u and direct generalised forces.
  Vector acceleration(const Vector& q, const Vector& qd, double t, const InputVector& u,
                      const Vector& q_direct = Vector::Zero()) const
  {
    const Terms<double> terms = evaluate<double>(toArray(q), toArray(qd), t, toArray(u), toArray(q_direct));
    return toEigen(terms.acceleration);
  }

  // ---- Model ------------------------------------------------------------------------------------------------------
  const SystemDescription& description() const override { return description_; }
  /// The oracle keeps no scratch between calls: its workspace is empty.
  std::unique_ptr<ModelWorkspace> makeWorkspace() const override { return std::make_unique<ModelWorkspace>(); }
  using Model::constraintHessians;
  using Model::constraints;
  using Model::forwardDynamics;
  using Model::forwardDynamicsDerivatives;
  using Model::inverseDynamics;
  using Model::momentumTerms;
  using Model::stateViolation;

  void forwardDynamics(ModelWorkspace& /*workspace*/, const double* q, const double* qd, double t, const double* u,
                       const double* q_direct, double* qdd, double* generalized_force,
                       double* lagrangian) const override
  {
    const Terms<double> terms = evaluateAt(t, q, qd, u, q_direct);
    for (int j = 0; j < kDof; ++j)
    {
      qdd[j] = terms.acceleration[j];
      generalized_force[j] = terms.generalized_force[j];
    }
    *lagrangian = terms.lagrangian;
  }

  void forwardDynamicsDerivatives(ModelWorkspace& /*workspace*/, const double* q, const double* qd, double t,
                                  const double* u, const double* q_direct,
                                  ForwardDynamicsDerivatives& out) const override
  {
    constexpr int kWidth = 2 * kDof + kInputs;
    using B = Dual<double, kWidth>;
    Vec<B, kDof> qa, qda, qf;
    Vec<B, kInputs> ua;
    for (int j = 0; j < kDof; ++j)
    {
      qa[j] = B::variable(q[j], j);
      qda[j] = B::variable(qd[j], kDof + j);
      qf[j] = B(q_direct ? q_direct[j] : 0.0);
    }
    for (int k = 0; k < kInputs; ++k)
      ua[k] = B::variable(u[k], 2 * kDof + k);
    const Terms<B> terms = evaluate<B>(qa, qda, B(t), ua, qf);
    out.acceleration.resize(kDof, kWidth);
    out.generalized_force.resize(kDof, kWidth);
    out.lagrangian.resize(kWidth);
    out.generalized_force_value.resize(kDof);
    for (int j = 0; j < kDof; ++j)
      out.generalized_force_value[j] = terms.generalized_force[j].v;
    for (int c = 0; c < kWidth; ++c)
    {
      for (int j = 0; j < kDof; ++j)
      {
        out.acceleration(j, c) = terms.acceleration[j].d[c];
        out.generalized_force(j, c) = terms.generalized_force[j].d[c];
      }
      out.lagrangian[c] = terms.lagrangian.d[c];
    }
  }

  void momentumTerms(ModelWorkspace& /*workspace*/, const double* q, const double* qd, double t, const double* u,
                     const double* q_direct, bool with_derivatives, MomentumTerms& out) const override
  {
    out.momentum.resize(kDof);
    out.force.resize(kDof);
    out.generalized_force.resize(kDof);
    if (with_derivatives)
    {
      using B = Dual<double, 2 * kDof>;  // along (q, q')
      pointTerms<B>(t, q, qd, u, q_direct, out);
    }
    else
      pointTerms<double>(t, q, qd, u, q_direct, out);
  }

  LagrangianPartials lagrangianPartials(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) const override
  {
    checkSize("q", q, kDof);
    checkSize("q'", qd, kDof);
    const auto d =
        differentiate<true>([this](const auto& a, const auto& b, const auto& c) { return this->lagrangianOf(a, b, c); },
                            toArray(q), toArray(qd), t);
    // Straight into the dynamic types: a fixed 1 x 1 Eigen temporary assigned to a dynamic one trips GCC 12's
    // -Warray-bounds on the vectorised copy.
    const auto vec = [](const Vec<double, kDof>& a)
    { return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(a.data(), kDof)); };
    const auto mat = [](const Mat<double, kDof>& a)
    {
      Eigen::MatrixXd m(kDof, kDof);
      for (int i = 0; i < kDof; ++i)
        for (int j = 0; j < kDof; ++j)
          m(i, j) = a[i][j];
      return m;
    };
    LagrangianPartials p;
    p.lagrangian = d.lagrangian;
    p.dL_dq = vec(d.dL_dq);
    p.dL_dqd = vec(d.dL_dqd);
    p.d2L_dqd_dt = vec(d.d2L_dqd_dt);
    p.d2L_dq2 = mat(d.d2L_dq2);
    p.d2L_dqd2 = mat(d.d2L_dqd2);
    p.d2L_dqd_dq = mat(d.d2L_dqd_dq);
    return p;
  }

  int constraintCount() const override { return kConstraints; }

  // Two dual layers on q, as in particleTerms: the inner one along q' gives f' = G q', the outer one along each e_j
  // gives G's columns and d/dq_j (G q'), whose contraction with q' is (d2f/dq2)[q', q'].
  void constraints(ModelWorkspace& /*workspace*/, const double* q, const double* qd, double* f, double* jacobian,
                   double* velocity_product) const override
  {
    if constexpr (kConstraints > 0)
    {
      using In = Dual<double, 1>;
      using Out = Dual<In, kDof>;
      Vec<Out, kDof> qx;
      for (int j = 0; j < kDof; ++j)
      {
        qx[j] = Out(In(q[j]));
        qx[j].v.d[0] = qd ? qd[j] : 0.0;
        qx[j].d[j] = In(1.0);
      }
      const std::array<Out, kConstraints> c = system_.constraints(qx);
      for (int i = 0; i < kConstraints; ++i)
      {
        if (f)
          f[i] = c[i].v.v;
        double product = 0.0;
        for (int j = 0; j < kDof; ++j)
        {
          if (jacobian)
            jacobian[j * kConstraints + i] = c[i].d[j].v;
          product += c[i].d[j].d[0] * (qd ? qd[j] : 0.0);
        }
        if (velocity_product)
          velocity_product[i] = product;
      }
    }
    else
    {
      (void)q, (void)qd, (void)f, (void)jacobian, (void)velocity_product;
    }
  }

  void constraintHessians(ModelWorkspace& /*workspace*/, const double* q, double* hessians) const override
  {
    if constexpr (kConstraints > 0)
    {
      using In = Dual<double, kDof>;
      using Out = Dual<In, kDof>;
      Vec<Out, kDof> qx;
      for (int j = 0; j < kDof; ++j)
      {
        qx[j] = Out(In::variable(q[j], j));
        qx[j].d[j] = In(1.0);
      }
      const std::array<Out, kConstraints> c = system_.constraints(qx);
      for (int k = 0; k < kConstraints; ++k)
        for (int j = 0; j < kDof; ++j)
          for (int i = 0; i < kDof; ++i)
            hessians[k * kDof * kDof + j * kDof + i] = c[k].d[i].d[j];
    }
    else
    {
      (void)q, (void)hessians;
    }
  }

  void constraintForces(const double* q, const double* multipliers, double* forces) const override
  {
    if constexpr (kConstraints > 0)
    {
      Vec<double, kDof> qa;
      for (int j = 0; j < kDof; ++j)
        qa[j] = q[j];
      double g[kConstraints * kDof];
      constraints(q, nullptr, nullptr, g, nullptr);
      const auto directions = system_.constraintForceDirections(qa);
      for (int k = 0; k < kConstraints; ++k)
      {
        double along = 0.0;  // G_k . d_k
        for (int j = 0; j < kDof; ++j)
          along += g[j * kConstraints + k] * directions[k][j];
        forces[k] = multipliers[k] * along;
      }
    }
    else
    {
      (void)q, (void)multipliers, (void)forces;
    }
  }

  void inverseDynamics(ModelWorkspace& /*workspace*/, const double* q, const double* qd, double t, const double* qdd,
                       const double* u, const double* q_direct, bool with_derivatives,
                       InverseDynamics& out) const override
  {
    out.residual.resize(kDof);
    out.generalized_force.resize(kDof);
    if (!with_derivatives)
    {
      const Terms<double> terms = evaluateAt(t, q, qd, u, q_direct);
      for (int j = 0; j < kDof; ++j)
      {
        double tau = terms.bias[j] - terms.generalized_force[j];
        for (int k = 0; k < kDof; ++k)
          tau += terms.mass_matrix[j][k] * qdd[k];
        out.residual[j] = tau;
        out.generalized_force[j] = terms.generalized_force[j];
      }
      out.lagrangian = terms.lagrangian;
      return;
    }
    constexpr int kWidth = 2 * kDof;
    using B = Dual<double, kWidth>;
    Vec<B, kDof> qa, qda, qf;
    Vec<B, kInputs> ua;
    for (int j = 0; j < kDof; ++j)
    {
      qa[j] = B::variable(q[j], j);
      qda[j] = B::variable(qd[j], kDof + j);
      qf[j] = B(q_direct ? q_direct[j] : 0.0);
    }
    for (int k = 0; k < kInputs; ++k)
      ua[k] = B(u[k]);
    const Terms<B> terms = evaluate<B>(qa, qda, B(t), ua, qf);
    out.mass_matrix.resize(kDof, kDof);
    out.residual_derivatives.resize(kDof, kWidth);
    out.generalized_force_derivatives.resize(kDof, kWidth);
    out.lagrangian_derivatives.resize(kWidth);
    for (int j = 0; j < kDof; ++j)
    {
      B tau = terms.bias[j] - terms.generalized_force[j];
      for (int k = 0; k < kDof; ++k)
      {
        tau += terms.mass_matrix[j][k] * qdd[k];
        out.mass_matrix(j, k) = terms.mass_matrix[j][k].v;
      }
      out.residual[j] = tau.v;
      out.generalized_force[j] = terms.generalized_force[j].v;
      for (int c = 0; c < kWidth; ++c)
      {
        out.residual_derivatives(j, c) = tau.d[c];
        out.generalized_force_derivatives(j, c) = terms.generalized_force[j].d[c];
      }
    }
    out.lagrangian = terms.lagrangian.v;
    for (int c = 0; c < kWidth; ++c)
      out.lagrangian_derivatives[c] = terms.lagrangian.d[c];
  }

  Dynamics dynamics(const State& state, double t, const Input& input) const override
  {
    checkShape(state);
    checkInput(input);
    Vec<double, kDof> qf = zeroVec<double, kDof>();
    if (input.generalized.size() == kDof)
      qf = toArray(Vector(input.generalized));
    const Terms<double> terms = evaluate<double>(toArray(Vector(state.position)), toArray(Vector(state.velocity)), t,
                                                 toArray(InputVector(input.applied)), qf);
    Dynamics d;
    d.mass_matrix = toEigen(terms.mass_matrix);
    d.bias = toEigen(terms.bias);
    d.generalized_force = toEigen(terms.generalized_force);
    d.acceleration = toEigen(terms.acceleration);
    d.kinetic_energy = terms.kinetic_energy;
    d.potential_energy = terms.potential_energy;
    d.lagrangian = terms.lagrangian;
    // h = p . q' - L: T + U for L = T - U (T quadratic in q'); from the momenta when the system adds to L.
    d.jacobi_integral = d.kinetic_energy + d.potential_energy;
    if constexpr (HasExtraLagrangian<System, double>::value)
    {
      // p . q' = d/de L(q, q' (1 + e)) at e = 0: one dual number along q' itself.
      using D = Dual<double, 1>;
      Vec<D, kDof> qa, qda;
      for (int j = 0; j < kDof; ++j)
      {
        qa[j] = D(state.position[j]);
        qda[j] = D(state.velocity[j]);
        qda[j].d[0] = state.velocity[j];
      }
      const D l = lagrangianOf(qa, qda, D(t));
      d.jacobi_integral = l.d[0] - l.v;
    }
    return d;
  }

  double potentialEnergy(const Eigen::VectorXd& q, double /*t*/) const override  // the built-in systems are scleronomic
  {
    checkSize("q", q, kDof);
    return system_.potential(toArray(Vector(q)));
  }

  std::vector<Vec2<double>> particlePositions(const Eigen::VectorXd& q) const override
  {
    checkSize("q", q, kDof);
    const auto r = system_.positions(toArray(Vector(q)));
    return std::vector<Vec2<double>>(r.begin(), r.end());
  }

  Eigen::MatrixXd particleJacobian(const Eigen::VectorXd& q) const override
  {
    checkSize("q", q, kDof);
    using D = Dual<double, kDof>;
    Vec<D, kDof> qx;
    for (int j = 0; j < kDof; ++j)
      qx[j] = D::variable(q[j], j);
    const auto r = system_.positions(qx);
    Eigen::MatrixXd jacobian(2 * kParticles, kDof);
    for (int i = 0; i < kParticles; ++i)
      for (int j = 0; j < kDof; ++j)
      {
        jacobian(2 * i, j) = r[i].x.d[j];
        jacobian(2 * i + 1, j) = r[i].y.d[j];
      }
    return jacobian;
  }

  std::string stateViolation(ModelWorkspace& /*workspace*/, const double* q, const double* qd, double t,
                             const double* u = nullptr, const double* q_direct = nullptr) const override
  {
    Vec<double, kDof> qa, qda, qf = zeroVec<double, kDof>();
    Vec<double, kInputs> ua = zeroVec<double, kInputs>();
    for (int j = 0; j < kDof; ++j)
    {
      qa[j] = q[j];
      qda[j] = qd[j];
      if (q_direct)
        qf[j] = q_direct[j];
    }
    for (int k = 0; k < kInputs && u; ++k)
      ua[k] = u[k];
    const std::string outside = system_.domainViolation(qa);
    if (!outside.empty())
      return "position outside the domain: " + outside;
    const std::vector<CoordinateInfo> coordinates(System::coordinates().begin(), System::coordinates().end());
    Terms<double> terms;
    try
    {
      terms = evaluate<double>(qa, qda, t, ua, qf);
    }
    catch (const std::domain_error& e)
    {
      return std::string("the equations of motion are not defined here: ") + e.what();
    }
    double m[kDof * kDof];
    for (int j = 0; j < kDof; ++j)
      for (int k = 0; k < kDof; ++k)
        m[j * kDof + k] = terms.mass_matrix[j][k];
    std::string why = massMatrixViolation(m, kDof, coordinates, kSolveDigits);
    if (!why.empty())
      return "the equations of motion are not defined here: " + why;
    // Numbers first, words only for a state that fails: this runs every output step.
    bool finite =
        std::isfinite(terms.kinetic_energy) && std::isfinite(terms.potential_energy) && std::isfinite(terms.lagrangian);
    for (int j = 0; j < kDof; ++j)
      finite = finite && std::isfinite(terms.bias[j]) && std::isfinite(terms.generalized_force[j]) &&
               std::isfinite(terms.acceleration[j]);
    if (finite)
      return {};
    std::ostringstream msg;
    msg << "the equations of motion are not defined here: ";
    if (!std::isfinite(terms.kinetic_energy))
      msg << "the kinetic energy T (J) is " << terms.kinetic_energy;
    else if (!std::isfinite(terms.potential_energy))
      msg << "the potential energy U (J) is " << terms.potential_energy;
    else if (!std::isfinite(terms.lagrangian))
      msg << "the Lagrangian L (J) is " << terms.lagrangian;
    else
    {
      // An infinite Q makes every q'' NaN: name the cause.
      int j = 0;
      while (j < kDof && std::isfinite(terms.generalized_force[j]))
        ++j;
      if (j < kDof)
        msg << "the generalised force Q_" << coordinates[j].name << " is " << terms.generalized_force[j]
            << " under the inputs";
      else
        for (j = 0; j < kDof; ++j)
          if (!std::isfinite(terms.bias[j]) || !std::isfinite(terms.acceleration[j]))
          {
            msg << "the bias term h_" << coordinates[j].name << " is " << terms.bias[j] << " and the acceleration "
                << terms.acceleration[j];
            break;
          }
    }
    return msg.str();
  }

private:
  // evaluate() on the Model interface's raw arguments (q_direct null: zero).
  Terms<double> evaluateAt(double t, const double* q, const double* qd, const double* u, const double* q_direct) const
  {
    Vec<double, kDof> qa, qda, qf;
    Vec<double, kInputs> ua;
    for (int j = 0; j < kDof; ++j)
    {
      qa[j] = q[j];
      qda[j] = qd[j];
      qf[j] = q_direct ? q_direct[j] : 0.0;
    }
    for (int k = 0; k < kInputs; ++k)
      ua[k] = u[k];
    return evaluate<double>(qa, qda, t, ua, qf);
  }

  template <class B>
  struct Derivatives
  {
    B lagrangian;
    Vec<B, kDof> dL_dq, dL_dqd, d2L_dqd_dt;
    Mat<B, kDof> d2L_dqd2, d2L_dqd_dq, d2L_dq2;
  };

  // Nested duals: the outer layer differentiates along each q'_j (giving p_j = dL/dq'_j) and, with kWithPositions,
  // along each q_j too; the inner one along each q'_k, each q_k and t. So outer-j/inner-k entries are the second
  // partials and the outer value's inner entries the first partials. The equations of motion need only the q'
  // rows; d2L/dq2 (for a discrete Lagrangian's Jacobians) doubles the outer layer, so it is asked for separately.
  template <bool kWithPositions, class F, class B>
  Derivatives<B> differentiate(const F& lagrangian, const Vec<B, kDof>& q, const Vec<B, kDof>& qd, const B& t) const
  {
    constexpr int kOuter = kWithPositions ? 2 * kDof : kDof;
    using In = Dual<B, 2 * kDof + 1>;
    using Out = Dual<In, kOuter>;
    Vec<Out, kDof> qx, qdx;
    for (int j = 0; j < kDof; ++j)
    {
      qx[j] = Out(In::variable(q[j], kDof + j));
      qdx[j] = Out(In::variable(qd[j], j));
      qdx[j].d[j] = In(B(1.0));
      if constexpr (kWithPositions)
        qx[j].d[kDof + j] = In(B(1.0));
    }
    const Out tx(In::variable(t, 2 * kDof));
    const Out l = lagrangian(qx, qdx, tx);
    Derivatives<B> d;
    d.lagrangian = l.v.v;
    for (int j = 0; j < kDof; ++j)
    {
      d.dL_dq[j] = l.v.d[kDof + j];
      d.dL_dqd[j] = l.d[j].v;
      d.d2L_dqd_dt[j] = l.d[j].d[2 * kDof];
      for (int k = 0; k < kDof; ++k)
      {
        d.d2L_dqd2[j][k] = l.d[j].d[k];
        d.d2L_dqd_dq[j][k] = l.d[j].d[kDof + k];
        if constexpr (kWithPositions)
          d.d2L_dq2[j][k] = l.d[kDof + j].d[kDof + k];
        else
          d.d2L_dq2[j][k] = B(0.0);
      }
    }
    return d;
  }

  // dL/dq', dL/dq + Q and L at (t, q, q'): an inner dual layer along (q, q') gives L's gradient; B = double for the
  // values, or a dual along (q, q') for their Jacobians.
  template <class B>
  void pointTerms(double t, const double* q, const double* qd, const double* u, const double* q_direct,
                  MomentumTerms& out) const
  {
    Vec<B, kDof> qb, vb, momentum, force, generalized;
    Vec<B, kInputs> ub;
    for (int j = 0; j < kDof; ++j)
    {
      qb[j] = B(q[j]);
      vb[j] = B(qd[j]);
      if constexpr (!std::is_same_v<B, double>)
      {
        qb[j].d[j] = 1.0;
        vb[j].d[kDof + j] = 1.0;
      }
      generalized[j] = B(q_direct ? q_direct[j] : 0.0);
    }
    for (int k = 0; k < kInputs; ++k)
      ub[k] = B(u[k]);
    B lagrangian;
    if (derivation_ == Derivation::kParticleKinematics && !HasExtraLagrangian<System, B>::value)
      lagrangian = particleMomentumTerms(qb, vb, ub, momentum, force, generalized);
    else
    {
      using In = Dual<B, 2 * kDof>;
      Vec<In, kDof> qx, vx;
      for (int j = 0; j < kDof; ++j)
      {
        qx[j] = In(qb[j]);
        qx[j].d[j] = B(1.0);
        vx[j] = In(vb[j]);
        vx[j].d[kDof + j] = B(1.0);
      }
      const In l = lagrangianOf(qx, vx, In(B(t)));
      addAppliedForces(qb, vb, ub, generalized);
      for (int j = 0; j < kDof; ++j)
      {
        momentum[j] = l.d[kDof + j];
        force[j] = l.d[j] + generalized[j];
      }
      lagrangian = l.v;
    }
    if constexpr (std::is_same_v<B, double>)
    {
      for (int j = 0; j < kDof; ++j)
      {
        out.momentum[j] = momentum[j];
        out.force[j] = force[j];
        out.generalized_force[j] = generalized[j];
      }
      out.lagrangian = lagrangian;
    }
    else
    {
      out.momentum_jacobian.resize(kDof, 2 * kDof);
      out.force_jacobian.resize(kDof, 2 * kDof);
      for (int j = 0; j < kDof; ++j)
      {
        out.momentum[j] = momentum[j].v;
        out.force[j] = force[j].v;
        out.generalized_force[j] = generalized[j].v;
        for (int c = 0; c < 2 * kDof; ++c)
        {
          out.momentum_jacobian(j, c) = momentum[j].d[c];
          out.force_jacobian(j, c) = force[j].d[c];
        }
      }
      out.lagrangian = lagrangian.v;
    }
  }

  // The same for L = sum_i m_i |r_i'|^2 / 2 - U from the one evaluation of the positions that particleTerms makes:
  // with r_i' = J_i q' (the inner dual layer) and d(r_i')/dq_j (the outer one), p_j = sum_i m_i r_i' . dr_i/dq_j and
  // dT/dq_j = sum_i m_i r_i' . d(r_i')/dq_j. Adds Q to `generalized`, returns L.
  template <class B>
  B particleMomentumTerms(const Vec<B, kDof>& q, const Vec<B, kDof>& qd, const Vec<B, kInputs>& u,
                          Vec<B, kDof>& momentum, Vec<B, kDof>& force, Vec<B, kDof>& generalized) const
  {
    using Out = Dual<Dual<B, 1>, kDof>;
    for (int j = 0; j < kDof; ++j)
      momentum[j] = force[j] = B(0.0);
    const auto r = positionsWithDerivatives(q, qd);
    const auto m = system_.masses();
    const auto f = system_.appliedForces(q, qd, u);
    B twice_t(0.0);
    for (int i = 0; i < kParticles; ++i)
    {
      const Out* components[2] = {&r[i].x, &r[i].y};
      const B applied[2] = {f[i].x, f[i].y};
      for (int c = 0; c < 2; ++c)
      {
        const Out& rc = *components[c];
        const B velocity = rc.v.d[0];
        const B weighted = m[i] * velocity;
        twice_t += weighted * velocity;
        for (int j = 0; j < kDof; ++j)
        {
          momentum[j] += weighted * rc.d[j].v;
          force[j] += weighted * rc.d[j].d[0];
          generalized[j] += applied[c] * rc.d[j].v;
        }
      }
    }
    const Dual<B, kDof> potential = potentialWithGradient(q);
    for (int j = 0; j < kDof; ++j)
      force[j] += generalized[j] - potential.d[j];
    return twice_t / 2.0 - potential.v;
  }

  // Adds the Euler-Lagrange terms of a Lagrangian (or Lagrangian term) to M and h.
  template <class F, class B>
  void addHessianTerms(const F& lagrangian, const Vec<B, kDof>& q, const Vec<B, kDof>& qd, const B& t,
                       Terms<B>& out) const
  {
    const Derivatives<B> d = differentiate<false>(lagrangian, q, qd, t);
    for (int j = 0; j < kDof; ++j)
    {
      B h = d.d2L_dqd_dt[j] - d.dL_dq[j];
      for (int k = 0; k < kDof; ++k)
      {
        h += d.d2L_dqd_dq[j][k] * qd[k];
        out.mass_matrix[j][k] += d.d2L_dqd2[j][k];
      }
      out.bias[j] += h;
    }
  }

  // Q_j += sum_i F_i . dr_i/dq_j, with the Jacobian from one dual evaluation of the positions.
  template <class B>
  void addAppliedForces(const Vec<B, kDof>& q, const Vec<B, kDof>& qd, const Vec<B, kInputs>& u,
                        Vec<B, kDof>& generalized) const
  {
    using D = Dual<B, kDof>;
    Vec<D, kDof> qx;
    for (int j = 0; j < kDof; ++j)
      qx[j] = D::variable(q[j], j);
    const auto r = system_.positions(qx);
    const auto f = system_.appliedForces(q, qd, u);
    for (int i = 0; i < kParticles; ++i)
      for (int j = 0; j < kDof; ++j)
        generalized[j] += f[i].x * r[i].x.d[j] + f[i].y * r[i].y.d[j];
  }

  // r_i(q) with two derivative layers on each q_j: the inner one along q' (r.v.d[0] = r' = J q'), the outer one along
  // e_j (r.d[j].v = dr/dq_j, r.d[j].d[0] = d/dq_j (J q')).
  template <class B>
  auto positionsWithDerivatives(const Vec<B, kDof>& q, const Vec<B, kDof>& qd) const
  {
    using In = Dual<B, 1>;
    using Out = Dual<In, kDof>;
    Vec<Out, kDof> qx;
    for (int j = 0; j < kDof; ++j)
    {
      qx[j] = Out(In(q[j]));
      qx[j].v.d[0] = qd[j];
      qx[j].d[j] = In(B(1.0));
    }
    return system_.positions(qx);
  }

  // U and dU/dq from one first-order dual evaluation.
  template <class B>
  Dual<B, kDof> potentialWithGradient(const Vec<B, kDof>& q) const
  {
    using D = Dual<B, kDof>;
    Vec<D, kDof> qu;
    for (int j = 0; j < kDof; ++j)
      qu[j] = D::variable(q[j], j);
    return system_.potential(qu);
  }

  // The particle-kinematics derivation. Each q_j carries two derivative layers: the inner one along q' (so r.v.d[0]
  // is r' = J q'), the outer one along e_j (so r.d[j].v = dr/dq_j and r.d[j].d[0] = d/dq_j (J q'), whose contraction
  // with q' is the velocity-product acceleration (d2r/dq2)[q', q']).
  template <class B>
  void particleTerms(const Vec<B, kDof>& q, const Vec<B, kDof>& qd, const Vec<B, kInputs>& u, Terms<B>& out) const
  {
    using Out = Dual<Dual<B, 1>, kDof>;
    const auto r = positionsWithDerivatives(q, qd);
    const auto m = system_.masses();
    const auto f = system_.appliedForces(q, qd, u);

    out.mass_matrix = zeroMat<B, kDof>();
    out.bias = zeroVec<B, kDof>();
    B twice_t(0.0);
    for (int i = 0; i < kParticles; ++i)
    {
      const Out* components[2] = {&r[i].x, &r[i].y};
      const B force[2] = {f[i].x, f[i].y};
      for (int c = 0; c < 2; ++c)
      {
        const Out& rc = *components[c];
        B jac[kDof];
        B velocity_product(0.0);
        for (int k = 0; k < kDof; ++k)
        {
          jac[k] = rc.d[k].v;
          velocity_product += rc.d[k].d[0] * qd[k];
        }
        const B velocity = rc.v.d[0];
        twice_t += m[i] * velocity * velocity;
        for (int j = 0; j < kDof; ++j)
        {
          const B mj = m[i] * jac[j];
          out.bias[j] += mj * velocity_product;
          out.generalized_force[j] += force[c] * jac[j];
          for (int k = 0; k <= j; ++k)
            out.mass_matrix[j][k] += mj * jac[k];
        }
      }
    }
    for (int j = 0; j < kDof; ++j)
      for (int k = j + 1; k < kDof; ++k)
        out.mass_matrix[j][k] = out.mass_matrix[k][j];
    out.kinetic_energy = twice_t / 2.0;

    const Dual<B, kDof> potential = potentialWithGradient(q);
    out.potential_energy = potential.v;
    for (int j = 0; j < kDof; ++j)
      out.bias[j] += potential.d[j];
  }

  // Sizes and finiteness: what every read of a state needs. Whether the equations are defined there is judged once,
  // where a state enters (checkState).
  static void checkShape(const State& state)
  {
    checkSize("position", state.position, kDof);
    checkSize("velocity", state.velocity, kDof);
    for (int j = 0; j < kDof; ++j)
    {
      checkFinite("position", j, state.position[j]);
      checkFinite("velocity", j, state.velocity[j]);
    }
  }
  static void checkSize(const char* what, const Eigen::VectorXd& v, int n)
  {
    if (v.size() != n)
      throw std::invalid_argument(std::string(System::kName) + ": " + what + " has " + std::to_string(v.size()) +
                                  " entries, expected " + std::to_string(n));
  }
  static void checkFinite(const char* what, int j, double v)
  {
    if (std::isfinite(v))
      return;
    std::ostringstream msg;
    msg << System::kName << ": " << what << " of '" << System::coordinates()[j].name << "' is " << v
        << ", expected a finite number";
    throw std::invalid_argument(msg.str());
  }

  static Vec<double, kDof> toArray(const Eigen::VectorXd& v)
  {
    Vec<double, kDof> a;
    for (int i = 0; i < kDof; ++i)
      a[i] = v[i];
    return a;
  }
  template <int K>
  static Vec<double, K> toArray(const Eigen::Matrix<double, K, 1>& v)
  {
    Vec<double, K> a;
    for (int i = 0; i < K; ++i)
      a[i] = v[i];
    return a;
  }
  template <std::size_t K>
  static Eigen::Matrix<double, static_cast<int>(K), 1> toEigen(const std::array<double, K>& a)
  {
    Eigen::Matrix<double, static_cast<int>(K), 1> v;
    for (int i = 0; i < static_cast<int>(K); ++i)
      v[i] = a[i];
    return v;
  }
  template <std::size_t K>
  static Eigen::Matrix<double, static_cast<int>(K), static_cast<int>(K)> toEigen(
      const std::array<std::array<double, K>, K>& a)
  {
    Eigen::Matrix<double, static_cast<int>(K), static_cast<int>(K)> m;
    for (int i = 0; i < static_cast<int>(K); ++i)
      for (int j = 0; j < static_cast<int>(K); ++j)
        m(i, j) = a[i][j];
    return m;
  }

  System system_;
  Derivation derivation_;
  SystemDescription description_;
};

}  // namespace lagrangian_sim
