// The run-time interface to a system's mechanics: what the simulation, the integrators and the ROS node need, with
// dynamic sizes so that one node class serves every system. CompiledModel (compiled_model.h) implements it, for the
// built-in systems and the system files alike; how a system is shown (its rviz shapes) is beside it, in
// presentation.h.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
/// Applied inputs, held constant between output steps.
struct Input
{
  Eigen::VectorXd applied;      ///< the system's applied-force inputs u (see SystemDescription::inputs), SI units
  Eigen::VectorXd generalized;  ///< generalised forces added directly to Q, one per coordinate (N or N m)
};

/// Position and velocity in generalised coordinates.
struct State
{
  Eigen::VectorXd position;  ///< q
  Eigen::VectorXd velocity;  ///< q'
};

/// The terms of the equations of motion M(q) q'' + h(q, q', t) = Q at one state.
struct Dynamics
{
  Eigen::MatrixXd mass_matrix;        ///< M = d2L/dq'2
  Eigen::VectorXd bias;               ///< h = d2L/dq'dq q' + d2L/dq'dt - dL/dq
  Eigen::VectorXd generalized_force;  ///< Q = sum_i F_i . dr_i/dq_j + direct generalised forces
  Eigen::VectorXd acceleration;       ///< q'' = M^-1 (Q - h)
  double kinetic_energy = 0.0;        ///< T, J
  double potential_energy = 0.0;      ///< U, J
  double lagrangian = 0.0;            ///< L (T - U plus any extra Lagrangian term), J
  /// The energy function (Jacobi integral) h = p . q' - L, J: conserved whenever L has no explicit t, even where
  /// T + U is not (a bead on a hoop driven round at a fixed rate); T + U itself for L = T - U with time-independent
  /// positions.
  double jacobi_integral = 0.0;
};

/// A physical parameter as data: its ROS parameter name, the notes' symbol, SI unit, default, domain, what it is,
/// and the value the model was built with.
struct ParameterDescription
{
  std::string name;
  std::string symbol;
  std::string unit;
  double default_value;
  ParameterDomain domain;
  std::string description;
  double value;
};

/// Everything about a system that is not its equations: names, units, counts, parameter values.
/// A non-numeric setting as data: its name, the value the model was built with, its default, the values allowed
/// (for messages and docs) and what it selects.
struct OptionDescription
{
  std::string name;
  std::string value;
  std::string default_value;
  std::string allowed;
  std::string description;
};

struct SystemDescription
{
  std::string name;
  std::string title;  ///< what the notes call it ("Pendulum on a cart")
  std::vector<CoordinateInfo> coordinates;
  std::vector<ParticleInfo> particles;
  /// Planar rigid bodies; their centres of mass follow the particles in Model::particlePositions.
  std::vector<BodyInfo> bodies;
  std::vector<InputInfo> inputs;
  std::vector<FrameInfo> frames;
  /// Joints that follow a coordinate without one of their own (a URDF's <mimic> joints: value multiplier *
  /// q[coordinate] + offset), which joint_states lists after the coordinates, with their values.
  struct FollowingJoint
  {
    std::string name;
    int coordinate;
    double multiplier, offset;
  };
  std::vector<FollowingJoint> following_joints;
  std::vector<double> default_position;   ///< initial q when no ~initial_position is given
  std::vector<double> default_velocity;   ///< initial q' when no ~initial_velocity is given
  std::string default_state_description;  ///< what the default initial state does
  std::vector<ParameterDescription> parameters;
  std::vector<OptionDescription> options;  ///< non-numeric settings
  int eliminated_constraints = 0;          ///< K_H of the notes' count M = 2N - K_H - K_S
  /// The holonomic constraints the coordinates keep (Model::constraints), in that order; together with the
  /// eliminated ones they make the notes' K_H, which is the same in every formulation of a system.
  std::vector<ConstraintInfo> constraints;
  /// The velocity (non-holonomic) constraints A(q, t) q' + a0(q, t) = 0 the system keeps (Model::velocityConstraints),
  /// in that order: the notes' K_S.
  std::vector<ConstraintInfo> velocity_constraints;
  /// The one-sided constraints f_k(q) >= 0 (Model::unilateralConstraints), in that order.
  std::vector<ConstraintInfo> unilateral_constraints;
  /// "minimal" (every constraint eliminated by the choice of coordinates) or "constrained" (the particles' Cartesian
  /// coordinates, every constraint kept with a multiplier).
  std::string formulation = "minimal";

