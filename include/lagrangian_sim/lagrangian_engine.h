// The Lagrangian engine: from a system definition (system.h) to its equations of motion, by automatic
// differentiation. No equation of motion is typed by hand anywhere.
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

#include "lagrangian_sim/dual.h"
#include "lagrangian_sim/model.h"
#include "lagrangian_sim/small_linear_algebra.h"
#include "lagrangian_sim/system.h"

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
  static constexpr int N = System::kDof;
  static constexpr int kP = System::kParticles;
  static constexpr int kI = System::kInputs;
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  using InputVector = Eigen::Matrix<double, kI, 1>;

  /// The terms of M q'' + h = Q, and T, U, L, at one state, in scalar type B (double, or a dual for Jacobians).
  template <class B>
  struct Terms
  {
    Mat<B, N> mass_matrix;
    Vec<B, N> bias;
    Vec<B, N> generalized_force;
    Vec<B, N> acceleration;
    B kinetic_energy;
    B potential_energy;
    B lagrangian;
  };

  /// First and second partial derivatives of L at one state (kLagrangianHessian's raw material).
  struct LagrangianPartials
  {
    double lagrangian;
    Vector dL_dq;
    Vector dL_dqd;  ///< generalised momenta p = dL/dq'
    Matrix d2L_dqd2;
    Matrix d2L_dqd_dq;  ///< (j, k) = d2L / dq'_j dq_k
    Vector d2L_dqd_dt;
  };

  /// Validates the system's parameters (std::invalid_argument naming the bad one).
  explicit LagrangianEngine(const System& system, Derivation derivation = Derivation::kParticleKinematics)
      : system_(system), derivation_(derivation)
  {
    system_.validate();
    description_.name = System::kName;
    description_.coordinates.assign(System::coordinates().begin(), System::coordinates().end());
    description_.particles.assign(System::particles().begin(), System::particles().end());
    description_.inputs.assign(System::inputs().begin(), System::inputs().end());
    description_.eliminated_constraints = System::kEliminatedConstraints;
    const auto frames = system_.frames();
    description_.frames.assign(frames.begin(), frames.end());
    description_.default_position.assign(System::kDefaultPosition.begin(), System::kDefaultPosition.end());
    description_.default_velocity.assign(System::kDefaultVelocity.begin(), System::kDefaultVelocity.end());
    for (const auto& p : System::parameters())
      description_.parameters.push_back({p.name, p.symbol, p.unit, system_.*(p.member)});
    if constexpr (HasOptions<System>::value)
      for (const auto& o : System::options())
        description_.options.push_back({o.name, o.get(system_)});
  }

  const System& system() const { return system_; }
  Derivation derivation() const { return derivation_; }

  // ---- the energies, in any scalar type ------------------------------------------------------------------------
  /// T = sum_i m_i |r_i'|^2 / 2 with r_i' = (dr_i/dq) q', the directional derivative of r_i(q) along q'.
  template <class S>
  S kineticEnergyT(const Vec<S, N>& q, const Vec<S, N>& qd) const
  {
    using V = Dual<S, 1>;
    Vec<V, N> qv;
    for (int j = 0; j < N; ++j)
    {
      qv[j] = V(q[j]);
      qv[j].d[0] = qd[j];
    }
    const auto r = system_.positions(qv);
    const auto m = system_.masses();
    S t(0.0);
    for (int i = 0; i < kP; ++i)
      t += m[i] * (r[i].x.d[0] * r[i].x.d[0] + r[i].y.d[0] * r[i].y.d[0]) / 2.0;
    return t;
  }

  /// L = T - U, plus the system's extraLagrangian term if it has one.
  template <class S>
  S lagrangianT(const Vec<S, N>& q, const Vec<S, N>& qd, const S& t) const
  {
    S l = kineticEnergyT(q, qd) - system_.potential(q);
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
  LAGRANGIAN_SIM_FLATTEN Terms<B> evaluate(const Vec<B, N>& q, const Vec<B, N>& qd, const B& t, const Vec<B, kI>& u,
                                           const Vec<B, N>& q_direct) const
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
      out.mass_matrix = zeroMat<B, N>();
      out.bias = zeroVec<B, N>();
      addHessianTerms([this](const auto& a, const auto& b, const auto& c) { return lagrangianT(a, b, c); }, q, qd, t,
                      out);
      addAppliedForces(q, qd, u, out.generalized_force);
      out.kinetic_energy = kineticEnergyT(q, qd);
      out.potential_energy = system_.potential(q);
      out.lagrangian = lagrangianT(q, qd, t);
    }
    Vec<B, N> rhs;
    for (int j = 0; j < N; ++j)
      rhs[j] = out.generalized_force[j] - out.bias[j];
    out.acceleration = solveSymmetricPositiveDefinite<B, N>(out.mass_matrix, rhs);
    return out;
  }

  /// q'' at (q, q', t) under inputs u and direct generalised forces.
  Vector acceleration(const Vector& q, const Vector& qd, double t, const InputVector& u,
                      const Vector& q_direct = Vector::Zero()) const
  {
    const Terms<double> terms = evaluate<double>(toArray(q), toArray(qd), t, toArray(u), toArray(q_direct));
    return toEigen(terms.acceleration);
  }

  /// L and its first and second partial derivatives, by nested dual numbers on L itself.
  LagrangianPartials lagrangianPartials(const Vector& q, const Vector& qd, double t) const
  {
    const auto d = differentiate([this](const auto& a, const auto& b, const auto& c) { return lagrangianT(a, b, c); },
                                 toArray(q), toArray(qd), t);
    LagrangianPartials p;
    p.lagrangian = d.lagrangian;
    p.dL_dq = toEigen(d.dL_dq);
    p.dL_dqd = toEigen(d.dL_dqd);
    p.d2L_dqd2 = toEigen(d.d2L_dqd2);
    p.d2L_dqd_dq = toEigen(d.d2L_dqd_dq);
    p.d2L_dqd_dt = toEigen(d.d2L_dqd_dt);
    return p;
  }

  // ---- Model ------------------------------------------------------------------------------------------------------
  const SystemDescription& description() const override { return description_; }

  void stateDerivative(double t, const double* x, const double* u, const double* q_direct, double* xdot) const override
  {
    Vec<double, N> q, qd, qf;
    Vec<double, kI> ui;
    for (int j = 0; j < N; ++j)
    {
      q[j] = x[j];
      qd[j] = x[N + j];
      qf[j] = q_direct ? q_direct[j] : 0.0;
    }
    for (int k = 0; k < kI; ++k)
      ui[k] = u[k];
    const Terms<double> terms = evaluate<double>(q, qd, t, ui, qf);
    double power = 0.0;
    for (int j = 0; j < N; ++j)
    {
      xdot[j] = qd[j];
      xdot[N + j] = terms.acceleration[j];
      power += terms.generalized_force[j] * qd[j];
    }
    xdot[2 * N] = power;
    xdot[2 * N + 1] = terms.lagrangian;
  }

  void stateJacobian(double t, const double* x, const double* u, const double* q_direct,
                     double* jacobian) const override
  {
    using B = Dual<double, 2 * N>;
    constexpr int kSize = 2 * N + 2;
    Vec<B, N> q, qd, qf;
    Vec<B, kI> ui;
    for (int j = 0; j < N; ++j)
    {
      q[j] = B::variable(x[j], j);
      qd[j] = B::variable(x[N + j], N + j);
      qf[j] = B(q_direct ? q_direct[j] : 0.0);
    }
    for (int k = 0; k < kI; ++k)
      ui[k] = B(u[k]);
    const Terms<B> terms = evaluate<B>(q, qd, B(t), ui, qf);
    B power(0.0);
    for (int j = 0; j < N; ++j)
      power += terms.generalized_force[j] * qd[j];
    for (int c = 0; c < kSize; ++c)
      for (int r = 0; r < kSize; ++r)
        jacobian[c * kSize + r] = 0.0;
    for (int c = 0; c < 2 * N; ++c)
    {
      for (int j = 0; j < N; ++j)
      {
        jacobian[c * kSize + j] = (c == N + j) ? 1.0 : 0.0;
        jacobian[c * kSize + N + j] = terms.acceleration[j].d[c];
      }
      jacobian[c * kSize + 2 * N] = power.d[c];
      jacobian[c * kSize + 2 * N + 1] = terms.lagrangian.d[c];
    }
  }

  Dynamics dynamics(const State& state, double t, const Input& input) const override
  {
    checkShape(state);
    checkInput(input);
    Vec<double, N> qf = zeroVec<double, N>();
    if (input.generalized.size() == N)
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
    return d;
  }

  double kineticEnergy(const State& state) const override
  {
    checkShape(state);
    return kineticEnergyT<double>(toArray(Vector(state.position)), toArray(Vector(state.velocity)));
  }

  double potentialEnergy(const Eigen::VectorXd& q) const override
  {
    checkSize("q", q, N);
    return system_.potential(toArray(Vector(q)));
  }

  std::vector<Vec2<double>> particlePositions(const Eigen::VectorXd& q) const override
  {
    checkSize("q", q, N);
    const auto r = system_.positions(toArray(Vector(q)));
    return std::vector<Vec2<double>>(r.begin(), r.end());
  }

  std::vector<VisualInfo> visuals(double density) const override { return system_.visuals(density); }

  std::string stateViolation(double t, const double* q, const double* qd, const double* u = nullptr,
                             const double* q_direct = nullptr) const override
  {
    Vec<double, N> qa, qda, qf = zeroVec<double, N>();
    Vec<double, kI> ua = zeroVec<double, kI>();
    for (int j = 0; j < N; ++j)
    {
      qa[j] = q[j];
      qda[j] = qd[j];
      if (q_direct)
        qf[j] = q_direct[j];
    }
    for (int k = 0; k < kI && u; ++k)
      ua[k] = u[k];
    const std::string outside = system_.domainViolation(qa);
    if (!outside.empty())
      return "position outside the domain: " + outside;
    const char* names[N];
    for (int j = 0; j < N; ++j)
      names[j] = System::coordinates()[j].name;
    Terms<double> terms;
    try
    {
      terms = evaluate<double>(qa, qda, t, ua, qf);
    }
    catch (const std::domain_error& e)
    {
      return std::string("the equations of motion are not defined here: ") + e.what();
    }
    std::string why = massMatrixViolation<N>(terms.mass_matrix, names, kSolveDigits);
    if (!why.empty())
      return "the equations of motion are not defined here: " + why;
    // Numbers first, words only for a state that fails: this runs every output step.
    bool finite =
        std::isfinite(terms.kinetic_energy) && std::isfinite(terms.potential_energy) && std::isfinite(terms.lagrangian);
    for (int j = 0; j < N; ++j)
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
      while (j < N && std::isfinite(terms.generalized_force[j]))
        ++j;
      if (j < N)
        msg << "the generalised force Q_" << names[j] << " is " << terms.generalized_force[j] << " under the inputs";
      else
        for (j = 0; j < N; ++j)
          if (!std::isfinite(terms.bias[j]) || !std::isfinite(terms.acceleration[j]))
          {
            msg << "the bias term h_" << names[j] << " is " << terms.bias[j] << " and the acceleration "
                << terms.acceleration[j];
            break;
          }
    }
    return msg.str();
  }

  void checkState(const State& state) const override
  {
    checkShape(state);
    const std::string why = stateViolation(0.0, state.position.data(), state.velocity.data());
    if (!why.empty())
      throw std::invalid_argument(std::string(System::kName) + ": " + why);
  }

