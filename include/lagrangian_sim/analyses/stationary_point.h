// Stationary points of a cost under equality constraints: the notes' constrained optimisation ("Lagrange
// multipliers"). A point x with multipliers lambda is stationary when
//   grad J(x) + sum_k lambda_k grad f_k(x) = 0,   f(x) = 0
// (the notes' sign convention), and its nature follows from the Hessian of the Lagrangian J + lambda^T f restricted
// to the tangent space of the constraints {d : G d = 0}, G = df/dx. The same problem is statics: an equilibrium of a
// mechanical system minimises or maximises U - Q . q on its constraint manifold.
//
// The problem is given by callbacks with exact derivatives (a symbolic or AD evaluation), so that Newton's method on
// the first-order conditions converges quadratically and the second-order test reads exact curvatures.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace lagrangian_sim
{
struct ConstrainedProblem
{
  int variables = 0;    ///< n
  int constraints = 0;  ///< m (0: an unconstrained stationary point)
  /// J(x), grad J (n), Hessian of J (n x n).
  std::function<double(const Eigen::VectorXd&)> cost;
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> cost_gradient;
  std::function<Eigen::MatrixXd(const Eigen::VectorXd&)> cost_hessian;
  /// f(x) (m), G = df/dx (m x n), and sum_k w_k Hessian(f_k) (n x n) for weights w (m).
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> constraint_values;
  std::function<Eigen::MatrixXd(const Eigen::VectorXd&)> constraint_jacobian;
  std::function<Eigen::MatrixXd(const Eigen::VectorXd&, const Eigen::VectorXd&)> weighted_constraint_hessian;
};

struct StationaryOptions
{
  double tolerance = 1e-12;  ///< on the largest first-order residual, scaled by max(1, |grad J|, |f|) at the guess
  int max_iterations = 100;
  /// An eigenvalue of the tangent Hessian is neutral when |eigenvalue| <= neutral_tolerance * max(1, largest |eig|).
  double neutral_tolerance = 1e-9;
};

enum class StationaryKind
{
  kMinimum,
  kMaximum,
  kSaddle,
  kDegenerate,  ///< every tangent direction neutral: the second-order test says nothing
};
const char* toString(StationaryKind kind);

struct StationaryPoint
{
  bool converged = false;
  std::string message;  ///< why not, when not converged or not regular; a summary otherwise
  Eigen::VectorXd point;
  Eigen::VectorXd multipliers;
  double cost = 0.0;
  double residual = 0.0;  ///< the largest |first-order condition| reached
  int iterations = 0;
  Eigen::VectorXd tangent_hessian_eigenvalues;  ///< ascending, n - m of them
  int neutral_directions = 0;
  StationaryKind kind = StationaryKind::kDegenerate;
};

/// Newton's method on the first-order conditions from `guess` (multipliers started at the least-squares solution
/// of grad J + G^T lambda = 0), with a backtracking line search on the residual norm, then the second-order test.
/// Throws std::invalid_argument for an ill-posed problem (m > n, missing callbacks, a guess of the wrong size).
/// Returns converged = false with the residual reached when Newton does not converge within the iteration cap, and
/// when the constraints are dependent at the point reached (G rank-deficient: the multipliers are not determined).
StationaryPoint findStationaryPoint(const ConstrainedProblem& problem, const Eigen::VectorXd& guess,
                                    const StationaryOptions& options = {});

/// The second-order test at a first-order point: eigenvalues of Z^T H Z (Z an orthonormal basis of G's null space),
/// ascending, the number of neutral ones, and the kind judged on the others.
void classifyStationaryPoint(const Eigen::MatrixXd& lagrangian_hessian, const Eigen::MatrixXd& constraint_jacobian,
                             double neutral_tolerance, StationaryPoint& point);

}  // namespace lagrangian_sim
