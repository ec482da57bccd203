#include "lagrangian_sim/model/compiled_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
// How closely a state must keep a system file's constraints (relative to the terms of f and G q').
constexpr double kOnConstraint = 1e-6;
void expectSizes(const std::string& system, const ExpressionProgram& p, const char* name, int inputs, int outputs)
{
  if (p.inputCount() != inputs || p.outputCount() != outputs)
    throw std::invalid_argument(system + ": the compiled program '" + name + "' reads " +
                                std::to_string(p.inputCount()) + " values and writes " +
                                std::to_string(p.outputCount()) + ", expected " + std::to_string(inputs) + " and " +
                                std::to_string(outputs));
}

// Coordinates whose q'' a state check solves for on the stack.
constexpr int kMaxStackDof = 16;

// M q'' = q_direct - b for n > 2: Cholesky of the symmetric M (n is a handful: on the stack up to 8 coordinates),
// then two triangular solves. Apart, so that the small systems' path does not carry its stack frame.
__attribute__((noinline)) bool solveByCholesky(int n, const double* terms, const double* b, const double* q_direct,
                                               double* qdd)
{
  constexpr int kStack = 64;
  double stack[kStack];
  std::vector<double> heap;
  double* l = stack;
  if (n * n > kStack)
  {
    heap.resize(n * n);
    l = heap.data();
  }
  std::copy(terms, terms + n * n, l);
  for (int j = 0; j < n; ++j)
  {
    double d = l[j * n + j];
    for (int k = 0; k < j; ++k)
      d -= l[j * n + k] * l[j * n + k];
    if (!(d > 0.0))
      return false;
    d = std::sqrt(d);
    l[j * n + j] = d;
    for (int i = j + 1; i < n; ++i)
    {
      double s = l[i * n + j];
      for (int k = 0; k < j; ++k)
        s -= l[i * n + k] * l[j * n + k];
      l[i * n + j] = s / d;
    }
  }
  for (int i = 0; i < n; ++i)
  {
    double s = (q_direct ? q_direct[i] : 0.0) - b[i];
    for (int k = 0; k < i; ++k)
      s -= l[i * n + k] * qdd[k];
    qdd[i] = s / l[i * n + i];
  }
  for (int i = n - 1; i >= 0; --i)
  {
    double s = qdd[i];
    for (int k = i + 1; k < n; ++k)
      s -= l[k * n + i] * qdd[k];
    qdd[i] = s / l[i * n + i];
  }
  return true;
}

// M q'' = q_direct - b for N = 1 (one division) and N = 2 (Cramer's rule: one division, where Cholesky's chain of a
// root and four divisions is latency-bound); false if M is not positive definite.
template <int N>
bool solveSmall(const double* terms, const double* q_direct, double* qdd);
template <>
inline bool solveSmall<1>(const double* terms, const double* q_direct, double* qdd)
{
  qdd[0] = ((q_direct ? q_direct[0] : 0.0) - terms[1]) / terms[0];
  return terms[0] > 0.0;
}
template <>
inline bool solveSmall<2>(const double* terms, const double* q_direct, double* qdd)
{
  const double* b = terms + 4;
  const double r0 = (q_direct ? q_direct[0] : 0.0) - b[0], r1 = (q_direct ? q_direct[1] : 0.0) - b[1];
  const double det = terms[0] * terms[3] - terms[1] * terms[2];
  const double inv = 1.0 / det;
  qdd[0] = (terms[3] * r0 - terms[1] * r1) * inv;
  qdd[1] = (terms[0] * r1 - terms[2] * r0) * inv;
  return terms[0] > 0.0 && det > 0.0;
}

// The integrators' hot path with the number of coordinates N known to the compiler: (z, t) into the registers, the
// equations program, the solve, in one straight piece (measured: a third of Atwood's q'' was the general path's
// loops and branches around the same work). The outputs land in the workspace's slot 0, as run() puts them.
template <int N>
void forwardDynamicsOf(const ExpressionProgram& p, int inputs, double* r, double* terms, double t, const double* q,
                       const double* qd, const double* u, const double* q_direct, double* qdd,
                       double* generalized_force, double* lagrangian)
{
  for (int j = 0; j < N; ++j)
  {
    r[j] = q[j];
    r[N + j] = qd[j];
  }
  for (int k = 0; k < inputs; ++k)
    r[2 * N + k] = u ? u[k] : 0.0;
  r[2 * N + inputs] = t;
  p.evaluateInPlace(r, terms);
  if (!solveSmall<N>(terms, q_direct, qdd))
    std::fill(qdd, qdd + N, std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < N; ++j)
    generalized_force[j] = terms[N * N + N + j] + (q_direct ? q_direct[j] : 0.0);
  *lagrangian = terms[N * N + 2 * N];
}

}  // namespace

