#include "lagrangian_sim/linearization.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

namespace lagrangian_sim
{
Linearization linearize(const Model& model, double t, const State& state, const Input& input)
{
  if (model.constraintCount() > 0)  // x' = A x + B u in redundant coordinates would ignore the constraint forces
    throw std::invalid_argument(model.description().name + " keeps " + std::to_string(model.constraintCount()) +
                                " constraint(s) f(q) = 0 in its coordinates: linearisation needs minimal coordinates");
  model.checkState(state);
  model.checkInput(input);
  const int n = model.dof(), m = model.inputCount();
  const Eigen::VectorXd q_direct = input.generalized.size() ? input.generalized : Eigen::VectorXd::Zero(n);
  ForwardDynamicsDerivatives d;
  model.forwardDynamicsDerivatives(t, state.position.data(), state.velocity.data(), input.applied.data(),
                                   q_direct.data(), d);
  const Dynamics dynamics = model.dynamics(state, t, Input{input.applied, q_direct});

  Linearization out;
  const SystemDescription& description = model.description();
  for (const auto& c : description.coordinates)
    out.state_names.push_back(c.name);
  for (const auto& c : description.coordinates)
    out.state_names.push_back(c.name + "_dot");
  for (const auto& i : description.inputs)
    out.input_names.push_back(i.name);
  for (const auto& c : description.coordinates)
    out.input_names.push_back("Q_" + c.name);

  out.a = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  out.a.topRightCorner(n, n).setIdentity();
  out.a.bottomRows(n) = d.acceleration.leftCols(2 * n);
  out.b = Eigen::MatrixXd::Zero(2 * n, m + n);
  out.b.bottomLeftCorner(n, m) = d.acceleration.rightCols(m);
  out.b.bottomRightCorner(n, n) = dynamics.mass_matrix.ldlt().solve(Eigen::MatrixXd::Identity(n, n));

  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(out.a, false);
  std::vector<std::complex<double>> values(eigen.eigenvalues().data(), eigen.eigenvalues().data() + 2 * n);
  std::sort(values.begin(), values.end(),
            [](const std::complex<double>& x, const std::complex<double>& y)
            { return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag(); });
  out.eigenvalues = Eigen::Map<const Eigen::VectorXcd>(values.data(), 2 * n);
  return out;
}

}  // namespace lagrangian_sim