  /// n, the number of generalised coordinates (not the degrees of freedom M: see Model::coordinateCount).
  int coordinateCount() const { return static_cast<int>(coordinates.size()); }
  /// The points Model::particlePositions gives: the N particles, then the bodies' centres of mass.
  int points() const { return static_cast<int>(particles.size() + bodies.size()); }
};

/// L and its first and second partial derivatives at one (q, q', t): the raw material of a discrete Lagrangian
/// (D1 L, D2 L and their Jacobians) and of the generalised momenta p = dL/dq'.
struct LagrangianPartials
{
  double lagrangian = 0.0;
  Eigen::VectorXd dL_dq;
  Eigen::VectorXd dL_dqd;  ///< generalised momenta p = dL/dq'
  Eigen::VectorXd d2L_dqd_dt;
  Eigen::MatrixXd d2L_dq2;
  Eigen::MatrixXd d2L_dqd2;    ///< the mass matrix M
  Eigen::MatrixXd d2L_dqd_dq;  ///< (j, k) = d2L / dq'_j dq_k
};

/// First derivatives of the forward dynamics (q'', Q, L) at one point with respect to z = (q, q', u): columns
/// 0..n-1 are d/dq, n..2n-1 d/dq', 2n.. d/du (n = coordinateCount()). The u columns of generalized_force are the input
/// map dQ/du. Sized by Model::forwardDynamicsDerivatives on first use and reused after (no allocation per call).
struct ForwardDynamicsDerivatives
{
  Eigen::MatrixXd acceleration;       ///< dq''/dz, n x (2n + inputCount())
  Eigen::MatrixXd generalized_force;  ///< dQ/dz, n x (2n + inputCount())
  Eigen::RowVectorXd lagrangian;      ///< dL/dz, 1 x (2n + inputCount())
  /// Q at the point itself, from the same evaluation (d(Q . q')/dq' needs it).
  Eigen::VectorXd generalized_force_value;
};

/// The inverse dynamics tau = M(q) q'' + h(q, q', t) - Q(q, q', u) at a given q'' (the residual of the equations of
/// motion), with Q and L from the same evaluation, and, when asked for, the derivatives of tau, Q and L along
/// (q, q') (columns 0..n-1 d/dq, n..2n-1 d/dq') and d tau/dq'' = M: the residual of the constrained equations
/// M q'' + h = Q + G^T lambda and its exact Jacobian, for the DAE integrator. Sized on first use, reused after.
struct InverseDynamics
{
  Eigen::VectorXd residual;                       ///< tau, n entries
  Eigen::VectorXd generalized_force;              ///< Q, n entries
  double lagrangian = 0.0;                        ///< L
  Eigen::MatrixXd mass_matrix;                    ///< d tau/dq'' = M (with derivatives only)
  Eigen::MatrixXd residual_derivatives;           ///< d tau/d(q, q'), n x 2n (with derivatives only)
  Eigen::MatrixXd generalized_force_derivatives;  ///< dQ/d(q, q'), n x 2n (with derivatives only)
  Eigen::RowVectorXd lagrangian_derivatives;      ///< dL/d(q, q'), 1 x 2n (with derivatives only)
};

/// The terms of the discrete Euler-Lagrange equations at one point (q, q', t) of a step (a quadrature node of a
/// Galerkin discrete Lagrangian): the momentum and its rate, and with derivatives their Jacobians.
struct MomentumTerms
{
  Eigen::VectorXd momentum;           ///< p = dL/dq'
  Eigen::VectorXd force;              ///< p' = dL/dq + Q (the Euler-Lagrange equations with generalised forces)
  Eigen::VectorXd generalized_force;  ///< Q
  double lagrangian = 0.0;            ///< L
  Eigen::MatrixXd momentum_jacobian;  ///< d(dL/dq') / d(q, q'), n x 2n (with derivatives only)
  Eigen::MatrixXd force_jacobian;     ///< d(dL/dq + Q) / d(q, q'), n x 2n (with derivatives only)
};

