#include "lagrangian_sim/model/model.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
// "<what> has n entries, expected m", or "<what> '<name>' is nan" ("position of 'r' is nan" with of = true).
template <class NameOf>
void checkVector(const SystemDescription& d, const char* what, const Eigen::VectorXd& v, int expected,
                 bool empty_allowed, const NameOf& name_of, bool of = false)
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
    msg << d.name << ": " << what << (of ? " of '" : " '") << name_of(i) << "' is " << v[i]
        << ", expected a finite number";
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

void Model::checkState(const State& state) const
{
  const SystemDescription& d = description();
  const auto name_of = [&](int j) { return d.coordinates[j].name; };
  checkVector(d, "position", state.position, coordinateCount(), false, name_of, true);
  checkVector(d, "velocity", state.velocity, coordinateCount(), false, name_of, true);
  const std::string why = stateViolation(state.position.data(), state.velocity.data(), 0.0);
  if (!why.empty())
    throw std::invalid_argument(d.name + ": " + why);
}

double Model::kineticEnergy(const State& state, double t) const
{
  const SystemDescription& d = description();
  const auto name_of = [&](int j) { return d.coordinates[j].name; };
  checkVector(d, "position", state.position, coordinateCount(), false, name_of, true);
  checkVector(d, "velocity", state.velocity, coordinateCount(), false, name_of, true);
  return dynamics(state, t, zeroInput()).kinetic_energy;
}

namespace
{
// An upper bound on the condition number of the symmetric matrix s with unit diagonal, without its eigenvalues
// (infinity if it is not positive definite): the largest eigenvalue is at most the largest absolute row sum, and the
// smallest at least 1 / trace(s^-1), trace(s^-1) being |L^-1|_F^2 for the Cholesky factor L. At most n^2 times the
// condition number itself, and a fraction of an eigenvalue solver's cost: most states pass on it.
double conditionBound(const Eigen::MatrixXd& s)
{
  const Eigen::LLT<Eigen::MatrixXd> cholesky(s);
  if (cholesky.info() != Eigen::Success)
    return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd inverse_factor = cholesky.matrixL().solve(Eigen::MatrixXd::Identity(s.rows(), s.cols()));
  return s.cwiseAbs().rowwise().sum().maxCoeff() * inverse_factor.squaredNorm();
}
}  // namespace

std::string massMatrixViolation(const double* m, int n, const std::vector<CoordinateInfo>& coordinates, int digits)
{
  // Judged with numbers only; a message is written only for a matrix that fails (this runs every output step).
  int bad_j = -1, bad_k = -1;
  for (int j = 0; j < n && bad_j < 0; ++j)
    for (int k = 0; k < n; ++k)
      if (!std::isfinite(m[j * n + k]))
      {
        bad_j = j;
        bad_k = k;
        break;
      }
  int bad_pivot = -1;
  for (int j = 0; j < n && bad_j < 0 && bad_pivot < 0; ++j)
    if (!(m[j * n + j] >= std::numeric_limits<double>::min()))
      bad_pivot = j;
  double lo = 1.0, hi = 1.0;
  if (bad_j < 0 && bad_pivot < 0)
  {
    if (n == 2)
    {
      const double c = std::abs(m[1] / std::sqrt(m[0] * m[3]));  // S's eigenvalues are 1 -+ |c|
      lo = 1.0 - c;
      hi = 1.0 + c;
    }
    else if (n > 2)
    {
      Eigen::MatrixXd s(n, n);
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          s(j, k) = j == k ? 1.0 : m[j * n + k] / std::sqrt(m[j * n + j] * m[k * n + k]);
      if (conditionBound(s) * std::numeric_limits<double>::epsilon() <= std::pow(10.0, -digits))
        return {};
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(s, Eigen::EigenvaluesOnly);
      lo = eig.eigenvalues().minCoeff();
      hi = eig.eigenvalues().maxCoeff();
    }
    if (lo > 0.0 && hi / lo * std::numeric_limits<double>::epsilon() <= std::pow(10.0, -digits))
      return {};
  }
  const auto name = [&](int j) { return coordinates[j].name; };
  std::ostringstream why;
  if (bad_j >= 0)
    why << "the mass matrix entry M(" << name(bad_j) << ", " << name(bad_k) << ") is " << m[bad_j * n + bad_k];
  else if (bad_pivot >= 0)
    why << "the mass matrix entry M(" << name(bad_pivot) << ", " << name(bad_pivot)
        << ") = " << m[bad_pivot * n + bad_pivot] << " is not a positive normal number: the configuration is singular";
  else if (lo <= 0.0)
    why << "the mass matrix is not positive definite: the configuration is singular";
  else
    why << "the mass matrix is too ill-conditioned to solve to " << digits << " significant digits (scaled condition "
        << "number " << hi / lo << ")";
  return why.str();
}

