// The linearisation x' = A x + B u against the textbook: the cart pendulum's A and B at its upright and hanging
// equilibria in closed form (from M q'' + h = Q with the conventions of docs/errata.md items 1 and 3), its one
// unstable pole sqrt(g (m_Q + m_p) / (m_Q l)) upright and its poles on the imaginary axis hanging, the spring
// pendulum's radial and angular frequencies sqrt(k / m) and sqrt(g / (r_0 + m g / k)) at rest in both spring models;
// and at random states A and B against central differences of q'' (a cross-check of the AD, not the method).
#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "lagrangian_sim/analyses/linearization.h"
#include <ginac/ginac.h>

#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/symbolic/equation_text.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::shared_ptr<const Model> model(const std::string& name, const std::map<std::string, std::string>& p = {})
{
  TextParameters source(p);
  return makeModel(name, source);
}

constexpr double mQ = 1.0, mP = 0.1, l = 0.5, g = 9.81;  // the cart pendulum's defaults

// (m_Q + m_p) x'' + m_p l cos(theta) theta'' - m_p l sin(theta) theta'^2 = F + Q_x,
// m_p l cos(theta) x'' + m_p l^2 theta'' - m_p g l sin(theta) = Q_theta: linearised at theta = 0 (c = 1) or pi
// (c = -1), M0 q'' = [F + Q_x; Q_theta + c m_p g l dtheta] with M0 = [[m_Q + m_p, c m_p l], [c m_p l, m_p l^2]].
void cartClosedForm(double c, Eigen::MatrixXd& a, Eigen::MatrixXd& b)
{
  Eigen::Matrix2d m0;
  m0 << mQ + mP, c * mP * l, c * mP * l, mP * l * l;
  const Eigen::Matrix2d inverse = m0.inverse();
  a = Eigen::MatrixXd::Zero(4, 4);
  a(0, 2) = a(1, 3) = 1.0;
  a.block(2, 1, 2, 1) = inverse.col(1) * (c * mP * g * l);  // dq''/dtheta
  b = Eigen::MatrixXd::Zero(4, 3);
  b.block(2, 0, 2, 1) = inverse.col(0);  // F
  b.block(2, 1, 2, 2) = inverse;         // Q_x, Q_theta
}