/// Scratch space for one caller's evaluations of one model (a compiled model's registers and outputs), as Pinocchio's
/// Data beside its Model: made by Model::makeWorkspace, owned by the caller and used by one thread at a time, so that
/// one model serves several threads (a node's loop and its services) with no hidden per-thread state.
class ModelWorkspace
{
public:
  virtual ~ModelWorkspace() = default;
};

/// The mechanics of a system, in the notes' terms and nothing else: M(q), h(q, q', t), Q(q, q', u), T, U, L and its
/// partials, the positions r_i(q), and the holonomic constraints f(q) = 0 it keeps (none for a system whose
/// coordinates eliminate them all). No state, no integrator and no state layout: Simulation builds the first-order
/// (or, with constraints, the DAE) form its integrator needs from these.
class Model
{
public:
  virtual ~Model() = default;

  virtual const SystemDescription& description() const = 0;
  /// n, the number of generalised coordinates q. The degrees of freedom, the notes' M = 2N + 3B - K_H - K_S, are n
  /// less the constraints the coordinates keep (constraintCount() + velocityConstraintCount()).
  int coordinateCount() const { return description().coordinateCount(); }
  int inputCount() const { return static_cast<int>(description().inputs.size()); }
  /// 2 for a system in the notes' plane (the world x-z plane), 3 for one in space: 2 by default.
  virtual int dimension() const { return 2; }

  /// A workspace for the evaluations below that take one: an integrator makes one and passes it to every call. Each
  /// of those has a form without it, which makes a workspace per call (an allocation): for one-off queries. In every
  /// evaluation time comes right after the state it goes with: (q, t), (q, q', t), (state, t), then the inputs.
  virtual std::unique_ptr<ModelWorkspace> makeWorkspace() const = 0;

  /// q'' = M^-1 (Q - h) at (q, q', t) under the inputs u (inputCount() entries) and the direct generalised forces
  /// q_direct (coordinateCount() entries, or null for zero), with Q and L at the same point: one evaluation of the
  /// equations. Allocation-free with a workspace: this is the integrators' hot path. qdd and generalized_force have
  /// coordinateCount() entries.
  virtual void forwardDynamics(ModelWorkspace& workspace, const double* q, const double* qd, double t, const double* u,
                               const double* q_direct, double* qdd, double* generalized_force,
                               double* lagrangian) const = 0;
  /// The same evaluation with its exact first derivatives along (q, q', u) (no finite differences), for the BDF
  /// Jacobian and for linearisation (df/dx, df/du).
  virtual void forwardDynamicsDerivatives(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                          const double* u, const double* q_direct,
                                          ForwardDynamicsDerivatives& out) const = 0;
  /// The momentum terms at (q, q', t) under u and q_direct (null: zero); the Jacobians only with_derivatives.
  /// Allocation-free after the first call with `out`.
  virtual void momentumTerms(ModelWorkspace& workspace, const double* q, const double* qd, double t, const double* u,
                             const double* q_direct, bool with_derivatives, MomentumTerms& out) const = 0;
  /// L, dL/dq, dL/dq', and the second partials, exact.
  virtual LagrangianPartials lagrangianPartials(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                                double t) const = 0;