CompiledModel::CompiledModel(CompiledSystem system)
    : system_(std::move(system)),
      n_(system_.description.coordinateCount()),
      inputs_(static_cast<int>(system_.description.inputs.size())),
      points_(system_.description.points()),
      bodies_(static_cast<int>(system_.description.bodies.size())),
      width_(2 * n_ + inputs_),
      constraints_(static_cast<int>(system_.description.constraints.size())),
      velocity_constraints_(static_cast<int>(system_.description.velocity_constraints.size()))
{
  const auto expect = [&](const ExpressionProgram& p, const char* name, int outputs)
  { expectSizes(system_.description.name, p, name, width_ + 1, outputs); };
  expect(system_.equations, "equations", n_ * n_ + 2 * n_ + 1);
  expect(system_.terms, "terms", n_ * n_ + 2 * n_ + 4);
  expect(system_.momentum, "momentum", 4 * n_ + 1);
  if (system_.forward_dynamics.outputCount() > 0)
    expectSizes(system_.description.name, system_.forward_dynamics, "forward_dynamics", width_ + 1 + n_, 2 * n_ + 1);
  if (!system_.derivatives)
  {
    derivatives_ = {std::move(system_.terms_derivatives), std::move(system_.momentum_derivatives),
                    std::move(system_.forward_dynamics_derivatives)};
    checkDerivativePrograms(derivatives_);
  }
  expect(system_.kinematics, "kinematics", system_.dimension * points_ * (1 + n_) + bodyOrientationSize() * bodies_);
  if (constraints_ > 0)
  {
    expect(system_.constraints, "constraints", constraints_ * (2 + n_));
    expect(system_.constraint_hessians, "constraint_hessians", constraints_ * (1 + n_ * n_));
  }
  if (velocity_constraints_ > 0)
  {
    expect(system_.velocity_constraints, "velocity_constraints", velocity_constraints_ * (2 + 2 * n_));
    expect(system_.velocity_constraint_derivatives, "velocity_constraint_derivatives",
           velocity_constraints_ * (1 + n_ * n_));
  }
  if (static_cast<int>(system_.domains.size()) != n_ || (system_.dimension != 2 && system_.dimension != 3))
    throw std::invalid_argument(system_.description.name + ": domains or dimension of the wrong size");
}

void CompiledModel::checkDerivativePrograms(const DerivativePrograms& d) const
{
  const std::string& name = system_.description.name;
  expectSizes(name, d.terms, "terms_derivatives", width_ + 1, n_ * n_ * n_ + (2 * n_ + 1) * width_);
  expectSizes(name, d.momentum, "momentum_derivatives", width_ + 1, 6 * n_ * n_);
  if (d.forward_dynamics.outputCount() > 0)
    expectSizes(name, d.forward_dynamics, "forward_dynamics_derivatives", width_ + 1 + n_, (2 * n_ + 1) * width_);
}

const CompiledModel::DerivativePrograms& CompiledModel::derivativePrograms() const
{
  if (system_.derivatives)
    std::call_once(derivatives_once_,
                   [this]
                   {
                     CompiledSystem made;
                     system_.derivatives(made);
                     DerivativePrograms d{std::move(made.terms_derivatives), std::move(made.momentum_derivatives),
                                          std::move(made.forward_dynamics_derivatives)};
                     checkDerivativePrograms(d);
                     derivatives_ = std::move(d);
                   });
  return derivatives_;
}

void CompiledModel::fit(CompiledWorkspace& w, const ExpressionProgram& program)
{
  if (w.registers_.size() < static_cast<std::size_t>(program.registerCount()))
    w.registers_.resize(program.registerCount());
  for (auto& out : w.outputs_)
    if (out.size() < static_cast<std::size_t>(program.outputCount()))
      out.resize(program.outputCount());
}

CompiledWorkspace::CompiledWorkspace(const CompiledModel& owner) : owner_(&owner)
{
  std::size_t registers = 0, outputs = 0;
  const CompiledSystem& c = owner.system_;
  // Lazily made derivative programs are not read here (another thread may be making them): fit() sizes for them.
  const CompiledModel::DerivativePrograms none, &d = c.derivatives ? none : owner.derivatives_;
  for (const ExpressionProgram* p :
       {&c.equations, &c.terms, &d.terms, &c.momentum, &d.momentum, &c.kinematics, &c.constraints,
        &c.constraint_hessians, &c.velocity_constraints, &c.velocity_constraint_derivatives, &c.unilateral_constraints,
        &c.forward_dynamics, &d.forward_dynamics})
  {
    registers = std::max(registers, static_cast<std::size_t>(p->registerCount()));
    outputs = std::max(outputs, static_cast<std::size_t>(p->outputCount()));
  }
  registers_.resize(registers);
  outputs_[0].resize(outputs);
  outputs_[1].resize(outputs);
}

std::unique_ptr<ModelWorkspace> CompiledModel::makeWorkspace() const
{
  return std::make_unique<CompiledWorkspace>(*this);
}