TEST(Linearization, CartPendulumUprightMatchesTheClosedForm)
{
  const auto m = model("cart_pendulum");
  const Linearization lin = linearize(*m, 0.0, makeState({0.3, 0.0}, {0.0, 0.0}), m->zeroInput());
  Eigen::MatrixXd a, b;
  cartClosedForm(1.0, a, b);
  EXPECT_LE((lin.a - a).lpNorm<Eigen::Infinity>(), 1e-12) << lin.a << "\nvs\n" << a;
  EXPECT_LE((lin.b - b).lpNorm<Eigen::Infinity>(), 1e-12) << lin.b << "\nvs\n" << b;
  // In closed form: dx''/dtheta = -m_p g / m_Q, dtheta''/dtheta = (m_Q + m_p) g / (m_Q l), dx''/dF = 1 / m_Q.
  EXPECT_NEAR(lin.a(2, 1), -mP * g / mQ, 1e-12);
  EXPECT_NEAR(lin.a(3, 1), (mQ + mP) * g / (mQ * l), 1e-12);
  EXPECT_NEAR(lin.b(2, 0), 1.0 / mQ, 1e-12);
  EXPECT_NEAR(lin.b(3, 0), -1.0 / (mQ * l), 1e-12);
  // One unstable pole, its mirror, and the cart's double zero.
  const double pole = std::sqrt(g * (mQ + mP) / (mQ * l));
  ASSERT_EQ(lin.eigenvalues.size(), 4);
  EXPECT_NEAR(lin.eigenvalues[0].real(), pole, 1e-9);
  EXPECT_NEAR(lin.eigenvalues[3].real(), -pole, 1e-9);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(lin.eigenvalues[i].imag(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(lin.eigenvalues[1]), 0.0, 1e-7);
  EXPECT_NEAR(std::abs(lin.eigenvalues[2]), 0.0, 1e-7);
  EXPECT_EQ(lin.state_names, (std::vector<std::string>{"x", "theta", "x_dot", "theta_dot"}));
  EXPECT_EQ(lin.input_names, (std::vector<std::string>{"F", "Q_x", "Q_theta"}));
}

TEST(Linearization, CartPendulumHangingHasItsPolesOnTheImaginaryAxis)
{
  const auto m = model("cart_pendulum");
  const Linearization lin = linearize(*m, 0.0, makeState({0.0, M_PI}, {0.0, 0.0}), m->zeroInput());
  Eigen::MatrixXd a, b;
  cartClosedForm(-1.0, a, b);
  EXPECT_LE((lin.a - a).lpNorm<Eigen::Infinity>(), 1e-12) << lin.a << "\nvs\n" << a;
  EXPECT_LE((lin.b - b).lpNorm<Eigen::Infinity>(), 1e-12);
  const double omega = std::sqrt(g * (mQ + mP) / (mQ * l));
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(lin.eigenvalues[i].real(), 0.0, 1e-7) << lin.eigenvalues.transpose();
  EXPECT_NEAR(lin.eigenvalues.imag().maxCoeff(), omega, 1e-9);
  EXPECT_NEAR(lin.eigenvalues.imag().minCoeff(), -omega, 1e-9);
}

TEST(Linearization, SpringPendulumFrequenciesAtRest)
{
  for (const char* spring : {"potential", "applied_force"})
  {
    const double mass = 0.7, k = 30.0, r0 = 0.4;
    const auto m = model("spring_pendulum",
                         {{"mass", "0.7"}, {"stiffness", "30"}, {"rest_length", "0.4"}, {"spring_model", spring}});
    const double r = r0 + mass * g / k;
    const Linearization lin = linearize(*m, 0.0, makeState({r, 0.0}, {0.0, 0.0}), m->zeroInput());
    std::vector<double> frequencies;
    for (int i = 0; i < 4; ++i)
    {
      EXPECT_NEAR(lin.eigenvalues[i].real(), 0.0, 1e-9) << spring;
      if (lin.eigenvalues[i].imag() > 0.0)
        frequencies.push_back(lin.eigenvalues[i].imag());
    }
    ASSERT_EQ(frequencies.size(), 2u) << spring;
    std::sort(frequencies.rbegin(), frequencies.rend());
    EXPECT_NEAR(frequencies[0], std::sqrt(k / mass), 1e-9) << spring;  // radial, the larger here
    EXPECT_NEAR(frequencies[1], std::sqrt(g / r), 1e-9) << spring;
  }
}

// At random states and inputs of every system, A and B against central differences of q'' (step 1e-6 relative):
// the AD is exact, the differences are good to about 1e-8, so 1e-6 is a cross-check that cannot pass by accident.
TEST(Linearization, AgreesWithCentralDifferencesAtRandomStates)
{
  std::mt19937_64 rng(11);
  for (const char* name : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
  {
    const auto m = model(name);
    const int n = m->coordinateCount(), k = m->inputCount();
    for (int trial = 0; trial < 5; ++trial)
    {
      State s = makeState({}, {});
      s.position = Eigen::Map<const Eigen::VectorXd>(m->description().default_position.data(), n);
      s.velocity = Eigen::VectorXd::Zero(n);
      for (int j = 0; j < n; ++j)
      {
        s.position[j] += uniform(rng, -0.3, 0.3);
        s.velocity[j] = uniform(rng, -2.0, 2.0);
      }
      Input u = m->zeroInput();
      for (int i = 0; i < k; ++i)
        u.applied[i] = uniform(rng, -1.0, 1.0);
      for (int j = 0; j < n; ++j)
        u.generalized[j] = uniform(rng, -1.0, 1.0);
      const Linearization lin = linearize(*m, 0.0, s, u);
      const auto qdd = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& w)
      {
        const State at{x.head(n), x.tail(n)};
        return m->dynamics(at, 0.0, Input{w.head(k), w.tail(n)}).acceleration;
      };
      Eigen::VectorXd x(2 * n), w(k + n);
      x << s.position, s.velocity;
      w << u.applied, u.generalized;
      double worst = 0.0;
      for (int c = 0; c < 2 * n + k + n; ++c)
      {
        Eigen::VectorXd xp = x, xm = x, wp = w, wm = w;
        double step;
        if (c < 2 * n)
        {
          step = 1e-6 * std::max(1.0, std::abs(x[c]));
          xp[c] += step;
          xm[c] -= step;
        }
        else
        {
          step = 1e-6 * std::max(1.0, std::abs(w[c - 2 * n]));
          wp[c - 2 * n] += step;
          wm[c - 2 * n] -= step;
        }
        const Eigen::VectorXd column = (qdd(xp, wp) - qdd(xm, wm)) / (2 * step);
        const Eigen::VectorXd exact =
            c < 2 * n ? Eigen::VectorXd(lin.a.col(c).tail(n)) : Eigen::VectorXd(lin.b.col(c - 2 * n).tail(n));
        worst = std::max(worst, (column - exact).lpNorm<Eigen::Infinity>() / std::max(1.0, exact.norm()));
      }
      EXPECT_LE(worst, 1e-6) << name << " trial " << trial;
      EXPECT_EQ(lin.a.topLeftCorner(n, n), Eigen::MatrixXd::Zero(n, n));
      EXPECT_EQ(lin.a.topRightCorner(n, n), Eigen::MatrixXd::Identity(n, n));
      EXPECT_EQ(lin.b.topRows(n), Eigen::MatrixXd::Zero(n, k + n));
    }
  }
}

// The symbolic A and B (the linearize tool's --symbolic) are the numeric ones: upright, at a swinging state with the
// rates left symbolic and substituted afterwards, and for the spring pendulum in both models.
TEST(Linearization, SymbolicMatchesNumeric)
{
  struct Case
  {
    std::string system;
    std::map<std::string, std::string> options;
    State state;
  };
  for (const Case& c :
       {Case{"cart_pendulum", {}, makeState({0.3, 0.0}, {0.0, 0.0})},
        Case{"cart_pendulum", {}, makeState({0.3, 2.1}, {-0.4, 1.7})},
        Case{"spring_pendulum", {{"spring_model", "potential"}}, makeState({1.1, 0.4}, {0.2, -0.9})},
        Case{"spring_pendulum", {{"spring_model", "applied_force"}}, makeState({1.1, 0.4}, {0.2, -0.9})},
        Case{"atwood_machine", {}, makeState({1.2}, {0.3})}})
  {
    const auto m = model(c.system, c.options);
    const Linearization numeric = linearize(*m, 0.0, c.state, m->zeroInput());
    const SystemDescription& d = m->description();
    std::map<std::string, double> at;
    for (int j = 0; j < m->coordinateCount(); ++j)
      at[d.coordinates[j].name] = c.state.position[j];
    const LinearizationText text = deriveLinearizationText(c.system, c.options, at);
    EXPECT_EQ(text.state_names, numeric.state_names);
    EXPECT_EQ(text.input_names, numeric.input_names);
    // Every remaining symbol (the parameters and the rates) by its value, through GiNaC's parser.
    GiNaC::symtab table;
    GiNaC::exmap values;
    const auto bind = [&](const std::string& name, double value)
    {
      const GiNaC::symbol s(name);
      table[name] = s;
      values[s] = value;
    };
    for (const auto& p : d.parameters)
      bind(p.symbol, p.value);
    for (int j = 0; j < m->coordinateCount(); ++j)
      bind(d.coordinates[j].name + "_dot", c.state.velocity[j]);
    for (const auto& u : d.inputs)
      bind(u.name, 0.0);  // linearised at zero input
    GiNaC::parser reader(table);
    reader.strict = true;
    const auto value = [&](const std::string& e)
    { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(reader(e).subs(values))).to_double(); };
    for (int i = 0; i < numeric.a.rows(); ++i)
    {
      for (int j = 0; j < numeric.a.cols(); ++j)
        EXPECT_NEAR(value(text.a[i][j]), numeric.a(i, j), 1e-12 * (1.0 + std::abs(numeric.a(i, j))))
            << c.system << " A[" << i << "][" << j << "] = " << text.a[i][j];
      for (int j = 0; j < numeric.b.cols(); ++j)
        EXPECT_NEAR(value(text.b[i][j]), numeric.b(i, j), 1e-12 * (1.0 + std::abs(numeric.b(i, j))))
            << c.system << " B[" << i << "][" << j << "] = " << text.b[i][j];
    }
  }
}

