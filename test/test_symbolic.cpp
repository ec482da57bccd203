// The symbolic derivation (GiNaC) against docs/errata.md's closed forms, against the numeric engine, against its own
// printed text, under gauge terms, and as a LaTeX document.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Dense>

#include "oracle/lagrangian_engine.h"
#include "lagrangian_sim/symbolic/symbolic_derivation.h"
#include "lagrangian_sim/built_in_systems/atwood_machine_geometry.h"
#include "lagrangian_sim/built_in_systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum_geometry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using GiNaC::ex;

namespace
{
ex parse(const SymbolicDerivation& d, const std::string& text)
{
  GiNaC::parser reader(d.symbols(), true);  // strict: an unknown name is an error
  return reader(text);
}

bool simplifiesToZero(const ex& e)
{
  return simplifyTrig(e).is_zero();
}

// docs/errata.md, "The equations of motion", written lhs - rhs with the input forces on the right; the
// spring pendulum with a rest length r_0 (the notes' case is r_0 = 0).
void expectClosedForm(const SymbolicDerivation& d, const std::vector<std::string>& closed)
{
  ASSERT_EQ(d.lhs.size(), closed.size());
  for (size_t j = 0; j < closed.size(); ++j)
    EXPECT_TRUE(simplifiesToZero(d.lhs[j] - d.rhs[j] - parse(d, closed[j])))
        << d.system << " equation " << j << ": " << d.text().equations[j] << "   vs   " << closed[j] << " = 0";
}

TEST(Symbolic, CartPendulumIsTheNotesEquations)
{
  const auto d = deriveSymbolic<CartPendulum>();
  expectClosedForm(d, {"(m_p + m_Q)*x_ddot + m_p*l*cos(theta)*theta_ddot - m_p*l*sin(theta)*theta_dot^2 - F",
                       // the notes divide the pole equation by m_p
                       "x_ddot*l*cos(theta) + l^2*theta_ddot - g*l*sin(theta)"});
  EXPECT_TRUE(d.divided_by[1].is_equal(parse(d, "m_p")));
  EXPECT_TRUE(d.divided_by[0].is_equal(1));
  // The corrected intermediate lines (docs/errata.md items 2, 3).
  EXPECT_TRUE(simplifiesToZero(d.dL_dqd[1] - parse(d, "m_p*(x_dot*l*cos(theta) + l^2*theta_dot)")));
  EXPECT_TRUE(simplifiesToZero(d.dL_dqd[0] - parse(d, "m_p*(x_dot + l*cos(theta)*theta_dot) + m_Q*x_dot")));
  EXPECT_TRUE(d.dL_dq[0].is_zero()) << "x is cyclic";
  EXPECT_TRUE(simplifiesToZero(d.generalized_forces[0] - parse(d, "F")));
  EXPECT_TRUE(d.generalized_forces[1].is_zero());
}

TEST(Symbolic, SpringPendulumBothFormulationsAreTheNotesEquations)
{
  const std::vector<std::string> closed = {
      "m*r_ddot - m*r*theta_dot^2 + k*(r - r_0) - m*g*cos(theta) - (F_x*sin(theta) - F_y*cos(theta))",
      "m*r^2*theta_ddot + 2*m*r*r_dot*theta_dot + m*g*r*sin(theta) - r*(F_x*cos(theta) + F_y*sin(theta))",
  };
  const auto in_u = deriveSymbolic<SpringPendulum>();
  SymbolicOptions force;
  force.options["spring_model"] = "applied_force";
  const auto as_q = deriveSymbolic<SpringPendulum>(force);
  expectClosedForm(in_u, closed);
  expectClosedForm(as_q, closed);
  // Different L and Q (docs/errata.md item 6: U_0 = -m g r cos(theta), Q_r gains -k (r - r_0)), the same equations.
  EXPECT_TRUE(simplifiesToZero(in_u.potential - parse(in_u, "k*(r - r_0)^2/2 - m*g*r*cos(theta)")));
  EXPECT_TRUE(simplifiesToZero(as_q.potential - parse(as_q, "-m*g*r*cos(theta)")));
  EXPECT_TRUE(simplifiesToZero(as_q.generalized_forces[0] - in_u.generalized_forces[0] - parse(as_q, "-k*(r - r_0)")));
  EXPECT_NE(in_u.text().lagrangian, as_q.text().lagrangian);
  EXPECT_EQ(as_q.formulation, "spring_model = applied_force");
  // docs/errata.md item 5: dL/dr' = m r', dL/dtheta' = m r^2 theta'.
  EXPECT_TRUE(simplifiesToZero(in_u.dL_dqd[0] - parse(in_u, "m*r_dot")));
  EXPECT_TRUE(simplifiesToZero(in_u.dL_dqd[1] - parse(in_u, "m*r^2*theta_dot")));
}

TEST(Symbolic, AtwoodMachineIsTheNotesEquation)
{
  const auto d = deriveSymbolic<AtwoodMachine>();
  expectClosedForm(d, {"(m_1 + m_2)*z_ddot - (m_1 - m_2)*g - F"});
  EXPECT_TRUE(simplifiesToZero(d.dL_dqd[0] - parse(d, "(m_1 + m_2)*z_dot")));  // docs/errata.md item 7
}

TEST(Symbolic, DegreeOfFreedomCounts)
{
  const auto c = deriveSymbolic<CartPendulum>();
  const auto s = deriveSymbolic<SpringPendulum>();
  const auto a = deriveSymbolic<AtwoodMachine>();
  EXPECT_EQ(std::make_tuple(c.particles, c.holonomic_constraints, c.coordinateCount()), std::make_tuple(2, 2, 2));
  EXPECT_EQ(std::make_tuple(s.particles, s.holonomic_constraints, s.coordinateCount()), std::make_tuple(1, 0, 2));
  EXPECT_EQ(std::make_tuple(a.particles, a.holonomic_constraints, a.coordinateCount()), std::make_tuple(2, 3, 1));
}

// Evaluated numerically at 1,000 random states, inputs and parameter sets, the symbolic q'' (from M q'' = -b of the
// printed equations) equals the engine's to 1e-12 norm-wise relative.
template <template <class> class SystemT, class Draw>
void expectNumericMatch(const SymbolicOptions& options, Draw draw)
{
  const auto d = deriveSymbolic<SystemT>(options);
  const auto m_sym = d.massMatrix();
  const auto b_sym = d.remainder();
  const int n = d.coordinateCount();
  std::mt19937_64 rng(99);
  double worst = 0.0;
  for (int i = 0; i < 1000; ++i)
  {
    SystemT<double> system;
    if constexpr (HasOptions<SystemT<double>>::value)
      for (const auto& [name, value] : options.options)
        for (const auto& o : SystemT<double>::options())
          if (name == o.name)
            o.set(system, value);
    Eigen::VectorXd q(n), qd(n), u(static_cast<Eigen::Index>(d.inputs.size()));
    draw(rng, system, q, qd, u);
    GiNaC::exmap at;
    const auto& table = SystemT<double>::parameters();
    for (size_t k = 0; k < table.size(); ++k)
      at[d.parameters[k]] = system.*(table[k].member);
    for (int j = 0; j < n; ++j)
    {
      at[d.q[j]] = q[j];
      at[d.qd[j]] = qd[j];
    }
    for (size_t k = 0; k < d.inputs.size(); ++k)
      at[d.inputs[k]] = u[static_cast<Eigen::Index>(k)];
    const auto value = [&](const ex& e) { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(at))).to_double(); };
    Eigen::MatrixXd m(n, n);
    Eigen::VectorXd b(n);
    for (int j = 0; j < n; ++j)
    {
      b[j] = value(b_sym[j]);
      for (int k = 0; k < n; ++k)
        m(j, k) = value(m_sym[j][k]);
    }
    const Eigen::VectorXd symbolic = m.partialPivLu().solve(-b);
    const LagrangianEngine<SystemT<double>> engine(system);
    const Dynamics dyn = engine.dynamics(State{q, qd}, 0.0, Input{u, Eigen::VectorXd()});
    const double err = lagrangian_sim::testing::relativeError(symbolic, dyn.acceleration);
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-12) << d.system << " sample " << i;
  }
  ::testing::Test::RecordProperty("worst_relative_error_" + d.system, std::to_string(worst));
}