__attribute__((always_inline)) inline CompiledWorkspace& CompiledModel::own(ModelWorkspace& workspace) const
{
  auto& w = static_cast<CompiledWorkspace&>(workspace);
  // Every ModelWorkspace a CompiledModel is given is a CompiledWorkspace (the oracle's is of no use to it); its owner
  // says whether its buffers fit this model's programs.
  if (w.owner_ != this)
    throw std::invalid_argument(system_.description.name + ": a workspace made by another model");
  return w;
}

__attribute__((always_inline)) inline const double* CompiledModel::run(CompiledWorkspace& w,
                                                                       const ExpressionProgram& program, double t,
                                                                       const double* q, const double* qd,
                                                                       const double* u, int slot) const
{
  // (z, t) straight into the input registers.
  double* r = w.registers_.data();
  for (int j = 0; j < n_; ++j)
  {
    r[j] = q[j];
    r[n_ + j] = qd ? qd[j] : 0.0;
  }
  for (int k = 0; k < inputs_; ++k)
    r[2 * n_ + k] = u ? u[k] : 0.0;
  r[width_] = t;
  double* out = w.outputs_[slot].data();
  program.evaluateInPlace(r, out);
  return out;
}

const double* CompiledModel::runWithForces(CompiledWorkspace& w, const ExpressionProgram& program, double t,
                                           const double* q, const double* qd, const double* u, const double* q_direct,
                                           int slot) const
{
  double* r = w.registers_.data();
  for (int j = 0; j < n_; ++j)
    r[width_ + 1 + j] = q_direct ? q_direct[j] : 0.0;
  return run(w, program, t, q, qd, u, slot);
}

__attribute__((always_inline)) inline bool CompiledModel::solveAcceleration(const double* terms, const double* q_direct,
                                                                            double* qdd) const
{
  if (n_ == 1)
    return solveSmall<1>(terms, q_direct, qdd);
  if (n_ == 2)
    return solveSmall<2>(terms, q_direct, qdd);
  return solveByCholesky(n_, terms, terms + n_ * n_, q_direct, qdd);
}

void CompiledModel::forwardDynamics(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                    const double* u, const double* q_direct, double* qdd, double* generalized_force,
                                    double* lagrangian) const
{
  CompiledWorkspace& w = own(workspace);
  if (system_.forward_dynamics.outputCount() > 0)
  {
    const double* out = runWithForces(w, system_.forward_dynamics, t, q, qd, u, q_direct, 0);
    for (int j = 0; j < n_; ++j)
    {
      qdd[j] = out[j];
      generalized_force[j] = out[n_ + j] + (q_direct ? q_direct[j] : 0.0);
    }
    *lagrangian = out[2 * n_];
    return;
  }
  if (n_ == 1)
    return forwardDynamicsOf<1>(system_.equations, inputs_, w.registers_.data(), w.outputs_[0].data(), t, q, qd, u,
                                q_direct, qdd, generalized_force, lagrangian);
  if (n_ == 2)
    return forwardDynamicsOf<2>(system_.equations, inputs_, w.registers_.data(), w.outputs_[0].data(), t, q, qd, u,
                                q_direct, qdd, generalized_force, lagrangian);
  const double* terms = run(w, system_.equations, t, q, qd, u, 0);
  if (!solveAcceleration(terms, q_direct, qdd))
    std::fill(qdd, qdd + n_, std::numeric_limits<double>::quiet_NaN());
  const double* force = terms + n_ * n_ + n_;
  for (int j = 0; j < n_; ++j)
    generalized_force[j] = force[j] + (q_direct ? q_direct[j] : 0.0);
  *lagrangian = terms[n_ * n_ + 2 * n_];
}

void CompiledModel::forwardDynamicsDerivatives(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                               const double* u, const double* q_direct,
                                               ForwardDynamicsDerivatives& out) const
{
  CompiledWorkspace& w = own(workspace);
  // q'' = M^-1 (q_direct - b): dq''/dz = M^-1 (-db/dz - (dM/dz) q''), with M a function of q alone.
  out.acceleration.resize(n_, width_);
  out.generalized_force.resize(n_, width_);
  out.lagrangian.resize(width_);
  out.generalized_force_value.resize(n_);
  Eigen::VectorXd qdd(n_);
  double lagrangian = 0.0;
  forwardDynamics(w, q, qd, t, u, q_direct, qdd.data(), out.generalized_force_value.data(), &lagrangian);
  const DerivativePrograms& programs = derivativePrograms();
  if (programs.forward_dynamics.outputCount() > 0)
  {
    fit(w, programs.forward_dynamics);
    const double* d = runWithForces(w, programs.forward_dynamics, t, q, qd, u, q_direct, 1);
    for (int j = 0; j < n_; ++j)
      for (int c = 0; c < width_; ++c)
      {
        out.acceleration(j, c) = d[j * width_ + c];
        out.generalized_force(j, c) = d[(n_ + j) * width_ + c];
      }
    for (int c = 0; c < width_; ++c)
      out.lagrangian[c] = d[2 * n_ * width_ + c];
    return;
  }
  const double* terms = w.outputs_[0].data();
  Eigen::MatrixXd m(n_, n_);
  for (int j = 0; j < n_; ++j)
    for (int k = 0; k < n_; ++k)
      m(j, k) = terms[j * n_ + k];
  fit(w, programs.terms);
  const double* d = run(w, programs.terms, t, q, qd, u, 1);
  const double* db = d + n_ * n_ * n_;
  const double* dq = db + n_ * width_;
  const double* dl = dq + n_ * width_;
  Eigen::MatrixXd rhs(n_, width_);
  for (int j = 0; j < n_; ++j)
    for (int c = 0; c < width_; ++c)
    {
      double s = -db[j * width_ + c];
      if (c < n_)
        for (int k = 0; k < n_; ++k)
          s -= d[(j * n_ + k) * n_ + c] * qdd[k];
      rhs(j, c) = s;
      out.generalized_force(j, c) = dq[j * width_ + c];
    }
  out.acceleration = m.llt().solve(rhs);
  for (int c = 0; c < width_; ++c)
    out.lagrangian[c] = dl[c];
}

