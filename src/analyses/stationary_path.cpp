#include "lagrangian_sim/analyses/stationary_path.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Sparse>

namespace lagrangian_sim
{
namespace
{
// The two halves of the discrete Euler-Lagrange equations on one interval (a, b) of the midpoint rule, and their
// derivatives in a and b: D2 L_d(a, b) = (h/2) dL/dq + dL/dq', D1 L_d(a, b) = (h/2) dL/dq - dL/dq' at the midpoint.
struct Interval
{
  double lagrangian;
  Eigen::VectorXd d1, d2;          // D1 L_d, D2 L_d
  Eigen::MatrixXd d1_a, d1_b;      // dD1/da, dD1/db
  Eigen::MatrixXd d2_a, d2_b;      // dD2/da, dD2/db
  Eigen::VectorXd momentum_left;   // -D1 L_d: the momentum at a
  Eigen::VectorXd momentum_right;  // D2 L_d: the momentum at b
};

Interval interval(const Model& model, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double h, double t)
{
  const LagrangianPartials l = model.lagrangianPartials((a + b) / 2, (b - a) / h, t);
  Interval out;
  out.lagrangian = h * l.lagrangian;
  out.d2 = (h / 2) * l.dL_dq + l.dL_dqd;
  out.d1 = (h / 2) * l.dL_dq - l.dL_dqd;
  // g(m, v) with m = (a + b) / 2, v = (b - a) / h: dg/db = (1/2) g_q + (1/h) g_v, dg/da = (1/2) g_q - (1/h) g_v.
  const Eigen::MatrixXd& lqq = l.d2L_dq2;
  const Eigen::MatrixXd& lvq = l.d2L_dqd_dq;  // (j, k) = d2L / dq'_j dq_k
  const Eigen::MatrixXd lqv = lvq.transpose();
  const Eigen::MatrixXd& lvv = l.d2L_dqd2;
  const Eigen::MatrixXd d2_q = (h / 2) * lqq + lvq, d2_v = (h / 2) * lqv + lvv;
  const Eigen::MatrixXd d1_q = (h / 2) * lqq - lvq, d1_v = (h / 2) * lqv - lvv;
  out.d2_a = d2_q / 2 - d2_v / h;
  out.d2_b = d2_q / 2 + d2_v / h;
  out.d1_a = d1_q / 2 - d1_v / h;
  out.d1_b = d1_q / 2 + d1_v / h;
  out.momentum_left = -out.d1;
  out.momentum_right = out.d2;
  return out;
}

}  // namespace

double discreteAction(const Model& model, const std::vector<Eigen::VectorXd>& path, double h)
{
  double s = 0.0;
  for (std::size_t k = 0; k + 1 < path.size(); ++k)
    s += h *
         model.lagrangianPartials((path[k] + path[k + 1]) / 2, (path[k + 1] - path[k]) / h, h * (k + 0.5)).lagrangian;
  return s;
}

StationaryPath findStationaryPath(const Model& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, double T,
                                  const std::vector<Eigen::VectorXd>& guess, const StationaryPathOptions& options)
{
  const SystemDescription& d = model.description();
  const int n = model.coordinateCount(), steps = options.steps;
  if (model.velocityConstraintCount() > 0)
    throw std::invalid_argument(
        d.name + " keeps " + std::to_string(model.velocityConstraintCount()) +
        " velocity constraint(s) A q' + a0 = 0: Hamilton's principle needs independent variations of every coordinate, "
        "and a non-holonomic system's motion is not a stationary path of the action (its equations come from the "
        "Lagrange-d'Alembert principle instead)");
  if (q0.size() != n || q1.size() != n)
    throw std::invalid_argument(d.name + ": the end points need " + std::to_string(n) + " coordinates, got " +
                                std::to_string(q0.size()) + " and " + std::to_string(q1.size()));
  if (!(T > 0.0) || !std::isfinite(T))
    throw std::invalid_argument(d.name + ": the time T must be positive and finite, got " + std::to_string(T));
  if (steps < 2)
    throw std::invalid_argument(d.name + ": the number of steps N must be at least 2, got " + std::to_string(steps));
  for (const auto* end : {&q0, &q1})
  {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const std::string why = model.stateViolation(end->data(), zero.data(), 0.0);
    if (!why.empty())
      throw std::invalid_argument(d.name + ": the end point " + (end == &q0 ? "q(0)" : "q(T)") +
                                  " is not allowed: " + why);
  }
  if (!guess.empty() && static_cast<int>(guess.size()) != steps + 1)
    throw std::invalid_argument(d.name + ": the guess has " + std::to_string(guess.size()) +
                                " points, expected N + 1 = " + std::to_string(steps + 1));

  StationaryPath out;
  const double h = T / steps;
  out.time_step = h;
  out.path.resize(steps + 1);
  for (int k = 0; k <= steps; ++k)
    out.path[k] = guess.empty() ? Eigen::VectorXd(q0 + (q1 - q0) * (static_cast<double>(k) / steps)) : guess[k];
  out.path.front() = q0;
  out.path.back() = q1;
  // Hamilton's principle is about L alone: a force of the system's own that is not in U (the spring pendulum's spring
  // as an applied force, a damping term in a file's inputs) would be left out of the path without a word.
  for (int k = 0; k < steps; ++k)
  {
    const State mid{(out.path[k] + out.path[k + 1]) / 2, (out.path[k + 1] - out.path[k]) / h};
    const Eigen::VectorXd q_force = model.dynamics(mid, h * (k + 0.5), model.zeroInput()).generalized_force;
    for (int j = 0; j < n; ++j)
      if (q_force[j] != 0.0 && std::isfinite(q_force[j]))
      {
        std::ostringstream msg;
        msg << d.name << ": Q_" << d.coordinates[j].name << " = " << q_force[j] << " with every input zero, at "
            << describeState(model, mid) << ": the system has forces of its own that are not in L (an applied "
            << "spring, damping), and a stationary path of the action leaves them out; put them in the potential";
        throw std::invalid_argument(msg.str());
      }
  }

  const int unknowns = n * (steps - 1);
  Eigen::VectorXd residual(unknowns);
  Eigen::SparseMatrix<double> hessian(unknowns, unknowns);
  std::vector<Interval> intervals(steps);
  // The residual's scale: the momenta, so that the tolerance means the same for every system and every N.
  const auto evaluate = [&](const std::vector<Eigen::VectorXd>& path, bool with_hessian)
  {
    for (int k = 0; k < steps; ++k)
      intervals[k] = interval(model, path[k], path[k + 1], h, h * (k + 0.5));
    std::vector<Eigen::Triplet<double>> entries;
    double scale = 1.0;
    for (int k = 1; k < steps; ++k)
    {
      const Interval& left = intervals[k - 1];  // (q_k-1, q_k): its D2
      const Interval& right = intervals[k];     // (q_k, q_k+1): its D1
      residual.segment(n * (k - 1), n) = left.d2 + right.d1;
      scale = std::max(scale, left.momentum_right.lpNorm<Eigen::Infinity>());
      if (!with_hessian)
        continue;
      const auto block = [&](int row, int col, const Eigen::MatrixXd& m)
      {
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j)
            if (m(i, j) != 0.0)
              entries.emplace_back(n * row + i, n * col + j, m(i, j));
      };
      const int r = k - 1;
      block(r, r, left.d2_b + right.d1_a);
      if (k > 1)
        block(r, r - 1, left.d2_a);
      if (k + 1 < steps)
        block(r, r + 1, right.d1_b);
    }
    if (with_hessian)
      hessian.setFromTriplets(entries.begin(), entries.end());
    return scale;
  };

