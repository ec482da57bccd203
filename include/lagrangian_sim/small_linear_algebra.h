// Fixed-size dense linear algebra on any scalar the engine uses (double, dual numbers).
//
// Eigen needs NumTraits for custom scalars and is not faster at these sizes (n <= a few); these are plain loops the
// compiler unrolls.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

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

/// Solves A x = b for symmetric positive definite A by Cholesky (A = L L^T). The mass matrix of a mechanical system
/// is positive definite wherever the coordinates are valid, so a non-positive pivot means a singular configuration:
/// it throws std::domain_error rather than returning garbage.
template <class S, int N>
Vec<S, N> solveSymmetricPositiveDefinite(const Mat<S, N>& a, const Vec<S, N>& b)
{
  using std::sqrt;
  Mat<S, N> l{};
  Vec<S, N> inv_diag{};
  for (int j = 0; j < N; ++j)
  {
    S d = a[j][j];
    for (int k = 0; k < j; ++k)
      d -= l[j][k] * l[j][k];
    if (!(value(d) > 0.0))
      throw std::domain_error("mass matrix is not positive definite (pivot " + std::to_string(j) + " = " +
                              std::to_string(value(d)) + "): the configuration is singular");
    l[j][j] = sqrt(d);
    inv_diag[j] = S(1.0) / l[j][j];
    for (int i = j + 1; i < N; ++i)
    {
      S s = a[i][j];
      for (int k = 0; k < j; ++k)
        s -= l[i][k] * l[j][k];
      l[i][j] = s * inv_diag[j];
    }
  }
  Vec<S, N> y{};
  for (int i = 0; i < N; ++i)
  {
    S s = b[i];
    for (int k = 0; k < i; ++k)
      s -= l[i][k] * y[k];
    y[i] = s * inv_diag[i];
  }
  Vec<S, N> x{};
  for (int i = N - 1; i >= 0; --i)
  {
    S s = y[i];
    for (int k = i + 1; k < N; ++k)
      s -= l[k][i] * x[k];
    x[i] = s * inv_diag[i];
  }
  return x;
}

}  // namespace lagrangian_sim