TEST(Linearization, BadSizesAreRefused)
{
  const auto m = model("cart_pendulum");
  EXPECT_THROW(linearize(*m, 0.0, makeState({0.0}, {0.0}), m->zeroInput()), std::invalid_argument);
  EXPECT_THROW(linearize(*m, 0.0, makeState({0.0, 0.1}, {0.0, 0.0}), Input{vector({1.0, 2.0}), Eigen::VectorXd()}),
               std::invalid_argument);
}

// An answer that is not finite is a refusal naming the inputs: the spring pendulum under Q_r = 1e308 has a finite q''
// but dq''/dq overflows (the input found by the fuzz), and so does a state 1e300 m out under 1e10 N.
TEST(Linearization, ANonFiniteAnswerIsRefusedNamingTheInputs)
{
  const auto m = model("spring_pendulum");
  const State at = makeState({1.0, 0.5}, {0.0, 0.0});
  const Input hostile{vector({-1.04, 839316.3}), vector({1e308, -1e308})};
  try
  {
    linearize(*m, 0.0, at, hostile);
    ADD_FAILURE() << "a linearisation with non-finite entries was answered";
  }
  catch (const std::invalid_argument& e)
  {
    const std::string why = e.what();
    EXPECT_NE(why.find("is not finite"), std::string::npos) << why;
    EXPECT_NE(why.find("Q_r = 1e+308"), std::string::npos) << why;
    EXPECT_NE(why.find("F_y = 839316"), std::string::npos) << why;
  }
  // The same state under ordinary inputs is answered, finite.
  const Linearization ok = linearize(*m, 0.0, at, Input{vector({-1.04, 8.3}), vector({1.0, -1.0})});
  EXPECT_TRUE(ok.a.allFinite() && ok.b.allFinite());
}

}  // namespace
