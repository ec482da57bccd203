// The constrained stationary-point solver (the notes' Lagrange multipliers for optimisation) on problems with
// closed-form answers: the notes' worked example, two constraints in three variables, a circle with a minimum and a
// maximum, a saddle, a neutral direction, dependent constraints, and a cost with no stationary point. Points to
// 1e-12, multipliers to 1e-12, tangent curvatures to 1e-10.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "lagrangian_sim/analyses/stationary_point.h"

using namespace lagrangian_sim;

namespace
{
using V = Eigen::VectorXd;
using M = Eigen::MatrixXd;

V vec(std::initializer_list<double> v)
{
  V out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v)
    out[i++] = x;
  return out;
}

// J = sum_i c_i x_i^2 / 2 + b . x with linear constraints A x = r.
ConstrainedProblem quadratic(const V& c, const V& b, const M& a, const V& r)
{
  ConstrainedProblem p;
  p.variables = static_cast<int>(c.size());
  p.constraints = static_cast<int>(a.rows());
  p.cost = [=](const V& x) { return 0.5 * x.dot(c.asDiagonal() * x) + b.dot(x); };
  p.cost_gradient = [=](const V& x) -> V { return c.asDiagonal() * x + b; };
  p.cost_hessian = [=](const V&) -> M { return M(c.asDiagonal()); };
  p.constraint_values = [=](const V& x) -> V { return a * x - r; };
  p.constraint_jacobian = [=](const V&) -> M { return a; };
  p.weighted_constraint_hessian = [=](const V&, const V&) -> M { return M::Zero(c.size(), c.size()); };
  return p;
}

TEST(StationaryPoint, TheNotesWorkedExample)
{
  // J = x^2 + y^2 on y - 2x - 1 = 0: x = -2/5, y = 1/5, lambda = -2/5, J = 1/5, a minimum (docs/errata.md).
  M a(1, 2);
  a << -2.0, 1.0;
  const StationaryPoint s =
      findStationaryPoint(quadratic(vec({2.0, 2.0}), vec({0.0, 0.0}), a, vec({1.0})), vec({0, 0}));
  ASSERT_TRUE(s.converged) << s.message;
  EXPECT_NEAR(s.point[0], -0.4, 1e-12);
  EXPECT_NEAR(s.point[1], 0.2, 1e-12);
  EXPECT_NEAR(s.multipliers[0], -0.4, 1e-12);
  EXPECT_NEAR(s.cost, 0.2, 1e-12);
  EXPECT_EQ(s.kind, StationaryKind::kMinimum);
  // The tangent direction (1, 2)/sqrt(5) sees the Hessian 2 I: curvature 2.
  ASSERT_EQ(s.tangent_hessian_eigenvalues.size(), 1);
  EXPECT_NEAR(s.tangent_hessian_eigenvalues[0], 2.0, 1e-10);
}

