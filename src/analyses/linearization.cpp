#include "lagrangian_sim/analyses/linearization.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace lagrangian_sim
{
Linearization linearize(const Model& model, double t, const State& state, const Input& input)
{
  if (model.constraintCount() > 0)  // x' = A x + B u in redundant coordinates would ignore the constraint forces
    throw std::invalid_argument(model.description().name + " keeps " + std::to_string(model.constraintCount()) +
                                " constraint(s) f(q) = 0 in its coordinates: linearisation needs minimal coordinates");
  if (model.velocityConstraintCount() > 0)  // the constraints' forces A^T nu are not in q''(q, q', u)
    throw std::invalid_argument(model.description().name + " keeps " + std::to_string(model.velocityConstraintCount()) +
                                " velocity constraint(s) A q' + a0 = 0: the linearisation of q''(q, q', u) would "
                                "ignore their forces, and no choice of coordinates eliminates them");
  model.checkState(state);
  model.checkInput(input);
  const int n = model.coordinateCount(), m = model.inputCount();
  const Eigen::VectorXd q_direct = input.generalized.size() ? input.generalized : Eigen::VectorXd::Zero(n);
  ForwardDynamicsDerivatives d;
  model.forwardDynamicsDerivatives(state.position.data(), state.velocity.data(), t, input.applied.data(),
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
  // Exact zeros as +0: the solve for dq''/dz leaves -0 where a derivative vanishes, which would print as "-0".
  out.a.array() += 0.0;
  out.b.array() += 0.0;

  // An answer that is not finite is no linearisation: refused, naming the state and inputs that made it so (an input
  // so large that dq''/dq overflows where q'' itself does not).
  for (const auto& [name, matrix] : {std::make_pair("A", &out.a), std::make_pair("B", &out.b)})
    for (Eigen::Index i = 0; i < matrix->rows(); ++i)
      for (Eigen::Index j = 0; j < matrix->cols(); ++j)
        if (!std::isfinite((*matrix)(i, j)))
        {
          std::ostringstream msg;
          msg << description.name << ": the linearisation at " << describeState(model, state) << " under the inputs"
              << describeInputs(model, input) << " is not finite: " << name << "["
              << out.state_names[static_cast<std::size_t>(i)] << "]["
              << (name == std::string("A") ? out.state_names : out.input_names)[static_cast<std::size_t>(j)]
              << "] = " << (*matrix)(i, j) << " (an input or state too large for its derivatives to be represented)";
          throw std::invalid_argument(msg.str());
        }
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(out.a, false);
  if (eigen.info() != Eigen::Success)
    throw std::invalid_argument(description.name + ": the eigenvalues of A at " + describeState(model, state) +
                                " did not converge");
  std::vector<std::complex<double>> values(eigen.eigenvalues().data(), eigen.eigenvalues().data() + 2 * n);
  std::sort(values.begin(), values.end(),
            [](const std::complex<double>& x, const std::complex<double>& y)
            { return x.real() != y.real() ? x.real() > y.real() : x.imag() > y.imag(); });
  out.eigenvalues = Eigen::Map<const Eigen::VectorXcd>(values.data(), 2 * n);
  return out;
}

}  // namespace lagrangian_sim
