// The continuous-time linear-quadratic regulator: the stabilising solution X of the algebraic Riccati equation
//   A^T X + X A - X B R^-1 B^T X + Q = 0
// by Laub's ordered Schur method (IEEE Trans. Autom. Control 24, 1979): the Hamiltonian matrix
//   H = [[A, -B R^-1 B^T], [-Q, -A^T]]
// has its eigenvalues in pairs (lambda, -lambda); a Schur basis of H ordered so that the n stable eigenvalues come
// first spans the stable invariant subspace [U11; U21], and X = U21 U11^-1. The complex Schur form (Eigen) is
// reordered by Givens rotations that swap adjacent diagonal entries. The gain is K = R^-1 B^T X, for u = -K x.
// Plain C++ on Eigen: no ROS, no system of this package.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace lagrangian_sim
{
struct RiccatiSolution
{
  bool solved = false;
  std::string message;    ///< why not: (A, B) not stabilisable, eigenvalues of H on the imaginary axis, ...
  Eigen::MatrixXd x;      ///< the stabilising solution, symmetric positive semi-definite
  Eigen::MatrixXd gain;   ///< K = R^-1 B^T X
  double residual = 0.0;  ///< max |A^T X + X A - X B R^-1 B^T X + Q|, relative to max(|Q|, |X| |A|)
  Eigen::VectorXcd closed_loop_poles;  ///< eigenvalues of A - B K
};

/// Throws std::invalid_argument on inconsistent sizes, a non-square or non-symmetric Q or R, or R not positive
/// definite. A problem without a stabilising solution comes back with solved = false and the reason.
RiccatiSolution solveContinuousRiccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                                       const Eigen::MatrixXd& r);

}  // namespace lagrangian_sim
