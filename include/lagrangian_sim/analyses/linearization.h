// The linearised equations of motion about any state: with x = (q, q') and u = (the applied-force inputs, then one
// direct generalised force per coordinate), x' = f(x, u) = (q', q''(q, q', u)) has
//   A = df/dx = [[0, I], [dq''/dq, dq''/dq']],   B = df/du = [[0, 0], [dq''/du_applied, M^-1]],
// the q'' derivatives exact, from the model's forward dynamics derivatives (no finite differences), and
// dq''/dQ = M^-1 since q'' = M^-1 (Q - h). Not only at equilibria: a controller linearises along trajectories too.
// A free function over the model, as drake's Linearize is over a system.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "lagrangian_sim/model/model.h"

namespace lagrangian_sim
{
struct Linearization
{
  std::vector<std::string> state_names;  ///< the coordinates, then their rates: x, theta, x_dot, theta_dot
  std::vector<std::string> input_names;  ///< the inputs, then a generalised force per coordinate: F, Q_x, Q_theta
  Eigen::MatrixXd a;                     ///< 2n x 2n
  Eigen::MatrixXd b;                     ///< 2n x (m + n)
  Eigen::VectorXcd eigenvalues;          ///< of A, by descending real part, then descending imaginary part
};

/// A and B at (t, state) under `input` (input.generalized empty = zero). Throws std::invalid_argument on wrong sizes
/// or a state where the equations are not defined (Model::checkState).
Linearization linearize(const Model& model, double t, const State& state, const Input& input);

}  // namespace lagrangian_sim
