#include "lagrangian_sim/control/lqr.h"

#include <cmath>
#include <complex>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace lagrangian_sim
{
namespace
{
using Complex = std::complex<double>;

// Swaps the adjacent diagonal entries k and k + 1 of the upper-triangular t, keeping h = u t u^H: the first column of
// the rotation is the eigenvector of the 2 x 2 block for t(k+1, k+1), (t(k, k+1), t(k+1, k+1) - t(k, k)).
void swapDiagonal(Eigen::MatrixXcd& t, Eigen::MatrixXcd& u, Eigen::Index k)
{
  Eigen::JacobiRotation<Complex> g;
  g.makeGivens(t(k, k + 1), t(k + 1, k + 1) - t(k, k));
  t.applyOnTheLeft(k, k + 1, g.adjoint());
  t.applyOnTheRight(k, k + 1, g);
  u.applyOnTheRight(k, k + 1, g);
  t(k + 1, k) = 0.0;
}
}  // namespace

RiccatiSolution solveContinuousRiccati(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                                       const Eigen::MatrixXd& r)
{
  const Eigen::Index n = a.rows(), m = b.cols();
  const auto symmetric = [](const Eigen::MatrixXd& x)
  { return (x - x.transpose()).lpNorm<Eigen::Infinity>() <= 1e-12 * (1.0 + x.lpNorm<Eigen::Infinity>()); };
  if (a.cols() != n || b.rows() != n || q.rows() != n || q.cols() != n || r.rows() != m || r.cols() != m)
  {
    std::ostringstream msg;
    msg << "solveContinuousRiccati: A is " << a.rows() << " x " << a.cols() << ", B " << b.rows() << " x " << b.cols()
        << ", Q " << q.rows() << " x " << q.cols() << ", R " << r.rows() << " x " << r.cols()
        << ": expected A n x n, B n x m, Q n x n, R m x m";
    throw std::invalid_argument(msg.str());
  }
  if (!a.allFinite() || !b.allFinite() || !q.allFinite() || !r.allFinite())
    throw std::invalid_argument("solveContinuousRiccati: a matrix has a non-finite entry");
  if (!symmetric(q) || !symmetric(r))
    throw std::invalid_argument("solveContinuousRiccati: Q and R must be symmetric");
  const Eigen::LLT<Eigen::MatrixXd> r_factor(r);
  if (r_factor.info() != Eigen::Success)
    throw std::invalid_argument("solveContinuousRiccati: R must be positive definite");

  const Eigen::MatrixXd g = b * r_factor.solve(b.transpose());
  Eigen::MatrixXd h(2 * n, 2 * n);
  h << a, -g, -q, -a.transpose();
  RiccatiSolution out;
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(h);
  if (schur.info() != Eigen::Success)
  {
    out.message = "the Schur decomposition of the Hamiltonian matrix did not converge";
    return out;
  }
  Eigen::MatrixXcd t = schur.matrixT(), u = schur.matrixU();
  // Eigenvalues on (or numerically at) the imaginary axis: no stabilising solution (an uncontrollable or
  // unobservable mode there).
  const double scale = std::max(1.0, h.lpNorm<Eigen::Infinity>());
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if (std::abs(t(i, i).real()) <= 1e-10 * scale)
    {
      std::ostringstream msg;
      msg << "the Hamiltonian matrix has the eigenvalue " << t(i, i).real() << " + " << t(i, i).imag()
          << " i on the imaginary axis: (A, B) is not stabilisable or (Q, A) has an unobservable mode there";
      out.message = msg.str();
      return out;
    }
  // Bubble the stable eigenvalues (negative real part) to the front.
  for (Eigen::Index pass = 0; pass < 2 * n; ++pass)
    for (Eigen::Index k = 0; k + 1 < 2 * n; ++k)
      if (t(k, k).real() > 0.0 && t(k + 1, k + 1).real() < 0.0)
        swapDiagonal(t, u, k);
  for (Eigen::Index i = 0; i < 2 * n; ++i)
    if ((i < n) != (t(i, i).real() < 0.0))
    {
      out.message = "the Hamiltonian matrix does not have n stable eigenvalues";
      return out;
    }
  const Eigen::MatrixXcd u11 = u.topLeftCorner(n, n), u21 = u.bottomLeftCorner(n, n);
  const Eigen::FullPivLU<Eigen::MatrixXcd> lu(u11.transpose());
  if (!lu.isInvertible())
  {
    out.message = "U11 of the stable invariant subspace is singular: no stabilising solution";
    return out;
  }
  // X = U21 U11^-1, i.e. X^T = U11^-T U21^T: real and symmetric up to rounding.
  const Eigen::MatrixXcd xc = lu.solve(u21.transpose()).transpose();
  Eigen::MatrixXd x = xc.real();
  x = (x + x.transpose()) / 2;
  out.x = x;
  out.gain = r_factor.solve(b.transpose() * x);
  const Eigen::MatrixXd residual = a.transpose() * x + x * a - x * g * x + q;
  out.residual =
      residual.lpNorm<Eigen::Infinity>() /
      std::max({1.0, q.lpNorm<Eigen::Infinity>(), x.lpNorm<Eigen::Infinity>() * a.lpNorm<Eigen::Infinity>()});
  out.closed_loop_poles = Eigen::EigenSolver<Eigen::MatrixXd>(a - b * out.gain, false).eigenvalues();
  out.solved = true;
  std::ostringstream msg;
  msg << "stabilising solution, relative residual " << out.residual;
  out.message = msg.str();
  return out;
}

}  // namespace lagrangian_sim
