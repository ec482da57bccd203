// The Riccati solver against closed forms (the scalar equation, the double integrator's X = [[sqrt 3, 1], [1, sqrt 3]]
// and K = [1, sqrt 3]), on the cart pendulum's exact upright linearisation (residual and closed-loop stability), and
// the problems without a stabilising solution refused with a reason.
#include <cmath>

#include <gtest/gtest.h>

#include "lagrangian_sim/control/lqr.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
Eigen::MatrixXd matrix(int rows, int cols, std::initializer_list<double> values)
{
  Eigen::MatrixXd m(rows, cols);
  auto it = values.begin();
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      m(i, j) = *it++;
  return m;
}

// 2 a x - b^2 x^2 / r + q = 0: x = r (a + sqrt(a^2 + b^2 q / r)) / b^2, for a stable and an unstable a.
TEST(Lqr, ScalarClosedForm)
{
  for (double a : {-2.0, 0.0, 3.0})
  {
    const double b = 1.5, q = 2.0, r = 0.5;
    const RiccatiSolution s =
        solveContinuousRiccati(matrix(1, 1, {a}), matrix(1, 1, {b}), matrix(1, 1, {q}), matrix(1, 1, {r}));
    ASSERT_TRUE(s.solved) << s.message;
    const double x = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    EXPECT_NEAR(s.x(0, 0), x, 1e-12 * x) << "a = " << a;
    EXPECT_NEAR(s.gain(0, 0), b * x / r, 1e-12 * x) << "a = " << a;
    EXPECT_LT(s.closed_loop_poles[0].real(), 0.0);
  }
}

TEST(Lqr, DoubleIntegratorClosedForm)
{
  const RiccatiSolution s = solveContinuousRiccati(matrix(2, 2, {0, 1, 0, 0}), matrix(2, 1, {0, 1}),
                                                   Eigen::MatrixXd::Identity(2, 2), matrix(1, 1, {1}));
  ASSERT_TRUE(s.solved) << s.message;
  const double r3 = std::sqrt(3.0);
  EXPECT_LE((s.x - matrix(2, 2, {r3, 1, 1, r3})).lpNorm<Eigen::Infinity>(), 1e-12) << s.x;
  EXPECT_LE((s.gain - matrix(1, 2, {1, r3})).lpNorm<Eigen::Infinity>(), 1e-12) << s.gain;
  EXPECT_LE(s.residual, 1e-14);
}

// The cart pendulum upright, from the engine's exact A and B (the force F alone): X solves the equation to rounding,
// is symmetric positive definite, and A - B K is stable.
TEST(Lqr, CartPendulumUprightResidual)
{
  DefaultParameters defaults;
  const auto m = makeModel("cart_pendulum", defaults);
  const Linearization lin = linearize(*m, 0.0, makeState({0.0, 0.0}, {0.0, 0.0}), m->zeroInput());
  const Eigen::MatrixXd b = lin.b.leftCols(1);
  Eigen::MatrixXd q = Eigen::MatrixXd::Zero(4, 4);
  q.diagonal() << 10.0, 100.0, 1.0, 1.0;
  const RiccatiSolution s = solveContinuousRiccati(lin.a, b, q, matrix(1, 1, {0.1}));
  ASSERT_TRUE(s.solved) << s.message;
  EXPECT_LE(s.residual, 1e-12);
  EXPECT_LE((s.x - s.x.transpose()).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.x).eigenvalues().minCoeff(), 0.0);
  for (Eigen::Index i = 0; i < s.closed_loop_poles.size(); ++i)
    EXPECT_LT(s.closed_loop_poles[i].real(), 0.0) << s.closed_loop_poles.transpose();
  RecordProperty("residual", std::to_string(s.residual));
}

TEST(Lqr, NoStabilisingSolutionIsReported)
{
  // An unstable mode the input cannot reach.
  const RiccatiSolution unreachable = solveContinuousRiccati(matrix(2, 2, {1, 0, 0, 1}), matrix(2, 1, {1, 0}),
                                                             Eigen::MatrixXd::Identity(2, 2), matrix(1, 1, {1}));
  EXPECT_FALSE(unreachable.solved);
  EXPECT_FALSE(unreachable.message.empty());
  // An undamped oscillator that Q does not see: Hamiltonian eigenvalues on the imaginary axis.
  const RiccatiSolution unobserved = solveContinuousRiccati(matrix(2, 2, {0, 1, -1, 0}), matrix(2, 1, {0, 1}),
                                                            Eigen::MatrixXd::Zero(2, 2), matrix(1, 1, {1}));
  EXPECT_FALSE(unobserved.solved);
  EXPECT_NE(unobserved.message.find("imaginary axis"), std::string::npos) << unobserved.message;
  EXPECT_THROW(solveContinuousRiccati(matrix(2, 2, {0, 1, 0, 0}), matrix(2, 1, {0, 1}), Eigen::MatrixXd::Identity(2, 2),
                                      matrix(1, 1, {-1})),
               std::invalid_argument);
  EXPECT_THROW(solveContinuousRiccati(matrix(2, 2, {0, 1, 0, 0}), matrix(1, 1, {1}), Eigen::MatrixXd::Identity(2, 2),
                                      matrix(1, 1, {1})),
               std::invalid_argument);
}

}  // namespace