void CompiledModel::momentumTerms(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                  const double* u, const double* q_direct, bool with_derivatives,
                                  MomentumTerms& out) const
{
  CompiledWorkspace& w = own(workspace);
  out.momentum.resize(n_);
  out.force.resize(n_);
  out.generalized_force.resize(n_);
  const double* m = run(w, system_.momentum, t, q, qd, u, 0);
  for (int j = 0; j < n_; ++j)
  {
    out.momentum[j] = m[j];
    out.generalized_force[j] = m[2 * n_ + j] + (q_direct ? q_direct[j] : 0.0);
    out.force[j] = m[n_ + j] + out.generalized_force[j];
  }
  out.lagrangian = m[3 * n_];
  if (!with_derivatives)
    return;
  out.momentum_jacobian.resize(n_, 2 * n_);
  out.force_jacobian.resize(n_, 2 * n_);
  const ExpressionProgram& derivatives = derivativePrograms().momentum;
  fit(w, derivatives);
  const double* d = run(w, derivatives, t, q, qd, u, 1);
  const int block = 2 * n_ * n_;
  for (int j = 0; j < n_; ++j)
    for (int c = 0; c < 2 * n_; ++c)
    {
      out.momentum_jacobian(j, c) = d[j * 2 * n_ + c];
      out.force_jacobian(j, c) = d[block + j * 2 * n_ + c] + d[2 * block + j * 2 * n_ + c];
    }
}

void CompiledModel::constraints(ModelWorkspace& workspace, const double* q, const double* qd, double* f,
                                double* jacobian, double* velocity_product) const
{
  CompiledWorkspace& w = own(workspace);
  if (constraints_ == 0)
    return;
  const int m = constraints_;
  const double* c = run(w, system_.constraints, 0.0, q, qd, nullptr, 1);
  for (int k = 0; k < m; ++k)
  {
    if (f)
      f[k] = c[k];
    if (jacobian)
      for (int j = 0; j < n_; ++j)
        jacobian[j * m + k] = c[m + k * n_ + j];  // column-major m x n
    if (velocity_product)
      velocity_product[k] = qd ? c[m + m * n_ + k] : 0.0;
  }
}

void CompiledModel::unilateralConstraints(ModelWorkspace& workspace, const double* q, const double* qd, double* f,
                                          double* jacobian, double* velocity_product, double* restitution) const
{
  CompiledWorkspace& w = own(workspace);
  const int u = unilateralConstraintCount();
  if (u == 0)
    return;
  const double* c = run(w, system_.unilateral_constraints, 0.0, q, qd, nullptr, 1);
  for (int k = 0; k < u; ++k)
  {
    if (f)
      f[k] = c[k];
    if (jacobian)
      for (int j = 0; j < n_; ++j)
        jacobian[j * u + k] = c[u + k * n_ + j];  // column-major u x n
    if (velocity_product)
      velocity_product[k] = qd ? c[u + u * n_ + k] : 0.0;
    if (restitution)
      restitution[k] = c[2 * u + u * n_ + k];
  }
}

void CompiledModel::unilateralConstraintForces(ModelWorkspace& workspace, const double* q, const double* multipliers,
                                               double* forces) const
{
  CompiledWorkspace& w = own(workspace);
  const int u = unilateralConstraintCount();
  if (u == 0)
    return;
  const double* along = run(w, system_.unilateral_constraints, 0.0, q, nullptr, nullptr, 1) + 3 * u + u * n_;
  for (int k = 0; k < u; ++k)
    forces[k] = multipliers[k] * along[k];
}

void CompiledModel::constraintHessians(ModelWorkspace& workspace, const double* q, double* hessians) const
{
  CompiledWorkspace& w = own(workspace);
  if (constraints_ == 0)
    return;
  const double* c = run(w, system_.constraint_hessians, 0.0, q, nullptr, nullptr, 1);
  // Symmetric blocks: row- and column-major agree.
  std::copy(c, c + constraints_ * n_ * n_, hessians);
}