  /// The number m of holonomic constraints f(q) = 0 the system keeps (notes, "Lagrange multipliers"); 0 when the
  /// coordinates eliminate every constraint, as for the three systems of the notes.
  virtual int constraintCount() const = 0;
  /// f(q) (m entries), its Jacobian G = df/dq (column-major m x n) and G' q' = (d2f/dq2)[q', q'] (m entries), the
  /// velocity-product term of f'' = G q'' + G' q'. Any pointer may be null when that output is not wanted.
  virtual void constraints(ModelWorkspace& workspace, const double* q, const double* qd, double* f, double* jacobian,
                           double* velocity_product) const = 0;
  /// The Hessians d2f_k/dq2 of the constraints, m column-major n x n blocks one after the other (for the DAE
  /// Jacobian: d(G^T lambda)/dq = sum_k lambda_k d2f_k/dq2).
  virtual void constraintHessians(ModelWorkspace& workspace, const double* q, double* hessians) const = 0;
  /// The physical force of each constraint under the multipliers lambda (m entries), with one meaning for every
  /// system: force_k = d_k . G_k^T lambda_k, the constraint's generalised force measured along the direction d_k(q)
  /// its definition gives (the rod's tension along the bob's line to the pivot, the rail's force along +y; the unit
  /// normal grad f_k / |grad f_k| where a system file gives none), so unchanged when f_k is written as -f_k;
  /// description().constraints[k].force says what it is.
  virtual void constraintForces(const double* q, const double* multipliers, double* forces) const = 0;

  /// The number s of velocity (non-holonomic) constraints c_k = A_k(q, t) q' + a0_k(q, t) = 0 the system keeps (the
  /// notes' K_S), each held by a multiplier nu_k by the Lagrange-d'Alembert principle: M q'' + h = Q + G^T lambda +
  /// A^T nu. None by default.
  virtual int velocityConstraintCount() const { return 0; }
  /// c = A q' + a0 (s entries), A = dc/dq' (column-major s x n), the rate term gamma = (dc/dq) q' + dc/dt (s entries:
  /// c' = A q'' + gamma along the motion) and dc/dq (column-major s x n), at (q, q', t); any pointer may be null.
  virtual void velocityConstraints(ModelWorkspace& workspace, const double* q, const double* qd, double t, double* c,
                                   double* coefficients, double* rate, double* c_dq) const;
  /// dA_kj/dq_i at (t, q): s column-major n x n blocks, entry (j, i) of block k (for the DAE Jacobian:
  /// d(A^T nu)/dq = sum_k nu_k dA_k/dq).
  virtual void velocityConstraintCoefficientDerivatives(ModelWorkspace& workspace, const double* q, double t,
                                                        double* derivatives) const;
  /// The physical force of each velocity constraint under the multipliers nu (s entries), as constraintForces does
  /// for the holonomic ones: nu_k d_k . A_k along the direction d_k its definition gives, or nu_k |A_k|.
  virtual void velocityConstraintForces(const double* q, double t, const double* multipliers, double* forces) const;
  /// The number u of one-sided constraints f_k(q) >= 0 (description().unilateral_constraints): each held like a
  /// holonomic constraint while active (f_k = 0, its multiplier pushing), released when the multiplier reaches zero,
  /// and met with an impact of restitution e_k when f_k reaches 0 from above. None by default.
  int unilateralConstraintCount() const { return static_cast<int>(description().unilateral_constraints.size()); }
  /// f (u entries), G = df/dq (column-major u x n), the velocity product (d2f/dq2)[q', q'] (u; f'' = G q'' + it
  /// along the motion) and the restitutions e (u, each 0 to 1), at (q, q'); any pointer may be null (qd too: the
  /// product is then 0).
  virtual void unilateralConstraints(ModelWorkspace& workspace, const double* q, const double* qd, double* f,
                                     double* jacobian, double* velocity_product, double* restitution) const;
  /// The physical force of each one-sided constraint under the multipliers lambda (u entries), as constraintForces
  /// does for the kept ones: lambda_k d_k . G_k along the direction its definition gives, or lambda_k |G_k|.
  virtual void unilateralConstraintForces(ModelWorkspace& workspace, const double* q, const double* multipliers,
                                          double* forces) const;
  /// Whether the system keeps constraints of either kind: then only IDA integrates it (a DAE).
  bool keepsConstraints() const { return constraintCount() > 0 || velocityConstraintCount() > 0; }

  /// The inverse dynamics at (t, q, q', q'') under u and q_direct (null: zero), and with_derivatives, its
  /// derivatives (see InverseDynamics).
  virtual void inverseDynamics(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                               const double* qdd, const double* u, const double* q_direct, bool with_derivatives,
                               InverseDynamics& out) const = 0;

