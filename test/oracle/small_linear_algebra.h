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

#include "oracle/dual.h"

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

}  // namespace lagrangian_sim