TEST(StationaryPoint, TwoConstraintsInThreeVariables)
{
  // The point of the line x + y + z = 1, x = y nearest the origin: (1/3, 1/3, 1/3), lambda = (-2/3, 0).
  M a(2, 3);
  a << 1, 1, 1, 1, -1, 0;
  const StationaryPoint s =
      findStationaryPoint(quadratic(vec({2, 2, 2}), vec({0, 0, 0}), a, vec({1, 0})), vec({5.0, -3.0, 2.0}));
  ASSERT_TRUE(s.converged) << s.message;
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(s.point[i], 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.multipliers[0], -2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.multipliers[1], 0.0, 1e-12);
  EXPECT_NEAR(s.cost, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(s.kind, StationaryKind::kMinimum);
}

ConstrainedProblem lineOnCircle()
{
  // J = x + y on x^2 + y^2 = 1.
  ConstrainedProblem p;
  p.variables = 2;
  p.constraints = 1;
  p.cost = [](const V& x) { return x[0] + x[1]; };
  p.cost_gradient = [](const V&) -> V { return vec({1.0, 1.0}); };
  p.cost_hessian = [](const V&) -> M { return M::Zero(2, 2); };
  p.constraint_values = [](const V& x) -> V { return vec({x.squaredNorm() - 1.0}); };
  p.constraint_jacobian = [](const V& x) -> M { return 2.0 * x.transpose(); };
  p.weighted_constraint_hessian = [](const V&, const V& w) -> M { return 2.0 * w[0] * M::Identity(2, 2); };
  return p;
}

TEST(StationaryPoint, AMinimumAndAMaximumFromDifferentGuesses)
{
  const double h = 1.0 / std::sqrt(2.0);
  const StationaryPoint low = findStationaryPoint(lineOnCircle(), vec({-1.0, -0.5}));
  ASSERT_TRUE(low.converged) << low.message;
  EXPECT_NEAR(low.point[0], -h, 1e-12);
  EXPECT_NEAR(low.point[1], -h, 1e-12);
  EXPECT_NEAR(low.multipliers[0], h, 1e-12);  // 1 + 2 lambda x = 0
  EXPECT_EQ(low.kind, StationaryKind::kMinimum);
  // The Hessian of J + lambda f is 2 lambda I = sqrt(2) I: curvature sqrt(2) along the circle.
  EXPECT_NEAR(low.tangent_hessian_eigenvalues[0], std::sqrt(2.0), 1e-10);

  const StationaryPoint high = findStationaryPoint(lineOnCircle(), vec({1.0, 0.5}));
  ASSERT_TRUE(high.converged) << high.message;
  EXPECT_NEAR(high.point[0], h, 1e-12);
  EXPECT_NEAR(high.point[1], h, 1e-12);
  EXPECT_NEAR(high.multipliers[0], -h, 1e-12);
  EXPECT_NEAR(high.cost, std::sqrt(2.0), 1e-12);
  EXPECT_EQ(high.kind, StationaryKind::kMaximum);
  EXPECT_NEAR(high.tangent_hessian_eigenvalues[0], -std::sqrt(2.0), 1e-10);
}

TEST(StationaryPoint, SaddleAndNeutralDirections)
{
  const M none(0, 2);
  const StationaryPoint saddle =
      findStationaryPoint(quadratic(vec({2.0, -2.0}), vec({0, 0}), none, V(0)), vec({0.3, -0.7}));
  ASSERT_TRUE(saddle.converged) << saddle.message;
  EXPECT_EQ(saddle.kind, StationaryKind::kSaddle);
  EXPECT_NEAR(saddle.tangent_hessian_eigenvalues[0], -2.0, 1e-10);
  EXPECT_NEAR(saddle.tangent_hessian_eigenvalues[1], 2.0, 1e-10);
  // J = x^2: every y is stationary (like the cart's free x); a minimum with one neutral direction.
  const StationaryPoint valley = findStationaryPoint(quadratic(vec({2.0, 0.0}), vec({0, 0}), none, V(0)), vec({1, 4}));
  ASSERT_TRUE(valley.converged) << valley.message;
  EXPECT_NEAR(valley.point[0], 0.0, 1e-12);
  EXPECT_EQ(valley.neutral_directions, 1);
  EXPECT_EQ(valley.kind, StationaryKind::kMinimum);
  // J = 0 x^2: every direction neutral.
  const StationaryPoint flat = findStationaryPoint(quadratic(vec({0.0}), vec({0.0}), M(0, 1), V(0)), vec({2.0}));
  ASSERT_TRUE(flat.converged) << flat.message;
  EXPECT_EQ(flat.kind, StationaryKind::kDegenerate);
}

TEST(StationaryPoint, IllPosedProblemsAreReported)
{
  // The same constraint twice: the multipliers are not determined.
  M a(2, 2);
  a << 1, 1, 2, 2;
  const StationaryPoint dependent =
      findStationaryPoint(quadratic(vec({2, 2}), vec({0, 0}), a, vec({1, 2})), vec({0.0, 0.0}));
  EXPECT_FALSE(dependent.converged);
  EXPECT_NE(dependent.message.find("dependent"), std::string::npos) << dependent.message;
  // J = x has no stationary point: no convergence, with the residual reached (1), never a NaN or a hang.
  const StationaryPoint none = findStationaryPoint(quadratic(vec({0.0}), vec({1.0}), M(0, 1), V(0)), vec({0.0}));
  EXPECT_FALSE(none.converged);
  EXPECT_NEAR(none.residual, 1.0, 1e-15);
  EXPECT_NE(none.message.find("no convergence"), std::string::npos) << none.message;
  // More constraints than variables, and a guess of the wrong size.
  M three(3, 2);
  three << 1, 0, 0, 1, 1, 1;
  EXPECT_THROW(findStationaryPoint(quadratic(vec({2, 2}), vec({0, 0}), three, vec({1, 1, 1})), vec({0, 0})),
               std::invalid_argument);
  EXPECT_THROW(findStationaryPoint(lineOnCircle(), vec({0.0})), std::invalid_argument);
}

}  // namespace
