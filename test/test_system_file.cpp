// System files: the built-in systems described as files give the built-in derivation's equations (the same printed
// text, the same T, U and Q); the double pendulum's equations agree with an independent closed form; and every
// validation error names what is wrong and where.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/systems/registry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::string file(const char* name)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/systems/" + name;
}

void expectSameEquations(const SymbolicDerivation& from_file, const SymbolicDerivation& built_in)
{
  const EquationText a = from_file.text(), b = built_in.text();
  EXPECT_EQ(a.coordinates, b.coordinates);
  EXPECT_EQ(a.kinetic_energy, b.kinetic_energy);
  EXPECT_EQ(a.potential_energy, b.potential_energy);
  EXPECT_EQ(a.lagrangian, b.lagrangian);
  EXPECT_EQ(a.generalized_forces, b.generalized_forces);
  EXPECT_EQ(a.equations, b.equations);
  EXPECT_EQ(a.equations_latex, b.equations_latex);
  EXPECT_EQ(from_file.particles, built_in.particles);
  EXPECT_EQ(from_file.holonomic_constraints, built_in.holonomic_constraints);
}

TEST(SystemFile, BuiltInSystemsAsFilesGiveTheirEquations)
{
  expectSameEquations(readSystemFile(file("cart_pendulum.yaml")).derivation, deriveSymbolic<CartPendulum>());
  expectSameEquations(readSystemFile(file("spring_pendulum.yaml")).derivation, deriveSymbolic<SpringPendulum>());
  expectSameEquations(readSystemFile(file("atwood_machine.yaml")).derivation, deriveSymbolic<AtwoodMachine>());
}

// The double pendulum against the textbook form, written out here independently (angles from the downward
// vertical, torque tau1 at the pivot, horizontal push on bob 2):
//   (m1 + m2) l1 th1'' + m2 l2 cos(th1 - th2) th2'' + m2 l2 sin(th1 - th2) th2'^2 + (m1 + m2) g sin(th1)
//       = tau1 / l1 + push cos(th1),
//   l2 th2'' + l1 cos(th1 - th2) th1'' - l1 sin(th1 - th2) th1'^2 + g sin(th2) = push cos(th2) / m2,
// compared as q'' at random states (the file's M q'' + b = 0 solved), to 1e-12.
TEST(SystemFile, DoublePendulumMatchesItsClosedForm)
{
  const SystemFile f = readSystemFile(file("double_pendulum.yaml"));
  const SymbolicDerivation& d = f.derivation;
  ASSERT_EQ(d.degreesOfFreedom(), 2);
  ASSERT_EQ(d.inputs.size(), 2u);
  EXPECT_EQ(d.holonomic_constraints, 2);  // 2N - M = 4 - 2
  const double m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 0.7, g = 9.81;
  const auto mass = d.massMatrix();
  const auto rest = d.remainder();
  std::mt19937_64 rng(5);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial)
  {
    const double th1 = uniform(rng, -3, 3), th2 = uniform(rng, -3, 3), w1 = uniform(rng, -4, 4),
                 w2 = uniform(rng, -4, 4), tau = uniform(rng, -2, 2), push = uniform(rng, -2, 2);
    GiNaC::exmap at{{d.q[0], th1}, {d.q[1], th2},      {d.qd[0], w1},
                    {d.qd[1], w2}, {d.inputs[0], tau}, {d.inputs[1], push}};
    for (std::size_t i = 0; i < d.parameters.size(); ++i)
      at[d.parameters[i]] = f.parameter_values[i];
    const auto value = [&](const GiNaC::ex& e)
    { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(at))).to_double(); };
    Eigen::Matrix2d m;
    Eigen::Vector2d b;
    for (int j = 0; j < 2; ++j)
    {
      b[j] = value(rest[j]);
      for (int k = 0; k < 2; ++k)
        m(j, k) = value(mass[j][k]);
    }
    const Eigen::Vector2d from_file = m.partialPivLu().solve(-b);
    Eigen::Matrix2d mc;
    mc << (m1 + m2) * l1, m2 * l2 * std::cos(th1 - th2), l1 * std::cos(th1 - th2), l2;
    const Eigen::Vector2d rhs(
        tau / l1 + push * std::cos(th1) - m2 * l2 * std::sin(th1 - th2) * w2 * w2 - (m1 + m2) * g * std::sin(th1),
        push * std::cos(th2) / m2 + l1 * std::sin(th1 - th2) * w1 * w1 - g * std::sin(th2));
    const Eigen::Vector2d closed = mc.partialPivLu().solve(rhs);
    worst = std::max(worst, (from_file - closed).lpNorm<Eigen::Infinity>() / (1.0 + closed.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_EQ(f.initial_position, (std::vector<double>{1.0, 0.5}));
}

const char* const kGood = R"(name: bead
parameters:
  m: {value: 2.0, unit: kg, min: 0}
  g: 9.81
coordinates:
  - {name: x, unit: m}
particles:
  - {name: p, mass: m, position: [x, 0]}
potential: m*g*x
)";

