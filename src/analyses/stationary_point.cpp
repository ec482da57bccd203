#include "lagrangian_sim/analyses/stationary_point.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
const char* toString(StationaryKind kind)
{
  switch (kind)
  {
    case StationaryKind::kMinimum:
      return "minimum";
    case StationaryKind::kMaximum:
      return "maximum";
    case StationaryKind::kSaddle:
      return "saddle";
    case StationaryKind::kDegenerate:
      return "degenerate";
  }
  return "unknown";
}

namespace
{
struct Evaluation
{
  Eigen::VectorXd gradient;  // grad J + G^T lambda
  Eigen::VectorXd values;    // f
  Eigen::MatrixXd jacobian;  // G
  double norm = 0.0;         // max |first-order condition|
};

Evaluation evaluate(const ConstrainedProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda)
{
  Evaluation e;
  e.gradient = p.cost_gradient(x);
  if (p.constraints > 0)
  {
    e.jacobian = p.constraint_jacobian(x);
    e.values = p.constraint_values(x);
    e.gradient += e.jacobian.transpose() * lambda;
  }
  else
  {
    e.jacobian = Eigen::MatrixXd::Zero(0, p.variables);
    e.values = Eigen::VectorXd::Zero(0);
  }
  e.norm = e.gradient.lpNorm<Eigen::Infinity>();
  if (e.values.size() > 0)
    e.norm = std::max(e.norm, e.values.lpNorm<Eigen::Infinity>());
  if (!std::isfinite(e.norm))
    e.norm = std::numeric_limits<double>::infinity();
  return e;
}

Eigen::MatrixXd lagrangianHessian(const ConstrainedProblem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda)
{
  Eigen::MatrixXd h = p.cost_hessian(x);
  if (p.constraints > 0)
    h += p.weighted_constraint_hessian(x, lambda);
  return h;
}

int rank(const Eigen::MatrixXd& g)
{
  if (g.rows() == 0)
    return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(g);
  const auto& s = svd.singularValues();
  const double scale = std::max(1.0, s[0]);
  int r = 0;
  for (int i = 0; i < s.size(); ++i)
    r += s[i] > 1e-10 * scale ? 1 : 0;
  return r;
}
}  // namespace

void classifyStationaryPoint(const Eigen::MatrixXd& lagrangian_hessian, const Eigen::MatrixXd& constraint_jacobian,
                             double neutral_tolerance, StationaryPoint& point)
{
  const int n = static_cast<int>(lagrangian_hessian.rows());
  const int m = static_cast<int>(constraint_jacobian.rows());
  // Z: the last n - m right singular vectors of G span its null space (G has full row rank here).
  Eigen::MatrixXd z;
  if (m == 0)
    z = Eigen::MatrixXd::Identity(n, n);
  else
  {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(constraint_jacobian, Eigen::ComputeFullV);
    z = svd.matrixV().rightCols(n - m);
  }
  const Eigen::MatrixXd reduced = z.transpose() * (0.5 * (lagrangian_hessian + lagrangian_hessian.transpose())) * z;
  point.tangent_hessian_eigenvalues = Eigen::VectorXd::Zero(n - m);
  if (n - m > 0)
  {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(reduced, Eigen::EigenvaluesOnly);
    point.tangent_hessian_eigenvalues = eig.eigenvalues();  // ascending
  }
  const auto& ev = point.tangent_hessian_eigenvalues;
  const double scale = std::max(1.0, ev.size() ? ev.cwiseAbs().maxCoeff() : 0.0);
  int positive = 0, negative = 0;
  point.neutral_directions = 0;
  for (int i = 0; i < ev.size(); ++i)
  {
    if (std::abs(ev[i]) <= neutral_tolerance * scale)
      ++point.neutral_directions;
    else if (ev[i] > 0.0)
      ++positive;
    else
      ++negative;
  }
  if (positive > 0 && negative > 0)
    point.kind = StationaryKind::kSaddle;
  else if (positive > 0)
    point.kind = StationaryKind::kMinimum;
  else if (negative > 0)
    point.kind = StationaryKind::kMaximum;
  else
    point.kind = StationaryKind::kDegenerate;
}