  double scale = evaluate(out.path, true);
  out.residual = residual.lpNorm<Eigen::Infinity>();
  for (out.iterations = 0; out.iterations < options.max_iterations; ++out.iterations)
  {
    if (out.residual <= options.tolerance * scale)
    {
      out.converged = true;
      break;
    }
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    lu.compute(hessian);
    if (lu.info() != Eigen::Success)
      break;
    const Eigen::VectorXd step = lu.solve(residual);
    if (!step.allFinite())
      break;
    // A backtracking line search on |residual|_2 (for which the Newton direction always descends, unlike the max
    // norm), staying where the equations are defined.
    const double norm = residual.norm();
    double alpha = 1.0;
    bool accepted = false;
    for (int halving = 0; halving < 30 && !accepted; ++halving, alpha /= 2)
    {
      std::vector<Eigen::VectorXd> trial = out.path;
      bool inside = true;
      for (int k = 1; k < steps && inside; ++k)
      {
        trial[k] -= alpha * step.segment(n * (k - 1), n);
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
        inside = model.stateViolation(trial[k].data(), zero.data(), 0.0).empty();
      }
      if (!inside)
        continue;
      const Eigen::VectorXd saved = residual;
      const double trial_scale = evaluate(trial, false);
      const double trial_norm = residual.norm();
      if (std::isfinite(trial_norm) && trial_norm < norm)
      {
        out.path = trial;
        scale = trial_scale;
        accepted = true;
      }
      else
        residual = saved;
    }
    if (!accepted)
      break;
    scale = evaluate(out.path, true);
    out.residual = residual.lpNorm<Eigen::Infinity>();
  }
  if (!out.converged && out.residual <= options.tolerance * scale)
    out.converged = true;

  evaluate(out.path, true);
  out.action = 0.0;
  for (const Interval& i : intervals)
    out.action += i.lagrangian;
  // Sylvester's law of inertia: the signs of D in P H P^T = L D L^T are those of H's eigenvalues.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(hessian);
  out.negative_eigenvalues = 0;
  if (ldlt.info() == Eigen::Success)
    for (int i = 0; i < unknowns; ++i)
      out.negative_eigenvalues += ldlt.vectorD()[i] < 0.0 ? 1 : 0;
  const Eigen::VectorXd v_guess = (out.path[1] - out.path[0]) / h;
  out.initial_velocity = velocityOfMomentum(model, q0, intervals.front().momentum_left, 0.0, v_guess);
  out.final_velocity =
      velocityOfMomentum(model, q1, intervals.back().momentum_right, 0.0, (out.path[steps] - out.path[steps - 1]) / h);
  std::ostringstream msg;
  if (out.converged)
    msg << "stationary path after " << out.iterations << " Newton iterations, residual " << out.residual << "; "
        << (out.negative_eigenvalues == 0 ? "a minimum of the action (least action)"
                                          : "a saddle of the action: " + std::to_string(out.negative_eigenvalues) +
                                                " negative eigenvalue(s) of its second variation (past a conjugate "
                                                "point)");
  else
    msg << d.name << ": no stationary path found: Newton stopped after " << out.iterations
        << " iterations at the residual " << out.residual << " (tolerance " << options.tolerance * scale << ")";
  out.message = msg.str();
  return out;
}

}  // namespace lagrangian_sim
