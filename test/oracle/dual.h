// Forward-mode automatic differentiation with dual numbers.
//
// A Dual<T, N> is x = v + sum_k d[k] eps_k with eps_j eps_k = 0: evaluating a function on it carries the value and
// N directional derivatives through every operation (the chain rule applied exactly, to rounding; no finite
// differences). T may itself be a Dual, so Dual<Dual<double, 1>, N> carries second derivatives: that nesting is how
// the engine gets the mass matrix d2L/dq'2 and the bias terms of the Euler-Lagrange equations.
//
// Only the operations the system definitions use are provided; anything else fails to compile rather than silently
// dropping a derivative.
#pragma once

#include <array>
#include <cmath>
#include <type_traits>

// Dual arithmetic is a handful of flops per operation: forcing it inline lets the compiler see through nested layers
// (and, with -fno-math-errno, share one sincos between every use of the same angle in an evaluation).
// LAGRANGIAN_SIM_NO_FORCED_INLINING (the sanitizer build) leaves inlining to the compiler: the same code, built in a
// quarter of the time once instrumented (2.5 instead of 9.3 minutes for the gtests on 2 cores).
#if defined(__GNUC__) && !defined(LAGRANGIAN_SIM_NO_FORCED_INLINING)
#define LAGRANGIAN_SIM_INLINE inline __attribute__((always_inline))
#define LAGRANGIAN_SIM_FLATTEN __attribute__((flatten))
#else
#define LAGRANGIAN_SIM_INLINE inline
#define LAGRANGIAN_SIM_FLATTEN
#endif

namespace lagrangian_sim
{
template <class T, int N>
struct Dual
{
  using Scalar = T;
  static constexpr int kDirections = N;

  T v{};
  std::array<T, N> d{};

  constexpr Dual() = default;
  // Implicit from the inner type and from double, so that constants in system code ("0.5 * m * v * v") just work.
  constexpr Dual(const T& value) : v(value) {}  // NOLINT(google-explicit-constructor)
  template <class U = T, std::enable_if_t<!std::is_same<U, double>::value, int> = 0>
  constexpr Dual(double value) : v(value)  // NOLINT(google-explicit-constructor)
  {
  }

  /// A variable: value v, derivative 1 in direction k.
  static Dual variable(const T& value, int k)
  {
    Dual x(value);
    x.d[k] = T(1.0);
    return x;
  }

