// The symbolic derivation as text, for the node's get_equations service and the equations tool. Plain strings: no
// GiNaC header, so the ROS glue does not need one.
#pragma once

#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "lagrangian_sim/model/formulation.h"

namespace lagrangian_sim
{
struct EquationText
{
  std::string system;
  std::string formulation;               ///< e.g. "spring_model = potential", or empty
  std::vector<std::string> coordinates;  ///< q_j
  int particles = 0;                     ///< N
  int bodies = 0;                        ///< planar rigid bodies, 3 coordinates each before constraints
  int holonomic_constraints = 0;         ///< K_H
  int nonholonomic_constraints = 0;      ///< K_S
  int lagrangian_coordinates = 0;        ///< E: coordinates of a `lagrangian` term beyond the points' 2N + 3B
  int degrees_of_freedom = 0;            ///< M = 2N + 3B - K_H - K_S (3N + 6B in space)

  // Plain text in GiNaC's infix syntax (x_dot, x_ddot, sin(theta), ^ for powers), and LaTeX.
  std::string lagrangian, lagrangian_latex;
  std::string kinetic_energy, kinetic_energy_latex;
  std::string potential_energy, potential_energy_latex;
  std::vector<std::string> generalized_forces, generalized_forces_latex;      ///< Q_j
  std::vector<std::string> equations, equations_latex;                        ///< "lhs = rhs", one per coordinate
  std::string formulation_kind = "minimal";                                   ///< "minimal" or "constrained"
  std::vector<std::string> constraint_names;                                  ///< the constraints kept, if any
  std::vector<std::string> constraints, constraints_latex;                    ///< "f_k(q) = 0"
  std::vector<std::string> velocity_constraint_names;                         ///< the velocity constraints, if any
  std::vector<std::string> velocity_constraints, velocity_constraints_latex;  ///< "A_k(q, t) q' + a0_k(q, t) = 0"
};

/// An EquationText derived when first read: a system's printed equations can take longer to derive than its model
/// takes to compile (a tree's, from L), and a node need not pay for them before its first sample. Copies share one
/// derivation; get() is thread-safe. A derivation that fails leaves a text that says why in its Lagrangian.
class LazyEquationText
{
public:
  LazyEquationText() : shared_(std::make_shared<Shared>()) {}
  explicit LazyEquationText(std::function<EquationText()> derive) : LazyEquationText()
  {
    shared_->derive = std::move(derive);
  }
  const EquationText& get() const
  {
    std::call_once(shared_->once,
                   [s = shared_.get()]
                   {
                     if (!s->derive)
                       return;
                     try
                     {
                       s->text = s->derive();
                     }
                     catch (const std::exception& e)
                     {
                       s->text.lagrangian = std::string("(not derived: ") + e.what() + ")";
                     }
                   });
    return shared_->text;
  }

private:
  struct Shared
  {
    std::once_flag once;
    std::function<EquationText()> derive;
    EquationText text;
  };
  std::shared_ptr<Shared> shared_;
};

/// The equations of the built-in system called `system` (built_in_systems/registry.h), in symbols, in the formulation
/// its non-numeric options select (name -> value, e.g. spring_model -> potential; unset ones take their defaults).
/// Throws std::invalid_argument for an unknown system or option. The symbolic library implements it: callers need
/// no GiNaC header.
/// In the constrained formulation: the Cartesian coordinates, the constraints and the equations with their
/// multipliers lambda_<constraint>.
EquationText deriveEquationText(const std::string& system, const std::map<std::string, std::string>& options = {},
                                Formulation formulation = Formulation::kMinimal);

/// A and B of x' = f(x, u) (see linearization.h) in the notes' symbols, row by row, as text and LaTeX.
struct LinearizationText
{
  std::vector<std::string> state_names, input_names;
  std::vector<std::vector<std::string>> a, b, a_latex, b_latex;
};

/// The linearisation of the built-in system `system` from its symbolic equations: q'' = -M^-1 b solved in symbols
/// and differentiated. The coordinates and rates named in `at` (x, theta, x_dot, ...) are given those values before
/// simplifying (theta = 0: the textbook's upright A and B); the others stay symbols. Throws std::invalid_argument for
/// an unknown system, option or name in `at`.
LinearizationText deriveLinearizationText(const std::string& system, const std::map<std::string, std::string>& options,
                                          const std::map<std::string, double>& at);

}  // namespace lagrangian_sim
