// The two formulations of a system (notes, "Lagrange multipliers"): minimal coordinates, which eliminate every
// holonomic constraint, and the Cartesian coordinates of the particles, which keep them all with a multiplier each.
// They are the same physics; these are the maps between their states. The constrained coordinates are the
// particles' positions r_i themselves, so that the map from a minimal state is r_i(q) and the velocities J q'
// (J = dr/dq), and the map back is its least-squares inverse, solved from a guess that fixes the branch (an angle
// keeps its winding).
#pragma once

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/presentation/presentation.h"

namespace lagrangian_sim
{
enum class Formulation
{
  kMinimal,      ///< the system's own generalised coordinates, every constraint eliminated
  kConstrained,  ///< the particles' Cartesian coordinates, every constraint kept (a DAE, integrated by IDA)
};

/// "minimal" or "constrained"; throws std::invalid_argument naming the parameter otherwise.
Formulation parseFormulation(const std::string& name);
const char* toString(Formulation formulation);

/// One system in both formulations, built from the same parameters. `constrained` may be null (a system with only
/// minimal coordinates: then there are no constraint forces to report).
struct Formulations
{
  std::shared_ptr<const Model> minimal;
  std::shared_ptr<const Model> constrained;
  /// How the system is shown and driven (the minimal formulation's shapes; a node draws those either way).
  Presentation presentation;
};

/// The constrained formulation's state for the minimal state `s`: q_c = (x_1, y_1, ..., x_N, y_N) = r(q) and
/// q_c' = J(q) q'. It satisfies the constraints to rounding.
State constrainedState(const Model& minimal, const State& s);

/// The minimal state whose particles are at the constrained state `c`: Gauss-Newton on r(q) = q_c from `guess`, then
/// q' from J q' = q_c' in the least-squares sense. An angle (unit rad) keeps the turn nearest the guess: with the
/// guess extrapolated from the previous output step, a spinning pendulum counts its turns as long as it turns by
/// less than pi per output step more than the extrapolation says. Throws std::invalid_argument when c is not on the
/// constraints (residual beyond 1e-8 m) or Newton fails.
State minimalState(const Model& minimal, const State& c, const Eigen::VectorXd& guess);

/// Q of the minimal formulation for generalised forces F on the Cartesian coordinates (forces on the particles):
/// Q = J(q)^T F, the virtual work of F.
Eigen::VectorXd minimalGeneralizedForce(const Model& minimal, const Eigen::VectorXd& q, const Eigen::VectorXd& force);

}  // namespace lagrangian_sim