void CompiledModel::constraintForces(const double* q, const double* multipliers, double* forces) const
{
  CompiledWorkspace w(*this);
  if (constraints_ == 0)
    return;
  const double* along = run(w, system_.constraint_hessians, 0.0, q, nullptr, nullptr, 1) + constraints_ * n_ * n_;
  for (int k = 0; k < constraints_; ++k)
    forces[k] = multipliers[k] * along[k];
}

void CompiledModel::velocityConstraints(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                        double* c, double* coefficients, double* rate, double* c_dq) const
{
  CompiledWorkspace& w = own(workspace);
  const int s = velocity_constraints_;
  if (s == 0)
    return;
  const double* v = run(w, system_.velocity_constraints, t, q, qd, nullptr, 1);
  const double* a = v + s;
  const double* gamma = a + s * n_;
  const double* dc = gamma + s;
  for (int k = 0; k < s; ++k)
  {
    if (c)
      c[k] = v[k];
    if (rate)
      rate[k] = gamma[k];
    for (int j = 0; j < n_; ++j)
    {
      if (coefficients)
        coefficients[j * s + k] = a[k * n_ + j];  // column-major s x n
      if (c_dq)
        c_dq[j * s + k] = dc[k * n_ + j];
    }
  }
}

void CompiledModel::velocityConstraintCoefficientDerivatives(ModelWorkspace& workspace, const double* q, double t,
                                                             double* derivatives) const
{
  CompiledWorkspace& w = own(workspace);
  const int s = velocity_constraints_;
  if (s == 0)
    return;
  const double* d = run(w, system_.velocity_constraint_derivatives, t, q, nullptr, nullptr, 1);
  // Block k, entry (j, i) = dA_kj/dq_i: row-major (k n + j) n + i in the program, column-major j + i n here.
  for (int k = 0; k < s; ++k)
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < n_; ++i)
        derivatives[k * n_ * n_ + i * n_ + j] = d[(k * n_ + j) * n_ + i];
}

void CompiledModel::velocityConstraintForces(const double* q, double t, const double* multipliers, double* forces) const
{
  CompiledWorkspace w(*this);
  const int s = velocity_constraints_;
  if (s == 0)
    return;
  const double* along = run(w, system_.velocity_constraint_derivatives, t, q, nullptr, nullptr, 1) + s * n_ * n_;
  for (int k = 0; k < s; ++k)
    forces[k] = multipliers[k] * along[k];
}

LagrangianPartials CompiledModel::lagrangianPartials(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                                     double t) const
{
  CompiledWorkspace w(*this);
  if (q.size() != n_ || qd.size() != n_)
    throw std::invalid_argument(system_.description.name + ": lagrangianPartials needs " + std::to_string(n_) +
                                " coordinates and velocities");
  LagrangianPartials out;
  const double* m = run(w, system_.momentum, t, q.data(), qd.data(), nullptr, 0);
  out.lagrangian = m[3 * n_];
  out.dL_dqd = Eigen::Map<const Eigen::VectorXd>(m, n_);
  out.dL_dq = Eigen::Map<const Eigen::VectorXd>(m + n_, n_);
  out.d2L_dqd_dt = Eigen::Map<const Eigen::VectorXd>(m + 3 * n_ + 1, n_);
  const ExpressionProgram& derivatives = derivativePrograms().momentum;
  fit(w, derivatives);
  const double* d = run(w, derivatives, t, q.data(), qd.data(), nullptr, 1);
  const int block = 2 * n_ * n_;
  out.d2L_dq2.resize(n_, n_);
  out.d2L_dqd2.resize(n_, n_);
  out.d2L_dqd_dq.resize(n_, n_);
  for (int j = 0; j < n_; ++j)
    for (int k = 0; k < n_; ++k)
    {
      out.d2L_dqd_dq(j, k) = d[j * 2 * n_ + k];
      out.d2L_dqd2(j, k) = d[j * 2 * n_ + n_ + k];
      out.d2L_dq2(j, k) = d[block + j * 2 * n_ + k];
    }
  return out;
}

