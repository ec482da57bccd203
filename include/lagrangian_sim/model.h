// The run-time interface to a system's equations of motion: what the simulation, the integrators and the ROS node
// need, with dynamic sizes so that one node class serves every system. LagrangianEngine<System> implements it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/system.h"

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
};

struct NamedValue
{
  std::string name;
  std::string symbol;
  std::string unit;
  double value;
};

/// Everything about a system that is not its equations: names, units, counts, parameter values.
struct SystemDescription
{
  std::string name;
  std::vector<CoordinateInfo> coordinates;
  std::vector<ParticleInfo> particles;
  std::vector<InputInfo> inputs;
  std::vector<FrameInfo> frames;
  std::vector<double> default_position;  ///< initial q when no ~initial_position is given
  std::vector<double> default_velocity;  ///< initial q' when no ~initial_velocity is given
  std::vector<NamedValue> parameters;
  std::vector<std::pair<std::string, std::string>> options;  ///< non-numeric settings, name and value
  int eliminated_constraints = 0;                            ///< K_H of the notes' count M = 2N - K_H - K_S

  int degreesOfFreedom() const { return static_cast<int>(coordinates.size()); }
};

class Model
{
public:
  virtual ~Model() = default;

  virtual const SystemDescription& description() const = 0;
  int dof() const { return description().degreesOfFreedom(); }
  int inputCount() const { return static_cast<int>(description().inputs.size()); }
  /// Size of the first-order state x = [q, q', W, A]: W is the work done by the applied forces Q, A = integral L dt.
  int stateSize() const { return 2 * dof() + 2; }

  /// x' = [q', q'', Q . q', L] at time t. u has inputCount() entries; q_direct has dof() entries or is null.
  /// Allocation-free: this is the integrators' hot path.
  virtual void stateDerivative(double t, const double* x, const double* u, const double* q_direct,
                               double* xdot) const = 0;
  /// d x'/d x, column-major stateSize() x stateSize(), by automatic differentiation of stateDerivative.
  virtual void stateJacobian(double t, const double* x, const double* u, const double* q_direct,
                             double* jacobian) const = 0;

  virtual Dynamics dynamics(const State& state, double t, const Input& input) const = 0;
  virtual double kineticEnergy(const State& state) const = 0;
  virtual double potentialEnergy(const Eigen::VectorXd& q) const = 0;
  /// r_i(q) of every particle, in the notes' plane (m).
  virtual std::vector<Vec2<double>> particlePositions(const Eigen::VectorXd& q) const = 0;

  /// The system's rviz shapes, sized from its parameters; bodies are spheres or cubes of their mass at `density`.
  virtual std::vector<VisualInfo> visuals(double density) const = 0;
  /// Empty if the equations of motion are defined at (q, q') (dof() entries each) at time t under the inputs u
  /// (inputCount() entries) and q_direct (dof() entries; null: zero), otherwise why not: q inside the coordinates'
  /// domain (r > 0 for the spring pendulum, say), the mass matrix finite and well enough conditioned to solve for q''
  /// to kSolveDigits significant digits (massMatrixViolation), and T, U, L, h, Q and q'' finite. One evaluation of
  /// the equations: the simulation judges every state it holds with it, under the inputs it holds.
  virtual std::string stateViolation(double t, const double* q, const double* qd, const double* u = nullptr,
                                     const double* q_direct = nullptr) const = 0;
  /// Throws std::invalid_argument naming the offending value: wrong sizes, a non-finite entry, or a state where the
  /// equations are not defined (stateViolation at t = 0).
  virtual void checkState(const State& state) const = 0;
  /// Significant digits q'' must keep for a state to be accepted (see massMatrixViolation).
  static constexpr int kSolveDigits = 6;
  /// Throws std::invalid_argument on wrong sizes or a non-finite entry (an empty generalized vector means zero).
  void checkInput(const Input& input) const;
  /// An input of the right sizes, all zero.
  Input zeroInput() const;
};

}  // namespace lagrangian_sim
