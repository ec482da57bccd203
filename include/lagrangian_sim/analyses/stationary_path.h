// Hamilton's principle as a boundary-value problem: the path with q(0) = q_0 and q(T) = q_N that makes the discrete
// action S = sum_k L_d(q_k, q_k+1) stationary (the midpoint discrete Lagrangian of the variational integrator, with
// h = T / N). Its conditions are the discrete Euler-Lagrange equations at every interior point,
//   D2 L_d(q_k-1, q_k) + D1 L_d(q_k, q_k+1) = 0,   k = 1 .. N-1,
// solved all at once by Newton's method on their block-tridiagonal Jacobian (the Hessian of S in the interior points,
// exact from L's second partials). The nature of the stationary point is the second variation: the number of
// negative eigenvalues of that Hessian (Sylvester's inertia of its LDL^T factorisation). None: a true minimum, least
// action; one or more: a saddle, as happens past a conjugate point (Jacobi's criterion). No applied force.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
struct StationaryPathOptions
{
  int steps = 100;           ///< N, the number of time steps (N >= 2)
  double tolerance = 1e-10;  ///< on max |D2 L_d + D1 L_d| over the interior points, relative to the path's momenta
  int max_iterations = 50;
};

struct StationaryPath
{
  bool converged = false;
  std::string message;                ///< what was found, or why not (with the residual reached)
  std::vector<Eigen::VectorXd> path;  ///< q_0 .. q_N
  double time_step = 0.0;             ///< h = T / N, s
  double action = 0.0;                ///< S, J s
  double residual = 0.0;              ///< max |D2 L_d + D1 L_d| reached, N s (or its coordinate's units)
  int iterations = 0;
  int negative_eigenvalues = 0;      ///< of the action's Hessian in the interior points
  Eigen::VectorXd initial_velocity;  ///< q'(0), consistent with the discrete momentum p_0 = -D1 L_d(q_0, q_1)
  Eigen::VectorXd final_velocity;    ///< q'(T), from p_N = D2 L_d(q_N-1, q_N)
};

/// The stationary path of `model` from q0 to q1 in time T. `guess`: q_0 .. q_N (N + 1 entries) to start Newton
/// from, or empty for the straight line. Throws std::invalid_argument (naming the problem) on T <= 0, N < 2, sizes
/// that do not match the model, or an end point outside the coordinates' domain. converged = false, with the
/// residual reached, when Newton does not converge.
StationaryPath findStationaryPath(const Model& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double T,
                                  const std::vector<Eigen::VectorXd>& guess = {},
                                  const StationaryPathOptions& options = {});

/// S = sum_k L_d(q_k, q_k+1) of any path q_0 .. q_N with step h (the discrete action the variational integrator
/// accumulates).
double discreteAction(const Model& model, const std::vector<Eigen::VectorXd>& path, double h);

}  // namespace lagrangian_sim
