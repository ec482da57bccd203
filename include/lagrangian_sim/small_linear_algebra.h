// Fixed-size dense linear algebra on any scalar the engine uses (double, dual numbers).
//
// Eigen needs NumTraits for custom scalars and is not faster at these sizes (n <= a few); these are plain loops the
// compiler unrolls.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "lagrangian_sim/dual.h"

namespace lagrangian_sim
{
template <class S, int N>
using Vec = std::array<S, N>;
template <class S, int N>
using Mat = std::array<std::array<S, N>, N>;

template <class S, int N>
Vec<S, N> zeroVec()
{
  Vec<S, N> v;
  v.fill(S(0.0));
  return v;
}
template <class S, int N>
Mat<S, N> zeroMat()
{
  Mat<S, N> m;
  for (auto& row : m)
    row.fill(S(0.0));
  return m;
}

/// Solves A x = b for symmetric positive definite A by the LDL^T factorisation (Cholesky without square roots). The
/// mass matrix of a mechanical system is positive definite wherever the coordinates are valid, so a non-positive
/// pivot means a singular configuration: it throws std::domain_error rather than returning garbage.
template <class S, int N>
Vec<S, N> solveSymmetricPositiveDefinite(const Mat<S, N>& a, const Vec<S, N>& b)
{
  // One and two coordinates (every system of the notes): the explicit inverse needs one division where LDL^T needs
  // N dependent ones, the longest latency in an evaluation. A symmetric 2x2 matrix is positive definite iff
  // a00 > 0 and det > 0, the same pivots LDL^T would test.
  if constexpr (N == 1)
  {
    if (!(value(a[0][0]) > 0.0))
      throw std::domain_error("mass matrix is not positive definite (" + std::to_string(value(a[0][0])) +
                              "): the configuration is singular");
    return {b[0] / a[0][0]};
  }
  else if constexpr (N == 2)
  {
    const S det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if (!(value(a[0][0]) > 0.0) || !(value(det) > 0.0))
      throw std::domain_error("mass matrix is not positive definite (M00 = " + std::to_string(value(a[0][0])) +
                              ", det = " + std::to_string(value(det)) + "): the configuration is singular");
    const S inv_det = S(1.0) / det;
    return {(a[1][1] * b[0] - a[0][1] * b[1]) * inv_det, (a[0][0] * b[1] - a[1][0] * b[0]) * inv_det};
  }
  Mat<S, N> l{};  // unit lower triangular, below the diagonal
  Vec<S, N> d{}, inv_d{};
  for (int j = 0; j < N; ++j)
  {
    S dj = a[j][j];
    for (int k = 0; k < j; ++k)
      dj -= l[j][k] * l[j][k] * d[k];
    if (!(value(dj) > 0.0))
      throw std::domain_error("mass matrix is not positive definite (pivot " + std::to_string(j) + " = " +
                              std::to_string(value(dj)) + "): the configuration is singular");
    d[j] = dj;
    inv_d[j] = S(1.0) / dj;
    for (int i = j + 1; i < N; ++i)
    {
      S s = a[i][j];
      for (int k = 0; k < j; ++k)
        s -= l[i][k] * l[j][k] * d[k];
      l[i][j] = s * inv_d[j];
    }
  }
  Vec<S, N> x{};
  for (int i = 0; i < N; ++i)  // L y = b
  {
    S s = b[i];
    for (int k = 0; k < i; ++k)
      s -= l[i][k] * x[k];
    x[i] = s;
  }
  for (int i = N - 1; i >= 0; --i)  // D L^T x = y
  {
    S s = x[i] * inv_d[i];
    for (int k = i + 1; k < N; ++k)
      s -= l[k][i] * x[k];
    x[i] = s;
  }
  return x;
}

/// Empty if M q'' = b can be solved for q'' to at least `digits` significant digits, otherwise why not. Judged on the
/// Jacobi-scaled matrix S = D^-1/2 M D^-1/2 (D = diag M): the coordinates have different units (m, rad), so M's own
/// condition number says more about the units than about the equations (diag(m, m r^2) is solved exactly however
/// small r is), while S's is unit-free and bounds the solve's relative error by about cond(S) eps. M must be finite,
/// its diagonal positive normal numbers (a subnormal pivot has lost precision already), and S positive definite with
/// cond(S) eps <= 10^-digits.
template <int N>
std::string massMatrixViolation(const Mat<double, N>& m, const char* const* names, int digits)
{
  // Judged with numbers only; a message is written only for a matrix that fails (this runs every output step).
  int bad_j = -1, bad_k = -1;
  for (int j = 0; j < N && bad_j < 0; ++j)
    for (int k = 0; k < N; ++k)
      if (!std::isfinite(m[j][k]))
      {
        bad_j = j;
        bad_k = k;
        break;
      }
  int bad_pivot = -1;
  for (int j = 0; j < N && bad_j < 0 && bad_pivot < 0; ++j)
    if (!(m[j][j] >= std::numeric_limits<double>::min()))
      bad_pivot = j;
  double lo = 1.0, hi = 1.0;
  if (bad_j < 0 && bad_pivot < 0)
  {
    if constexpr (N == 2)
    {
      const double c = std::abs(m[0][1] / std::sqrt(m[0][0] * m[1][1]));  // S's eigenvalues are 1 -+ |c|
      lo = 1.0 - c;
      hi = 1.0 + c;
    }
    else if constexpr (N > 2)
    {
      Eigen::Matrix<double, N, N> s;
      for (int j = 0; j < N; ++j)
        for (int k = 0; k < N; ++k)
          s(j, k) = j == k ? 1.0 : m[j][k] / std::sqrt(m[j][j] * m[k][k]);
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(s, Eigen::EigenvaluesOnly);
      lo = eig.eigenvalues().minCoeff();
      hi = eig.eigenvalues().maxCoeff();
    }
    if (lo > 0.0 && hi / lo * std::numeric_limits<double>::epsilon() <= std::pow(10.0, -digits))
      return {};
  }
  std::ostringstream why;
  if (bad_j >= 0)
    why << "the mass matrix entry M(" << names[bad_j] << ", " << names[bad_k] << ") is " << m[bad_j][bad_k];
  else if (bad_pivot >= 0)
    why << "the mass matrix entry M(" << names[bad_pivot] << ", " << names[bad_pivot]
        << ") = " << m[bad_pivot][bad_pivot] << " is not a positive normal number: the configuration is singular";
  else if (lo <= 0.0)
    why << "the mass matrix is not positive definite: the configuration is singular";
  else
    why << "the mass matrix is too ill-conditioned to solve to " << digits << " significant digits (scaled condition "
        << "number " << hi / lo << ")";
  return why.str();
}

}  // namespace lagrangian_sim
