// The one implementation of Model: every system's equations as compiled expressions (ExpressionProgram), the
// built-in systems' and the system files' alike. The symbolic library derives and differentiates the expressions
// once from a system's definition (symbolic/model_compiler.h); this class, plain C++ in the core, evaluates them
// without GiNaC, and without allocation in a caller's workspace (CompiledWorkspace, made by makeWorkspace).
//
// Every program reads (z, t) with z = (q, q', u) (2n + inputCount() + 1 registers; t last, so that a system whose
// positions or L depend on time is run like any other) and writes, in this order:
//   equations:            M (n x n, row-major), b = h - Q (the Euler-Lagrange equations are M q'' + b = q_direct),
//                         Q, L: the integrators' hot path, nothing more
//   terms:                the same M, b, Q, then T, U, L, the Jacobi integral p . q' - L (for the samples)
//   terms_derivatives:    dM_jk/dq_l (index (j n + k) n + l), db/dz, dQ/dz, dL/dz (row-major, 2n + inputCount()
//                         columns)
//   momentum:             p = dL/dq', dL/dq, Q, L, dp/dt
//   momentum_derivatives: dp/d(q, q'), d(dL/dq)/d(q, q'), dQ/d(q, q') (row-major, 2n columns)
//   kinematics:           r_i (d = dimension components per point: the particles, then the bodies' centres of
//                         mass), dr/dq (d points x n, row-major), the bodies' angles phi_b (in space: their
//                         rotations R_b, 9 each, row-major)
//   constraints:          f (m), G = df/dq (m x n, row-major), (d2f/dq2)[q', q'] (m): a DAE residual's (empty
//                         without constraints)
//   constraint_hessians:  d2f_k/dq2 (m blocks n x n), d_k . grad f_k (m: each constraint's physical force per unit
//                         multiplier, see ConstraintInfo): the DAE Jacobian's and the samples' (empty without)
//   velocity_constraints: c = A q' + a0 (s), A (s x n, row-major), gamma = (dc/dq) q' + dc/dt (s), dc/dq (s x n)
//                         (empty without velocity constraints)
//   velocity_constraint_derivatives: dA_kj/dq_i (s blocks n x n, index (k n + j) n + i), each one's physical force
//                         per unit multiplier (s) (empty without)
//   unilateral_constraints: f (u), G = df/dq (u x n, row-major), (d2f/dq2)[q', q'] (u), the restitutions e (u), and
//                         d_k . grad f_k (u: each one's physical force per unit multiplier) of the one-sided
//                         constraints f >= 0 (empty without)
// and, for a system whose q'' has a program of its own (a kinematic tree's articulated-body algorithm), reading
// (z, t, tau) with tau the direct generalised forces (n more registers):
//   forward_dynamics:     q'', Q, L (the hot path instead of equations' M and b and a solve)
//   forward_dynamics_derivatives: dq''/dz, dQ/dz (n x (2n + inputCount()) each, row-major), dL/dz
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "lagrangian_sim/model/expression_program.h"
#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
struct CompiledSystem
{
  SystemDescription description;
  std::vector<std::array<double, 2>> domains;  ///< each coordinate's [lo, hi]
  int dimension = 2;                           ///< 2: the notes' plane; 3: space (e_z = e_x x e_y)
  /// Empty, or why q (coordinateCount() entries) is outside the coordinates' domain where a box of domains cannot say
  /// it (the spring pendulum's r > 0 in Cartesian coordinates); null: the domains alone.
  std::function<std::string(const double* q)> domain_violation;
  ExpressionProgram equations, terms, terms_derivatives, momentum, momentum_derivatives, kinematics, constraints,
      constraint_hessians, velocity_constraints, velocity_constraint_derivatives, unilateral_constraints;
  ExpressionProgram forward_dynamics, forward_dynamics_derivatives;  ///< empty, or as above
  /// Null, or what makes terms_derivatives, momentum_derivatives and forward_dynamics_derivatives when a model first
  /// needs one of them (left empty until then: their size grows as n^3 where the rest grows as n^2).
  std::function<void(CompiledSystem&)> derivatives;
};

class CompiledModel;

/// A CompiledModel's workspace: the programs' registers and two output buffers, sized once for its largest program.
class CompiledWorkspace final : public ModelWorkspace
{
public:
  explicit CompiledWorkspace(const CompiledModel& owner);

private:
  friend class CompiledModel;
  const CompiledModel* owner_;
  std::vector<double> registers_;
  std::vector<double> outputs_[2];
};

class CompiledModel final : public Model
{
public:
  /// Throws std::invalid_argument when a program's sizes do not match the description.
  explicit CompiledModel(CompiledSystem system);