  Dual& operator+=(const Dual& b)
  {
    v += b.v;
    for (int k = 0; k < N; ++k)
      d[k] += b.d[k];
    return *this;
  }
  Dual& operator-=(const Dual& b)
  {
    v -= b.v;
    for (int k = 0; k < N; ++k)
      d[k] -= b.d[k];
    return *this;
  }
  LAGRANGIAN_SIM_INLINE Dual& operator*=(const Dual& b) { return *this = *this * b; }
  LAGRANGIAN_SIM_INLINE Dual& operator/=(const Dual& b) { return *this = *this / b; }
};

template <class T>
struct IsDual : std::false_type
{
};
template <class T, int N>
struct IsDual<Dual<T, N>> : std::true_type
{
};

/// The plain value under any number of dual layers.
inline double value(double x)
{
  return x;
}
template <class T, int N>
double value(const Dual<T, N>& x)
{
  return value(x.v);
}

// ---- arithmetic -------------------------------------------------------------------------------------------------
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator-(const Dual<T, N>& a)
{
  Dual<T, N> r;
  r.v = -a.v;
  for (int k = 0; k < N; ++k)
    r.d[k] = -a.d[k];
  return r;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator+(const Dual<T, N>& a, const Dual<T, N>& b)
{
  Dual<T, N> r(a);
  return r += b;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator-(const Dual<T, N>& a, const Dual<T, N>& b)
{
  Dual<T, N> r(a);
  return r -= b;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator*(const Dual<T, N>& a, const Dual<T, N>& b)
{
  Dual<T, N> r;
  r.v = a.v * b.v;
  for (int k = 0; k < N; ++k)
    r.d[k] = a.v * b.d[k] + a.d[k] * b.v;
  return r;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator/(const Dual<T, N>& a, const Dual<T, N>& b)
{
  Dual<T, N> r;
  const T inv = T(1.0) / b.v;
  r.v = a.v * inv;
  for (int k = 0; k < N; ++k)
    r.d[k] = (a.d[k] - r.v * b.d[k]) * inv;
  return r;
}

// Mixed with a plain double: cheaper than promoting the double to a Dual.
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator+(const Dual<T, N>& a, double b)
{
  Dual<T, N> r(a);
  r.v += b;
  return r;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator+(double a, const Dual<T, N>& b)
{
  return b + a;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator-(const Dual<T, N>& a, double b)
{
  Dual<T, N> r(a);
  r.v -= b;
  return r;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator-(double a, const Dual<T, N>& b)
{
  return -b + a;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator*(const Dual<T, N>& a, double b)
{
  Dual<T, N> r;
  r.v = a.v * b;
  for (int k = 0; k < N; ++k)
    r.d[k] = a.d[k] * b;
  return r;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator*(double a, const Dual<T, N>& b)
{
  return b * a;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator/(const Dual<T, N>& a, double b)
{
  return a * (1.0 / b);
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> operator/(double a, const Dual<T, N>& b)
{
  return Dual<T, N>(a) / b;
}

// ---- elementary functions (chain rule: f(v + d eps) = f(v) + f'(v) d eps) ----------------------------------------
namespace detail
{
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> chain(const Dual<T, N>& a, const T& f, const T& df)
{
  Dual<T, N> r;
  r.v = f;
  for (int k = 0; k < N; ++k)
    r.d[k] = df * a.d[k];
  return r;
}
}  // namespace detail

// sin and cos of a dual need both sin(v) and cos(v); computing them together keeps a nested dual at one libm sincos
// per angle instead of doubling the calls at every layer.
LAGRANGIAN_SIM_INLINE void sincos(double x, double& s, double& c)
{
  s = std::sin(x);  // adjacent calls on one argument become one sincos (with -fno-math-errno)
  c = std::cos(x);
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE void sincos(const Dual<T, N>& a, Dual<T, N>& s, Dual<T, N>& c)
{
  T s0, c0;
  sincos(a.v, s0, c0);
  s.v = s0;
  c.v = c0;
  for (int k = 0; k < N; ++k)
  {
    s.d[k] = c0 * a.d[k];
    c.d[k] = -(s0 * a.d[k]);
  }
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> sin(const Dual<T, N>& a)
{
  Dual<T, N> s, c;
  sincos(a, s, c);
  return s;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> cos(const Dual<T, N>& a)
{
  Dual<T, N> s, c;
  sincos(a, s, c);
  return c;
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> tan(const Dual<T, N>& a)
{
  using std::tan;
  const T t = tan(a.v);
  return detail::chain(a, t, T(1.0 + t * t));
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> exp(const Dual<T, N>& a)
{
  using std::exp;
  const T e = exp(a.v);
  return detail::chain(a, e, e);
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> log(const Dual<T, N>& a)
{
  using std::log;
  return detail::chain(a, T(log(a.v)), T(1.0 / a.v));
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> sqrt(const Dual<T, N>& a)
{
  using std::sqrt;
  const T s = sqrt(a.v);
  return detail::chain(a, s, T(0.5 / s));
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> pow(const Dual<T, N>& a, double p)
{
  using std::pow;
  return detail::chain(a, T(pow(a.v, p)), T(p * pow(a.v, p - 1.0)));
}
template <class T, int N>
LAGRANGIAN_SIM_INLINE Dual<T, N> atan2(const Dual<T, N>& y, const Dual<T, N>& x)
{
  using std::atan2;
  Dual<T, N> r;
  r.v = atan2(y.v, x.v);
  const T inv = T(1.0) / (x.v * x.v + y.v * y.v);
  for (int k = 0; k < N; ++k)
    r.d[k] = (x.v * y.d[k] - y.v * x.d[k]) * inv;
  return r;
}

}  // namespace lagrangian_sim