private:
  template <class B>
  struct Derivatives
  {
    B lagrangian;
    Vec<B, N> dL_dq, dL_dqd, d2L_dqd_dt;
    Mat<B, N> d2L_dqd2, d2L_dqd_dq;
  };

  // Nested duals: the outer layer differentiates along each q'_j (giving p_j = dL/dq'_j), the inner one along each
  // q'_k, each q_k and t, so outer-j/inner-k entries are the second partials and the outer value's inner entries the
  // first partials.
  template <class F, class B>
  Derivatives<B> differentiate(const F& lagrangian, const Vec<B, N>& q, const Vec<B, N>& qd, const B& t) const
  {
    using In = Dual<B, 2 * N + 1>;
    using Out = Dual<In, N>;
    Vec<Out, N> qx, qdx;
    for (int j = 0; j < N; ++j)
    {
      qx[j] = Out(In::variable(q[j], N + j));
      qdx[j] = Out(In::variable(qd[j], j));
      qdx[j].d[j] = In(B(1.0));
    }
    const Out tx(In::variable(t, 2 * N));
    const Out l = lagrangian(qx, qdx, tx);
    Derivatives<B> d;
    d.lagrangian = l.v.v;
    for (int j = 0; j < N; ++j)
    {
      d.dL_dq[j] = l.v.d[N + j];
      d.dL_dqd[j] = l.d[j].v;
      d.d2L_dqd_dt[j] = l.d[j].d[2 * N];
      for (int k = 0; k < N; ++k)
      {
        d.d2L_dqd2[j][k] = l.d[j].d[k];
        d.d2L_dqd_dq[j][k] = l.d[j].d[N + k];
      }
    }
    return d;
  }

  // Adds the Euler-Lagrange terms of a Lagrangian (or Lagrangian term) to M and h.
  template <class F, class B>
  void addHessianTerms(const F& lagrangian, const Vec<B, N>& q, const Vec<B, N>& qd, const B& t, Terms<B>& out) const
  {
    const Derivatives<B> d = differentiate(lagrangian, q, qd, t);
    for (int j = 0; j < N; ++j)
    {
      B h = d.d2L_dqd_dt[j] - d.dL_dq[j];
      for (int k = 0; k < N; ++k)
      {
        h += d.d2L_dqd_dq[j][k] * qd[k];
        out.mass_matrix[j][k] += d.d2L_dqd2[j][k];
      }
      out.bias[j] += h;
    }
  }

  // Q_j += sum_i F_i . dr_i/dq_j, with the Jacobian from one dual evaluation of the positions.
  template <class B>
  void addAppliedForces(const Vec<B, N>& q, const Vec<B, N>& qd, const Vec<B, kI>& u, Vec<B, N>& generalized) const
  {
    using D = Dual<B, N>;
    Vec<D, N> qx;
    for (int j = 0; j < N; ++j)
      qx[j] = D::variable(q[j], j);
    const auto r = system_.positions(qx);
    const auto f = system_.appliedForces(q, qd, u);
    for (int i = 0; i < kP; ++i)
      for (int j = 0; j < N; ++j)
        generalized[j] += f[i].x * r[i].x.d[j] + f[i].y * r[i].y.d[j];
  }

  // The particle-kinematics derivation. Each q_j carries two derivative layers: the inner one along q' (so r.v.d[0]
  // is r' = J q'), the outer one along e_j (so r.d[j].v = dr/dq_j and r.d[j].d[0] = d/dq_j (J q'), whose contraction
  // with q' is the velocity-product acceleration (d2r/dq2)[q', q']).
  template <class B>
  void particleTerms(const Vec<B, N>& q, const Vec<B, N>& qd, const Vec<B, kI>& u, Terms<B>& out) const
  {
    using In = Dual<B, 1>;
    using Out = Dual<In, N>;
    Vec<Out, N> qx;
    for (int j = 0; j < N; ++j)
    {
      qx[j] = Out(In(q[j]));
      qx[j].v.d[0] = qd[j];
      qx[j].d[j] = In(B(1.0));
    }
    const auto r = system_.positions(qx);
    const auto m = system_.masses();
    const auto f = system_.appliedForces(q, qd, u);

    out.mass_matrix = zeroMat<B, N>();
    out.bias = zeroVec<B, N>();
    B twice_t(0.0);
    for (int i = 0; i < kP; ++i)
    {
      const Out* components[2] = {&r[i].x, &r[i].y};
      const B force[2] = {f[i].x, f[i].y};
      for (int c = 0; c < 2; ++c)
      {
        const Out& rc = *components[c];
        B jac[N];
        B velocity_product(0.0);
        for (int k = 0; k < N; ++k)
        {
          jac[k] = rc.d[k].v;
          velocity_product += rc.d[k].d[0] * qd[k];
        }
        const B velocity = rc.v.d[0];
        twice_t += m[i] * velocity * velocity;
        for (int j = 0; j < N; ++j)
        {
          const B mj = m[i] * jac[j];
          out.bias[j] += mj * velocity_product;
          out.generalized_force[j] += force[c] * jac[j];
          for (int k = 0; k <= j; ++k)
            out.mass_matrix[j][k] += mj * jac[k];
        }
      }
    }
    for (int j = 0; j < N; ++j)
      for (int k = j + 1; k < N; ++k)
        out.mass_matrix[j][k] = out.mass_matrix[k][j];
    out.kinetic_energy = twice_t / 2.0;

    // dU/dq from one first-order dual evaluation of U.
    using D = Dual<B, N>;
    Vec<D, N> qu;
    for (int j = 0; j < N; ++j)
      qu[j] = D::variable(q[j], j);
    const D potential = system_.potential(qu);
    out.potential_energy = potential.v;
    for (int j = 0; j < N; ++j)
      out.bias[j] += potential.d[j];
  }

  // Sizes and finiteness: what every read of a state needs. Whether the equations are defined there is judged once,
  // where a state enters (checkState).
  static void checkShape(const State& state)
  {
    checkSize("position", state.position, N);
    checkSize("velocity", state.velocity, N);
    for (int j = 0; j < N; ++j)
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