void Model::checkInput(const Input& input) const
{
  const SystemDescription& d = description();
  checkVector(d, "applied force input", input.applied, inputCount(), false, [&](int i) { return d.inputs[i].name; });
  checkVector(d, "generalized force", input.generalized, coordinateCount(), true,
              [&](int i) { return std::string("Q_") + d.coordinates[i].name; });
}

Eigen::Matrix<double, 3, Eigen::Dynamic> Model::pointJacobianInWorld(const Eigen::VectorXd& q, double, int point) const
{
  const Eigen::MatrixXd planar = particleJacobian(q);
  if (point < 0 || 2 * point + 1 >= planar.rows())
    throw std::out_of_range(description().name + ": no point " + std::to_string(point));
  Eigen::Matrix<double, 3, Eigen::Dynamic> j = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, planar.cols());
  j.row(0) = planar.row(2 * point);
  j.row(2) = planar.row(2 * point + 1);
  return j;
}

Model::PointKinematics Model::pointKinematicsInWorld(const Eigen::VectorXd& q, double t, int point) const
{
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian = pointJacobianInWorld(q, t, point);
  return {pointsInWorld(q, t).at(static_cast<std::size_t>(point)), std::move(jacobian)};
}

std::vector<Eigen::Vector3d> Model::pointsInWorld(const Eigen::VectorXd& q, double) const
{
  std::vector<Eigen::Vector3d> out;
  for (const Vec2<double>& r : particlePositions(q))
    out.emplace_back(r.x, 0.0, r.y);
  return out;
}

std::vector<double> Model::bodyAngles(const Eigen::VectorXd&, double) const
{
  return {};
}

std::vector<Eigen::Matrix3d> Model::bodyRotationsInWorld(const Eigen::VectorXd& q, double t) const
{
  std::vector<Eigen::Matrix3d> out;
  for (double angle : bodyAngles(q, t))
    out.push_back(Eigen::AngleAxisd(angle, -Eigen::Vector3d::UnitY()).toRotationMatrix());
  return out;
}

void Model::pointsAndRotationsInWorld(const Eigen::VectorXd& q, double t, std::vector<Eigen::Vector3d>& points,
                                      std::vector<Eigen::Matrix3d>& rotations) const
{
  points = pointsInWorld(q, t);
  rotations = description().bodies.empty() ? std::vector<Eigen::Matrix3d>() : bodyRotationsInWorld(q, t);
}

// A model without velocity constraints (velocityConstraintCount() = 0) has nothing to write.
void Model::velocityConstraints(ModelWorkspace&, const double*, const double*, double, double*, double*, double*,
                                double*) const
{
}

void Model::velocityConstraintCoefficientDerivatives(ModelWorkspace&, const double*, double, double*) const {}

void Model::velocityConstraintForces(const double*, double, const double*, double*) const {}

// A model without one-sided constraints has nothing to write.
void Model::unilateralConstraints(ModelWorkspace&, const double*, const double*, double*, double*, double*,
                                  double*) const
{
}

void Model::unilateralConstraintForces(ModelWorkspace&, const double*, const double*, double*) const {}

Input Model::zeroInput() const
{
  return Input{Eigen::VectorXd::Zero(inputCount()), Eigen::VectorXd::Zero(coordinateCount())};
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
  model.momentumTerms(q.data(), v.data(), t, u.data(), nullptr, true, terms);
  const Eigen::LDLT<Eigen::MatrixXd> mass(terms.momentum_jacobian.rightCols(model.coordinateCount()));
  for (int i = 0; i < 50; ++i)
  {
    const Eigen::VectorXd step = mass.solve(terms.momentum - p);
    v -= step;
    if (step.lpNorm<Eigen::Infinity>() <= 1e-15 * (1.0 + v.lpNorm<Eigen::Infinity>()))
      break;
    model.momentumTerms(q.data(), v.data(), t, u.data(), nullptr, false, terms);
  }
  return v;
}

}  // namespace lagrangian_sim