void CompiledModel::inverseDynamics(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                    const double* qdd, const double* u, const double* q_direct, bool with_derivatives,
                                    InverseDynamics& out) const
{
  CompiledWorkspace& w = own(workspace);
  // tau = M q'' + b - q_direct (b = h - Q), with Q = Q(q, q', u) + q_direct reported.
  out.residual.resize(n_);
  out.generalized_force.resize(n_);
  const double* terms = run(w, system_.equations, t, q, qd, u, 0);
  for (int j = 0; j < n_; ++j)
  {
    double s = terms[n_ * n_ + j] - (q_direct ? q_direct[j] : 0.0);
    for (int k = 0; k < n_; ++k)
      s += terms[j * n_ + k] * qdd[k];
    out.residual[j] = s;
    out.generalized_force[j] = terms[n_ * n_ + n_ + j] + (q_direct ? q_direct[j] : 0.0);
  }
  out.lagrangian = terms[n_ * n_ + 2 * n_];
  if (!with_derivatives)
    return;
  out.mass_matrix.resize(n_, n_);
  for (int j = 0; j < n_; ++j)
    for (int k = 0; k < n_; ++k)
      out.mass_matrix(j, k) = terms[j * n_ + k];
  out.residual_derivatives.resize(n_, 2 * n_);
  out.generalized_force_derivatives.resize(n_, 2 * n_);
  out.lagrangian_derivatives.resize(2 * n_);
  const ExpressionProgram& derivatives = derivativePrograms().terms;
  fit(w, derivatives);
  const double* d = run(w, derivatives, t, q, qd, u, 1);
  const double* db = d + n_ * n_ * n_;
  const double* dq = db + n_ * width_;
  const double* dl = dq + n_ * width_;
  for (int j = 0; j < n_; ++j)
    for (int c = 0; c < 2 * n_; ++c)
    {
      double s = db[j * width_ + c];
      if (c < n_)
        for (int k = 0; k < n_; ++k)
          s += d[(j * n_ + k) * n_ + c] * qdd[k];
      out.residual_derivatives(j, c) = s;
      out.generalized_force_derivatives(j, c) = dq[j * width_ + c];
    }
  for (int c = 0; c < 2 * n_; ++c)
    out.lagrangian_derivatives[c] = dl[c];
}

Dynamics CompiledModel::dynamics(const State& state, double t, const Input& input) const
{
  CompiledWorkspace w(*this);
  Model::checkInput(input);
  Dynamics out;
  const double* u = input.applied.size() ? input.applied.data() : nullptr;
  const double* direct = input.generalized.size() ? input.generalized.data() : nullptr;
  const double* terms = run(w, system_.terms, t, state.position.data(), state.velocity.data(), u, 0);
  out.mass_matrix.resize(n_, n_);
  out.bias.resize(n_);
  out.generalized_force.resize(n_);
  out.acceleration.resize(n_);
  for (int j = 0; j < n_; ++j)
  {
    for (int k = 0; k < n_; ++k)
      out.mass_matrix(j, k) = terms[j * n_ + k];
    const double q = terms[n_ * n_ + n_ + j];
    out.bias[j] = terms[n_ * n_ + j] + q;  // h = b + Q
    out.generalized_force[j] = q + (direct ? direct[j] : 0.0);
  }
  out.kinetic_energy = terms[n_ * n_ + 2 * n_];
  out.potential_energy = terms[n_ * n_ + 2 * n_ + 1];
  out.lagrangian = terms[n_ * n_ + 2 * n_ + 2];
  out.jacobi_integral = terms[n_ * n_ + 2 * n_ + 3];
  if (!solveAcceleration(terms, direct, out.acceleration.data()))
    out.acceleration.setConstant(std::numeric_limits<double>::quiet_NaN());
  return out;
}

double CompiledModel::potentialEnergy(const Eigen::VectorXd& q, double t) const
{
  CompiledWorkspace w(*this);
  return run(w, system_.terms, t, q.data(), nullptr, nullptr, 0)[n_ * n_ + 2 * n_ + 1];
}

std::vector<Vec2<double>> CompiledModel::particlePositions(const Eigen::VectorXd& q) const
{
  CompiledWorkspace w(*this);
  const int dim = system_.dimension;
  const double* k = run(w, system_.kinematics, 0.0, q.data(), nullptr, nullptr, 0);
  std::vector<Vec2<double>> out(points_);
  for (int i = 0; i < points_; ++i)
    out[i] = {k[dim * i], k[dim * i + 1]};
  return out;
}

void CompiledModel::pointsFrom(const double* k, std::vector<Eigen::Vector3d>& points) const
{
  points.resize(points_);
  for (int i = 0; i < points_; ++i)
    points[i] = system_.dimension == 3 ? Eigen::Vector3d(k[3 * i], k[3 * i + 1], k[3 * i + 2])
                                       : Eigen::Vector3d(k[2 * i], 0.0, k[2 * i + 1]);
}

void CompiledModel::rotationsFrom(const double* k, std::vector<Eigen::Matrix3d>& rotations) const
{
  rotations.resize(bodies_);
  const double* r = k + 3 * points_ * (1 + n_);
  for (int b = 0; b < bodies_; ++b)
    for (int e = 0; e < 9; ++e)
      rotations[b](e / 3, e % 3) = r[9 * b + e];
}

std::vector<Eigen::Vector3d> CompiledModel::pointsInWorld(const Eigen::VectorXd& q, double t) const
{
  CompiledWorkspace w(*this);
  std::vector<Eigen::Vector3d> out;
  pointsFrom(run(w, system_.kinematics, t, q.data(), nullptr, nullptr, 0), out);
  return out;
}

