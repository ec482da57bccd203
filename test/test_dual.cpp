// Dual numbers: first and second derivatives of the elementary functions against their analytic derivatives,
// to 1e-15 relative (one or two roundings).
#include <gtest/gtest.h>

#include <cmath>

#include "oracle/dual.h"

using namespace lagrangian_sim;

namespace
{
using D1 = Dual<double, 1>;
using D2 = Dual<D1, 1>;

// f(x), f'(x) and f''(x) from one nested evaluation.
template <class F>
void expectDerivatives(F f, double x, double f0, double f1, double f2)
{
  D2 v(D1::variable(x, 0));
  v.d[0] = D1(1.0);
  const D2 r = f(v);
  EXPECT_NEAR(r.v.v, f0, 1e-15 * std::max(1.0, std::abs(f0)));
  EXPECT_NEAR(r.d[0].v, f1, 1e-15 * std::max(1.0, std::abs(f1)));
  EXPECT_NEAR(r.v.d[0], f1, 1e-15 * std::max(1.0, std::abs(f1)));
  EXPECT_NEAR(r.d[0].d[0], f2, 1e-14 * std::max(1.0, std::abs(f2)));
}

TEST(Dual, ElementaryFunctions)
{
  const double x = 0.7;
  expectDerivatives([](auto a) { return sin(a); }, x, std::sin(x), std::cos(x), -std::sin(x));
  expectDerivatives([](auto a) { return cos(a); }, x, std::cos(x), -std::sin(x), -std::cos(x));
  const double t = std::tan(x);
  expectDerivatives([](auto a) { return tan(a); }, x, t, 1 + t * t, 2 * t * (1 + t * t));
  expectDerivatives([](auto a) { return exp(a); }, x, std::exp(x), std::exp(x), std::exp(x));
  expectDerivatives([](auto a) { return log(a); }, x, std::log(x), 1 / x, -1 / (x * x));
  expectDerivatives([](auto a) { return sqrt(a); }, x, std::sqrt(x), 0.5 / std::sqrt(x), -0.25 * std::pow(x, -1.5));
  expectDerivatives([](auto a) { return pow(a, 3.5); }, x, std::pow(x, 3.5), 3.5 * std::pow(x, 2.5),
                    8.75 * std::pow(x, 1.5));
  expectDerivatives([](auto a) { return 1.0 / a; }, x, 1 / x, -1 / (x * x), 2 / (x * x * x));
  expectDerivatives([](auto a) { return a * a * a - 2.0 * a + 1.0; }, x, x * x * x - 2 * x + 1, 3 * x * x - 2, 6 * x);
  expectDerivatives([](auto a) { return (a - 1.0) / (a + 2.0); }, x, (x - 1) / (x + 2), 3 / ((x + 2) * (x + 2)),
                    -6 / ((x + 2) * (x + 2) * (x + 2)));
}

TEST(Dual, PartialDerivativesOfSeveralVariables)
{
  using D = Dual<double, 2>;
  const D x = D::variable(0.3, 0), y = D::variable(-1.2, 1);
  const D f = x * sin(y) + atan2(y, x);
  EXPECT_NEAR(f.d[0], std::sin(-1.2) + (-(-1.2)) / (0.09 + 1.44), 1e-15);
  EXPECT_NEAR(f.d[1], 0.3 * std::cos(-1.2) + 0.3 / (0.09 + 1.44), 1e-15);
  D g = x;
  g += y;
  g -= 2.0 * x;
  g *= y;
  g /= x;
  EXPECT_NEAR(g.v, (-0.3 - 1.2) * -1.2 / 0.3, 1e-14);
  EXPECT_NEAR(value(g), g.v, 0.0);
}

}  // namespace