  const SystemDescription& description() const override { return system_.description; }
  /// A CompiledWorkspace; the evaluations refuse (std::invalid_argument) a workspace another model made.
  std::unique_ptr<ModelWorkspace> makeWorkspace() const override;
  using Model::constraintHessians;
  using Model::constraints;
  using Model::forwardDynamics;
  using Model::forwardDynamicsDerivatives;
  using Model::inverseDynamics;
  using Model::momentumTerms;
  using Model::stateViolation;
  void forwardDynamics(ModelWorkspace& workspace, const double* q, const double* qd, double t, const double* u,
                       const double* q_direct, double* qdd, double* generalized_force,
                       double* lagrangian) const override;
  void forwardDynamicsDerivatives(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                  const double* u, const double* q_direct,
                                  ForwardDynamicsDerivatives& out) const override;
  void momentumTerms(ModelWorkspace& workspace, const double* q, const double* qd, double t, const double* u,
                     const double* q_direct, bool with_derivatives, MomentumTerms& out) const override;
  LagrangianPartials lagrangianPartials(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, double t) const override;
  int constraintCount() const override { return constraints_; }
  void constraints(ModelWorkspace& workspace, const double* q, const double* qd, double* f, double* jacobian,
                   double* velocity_product) const override;
  void constraintHessians(ModelWorkspace& workspace, const double* q, double* hessians) const override;
  void constraintForces(const double* q, const double* multipliers, double* forces) const override;
  void unilateralConstraints(ModelWorkspace& workspace, const double* q, const double* qd, double* f, double* jacobian,
                             double* velocity_product, double* restitution) const override;
  void unilateralConstraintForces(ModelWorkspace& workspace, const double* q, const double* multipliers,
                                  double* forces) const override;
  int velocityConstraintCount() const override { return velocity_constraints_; }
  using Model::velocityConstraints;
  void velocityConstraints(ModelWorkspace& workspace, const double* q, const double* qd, double t, double* c,
                           double* coefficients, double* rate, double* c_dq) const override;
  void velocityConstraintCoefficientDerivatives(ModelWorkspace& workspace, const double* q, double t,
                                                double* derivatives) const override;
  void velocityConstraintForces(const double* q, double t, const double* multipliers, double* forces) const override;
  void inverseDynamics(ModelWorkspace& workspace, const double* q, const double* qd, double t, const double* qdd,
                       const double* u, const double* q_direct, bool with_derivatives,
                       InverseDynamics& out) const override;
  Dynamics dynamics(const State& state, double t, const Input& input) const override;
  double potentialEnergy(const Eigen::VectorXd& q, double t) const override;
  /// (x, y) at t = 0 (for a spatial system, the projection onto its x-y plane): pointsInWorld has r_i.
  std::vector<Vec2<double>> particlePositions(const Eigen::VectorXd& q) const override;
  /// dr/dq at t = 0, dimension * N rows (x, y and, in space, z of each particle in turn).
  Eigen::MatrixXd particleJacobian(const Eigen::VectorXd& q) const override;
  std::vector<double> bodyAngles(const Eigen::VectorXd& q, double t) const override;
  std::vector<Eigen::Matrix3d> bodyRotationsInWorld(const Eigen::VectorXd& q, double t) const override;
  int dimension() const override { return system_.dimension; }
  std::vector<Eigen::Vector3d> pointsInWorld(const Eigen::VectorXd& q, double t) const override;
  Eigen::Matrix<double, 3, Eigen::Dynamic> pointJacobianInWorld(const Eigen::VectorXd& q, double t,
                                                                int point) const override;
  PointKinematics pointKinematicsInWorld(const Eigen::VectorXd& q, double t, int point) const override;
  /// One run of the kinematics program for both.
  void pointsAndRotationsInWorld(const Eigen::VectorXd& q, double t, std::vector<Eigen::Vector3d>& points,
                                 std::vector<Eigen::Matrix3d>& rotations) const override;
  std::string stateViolation(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                             const double* u = nullptr, const double* q_direct = nullptr) const override;

private:
  friend class CompiledWorkspace;
  /// The workspace as this model's own; throws std::invalid_argument for one another model made.
  CompiledWorkspace& own(ModelWorkspace& workspace) const;
  /// Runs `program` at (z, t), z = (q, q', u) (null q' or u: zero), into the workspace's output buffer `slot` (0 or 1).
  const double* run(CompiledWorkspace& w, const ExpressionProgram& program, double t, const double* q, const double* qd,
                    const double* u, int slot) const;
  /// The same for a program that also reads the direct generalised forces tau (registers after t; null: zero).
  const double* runWithForces(CompiledWorkspace& w, const ExpressionProgram& program, double t, const double* q,
                              const double* qd, const double* u, const double* q_direct, int slot) const;
  /// q'' from the terms program's outputs: M q'' = q_direct - b (Cholesky; false if M is not positive definite).
  bool solveAcceleration(const double* terms, const double* q_direct, double* qdd) const;
  /// How many kinematics outputs a body's orientation takes: its angle in the plane, its rotation's 9 in space.
  int bodyOrientationSize() const { return system_.dimension == 3 ? 9 : 1; }
  struct DerivativePrograms
  {
    ExpressionProgram terms, momentum, forward_dynamics;  ///< CompiledSystem's *_derivatives
  };
  /// The derivative programs, made on the first call where the system makes them lazily (thread-safe: a model is
  /// shared, const, between threads, and call_once orders the one write before every read).
  const DerivativePrograms& derivativePrograms() const;
  /// Throws std::invalid_argument when the derivative programs' sizes do not match the description.
  void checkDerivativePrograms(const DerivativePrograms& d) const;
  /// The points and the rotations from the kinematics program's outputs k.
  void pointsFrom(const double* k, std::vector<Eigen::Vector3d>& points) const;
  void rotationsFrom(const double* k, std::vector<Eigen::Matrix3d>& rotations) const;
  /// The program's registers and outputs in the workspace, grown for a program made after it was.
  static void fit(CompiledWorkspace& w, const ExpressionProgram& program);

  CompiledSystem system_;
  mutable std::once_flag derivatives_once_;
  mutable DerivativePrograms derivatives_;
  int n_, inputs_, points_, bodies_, width_, constraints_, velocity_constraints_;
};

}  // namespace lagrangian_sim
