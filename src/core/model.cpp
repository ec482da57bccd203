#include "lagrangian_sim/model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
template <class NameOf>
void checkVector(const SystemDescription& d, const char* what, const Eigen::VectorXd& v, int expected,
                 bool empty_allowed, const NameOf& name_of)
{
  if (!(v.size() == expected || (empty_allowed && v.size() == 0)))
  {
    std::ostringstream msg;
    msg << d.name << ": " << what << " has " << v.size() << " entries, expected " << expected;
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < v.size(); ++i)
  {
    if (std::isfinite(v[i]))
      continue;
    std::ostringstream msg;
    msg << d.name << ": " << what << " '" << name_of(i) << "' is " << v[i] << ", expected a finite number";
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

void Model::checkInput(const Input& input) const
{
  const SystemDescription& d = description();
  checkVector(d, "applied force input", input.applied, inputCount(), false, [&](int i) { return d.inputs[i].name; });
  checkVector(d, "generalized force", input.generalized, dof(), true,
              [&](int i) { return std::string("Q_") + d.coordinates[i].name; });
}

std::vector<Eigen::Vector3d> Model::particlePositionsInSpace(const Eigen::VectorXd& q, double) const
{
  std::vector<Eigen::Vector3d> out;
  for (const Vec2<double>& r : particlePositions(q))
    out.emplace_back(r.x, r.y, 0.0);
  return out;
}

Input Model::zeroInput() const
{
  return Input{Eigen::VectorXd::Zero(inputCount()), Eigen::VectorXd::Zero(dof())};
}

std::string describeInputs(const Model& model, const Input& input)
{
  const SystemDescription& d = model.description();
  std::ostringstream out;
  const char* separator = " ";
  for (int k = 0; k < input.applied.size(); ++k)
    if (input.applied[k] != 0.0)
    {
      out << separator << d.inputs[k].name << " = " << input.applied[k] << " " << d.inputs[k].unit;
      separator = ", ";
    }
  for (int j = 0; j < input.generalized.size(); ++j)
    if (input.generalized[j] != 0.0)
    {
      out << separator << "Q_" << d.coordinates[j].name << " = " << input.generalized[j];
      separator = ", ";
    }
  return out.str().empty() ? " (none)" : out.str();
}

std::string describeState(const Model& model, const State& state)
{
  const SystemDescription& d = model.description();
  std::ostringstream out;
  for (const auto& [name, v] : {std::make_pair("q", &state.position), std::make_pair("q'", &state.velocity)})
  {
    out << (v == &state.velocity ? ", " : "") << name << " = (";
    for (Eigen::Index j = 0; j < v->size(); ++j)
      out << (j ? ", " : "") << d.coordinates[static_cast<std::size_t>(j)].name << " = " << (*v)[j];
    out << ")";
  }
  return out.str();
}

Eigen::VectorXd velocityOfMomentum(const Model& model, const Eigen::VectorXd& q, const Eigen::VectorXd& p, double t,
                                   const Eigen::VectorXd& guess)
{
  // Simplified Newton on d2L/dq'2 at the guess: exact in one step for L = T - U, linear convergence otherwise.
  Eigen::VectorXd v = guess;
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(model.inputCount());  // p does not depend on the inputs
  MomentumTerms terms;
  model.momentumTerms(t, q.data(), v.data(), u.data(), nullptr, true, terms);
  const Eigen::LDLT<Eigen::MatrixXd> mass(terms.momentum_jacobian.rightCols(model.dof()));
  for (int i = 0; i < 50; ++i)
  {
    const Eigen::VectorXd step = mass.solve(terms.momentum - p);
    v -= step;
    if (step.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + v.lpNorm<Eigen::Infinity>()))
      break;
    model.momentumTerms(t, q.data(), v.data(), u.data(), nullptr, false, terms);
  }
  return v;
}

}  // namespace lagrangian_sim