  virtual Dynamics dynamics(const State& state, double t, const Input& input) const = 0;
  /// U at (q, t) (a system file's U may depend on t).
  virtual double potentialEnergy(const Eigen::VectorXd& q, double t) const = 0;
  /// T at (q, q', t): dynamics() at the state, without inputs. Throws like checkState on a state of the wrong size or
  /// with a non-finite entry.
  double kineticEnergy(const State& state, double t) const;
  /// r_i(q) of every particle, in the notes' plane (m).
  virtual std::vector<Vec2<double>> particlePositions(const Eigen::VectorXd& q) const = 0;
  /// dr/dq, 2N x n: rows 2i and 2i + 1 are dx_i/dq and dy_i/dq, so that the particles' velocities are J q'.
  virtual Eigen::MatrixXd particleJacobian(const Eigen::VectorXd& q) const = 0;
  /// The points r_i(q, t) (the particles, then the bodies' centres of mass) in the world frame (REP-103, z up), m:
  /// where each one's tf frame goes. The notes' plane (e_x, e_y up) is the world x-z plane, (x, y) at (x, 0, y); a
  /// system in space (a system file's `dimension: 3`) is in world axes as it is. The planar particlePositions(q) by
  /// default; a system file's own (it may be rheonomic, with t in r_i).
  virtual std::vector<Eigen::Vector3d> pointsInWorld(const Eigen::VectorXd& q, double t) const;
  /// dr_i/dq of the point `point` (pointsInWorld's order) at (q, t), 3 x n in the same world axes: the point moves at
  /// J q' along the coordinates, and a force F on it does the virtual work F . J dq, so it enters as Q = J^T F.
  /// std::out_of_range for a point the model does not have. The planar particleJacobian(q)'s rows by default.
  virtual Eigen::Matrix<double, 3, Eigen::Dynamic> pointJacobianInWorld(const Eigen::VectorXd& q, double t,
                                                                        int point) const;
  /// The point r_i and its Jacobian together (one run of a compiled model's kinematics): what a force on the point
  /// needs.
  struct PointKinematics
  {
    Eigen::Vector3d at;
    Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian;
  };
  virtual PointKinematics pointKinematicsInWorld(const Eigen::VectorXd& q, double t, int point) const;
  /// Each planar rigid body's angle phi_b(q, t) (rad, counterclockwise from e_x): none without bodies.
  /// std::logic_error for bodies in space, which have rotations.
  virtual std::vector<double> bodyAngles(const Eigen::VectorXd& q, double t) const;
  /// Each rigid body's orientation in the world frame, its columns the body's axes there: a planar body's frame
  /// turned by phi_b about e_z, world -y (so that its x axis lies along the body's x, its z axis along the body's y);
  /// a body in space's R_b(q, t). None without bodies.
  virtual std::vector<Eigen::Matrix3d> bodyRotationsInWorld(const Eigen::VectorXd& q, double t) const;
  /// Both at once (what tf needs every sample): pointsInWorld, and bodyRotationsInWorld (none without bodies).
  virtual void pointsAndRotationsInWorld(const Eigen::VectorXd& q, double t, std::vector<Eigen::Vector3d>& points,
                                         std::vector<Eigen::Matrix3d>& rotations) const;

  /// Empty if the equations of motion are defined at (q, q') (coordinateCount() entries each) at time t under the
  /// inputs u (inputCount() entries) and q_direct (coordinateCount() entries; null: zero), otherwise why not: q inside
  /// the coordinates' domain (r > 0 for the spring pendulum, say), the mass matrix finite and well enough conditioned
  /// to solve for q'' to kSolveDigits significant digits (massMatrixViolation), and T, U, L, h, Q and q'' finite. One
  /// evaluation of the equations: the simulation judges every state it holds with it, under the inputs it holds.
  virtual std::string stateViolation(ModelWorkspace& workspace, const double* q, const double* qd, double t,
                                     const double* u = nullptr, const double* q_direct = nullptr) const = 0;