void CompiledModel::pointsAndRotationsInWorld(const Eigen::VectorXd& q, double t, std::vector<Eigen::Vector3d>& points,
                                              std::vector<Eigen::Matrix3d>& rotations) const
{
  if (system_.dimension != 3)
    return Model::pointsAndRotationsInWorld(q, t, points, rotations);
  CompiledWorkspace w(*this);
  const double* k = run(w, system_.kinematics, t, q.data(), nullptr, nullptr, 0);
  pointsFrom(k, points);
  rotationsFrom(k, rotations);
}

std::vector<double> CompiledModel::bodyAngles(const Eigen::VectorXd& q, double t) const
{
  if (system_.dimension == 3 && bodies_ > 0)
    throw std::logic_error(system_.description.name + ": its bodies are in space, with rotations, not angles");
  CompiledWorkspace w(*this);
  const double* k =
      run(w, system_.kinematics, t, q.data(), nullptr, nullptr, 0) + system_.dimension * points_ * (1 + n_);
  return std::vector<double>(k, k + bodies_);
}

std::vector<Eigen::Matrix3d> CompiledModel::bodyRotationsInWorld(const Eigen::VectorXd& q, double t) const
{
  if (system_.dimension != 3)
    return Model::bodyRotationsInWorld(q, t);
  CompiledWorkspace w(*this);
  std::vector<Eigen::Matrix3d> out;
  rotationsFrom(run(w, system_.kinematics, t, q.data(), nullptr, nullptr, 0), out);
  return out;
}

Eigen::MatrixXd CompiledModel::particleJacobian(const Eigen::VectorXd& q) const
{
  CompiledWorkspace w(*this);
  const int rows = system_.dimension * points_;
  const double* k = run(w, system_.kinematics, 0.0, q.data(), nullptr, nullptr, 0) + rows;
  Eigen::MatrixXd j(rows, n_);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < n_; ++c)
      j(r, c) = k[r * n_ + c];
  return j;
}

Eigen::Matrix<double, 3, Eigen::Dynamic> CompiledModel::pointJacobianInWorld(const Eigen::VectorXd& q, double t,
                                                                             int point) const
{
  return pointKinematicsInWorld(q, t, point).jacobian;
}

Model::PointKinematics CompiledModel::pointKinematicsInWorld(const Eigen::VectorXd& q, double t, int point) const
{
  if (point < 0 || point >= points_)
    throw std::out_of_range(system_.description.name + ": no point " + std::to_string(point) + " (it has " +
                            std::to_string(points_) + ")");
  CompiledWorkspace w(*this);
  const int d = system_.dimension;
  const double* k = run(w, system_.kinematics, t, q.data(), nullptr, nullptr, 0);
  PointKinematics out;
  std::vector<Eigen::Vector3d> points;
  pointsFrom(k, points);
  out.at = points[static_cast<std::size_t>(point)];
  // The notes' plane (x, y) is the world x-z plane.
  const std::array<int, 3> world_row = d == 3 ? std::array<int, 3>{0, 1, 2} : std::array<int, 3>{0, -1, 1};
  const double* jacobian = k + d * points_;
  out.jacobian = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n_);
  for (int axis = 0; axis < 3; ++axis)
    if (world_row[axis] >= 0)
      for (int c = 0; c < n_; ++c)
        out.jacobian(axis, c) = jacobian[(d * point + world_row[axis]) * n_ + c];
  return out;
}