std::string with(const std::string& from, const std::string& to)
{
  std::string s = kGood;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(SystemFile, EveryBadInputIsNamedWithItsPlace)
{
  ASSERT_NO_THROW(parseSystemFile(kGood, "good.yaml"));
  const auto bad = [](const std::string& text, std::initializer_list<std::string> words)
  { expectInvalid([&] { parseSystemFile(text, "bad.yaml"); }, words); };
  bad("name: [unclosed\n", {"bad.yaml:", "YAML syntax"});
  bad(with("potential: m*g*x", "potential: m*g*x +"), {"bad.yaml:9:", "potential", "does not parse"});
  bad(with("potential: m*g*x", "potential: m*g*omega*x"), {"bad.yaml:9:", "unknown symbol 'omega'", "known here", "m"});
  bad(with("potential: m*g*x", "potential: m*g*x*t"), {"explicit time t"});
  bad(with("{name: p, mass: m", "{name: x, mass: m"), {"bad.yaml:8:", "'x' is used twice"});
  bad(with("position: [x, 0]", "position: [x]"), {"bad.yaml:8:", "position must be [x, y]"});
  bad(with("value: 2.0, unit: kg, min: 0", "value: -2.0, unit: kg, min: 0"), {"bad.yaml:3:", "'m'", "below its min"});
  bad(with("position: [x, 0]", "position: [0, 0]"), {"mass matrix is singular"});
  bad(with("mass: m,", "mass: m*x,"), {"'x'", "unknown symbol", "mass"});
  bad(with("potential:", "kinetic: 0\npotential:"), {"bad.yaml:9:", "unknown key 'kinetic'"});
  bad(with("name: bead", "name: 3bead"), {"'3bead'", "must be a name"});
  bad(std::string(kGood) + "initial_position: [0, 1]\n", {"initial_position", "list of 1 numbers"});
  bad(std::string(kGood) + "constraints: [x]\n", {"'constraints' is not described by system files yet"});
  bad(std::string(kGood) + "dimension: 3\n", {"only planar systems"});
  bad(std::string(kGood) + "inputs:\n  - {name: F, particle: q, force: [F, 0]}\n",
      {"input 'F'", "no particle is named 'q'"});
  bad(std::string(kGood) + "inputs:\n  - {name: F, generalized_force: [F, 0]}\n",
      {"generalized_force must list 1 components"});
  expectInvalid([] { readSystemFile("/nonexistent/system.yaml"); }, {"/nonexistent/system.yaml", "cannot be read"});
  EXPECT_TRUE(isSystemFilePath("systems/double_pendulum.yaml"));
  EXPECT_FALSE(isSystemFilePath("cart_pendulum"));
}

// The equations tool takes a file where it takes a system name; a bad file is exit status 2 with its message.
TEST(SystemFile, EquationsToolReadsFiles)
{
  const std::string out = ::testing::TempDir() + "system_file_equations.txt";
  const std::string tool = LAGRANGIAN_SIM_EQUATIONS_TOOL;
  ASSERT_EQ(std::system((tool + " " + file("double_pendulum.yaml") + " --param m1=2 > " + out + " 2>&1").c_str()), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("Double pendulum (double_pendulum)"), std::string::npos) << text;
  EXPECT_NE(text.find("Parameter values: m1 = 2"), std::string::npos) << text;
  EXPECT_NE(text.find("Q_theta1 = "), std::string::npos) << text;
  EXPECT_EQ(text.find("m1", text.find("Degrees of freedom")), std::string::npos) << "m1 = 2 substituted everywhere";
  const std::string bad = ::testing::TempDir() + "system_file_bad.yaml";
  std::ofstream(bad) << "name: bad\ncoordinates: [{name: x}]\nparticles: [{name: p, mass: 1, position: [x, y]}]\n";
  const int status = std::system((tool + " " + bad + " > " + out + " 2>&1").c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream err(out);
  const std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("unknown symbol 'y'"), std::string::npos) << message;
  EXPECT_NE(message.find(":3:"), std::string::npos) << message;
}

TEST(SystemFile, ParametersCanBeGivenValues)
{
  SymbolicOptions options;
  options.values["m"] = 3.0;
  const SystemFile f = parseSystemFile(kGood, "good.yaml", options);
  // Substituted after the derivation, as for the built-in systems: U = 3 g x, and the equation divided by m = 3.
  const SymbolicDerivation& d = f.derivation;
  const GiNaC::ex g = d.parameters[1], x = d.q[0];
  EXPECT_TRUE((d.potential - 3 * g * x).expand().is_zero()) << d.potential;
  EXPECT_TRUE((d.lhs[0] - d.qdd[0] - g).expand().is_zero()) << d.lhs[0];
  EXPECT_TRUE(d.rhs[0].is_zero());
  EXPECT_TRUE(f.derivation.divided_by[0].is_equal(3));
}

}  // namespace
