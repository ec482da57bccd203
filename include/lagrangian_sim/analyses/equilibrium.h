// Equilibria of a mechanical system under constant inputs, and their stability: the statics of the notes'
// constrained optimisation. At rest (q' = 0) the equations of motion M q'' + h = Q reduce to Q(q) - h(q, 0) = 0, and
// since M is positive definite that is q''(q, 0) = 0, which Newton's method solves with the exact Jacobian
// dq''/dq from the model's derivatives (differentiated symbolically and compiled). The stability follows from the
// generalised stiffness K = -d(Q - h)/dq = -M dq''/dq at the equilibrium, the Hessian of U - F . r(q) for constant
// forces F: a strict minimum of that potential is stable (Lagrange-Dirichlet), a direction of zero stiffness (the
// cart's free x) is neutral and left out of the judgement.
#pragma once

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/analyses/stationary_point.h"

namespace lagrangian_sim
{
struct Equilibrium
{
  bool found = false;
  std::string message;       ///< why not, or a summary
  Eigen::VectorXd position;  ///< q*, minimal coordinates
  double potential = 0.0;    ///< U(q*), J
  double residual = 0.0;     ///< max |q''| reached, SI units
  int iterations = 0;
  Eigen::VectorXd stiffness_eigenvalues;  ///< of K, ascending (N/m, N m/rad, ...)
  int neutral_directions = 0;
  StationaryKind kind = StationaryKind::kDegenerate;
  /// Lagrange-Dirichlet: a minimum of the potential, with or without neutral directions.
  bool stable() const { return found && kind == StationaryKind::kMinimum; }
};

struct EquilibriumOptions
{
  double tolerance = 1e-12;  ///< on max |q''|, scaled by max(1, |q''| at the guess)
  int max_iterations = 100;
  double neutral_tolerance = 1e-9;  ///< relative to the largest |stiffness eigenvalue|
};

/// Newton's method on q''(q, 0) = 0 from `guess` under the inputs held constant, with a backtracking line search that
/// stays where the equations are defined (Model::stateViolation). found = false, with the residual reached, when
/// there is no equilibrium near (Atwood's machine with unequal masses accelerates everywhere) or Newton does not
/// converge. Throws std::invalid_argument on wrong sizes or a guess where the equations are not defined.
Equilibrium findEquilibrium(const Model& model, const Eigen::VectorXd& guess, const Input& input,
                            const EquilibriumOptions& options = {});

}  // namespace lagrangian_sim