  // The same without a workspace of the caller's (one per call).
  void forwardDynamics(const double* q, const double* qd, double t, const double* u, const double* q_direct,
                       double* qdd, double* generalized_force, double* lagrangian) const
  {
    forwardDynamics(*makeWorkspace(), q, qd, t, u, q_direct, qdd, generalized_force, lagrangian);
  }
  void forwardDynamicsDerivatives(const double* q, const double* qd, double t, const double* u, const double* q_direct,
                                  ForwardDynamicsDerivatives& out) const
  {
    forwardDynamicsDerivatives(*makeWorkspace(), q, qd, t, u, q_direct, out);
  }
  void momentumTerms(const double* q, const double* qd, double t, const double* u, const double* q_direct,
                     bool with_derivatives, MomentumTerms& out) const
  {
    momentumTerms(*makeWorkspace(), q, qd, t, u, q_direct, with_derivatives, out);
  }
  void constraints(const double* q, const double* qd, double* f, double* jacobian, double* velocity_product) const
  {
    constraints(*makeWorkspace(), q, qd, f, jacobian, velocity_product);
  }
  void constraintHessians(const double* q, double* hessians) const
  {
    constraintHessians(*makeWorkspace(), q, hessians);
  }
  void velocityConstraints(const double* q, const double* qd, double t, double* c, double* coefficients, double* rate,
                           double* c_dq) const
  {
    velocityConstraints(*makeWorkspace(), q, qd, t, c, coefficients, rate, c_dq);
  }
  void inverseDynamics(const double* q, const double* qd, double t, const double* qdd, const double* u,
                       const double* q_direct, bool with_derivatives, InverseDynamics& out) const
  {
    inverseDynamics(*makeWorkspace(), q, qd, t, qdd, u, q_direct, with_derivatives, out);
  }
  std::string stateViolation(const double* q, const double* qd, double t, const double* u = nullptr,
                             const double* q_direct = nullptr) const
  {
    return stateViolation(*makeWorkspace(), q, qd, t, u, q_direct);
  }
  /// Throws std::invalid_argument naming the offending value: wrong sizes, a non-finite entry, or a state where the
  /// equations are not defined (stateViolation at t = 0).
  void checkState(const State& state) const;
  /// Significant digits q'' must keep for a state to be accepted (see massMatrixViolation).
  static constexpr int kSolveDigits = 6;
  /// Throws std::invalid_argument on wrong sizes or a non-finite entry (an empty generalized vector means zero).
  void checkInput(const Input& input) const;
  /// An input of the right sizes, all zero.
  Input zeroInput() const;
};

/// Empty if M q'' = b can be solved for q'' to at least `digits` significant digits, otherwise why not, naming the
/// coordinates. M is n x n, row-major. Judged on the Jacobi-scaled matrix S = D^-1/2 M D^-1/2 (D = diag M): the
/// coordinates have different units (m, rad), so M's own condition number says more about the units than about the
/// equations (diag(m, m r^2) is solved exactly however small r is), while S's is unit-free and bounds the solve's
/// relative error by about cond(S) eps. M must be finite, its diagonal positive normal numbers (a subnormal pivot has
/// lost precision already), and S positive definite with cond(S) eps <= 10^-digits.
std::string massMatrixViolation(const double* m, int n, const std::vector<CoordinateInfo>& coordinates, int digits);

/// " F = 1e+308 N, Q_x = 2": the non-zero entries of an input, named, for messages (" (none)" when all are zero).
std::string describeInputs(const Model& model, const Input& input);
/// "q = (x = 0, theta = 3.14), q' = (x = 0, theta = 0)", for messages.
std::string describeState(const Model& model, const State& state);

/// The velocity q' with dL/dq'(q, q', t) = p: Newton's method on the momenta from `guess`, the Legendre transform
/// backwards (one iteration for L = T - U, where p is linear in q'; linear convergence for any other L regular in q').
Eigen::VectorXd velocityOfMomentum(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& p, double t,
                                   const Eigen::VectorXd& guess);

}  // namespace lagrangian_sim