StationaryPoint findStationaryPoint(const ConstrainedProblem& p, const Eigen::VectorXd& guess,
                                    const StationaryOptions& options)
{
  const int n = p.variables, m = p.constraints;
  if (n <= 0)
    throw std::invalid_argument("findStationaryPoint: the problem has no variables");
  if (m < 0 || m > n)
    throw std::invalid_argument("findStationaryPoint: " + std::to_string(m) + " constraints on " + std::to_string(n) +
                                " variables: at most as many constraints as variables");
  if (!p.cost || !p.cost_gradient || !p.cost_hessian ||
      (m > 0 && (!p.constraint_values || !p.constraint_jacobian || !p.weighted_constraint_hessian)))
    throw std::invalid_argument("findStationaryPoint: a callback of the problem is missing");
  if (guess.size() != n || !guess.allFinite())
    throw std::invalid_argument("findStationaryPoint: the guess must have " + std::to_string(n) + " finite entries");

  StationaryPoint out;
  Eigen::VectorXd x = guess;
  // Multipliers that best satisfy grad J + G^T lambda = 0 at the guess.
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
  if (m > 0)
  {
    const Eigen::MatrixXd g = p.constraint_jacobian(x);
    lambda = g.transpose().completeOrthogonalDecomposition().solve(-p.cost_gradient(x));
  }
  Evaluation e = evaluate(p, x, lambda);
  const double scale = std::max(1.0, e.norm);
  const double target = options.tolerance * scale;
  int it = 0;
  for (; it < options.max_iterations && e.norm > target; ++it)
  {
    // The KKT system of the Newton step: [H G^T; G 0] [dx; dlambda] = -[grad J + G^T lambda; f].
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + m, n + m);
    kkt.topLeftCorner(n, n) = lagrangianHessian(p, x, lambda);
    if (m > 0)
    {
      kkt.topRightCorner(n, m) = e.jacobian.transpose();
      kkt.bottomLeftCorner(m, n) = e.jacobian;
    }
    Eigen::VectorXd rhs(n + m);
    rhs << -e.gradient, -e.values;
    // A minimum-norm step where the KKT matrix is singular (neutral directions, like the cart's free x).
    const Eigen::VectorXd step = kkt.completeOrthogonalDecomposition().solve(rhs);
    if (!step.allFinite())
      break;
    // Backtracking on the residual: the full Newton step when it helps, halved otherwise.
    double alpha = 1.0;
    Evaluation trial;
    Eigen::VectorXd xt, lt;
    for (int k = 0; k < 30; ++k, alpha *= 0.5)
    {
      xt = x + alpha * step.head(n);
      lt = lambda + alpha * step.tail(m);
      trial = evaluate(p, xt, lt);
      if (trial.norm < e.norm)
        break;
    }
    if (!(trial.norm < e.norm))
      break;  // no descent along the Newton direction: stop with what was reached
    x = xt;
    lambda = lt;
    e = trial;
  }
  out.point = x;
  out.multipliers = lambda;
  out.cost = p.cost(x);
  out.residual = e.norm;
  out.iterations = it;
  std::ostringstream msg;
  if (e.norm > target)
  {
    msg << "no convergence: the first-order conditions reached " << e.norm << " after " << it
        << " Newton iterations (tolerance " << target << ")";
    out.message = msg.str();
    return out;
  }
  if (rank(e.jacobian) < m)
  {
    msg << "the constraints are dependent at the point reached (their Jacobian has rank " << rank(e.jacobian) << " < "
        << m << "): the multipliers are not determined";
    out.message = msg.str();
    return out;
  }
  out.converged = true;
  classifyStationaryPoint(lagrangianHessian(p, x, lambda), e.jacobian, options.neutral_tolerance, out);
  msg << toString(out.kind) << " after " << it << " Newton iterations, residual " << e.norm;
  out.message = msg.str();
  return out;
}

}  // namespace lagrangian_sim