std::string CompiledModel::stateViolation(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                          const double* u, const double* q_direct) const
{
  CompiledWorkspace& w = own(workspace);
  const auto& coordinates = system_.description.coordinates;
  if (system_.domain_violation)
  {
    const std::string outside = system_.domain_violation(q);
    if (!outside.empty())
      return "position outside the domain: " + outside;
  }
  for (int j = 0; j < n_; ++j)
    if (!(q[j] >= system_.domains[j][0] && q[j] <= system_.domains[j][1]))
    {
      std::ostringstream msg;
      msg << "position outside the domain: " << coordinates[j].name << " = " << q[j] << " " << coordinates[j].unit
          << " is outside [" << system_.domains[j][0] << ", " << system_.domains[j][1] << "]";
      return msg.str();
    }
  // On the allowed side of the one-sided constraints (f >= 0 to the same 1e-6 relative: a contact is on f = 0).
  if (const int u = unilateralConstraintCount(); u > 0)
  {
    const double* c = run(w, system_.unilateral_constraints, t, q, qd, nullptr, 1);
    for (int k = 0; k < u; ++k)
    {
      double scale = 0.0;
      for (int j = 0; j < n_; ++j)
        scale += std::abs(c[u + k * n_ + j] * q[j]);
      if (!(c[k] >= -kOnConstraint * std::max(1.0, scale)))
      {
        std::ostringstream msg;
        msg << "the position breaks the one-sided constraint '" << system_.description.unilateral_constraints[k].name
            << "': f = " << c[k] << " < 0";
        return msg.str();
      }
    }
  }
  // On the kept constraints, moving along them (1e-6 relative: what set_state accepts; the integrators hold them far
  // closer).
  if (constraints_ > 0)
  {
    const int m = constraints_;
    const double* c = run(w, system_.constraints, t, q, qd, nullptr, 1);
    for (int k = 0; k < m; ++k)
    {
      double scale = 0.0, rate = 0.0, rate_scale = 0.0;
      for (int j = 0; j < n_; ++j)
      {
        const double g = c[m + k * n_ + j];
        scale += std::abs(g * q[j]);
        rate += g * (qd ? qd[j] : 0.0);
        rate_scale += std::abs(g * (qd ? qd[j] : 0.0));
      }
      const std::string& name = system_.description.constraints[k].name;
      std::ostringstream msg;
      if (!(std::abs(c[k]) <= kOnConstraint * std::max(1.0, scale)))
      {
        msg << "the position is off the constraint '" << name << "': f = " << c[k] << ", not 0";
        return msg.str();
      }
      if (!(std::abs(rate) <= kOnConstraint * std::max(1.0, rate_scale)))
      {
        msg << "the velocity leaves the constraint '" << name << "': G q' = " << rate << ", not 0";
        return msg.str();
      }
    }
  }
  // Moving as the velocity constraints allow, to the same 1e-6 relative.
  if (velocity_constraints_ > 0)
  {
    const int s = velocity_constraints_;
    const double* v = run(w, system_.velocity_constraints, t, q, qd, nullptr, 1);
    for (int k = 0; k < s; ++k)
    {
      // The scale of the terms of A q' + a0 (a0 itself is c at q' = 0, not among the outputs: bounded by |c| + |A q'|).
      double rate_scale = 0.0;
      for (int j = 0; j < n_; ++j)
        rate_scale += std::abs(v[s + k * n_ + j] * (qd ? qd[j] : 0.0));
      if (!(std::abs(v[k]) <= kOnConstraint * std::max(1.0, rate_scale)))
      {
        std::ostringstream msg;
        msg << "the velocity breaks the velocity constraint '" << system_.description.velocity_constraints[k].name
            << "': A q' + a0 = " << v[k] << ", not 0";
        return msg.str();
      }
    }
  }
  const double* terms = run(w, system_.terms, t, q, qd, u, 0);
  std::string why = massMatrixViolation(terms, n_, coordinates, kSolveDigits);
  if (!why.empty())
    return "the equations of motion are not defined here: " + why;
  double qdd[kMaxStackDof];
  std::vector<double> heap;
  double* a = qdd;
  if (n_ > kMaxStackDof)
  {
    heap.resize(n_);
    a = heap.data();
  }
  if (!solveAcceleration(terms, q_direct, a))
    return "the equations of motion are not defined here: the mass matrix is not positive definite";
  // Numbers first, words only for a state that fails: this runs every output step.
  const double* b = terms + n_ * n_;
  const double* generalized_force = b + n_;
  const double kinetic = generalized_force[n_], potential = generalized_force[n_ + 1],
               lagrangian = generalized_force[n_ + 2], jacobi = generalized_force[n_ + 3];
  bool finite =
      std::isfinite(kinetic) && std::isfinite(potential) && std::isfinite(lagrangian) && std::isfinite(jacobi);
  for (int j = 0; j < n_; ++j)
    finite = finite && std::isfinite(b[j]) && std::isfinite(generalized_force[j]) && std::isfinite(a[j]) &&
             (!q_direct || std::isfinite(q_direct[j]));
  if (finite)
    return {};
  std::ostringstream msg;
  msg << "the equations of motion are not defined here: ";
  if (!std::isfinite(kinetic))
    msg << "the kinetic energy T (J) is " << kinetic;
  else if (!std::isfinite(potential))
    msg << "the potential energy U (J) is " << potential;
  else if (!std::isfinite(lagrangian))
    msg << "the Lagrangian L (J) is " << lagrangian;
  else if (!std::isfinite(jacobi))
    msg << "the Jacobi integral (J) is " << jacobi;
  else
  {
    // An infinite Q makes every q'' NaN: name the cause.
    int j = 0;
    while (j < n_ && std::isfinite(generalized_force[j]) && (!q_direct || std::isfinite(q_direct[j])))
      ++j;
    if (j < n_)
      msg << "the generalised force Q_" << coordinates[j].name << " is "
          << generalized_force[j] + (q_direct ? q_direct[j] : 0.0) << " under the inputs";
    else
      for (j = 0; j < n_; ++j)
        if (!std::isfinite(b[j]) || !std::isfinite(a[j]))
        {
          msg << "the bias term h_" << coordinates[j].name << " is " << b[j] + generalized_force[j]
              << " and the acceleration " << a[j];
          break;
        }
  }
  return msg.str();
}

}  // namespace lagrangian_sim