double uniform(std::mt19937_64& rng, double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

TEST(Symbolic, NumericValuesMatchTheEngine)
{
  expectNumericMatch<CartPendulum>({},
                                   [](auto& rng, auto& s, auto& q, auto& qd, auto& u)
                                   {
                                     s.cart_mass = uniform(rng, 0.1, 10);
                                     s.bob_mass = uniform(rng, 0.01, 5);
                                     s.length = uniform(rng, 0.1, 3);
                                     s.gravity = uniform(rng, 0, 20);
                                     q << uniform(rng, -5, 5), uniform(rng, -M_PI, M_PI);
                                     qd << uniform(rng, -5, 5), uniform(rng, -10, 10);
                                     u << uniform(rng, -50, 50);
                                   });
  for (const char* model : {"potential", "applied_force"})
  {
    SymbolicOptions o;
    o.options["spring_model"] = model;
    expectNumericMatch<SpringPendulum>(o,
                                       [](auto& rng, auto& s, auto& q, auto& qd, auto& u)
                                       {
                                         s.mass = uniform(rng, 0.1, 10);
                                         s.stiffness = uniform(rng, 1, 200);
                                         s.rest_length = uniform(rng, 0, 1);
                                         s.gravity = uniform(rng, 0, 20);
                                         q << uniform(rng, 0.2, 3), uniform(rng, -M_PI, M_PI);
                                         qd << uniform(rng, -5, 5), uniform(rng, -10, 10);
                                         u << uniform(rng, -50, 50), uniform(rng, -50, 50);
                                       });
  }
  expectNumericMatch<AtwoodMachine>({},
                                    [](auto& rng, auto& s, auto& q, auto& qd, auto& u)
                                    {
                                      s.mass1 = uniform(rng, 0.1, 10);
                                      s.mass2 = uniform(rng, 0.1, 10);
                                      s.gravity = uniform(rng, 0, 20);
                                      q << uniform(rng, 0, s.rope_length);
                                      qd << uniform(rng, -5, 5);
                                      u << uniform(rng, -50, 50);
                                    });
}

// The plain text reads back, with GiNaC's parser, into the very expressions printed.
template <template <class> class SystemT>
void expectTextParsesBack(const SymbolicOptions& options = {})
{
  const auto d = deriveSymbolic<SystemT>(options);
  const EquationText t = d.text();
  EXPECT_TRUE(simplifiesToZero(parse(d, t.lagrangian) - d.lagrangian)) << t.lagrangian;
  EXPECT_TRUE(simplifiesToZero(parse(d, t.kinetic_energy) - d.kinetic)) << t.kinetic_energy;
  EXPECT_TRUE(simplifiesToZero(parse(d, t.potential_energy) - d.potential)) << t.potential_energy;
  for (size_t j = 0; j < t.equations.size(); ++j)
  {
    EXPECT_TRUE(simplifiesToZero(parse(d, t.generalized_forces[j]) - d.generalized_forces[j]));
    const auto split = t.equations[j].find(" = ");
    ASSERT_NE(split, std::string::npos) << t.equations[j];
    EXPECT_TRUE(simplifiesToZero(parse(d, t.equations[j].substr(0, split)) - d.lhs[j])) << t.equations[j];
    EXPECT_TRUE(simplifiesToZero(parse(d, t.equations[j].substr(split + 3)) - d.rhs[j])) << t.equations[j];
  }
  for (const auto& e : t.equations_latex)
    EXPECT_NE(e.find("\\ddot{"), std::string::npos) << e;
}

TEST(Symbolic, PlainTextParsesBack)
{
  expectTextParsesBack<CartPendulum>();
  expectTextParsesBack<SpringPendulum>();
  SymbolicOptions o;
  o.options["spring_model"] = "applied_force";
  expectTextParsesBack<SpringPendulum>(o);
  expectTextParsesBack<AtwoodMachine>();
}

TEST(Symbolic, LatexUsesTheNotesNotation)
{
  const EquationText t = deriveSymbolic<CartPendulum>().text();
  const std::string& e = t.equations_latex[0];
  EXPECT_TRUE(e.find("(m_{Q}+m_{p}) \\ddot{x}") != std::string::npos ||
              e.find("(m_{p}+m_{Q}) \\ddot{x}") != std::string::npos)
      << e;
  EXPECT_EQ(e.find("  "), std::string::npos) << "double space in " << e;
  EXPECT_NE(t.equations_latex[0].find("\\cos\\theta"), std::string::npos) << t.equations_latex[0];
  EXPECT_NE(t.equations_latex[0].find("\\dot{\\theta}^{2}"), std::string::npos) << t.equations_latex[0];
  EXPECT_EQ(t.equations_latex[0].find("\\cos(\\theta)"), std::string::npos) << t.equations_latex[0];
}

// L + dG/dt for polynomial, trigonometric and mixed G: L changes, the equations do not (docs/errata.md item 8).
TEST(Symbolic, GaugeTermsLeaveTheEquationsUnchanged)
{
  const auto plain = deriveSymbolic<CartPendulum>();
  for (const char* g :
       {"x^3*theta - 2*theta^2", "sin(theta)*cos(theta) + cos(3*theta)", "x*sin(theta) + exp(x)*l*theta^2"})
  {
    SymbolicOptions o;
    o.gauge = g;
    const auto gauged = deriveSymbolic<CartPendulum>(o);
    EXPECT_FALSE(simplifiesToZero(gauged.lagrangian - plain.lagrangian)) << g;
    EXPECT_FALSE(simplifiesToZero(gauged.dL_dqd[0] - plain.dL_dqd[0]) &&
                 simplifiesToZero(gauged.dL_dqd[1] - plain.dL_dqd[1]))
        << g << ": the momenta change by dG/dq";
    for (size_t j = 0; j < 2; ++j)
      EXPECT_TRUE(simplifiesToZero((gauged.lhs[j] - gauged.rhs[j]) - (plain.lhs[j] - plain.rhs[j])))
          << g << ", equation " << j << ": " << gauged.text().equations[j];
  }
  SymbolicOptions bad;
  bad.gauge = "x*y";
  EXPECT_THROW(deriveSymbolic<CartPendulum>(bad), std::invalid_argument) << "y is not a coordinate";
  // A gauge nested 20,000 deep (which overflowed GiNaC's parser's stack) or 200 deep is refused by the limit.
  for (const int depth : {20000, 200})
  {
    SymbolicOptions deep;
    for (int i = 0; i < depth; ++i)
      deep.gauge += "sin(";
    deep.gauge += "x" + std::string(static_cast<std::size_t>(depth), ')');
    try
    {
      deriveSymbolic<CartPendulum>(deep);
      ADD_FAILURE() << "a gauge nested " << depth << " deep was taken";
    }
    catch (const std::invalid_argument& e)
    {
      const std::string why = e.what();
      EXPECT_NE(why.find(depth > 5000 ? "longer than 20000 characters" : "nested more than 100 levels deep"),
                std::string::npos)
          << why;
      EXPECT_LT(why.size(), 400u) << "the message quotes the start of the expression, not all of it";
    }
  }
  SymbolicOptions spring;
  spring.gauge = "r^2*cos(theta)";
  const auto s0 = deriveSymbolic<SpringPendulum>(), s1 = deriveSymbolic<SpringPendulum>(spring);
  for (size_t j = 0; j < 2; ++j)
    EXPECT_TRUE(simplifiesToZero((s1.lhs[j] - s1.rhs[j]) - (s0.lhs[j] - s0.rhs[j])));
}

TEST(Symbolic, BadOptionsAreRefused)
{
  SymbolicOptions o;
  o.values["m_z"] = 1.0;
  EXPECT_THROW(deriveSymbolic<CartPendulum>(o), std::invalid_argument);
  SymbolicOptions m;
  m.options["spring_model"] = "hooke";
  EXPECT_THROW(deriveSymbolic<SpringPendulum>(m), std::invalid_argument);
  SymbolicOptions unknown;
  unknown.options["damping"] = "on";
  EXPECT_THROW(deriveSymbolic<CartPendulum>(unknown), std::invalid_argument);
  SymbolicOptions values;
  values.values["bob_mass"] = 0.2;  // by parameter name, exact as 1/5
  EXPECT_NE(deriveSymbolic<CartPendulum>(values).text().equations[0].find("1/5"), std::string::npos);
}

// SymPy reads the plain text too (parse_expr with convert_xor, for ^): each printed expression equals, in SymPy, the
// same expression in GiNaC's Python syntax. Skipped where Debian's python3-sympy is not installed.
TEST(Symbolic, PlainTextIsReadBySympy)
{
  if (std::system("/usr/bin/python3 -c 'import sympy' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "python3-sympy is not installed (optional)";
  const std::string dir = ::testing::TempDir();
  std::ofstream pairs(dir + "/sympy_pairs.txt");
  const auto add = [&](const std::string& text, const ex& e)
  {
    std::ostringstream python;
    python << GiNaC::python << e << GiNaC::dflt;
    pairs << text << "\n" << python.str() << "\n";
  };
  for (const auto& d :
       {deriveSymbolic<CartPendulum>(), deriveSymbolic<SpringPendulum>(), deriveSymbolic<AtwoodMachine>()})
  {
    const EquationText t = d.text();
    add(t.lagrangian, d.lagrangian);
    for (size_t j = 0; j < t.equations.size(); ++j)
    {
      const auto split = t.equations[j].find(" = ");
      add(t.equations[j].substr(0, split), d.lhs[j]);
      add(t.equations[j].substr(split + 3), d.rhs[j]);
    }
  }
  pairs.close();
  std::ofstream script(dir + "/sympy_check.py");
  script << "import sys\n"
            "from sympy import simplify\n"
            "from sympy.parsing.sympy_parser import parse_expr, standard_transformations, convert_xor\n"
            "T = standard_transformations + (convert_xor,)\n"
            "lines = open(sys.argv[1]).read().splitlines()\n"
            "bad = [a for a, b in zip(lines[0::2], lines[1::2])\n"
            "       if simplify(parse_expr(a, transformations=T) - parse_expr(b)) != 0]\n"
            "print('\\n'.join(bad))\n"
            "sys.exit(1 if bad else 0)\n";
  script.close();
  const std::string cmd = "/usr/bin/python3 " + dir + "/sympy_check.py " + dir + "/sympy_pairs.txt";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << "SymPy read some expressions differently (printed above)";
}

// The tool's LaTeX document compiles where a LaTeX compiler is installed (skipped, not failed, without one).
TEST(Symbolic, LatexDocumentCompiles)
{
  const std::string dir = ::testing::TempDir();
  for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
  {
    const std::string tex = dir + "/" + system + ".tex";
    ASSERT_EQ(std::system((std::string(LAGRANGIAN_SIM_EQUATIONS_TOOL) + " " + system + " --latex > " + tex).c_str()),
              0);
    std::ifstream in(tex);
    const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(doc.find("\\begin{document}"), std::string::npos);
    EXPECT_NE(doc.find("\\end{document}"), std::string::npos);
  }
  if (std::system("command -v pdflatex > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "pdflatex is not installed (optional: Debian's texlive-latex-base)";
  for (const char* system : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
  {
    const std::string cmd =
        "cd " + dir + " && pdflatex -interaction=nonstopmode -halt-on-error " + system + ".tex > /dev/null 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << system << ".tex does not compile";
  }
}

}  // namespace
