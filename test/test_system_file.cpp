// System files: the built-in systems described as files give the built-in derivation's equations (the same printed
// text, the same T, U and Q); the double pendulum's equations agree with an independent closed form; and every
// validation error names what is wrong and where.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "lagrangian_sim/analyses/equilibrium.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::string file(const char* name)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name;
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
Eigen::Vector2d doublePendulumAcceleration(double th1, double th2, double w1, double w2, double tau, double push)
{
  const double m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 0.7, g = 9.81;  // the file's values
  Eigen::Matrix2d mc;
  mc << (m1 + m2) * l1, m2 * l2 * std::cos(th1 - th2), l1 * std::cos(th1 - th2), l2;
  const Eigen::Vector2d rhs(
      tau / l1 + push * std::cos(th1) - m2 * l2 * std::sin(th1 - th2) * w2 * w2 - (m1 + m2) * g * std::sin(th1),
      push * std::cos(th2) / m2 + l1 * std::sin(th1 - th2) * w1 * w1 - g * std::sin(th2));
  return mc.partialPivLu().solve(rhs);
}

TEST(SystemFile, DoublePendulumMatchesItsClosedForm)
{
  const SystemFile f = readSystemFile(file("double_pendulum.yaml"));
  const SymbolicDerivation& d = f.derivation;
  ASSERT_EQ(d.coordinateCount(), 2);
  ASSERT_EQ(d.inputs.size(), 2u);
  EXPECT_EQ(d.holonomic_constraints, 2);  // 2N - M = 4 - 2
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
    const Eigen::Vector2d closed = doublePendulumAcceleration(th1, th2, w1, w2, tau, push);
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

std::string replaceOnce(std::string s, const std::string& from, const std::string& to)
{
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

std::string with(const std::string& from, const std::string& to)
{
  return replaceOnce(kGood, from, to);
}

TEST(SystemFile, EveryBadInputIsNamedWithItsPlace)
{
  ASSERT_NO_THROW(parseSystemFile(kGood, "good.yaml"));
  const auto bad = [](const std::string& text, std::initializer_list<std::string> words)
  { expectInvalid([&] { parseSystemFile(text, "bad.yaml"); }, words); };
  bad("name: [unclosed\n", {"bad.yaml:", "YAML syntax"});
  bad(with("potential: m*g*x", "potential: m*g*x +"), {"bad.yaml:9:", "potential", "does not parse"});
  bad(with("potential: m*g*x", "potential: m*g*omega*x"), {"bad.yaml:9:", "unknown symbol 'omega'", "known here", "m"});
  bad(with("mass: m,", "mass: m*t,"), {"'t'", "unknown symbol", "mass"});
  bad(with("{name: p, mass: m", "{name: t, mass: m"), {"bad.yaml:8:", "the name 't' is time"});
  bad(with("{name: p, mass: m", "{name: x, mass: m"), {"bad.yaml:8:", "'x' is used twice"});
  bad(with("position: [x, 0]", "position: [x]"), {"bad.yaml:8:", "position must be [x, y]"});
  bad(with("value: 2.0, unit: kg, min: 0", "value: -2.0, unit: kg, min: 0"), {"bad.yaml:3:", "'m'", "below its min"});
  bad(with("position: [x, 0]", "position: [0, 0]"), {"mass matrix is singular"});
  bad(with("mass: m,", "mass: m*x,"), {"'x'", "unknown symbol", "mass"});
  bad(with("potential:", "kinetic: 0\npotential:"), {"bad.yaml:9:", "unknown key 'kinetic'"});
  // A slip of the keyboard: the nearest key is suggested; an entry with a name is named by it.
  bad(with("potential:", "potental:"), {"bad.yaml:9:", "unknown key 'potental'", "did you mean 'potential'?"});
  bad(with("{name: p, mass: m", "{name: p, mas: m"), {"unknown key 'mas' in particle 'p'", "did you mean 'mass'?"});
  bad(with("{name: p, mass: m", "{name: p, charge: m"), {"unknown key 'charge' in particle 'p' (known:"});
  bad(with("name: bead", "name: 3bead"), {"'3bead'", "must be a name"});
  bad(std::string(kGood) + "initial_position: [0, 1]\n", {"initial_position", "list of 1 numbers"});
  bad(std::string(kGood) + "constraints: [x]\n", {"bad.yaml:10:", "constraint 1 must be a mapping"});
  bad(std::string(kGood) + "dimension: 4\n", {"bad.yaml:10:", "dimension must be 2", "or 3"});
  bad(std::string(kGood) + "dimension: 3\n", {"bad.yaml:8:", "position must be [x, y, z]"});
  bad(with("position: [x, 0]", "position: [x, 0, 0]"), {"bad.yaml:8:", "position must be [x, y]"});
  bad(std::string(kGood) + "links:\n  - [p, q]\n", {"bad.yaml:11:", "link 1", "no particle is named 'q'"});
  bad(std::string(kGood) + "links:\n  - [p, p]\n", {"link 1 joins 'p' to itself"});
  bad(std::string(kGood) + "links:\n  - [p]\n", {"link 1 must be [a, b]"});
  bad(std::string(kGood) + "inputs:\n  - {name: F, particle: q, force: [F, 0]}\n",
      {"input 'F'", "no particle is named 'q'"});
  bad(std::string(kGood) + "inputs:\n  - {name: F, generalized_force: [F, 0]}\n",
      {"generalized_force must list 1 components"});
  expectInvalid([] { readSystemFile("/nonexistent/system.yaml"); },
                {"/nonexistent/system.yaml", "cannot be read", "No such file or directory"});
  expectInvalid([] { readSystemFile("/dev/zero"); }, {"/dev/zero", "larger than 1048576 bytes"});
  EXPECT_TRUE(isSystemFilePath("system_files/double_pendulum.yaml"));
  EXPECT_FALSE(isSystemFilePath("cart_pendulum"));
}

std::string repeated(const std::string& piece, int times)
{
  std::string out;
  for (int i = 0; i < times; ++i)
    out += piece;
  return out;
}

// Hostile expressions are refused with their place and the limit before GiNaC's parser sees them (which would
// overflow its stack on sin(sin(...)) 20,000 deep, or compute 2^1000000000 exactly), and a failure found later
// (deriving, evaluating at the initial state, compiling at other parameter values) names its expression's key and
// place, never a library's message alone.
TEST(SystemFile, HostileExpressionsAreRefusedWithTheirPlaceAndTheLimit)
{
  const auto bad = [](const std::string& text, std::initializer_list<std::string> words)
  { expectInvalid([&] { parseSystemFile(text, "bad.yaml"); }, words); };
  const std::string potential = "potential: m*g*x";
  bad(with(potential, "potential: " + repeated("sin(", 20000) + "x" + repeated(")", 20000)),
      {"bad.yaml:9:12:", "potential", "longer than 20000 characters"});
  bad(with(potential, "potential: " + repeated("sin(", 3000) + "x" + repeated(")", 3000)),
      {"bad.yaml:9:12:", "potential", "nested more than 100 levels deep", "at character 405"});
  // Parentheses and signs count together: 60 of each.
  bad(with(potential, "potential: " + repeated("(-", 60) + "x" + repeated(")", 60)),
      {"bad.yaml:9:", "nested more than 100 levels deep"});
  bad(with(potential, "potential: (x + 1)^1000000000"),
      {"bad.yaml:9:12:", "potential", "an integer power beyond 100", "at character 8"});
  bad(with(potential, "potential: 2^(2^(2^(2^(2^(2^2)))))"), {"bad.yaml:9:", "an integer power beyond 100"});
  bad(with(potential, "potential: (10^100)^20*x"), {"bad.yaml:9:", "a power of numbers with more than 1000 digits"});
  bad(with(potential, "potential: (x^20)^10"), {"bad.yaml:9:", "the power x^200", "beyond 100"});
  bad(with("position: [x, 0]", "position: [x, " + repeated("-", 150) + "x]"),
      {"bad.yaml:8:", "position y", "nested more than 100"});
  // Within the limits: a real system's depth and powers are far below them.
  ASSERT_NO_THROW(parseSystemFile(
      with(potential, "potential: " + repeated("cos(", 20) + "x" + repeated(")", 20) + " + (x + 1)^100"), "good.yaml"));

  // Later failures, named by the expression that fails on its own: a position undefined at the initial state, and
  // a function the compiler does not take (tanh), at the key and place where the file gives it.
  const std::string with_a = with("parameters:", "parameters:\n  a: 2");
  bad(replaceOnce(with_a, "position: [x, 0]", "position: [x/(a - 2), 0]"),
      {"bad.yaml:9:", "particle 'p': position x", "not defined at the initial state", "division by zero"});
  expectInvalid([] { compileSystemModel(parseSystemFile(with("potential: m*g*x", "potential: tanh(x)"), "bad.yaml")); },
                {"bad.yaml:9:12:", "potential", "compiling", "'tanh' is not one it compiles"});
  // A parameter value given at run time (a node's private parameter) that makes an expression undefined.
  SystemFile f = parseSystemFile(replaceOnce(with_a, "position: [x, 0]", "position: [x/(a - 3), 0]"), "bad.yaml");
  f.parameter_values[0] = 3.0;  // a
  expectInvalid([&] { compileSystemModel(f); },
                {"bad.yaml:9:", "particle 'p': position x", "at the parameter values (a = 3, m = 2, g = 9.81)",
                 "division by zero"});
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

// A file written point by point grows as n^2 in its printed equations: past a total (kPrintedTotal; here 8 kB) the
// longest expressions give way to their sizes, and T, L and the equations are printed as what they are made of. A
// 12-bob chain (some 40 kB of expanded T, L, Q and equations) prints within the bound, all of it on request; the cart
// pendulum's text is whole either way.
TEST(SystemFile, LargeEquationsArePrintedInBoundedSize)
{
  const int n = 12;
  std::string file = "name: chain\nparameters: {m: {value: 1}, l: {value: 0.5}, g: {value: 9.81}}\ncoordinates:\n";
  for (int i = 1; i <= n; ++i)
    file += "  - {name: theta_" + std::to_string(i) + "}\n";
  file += "particles:\n";
  std::string x, y, potential;
  for (int i = 1; i <= n; ++i)
  {
    x += (i > 1 ? " + " : "") + std::string("l*sin(theta_") + std::to_string(i) + ")";
    y += (i > 1 ? " - " : "-") + std::string("l*cos(theta_") + std::to_string(i) + ")";
    file += "  - {name: bob_" + std::to_string(i) + ", mass: m, position: [" + x + ", " + y + "]}\n";
    potential += (i > 1 ? " + " : "") + std::string("m*g*(") + y + ")";
  }
  file += "potential: " + potential + "\n";
  const SystemFile f = parseSystemFile(file, "chain.yaml");
  const auto size = [](const EquationText& t)
  {
    std::size_t s = t.kinetic_energy.size() + t.potential_energy.size() + t.lagrangian.size();
    for (const auto* v : {&t.equations, &t.generalized_forces})
      for (const std::string& e : *v)
        s += e.size();
    return s;
  };
  const std::size_t total = 8192;
  const EquationText full = f.derivation.text(std::string::npos, std::string::npos);
  const EquationText bounded = f.derivation.text(kPrintedLength, total);
  EXPECT_GT(size(full), 4 * total);
  EXPECT_LT(size(bounded), total + 400);  // T's sum of named terms and L's "T - U" beside their summaries
  EXPECT_EQ(bounded.kinetic_energy.rfind("1/2*m*|v_bob_1|^2 + 1/2*m*|v_bob_2|^2", 0), 0u) << bounded.kinetic_energy;
  EXPECT_NE(bounded.kinetic_energy.find(" terms, "), std::string::npos);
  EXPECT_EQ(bounded.lagrangian.rfind("T - U [", 0), 0u) << bounded.lagrangian;
  EXPECT_EQ(bounded.equations[0].rfind("d/dt(dL/dtheta_1_dot) - dL/dtheta_1 = Q_theta_1 [", 0), 0u)
      << bounded.equations[0];
  EXPECT_EQ(bounded.generalized_forces[0], "0");  // a short expression is printed as it is
  EXPECT_EQ(full.kinetic_energy, toText(f.derivation.kinetic));
  const SystemFile cart = readSystemFile(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/cart_pendulum.yaml");
  const EquationText whole = cart.derivation.text(std::string::npos, std::string::npos), small = cart.derivation.text();
  EXPECT_EQ(small.kinetic_energy, whole.kinetic_energy);
  EXPECT_EQ(small.lagrangian, whole.lagrangian);
  EXPECT_EQ(small.equations, whole.equations);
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

// The compiled model of each built-in system's file against the built-in engine (which derives the same physics by
// dual numbers from the C++ definition): q'', Q, L, T, U, the momentum terms and every Jacobian the integrators use,
// at 1,000 random states and inputs. q'', Q, T, U and the momenta to 1e-12 relative to their scale; the derivatives
// to 1e-10 (they come from two different differentiations, symbolic and forward-mode).
struct Sampler
{
  const char* system;
  const char* file;
  std::function<Eigen::VectorXd(std::mt19937_64&)> position;
};

TEST(SystemFile, CompiledModelsAreTheBuiltInSystems)
{
  const std::vector<Sampler> samplers{
      {"cart_pendulum", "cart_pendulum.yaml",
       [](std::mt19937_64& r) {
         return vector({uniform(r, -5, 5), uniform(r, -6, 6)});
       }},
      {"spring_pendulum", "spring_pendulum.yaml",
       [](std::mt19937_64& r) {
         return vector({uniform(r, 0.1, 3), uniform(r, -6, 6)});
       }},
      {"atwood_machine", "atwood_machine.yaml", [](std::mt19937_64& r) { return vector({uniform(r, 0.1, 1.9)}); }}};
  for (const Sampler& s : samplers)
  {
    SCOPED_TRACE(s.system);
    TextParameters defaults({});
    const std::shared_ptr<const Model> built_in = makeModel(s.system, defaults);
    const std::shared_ptr<const CompiledModel> compiled = compileSystemModel(readSystemFile(file(s.file)));
    const int n = built_in->coordinateCount(), k = built_in->inputCount();
    ASSERT_EQ(compiled->coordinateCount(), n);
    ASSERT_EQ(compiled->inputCount(), k);
    std::mt19937_64 rng(11);
    double worst = 0.0, worst_derivative = 0.0;
    // NaN-propagating: an undefined value must fail the test, not vanish in std::max.
    const auto compare = [](double& w, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b)
    {
      const double e = (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>());
      w = (std::isnan(e) || e > w) ? e : w;
    };
    for (int trial = 0; trial < 1000; ++trial)
    {
      const Eigen::VectorXd q = s.position(rng);
      Eigen::VectorXd qd(n), u(k), direct(n);
      for (int j = 0; j < n; ++j)
      {
        qd[j] = uniform(rng, -4, 4);
        direct[j] = uniform(rng, -2, 2);
      }
      for (int j = 0; j < k; ++j)
        u[j] = uniform(rng, -3, 3);
      Eigen::VectorXd qdd_a(n), qdd_b(n), force_a(n), force_b(n);
      double l_a = 0.0, l_b = 0.0;
      compiled->forwardDynamics(q.data(), qd.data(), 0.0, u.data(), direct.data(), qdd_a.data(), force_a.data(), &l_a);
      built_in->forwardDynamics(q.data(), qd.data(), 0.0, u.data(), direct.data(), qdd_b.data(), force_b.data(), &l_b);
      compare(worst, qdd_a, qdd_b);
      compare(worst, force_a, force_b);
      compare(worst, Eigen::VectorXd::Constant(1, l_a), Eigen::VectorXd::Constant(1, l_b));
      const State x{q, qd};
      compare(worst, Eigen::VectorXd::Constant(1, compiled->kineticEnergy(x, 0.0)),
              Eigen::VectorXd::Constant(1, built_in->kineticEnergy(x, 0.0)));
      compare(worst, Eigen::VectorXd::Constant(1, compiled->potentialEnergy(q, 0.0)),
              Eigen::VectorXd::Constant(1, built_in->potentialEnergy(q, 0.0)));

      MomentumTerms ma, mb;
      compiled->momentumTerms(q.data(), qd.data(), 0.0, u.data(), direct.data(), true, ma);
      built_in->momentumTerms(q.data(), qd.data(), 0.0, u.data(), direct.data(), true, mb);
      compare(worst, ma.momentum, mb.momentum);
      compare(worst, ma.force, mb.force);
      compare(worst, ma.generalized_force, mb.generalized_force);
      compare(worst_derivative, ma.momentum_jacobian, mb.momentum_jacobian);
      compare(worst_derivative, ma.force_jacobian, mb.force_jacobian);

      ForwardDynamicsDerivatives da, db;
      compiled->forwardDynamicsDerivatives(q.data(), qd.data(), 0.0, u.data(), direct.data(), da);
      built_in->forwardDynamicsDerivatives(q.data(), qd.data(), 0.0, u.data(), direct.data(), db);
      compare(worst_derivative, da.acceleration, db.acceleration);
      compare(worst_derivative, da.generalized_force, db.generalized_force);
      compare(worst_derivative, da.lagrangian, db.lagrangian);

      InverseDynamics ia, ib;
      compiled->inverseDynamics(q.data(), qd.data(), 0.0, qdd_b.data(), u.data(), direct.data(), true, ia);
      built_in->inverseDynamics(q.data(), qd.data(), 0.0, qdd_b.data(), u.data(), direct.data(), true, ib);
      compare(worst, ia.residual, ib.residual);
      compare(worst_derivative, ia.mass_matrix, ib.mass_matrix);
      compare(worst_derivative, ia.residual_derivatives, ib.residual_derivatives);

      const LagrangianPartials pa = compiled->lagrangianPartials(q, qd, 0.0),
                               pb = built_in->lagrangianPartials(q, qd, 0.0);
      compare(worst_derivative, pa.d2L_dq2, pb.d2L_dq2);
      compare(worst_derivative, pa.d2L_dqd2, pb.d2L_dqd2);
      compare(worst_derivative, pa.d2L_dqd_dq, pb.d2L_dqd_dq);

      const auto ra = compiled->particlePositions(q), rb = built_in->particlePositions(q);
      ASSERT_EQ(ra.size(), rb.size());
      for (std::size_t i = 0; i < ra.size(); ++i)
        compare(worst, vector({ra[i].x, ra[i].y}), vector({rb[i].x, rb[i].y}));
      compare(worst_derivative, compiled->particleJacobian(q), built_in->particleJacobian(q));
      EXPECT_EQ(compiled->stateViolation(q.data(), qd.data(), 0.0, u.data()), "");
    }
    EXPECT_LE(worst, 1e-12);
    EXPECT_LE(worst_derivative, 1e-10);
  }
}

// The double pendulum from its file: q'' against the closed form above at random states (1e-12), and its energy
// kept over 100 s with no input (CVODE Adams at the default 1e-12: |E - E0| <= 1e-8 J), as a Simulation runs it.
TEST(SystemFile, DoublePendulumRunsAsAModel)
{
  const std::shared_ptr<const CompiledModel> model = compileSystemModel(readSystemFile(file("double_pendulum.yaml")));
  std::mt19937_64 rng(6);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double th1 = uniform(rng, -3, 3), th2 = uniform(rng, -3, 3), w1 = uniform(rng, -4, 4),
                 w2 = uniform(rng, -4, 4), tau = uniform(rng, -2, 2), push = uniform(rng, -2, 2);
    const double q[2] = {th1, th2}, qd[2] = {w1, w2}, u[2] = {tau, push};
    Eigen::Vector2d qdd, force;
    double l = 0.0;
    model->forwardDynamics(q, qd, 0.0, u, nullptr, qdd.data(), force.data(), &l);
    const Eigen::Vector2d closed = doublePendulumAcceleration(th1, th2, w1, w2, tau, push);
    worst = std::max(worst, (qdd - closed).lpNorm<Eigen::Infinity>() / (1.0 + closed.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);

  const State initial{vector({1.0, 0.5}), vector({0.0, 0.0})};
  Simulation sim(model, IntegratorOptions{}, initial);
  const double e0 = totalEnergy(sim);
  double drift = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    sim.advanceTo(0.1 * i);
    drift = std::max(drift, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(drift, 1e-8);
  EXPECT_GT(std::abs(sim.state().position[1] - 0.5), 1e-3);  // it moved
}

// A parameter given a value below its file's min is refused by name when the model is compiled.
TEST(SystemFile, CompiledModelChecksParameterValues)
{
  SystemFile f = readSystemFile(file("double_pendulum.yaml"));
  f.parameter_values[0] = -1.0;
  expectInvalid([&] { compileSystemModel(f); }, {"double_pendulum", "parameter 'm1'", "at least 0", "-1"});
}

// The pendulum on a spring-mounted cart from its file against its closed form, written out here:
//   (M + m) x'' + m l cos(th) th'' - m l sin(th) th'^2 + k x = F,   m l cos(th) x'' + m l^2 th'' + m g l sin(th) = 0,
// as q'' at random states (1e-12); its links drawn as rods (origin to cart, cart to bob) beside a sphere per
// particle, which trails.
TEST(SystemFile, SpringCartPendulumMatchesItsClosedForm)
{
  const SystemFile system = readSystemFile(file("spring_cart_pendulum.yaml"));
  const std::shared_ptr<const CompiledModel> model = compileSystemModel(system);
  const double cm = 1.0, m = 0.5, l = 0.8, k = 10.0, g = 9.81;
  std::mt19937_64 rng(7);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double x = uniform(rng, -2, 2), th = uniform(rng, -3, 3), v = uniform(rng, -3, 3), w = uniform(rng, -4, 4),
                 f = uniform(rng, -5, 5);
    const double q[2] = {x, th}, qd[2] = {v, w}, u[1] = {f};
    Eigen::Vector2d qdd, force;
    double lagrangian = 0.0;
    model->forwardDynamics(q, qd, 0.0, u, nullptr, qdd.data(), force.data(), &lagrangian);
    Eigen::Matrix2d mc;
    mc << cm + m, m * l * std::cos(th), m * l * std::cos(th), m * l * l;
    const Eigen::Vector2d rhs(f + m * l * std::sin(th) * w * w - k * x, -m * g * l * std::sin(th));
    const Eigen::Vector2d closed = mc.partialPivLu().solve(rhs);
    worst = std::max(worst, (qdd - closed).lpNorm<Eigen::Infinity>() / (1.0 + closed.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
  const std::vector<VisualInfo> visuals = compileSystemPresentation(system).shapes(1000.0);
  ASSERT_EQ(visuals.size(), 4u);
  EXPECT_EQ(visuals[0].kind, VisualInfo::kLink);
  EXPECT_EQ(visuals[0].frame, "");
  EXPECT_EQ(visuals[0].to_frame, "cart");
  EXPECT_EQ(visuals[1].frame, "cart");
  EXPECT_EQ(visuals[1].to_frame, "bob");
  EXPECT_EQ(visuals[3].kind, VisualInfo::kSphere);
  EXPECT_EQ(visuals[3].frame, "bob");
  EXPECT_NEAR(visuals[3].size[0], sphereDiameter(0.5, 1000.0), 1e-15);
  EXPECT_TRUE(visuals[3].trail);
  EXPECT_EQ(visuals[3].color[3], 1.0f);
}

// `lagrangian:` adds any L(q, q') to T - U. A charge q_e in a uniform magnetic field B along e_z, in the symmetric
// gauge: L = m |r'|^2 / 2 + (q_e B / 2)(x y' - y x'); the Lorentz force gives x'' = w y' + F_x / m, y'' = -w x' + F_y
// / m with w = q_e B / m, and the energy T + U = m |r'|^2 / 2 is kept (the term is linear in the velocities). The
// notes' non-uniqueness: the cart pendulum's file plus dG/dt for G = x sin(theta), written out, moves as the
// built-in cart pendulum (q'' to 1e-12), and a file with L alone (no particles) is a system too.
TEST(SystemFile, LagrangianTermsFromTheFile)
{
  const char* const magnetic = R"(name: charge_in_field
parameters: {m: {value: 2.0, unit: kg, min: 0}, q_e: 0.5, B: 3.0}
coordinates: [{name: x, unit: m}, {name: y, unit: m}]
particles: [{name: charge, mass: m, position: [x, y]}]
lagrangian: q_e*B/2*(x*y_dot - y*x_dot)
inputs: [{name: F_x, particle: charge, force: [F_x, 0]}, {name: F_y, particle: charge, force: [0, F_y]}]
initial_velocity: [1.0, 0.0]
)";
  const std::shared_ptr<const CompiledModel> model = compileSystemModel(parseSystemFile(magnetic, "magnetic.yaml"));
  const double w = 0.5 * 3.0 / 2.0;
  std::mt19937_64 rng(8);
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double q[2] = {uniform(rng, -3, 3), uniform(rng, -3, 3)}, qd[2] = {uniform(rng, -3, 3), uniform(rng, -3, 3)},
                 u[2] = {uniform(rng, -2, 2), uniform(rng, -2, 2)};
    Eigen::Vector2d qdd, force;
    double lagrangian = 0.0;
    model->forwardDynamics(q, qd, 0.0, u, nullptr, qdd.data(), force.data(), &lagrangian);
    const Eigen::Vector2d closed(w * qd[1] + u[0] / 2.0, -w * qd[0] + u[1] / 2.0);
    worst = std::max(worst, (qdd - closed).lpNorm<Eigen::Infinity>() / (1.0 + closed.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);
  // The circle of radius |v| / w, the energy kept (CVODE at its defaults over 10 s, 1e-9 J).
  Simulation sim(model, IntegratorOptions{}, State{vector({0.0, 0.0}), vector({1.0, 0.0})});
  const double e0 = totalEnergy(sim);
  EXPECT_NEAR(e0, 1.0, 1e-15);
  double drift = 0.0, radius = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    sim.advanceTo(0.01 * i);
    drift = std::max(drift, std::abs(totalEnergy(sim) - e0));
    // Centre (0, -1 / w): the Lorentz force turns the charge clockwise from (0, 0) moving along +x.
    radius = std::max(radius, std::abs((sim.state().position - vector({0.0, -1.0 / w})).norm() - 1.0 / w));
  }
  EXPECT_LE(drift, 1e-9);
  EXPECT_LE(radius, 1e-9);

  // L + dG/dt, G = x sin(theta): the same motion.
  std::ifstream in(file("cart_pendulum.yaml"));
  const std::string cart((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto gauged_model = compileSystemModel(
      parseSystemFile(cart + "lagrangian: x_dot*sin(theta) + x*cos(theta)*theta_dot\n", "gauged.yaml"));
  TextParameters defaults({});
  const std::shared_ptr<const Model> built_in = makeModel("cart_pendulum", defaults);
  worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double q[2] = {uniform(rng, -3, 3), uniform(rng, -6, 6)}, qd[2] = {uniform(rng, -3, 3), uniform(rng, -4, 4)},
                 u[1] = {uniform(rng, -2, 2)};
    Eigen::Vector2d a, b, fa, fb;
    double la = 0.0, lb = 0.0;
    gauged_model->forwardDynamics(q, qd, 0.0, u, nullptr, a.data(), fa.data(), &la);
    built_in->forwardDynamics(q, qd, 0.0, u, nullptr, b.data(), fb.data(), &lb);
    worst = std::max(worst, (a - b).lpNorm<Eigen::Infinity>() / (1.0 + b.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12);

  // L alone: a harmonic oscillator, L = x_dot^2 / 2 - 4 x^2 / 2 (w = 2), with its energy function as T + U.
  const auto alone = compileSystemModel(parseSystemFile(
      "name: oscillator\ncoordinates: [{name: x, unit: m}]\nlagrangian: x_dot^2/2 - 2*x^2\n", "alone.yaml"));
  EXPECT_EQ(alone->description().particles.size(), 0u);
  const double q[1] = {0.3}, qd[1] = {0.5};
  double qdd = 0.0, force = 0.0, l = 0.0;
  alone->forwardDynamics(q, qd, 0.0, nullptr, nullptr, &qdd, &force, &l);
  EXPECT_NEAR(qdd, -4.0 * 0.3, 1e-15);
  EXPECT_NEAR(alone->kineticEnergy(State{vector({0.3}), vector({0.5})}, 0.0), 0.5 * 0.25 + 2 * 0.09, 1e-15);
  expectInvalid([] { parseSystemFile("name: nothing\ncoordinates: [{name: x}]\n", "nothing.yaml"); },
                {"'particles' is missing", "lagrangian"});
  expectInvalid([] { parseSystemFile("name: bad\ncoordinates: [{name: x}]\nlagrangian: x_dot^2 + z\n", "bad.yaml"); },
                {"bad.yaml:3:", "lagrangian", "unknown symbol 'z'"});
}

namespace
{
// The bead on the rotating hoop's file with the hoop turning at `omega`.
std::shared_ptr<const CompiledModel> hoop(double omega)
{
  SystemFile f = readSystemFile(file("rotating_hoop.yaml"));
  for (std::size_t i = 0; i < f.parameters.size(); ++i)
    if (f.parameters[i].name == "omega")
      f.parameter_values[i] = omega;
  return compileSystemModel(f);
}
}  // namespace

// The bead on a hoop turned at the fixed rate omega about its vertical diameter (a rheonomic system in space): its
// file against the closed form written here,
//   m R^2 th'' = m R^2 omega^2 sin(th) cos(th) - m g R sin(th) + tau,
// at random states and times (1e-12), and the bead at r(th, t) on the turning hoop (1e-15 m). The Euler-Lagrange
// equations do not contain t (sin^2 + cos^2 of omega t), and the equations the derivation prints say so.
TEST(SystemFile, RotatingHoopMatchesItsClosedForm)
{
  const double m = 0.1, R = 0.5, g = 9.81, omega = 6.0;
  const auto model = hoop(omega);
  EXPECT_EQ(model->description().particles.size(), 1u);
  EXPECT_EQ(model->description().eliminated_constraints, 2);  // 3N - n: the bead stays on the turning hoop
  std::mt19937_64 rng(11);
  double worst = 0.0, worst_position = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    const double th = uniform(rng, -3, 3), w = uniform(rng, -10, 10), tau = uniform(rng, -1, 1),
                 t = uniform(rng, 0, 100);
    const double q[1] = {th}, qd[1] = {w}, u[1] = {tau};
    double qdd = 0.0, force = 0.0, l = 0.0;
    model->forwardDynamics(q, qd, t, u, nullptr, &qdd, &force, &l);
    const double closed = omega * omega * std::sin(th) * std::cos(th) - g / R * std::sin(th) + tau / (m * R * R);
    worst = std::max(worst, std::abs(qdd - closed) / (1.0 + std::abs(closed)));
    const Eigen::Vector3d r = model->pointsInWorld(vector({th}), t)[0];
    const Eigen::Vector3d expected(R * std::sin(th) * std::cos(omega * t), R * std::sin(th) * std::sin(omega * t),
                                   -R * std::cos(th));
    worst_position = std::max(worst_position, (r - expected).lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(worst_position, 1e-15);

  // Its tf frame: a system in space is in world axes as it is.
  const auto& frames = model->description().frames;
  const std::vector<int> parents = frameParents("rotating_hoop", frames, 1, 1);
  const Eigen::VectorXd q = vector({0.7});
  const std::vector<Eigen::Vector3d> r = model->pointsInWorld(q, 0.1);
  const Eigen::Vector3d world = rootTransforms(frames, parents, q, &r)[0].translation();
  EXPECT_NEAR((world - r[0]).norm(), 0.0, 1e-15);
  // The hoop turns right-handed about world z: by omega t = 0.6 its far side has come round to world +y.
  EXPECT_NEAR(world.y(), 0.5 * std::sin(0.7) * std::sin(0.6), 1e-15);

  const SymbolicDerivation d = readSystemFile(file("rotating_hoop.yaml")).derivation;
  EXPECT_EQ(d.dimension, 3);
  ASSERT_EQ(d.lhs.size(), 1u);
  EXPECT_FALSE(d.lhs[0].has(timeSymbol())) << toText(d.lhs[0]);
  EXPECT_TRUE(d.positions[0][1].has(timeSymbol()));
  EXPECT_FALSE(d.positions[0][2].has(timeSymbol()));
}

// The equilibrium away from the bottom exists exactly when omega^2 > g / R, at cos(th*) = g / (R omega^2), and is
// stable (stiffness m R^2 omega^2 sin^2 th* > 0) while the bottom is then unstable. Below the threshold, Newton's
// method from the same guess finds only the bottom (or the top): there is no other.
TEST(SystemFile, RotatingHoopEquilibriumAwayFromTheBottom)
{
  const double R = 0.5, g = 9.81, critical = std::sqrt(g / R);
  for (const double ratio : {0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 3.0})
  {
    const double omega = ratio * critical;
    const auto model = hoop(omega);
    const Equilibrium e = findEquilibrium(*model, vector({1.2}), model->zeroInput());
    ASSERT_TRUE(e.found) << "omega = " << omega << ": " << e.message;
    const double th = e.position[0];
    if (ratio > 1.0)
    {
      EXPECT_NEAR(std::cos(th), g / (R * omega * omega), 1e-12) << "omega = " << omega;
      EXPECT_GT(std::abs(std::sin(th)), 1e-3);
      EXPECT_TRUE(e.stable()) << "omega = " << omega;
      const Equilibrium bottom = findEquilibrium(*model, vector({0.0}), model->zeroInput());
      ASSERT_TRUE(bottom.found);
      EXPECT_NEAR(bottom.position[0], 0.0, 1e-15);
      EXPECT_FALSE(bottom.stable()) << "omega = " << omega;
    }
    else
    {
      EXPECT_LE(std::abs(std::sin(th)), 1e-12) << "omega = " << omega << ": found th = " << th;
    }
  }
}

// The motor turning the hoop does work on the bead, so T + U changes; the Jacobi integral
// h = p th' - L = m R^2 (th'^2 - omega^2 sin^2 th) / 2 - m g R cos th is conserved (L has no explicit t), to 1e-8 J
// over 100 s, and is that closed form.
TEST(SystemFile, RotatingHoopConservesItsJacobiIntegral)
{
  const double m = 0.1, R = 0.5, g = 9.81, omega = 6.0;
  const auto model = hoop(omega);
  Simulation sim(model, IntegratorOptions{}, State{vector({0.3}), vector({0.0})});
  const double h0 = sim.dynamics().jacobi_integral;
  const auto closed = [&](const State& s)
  {
    const double th = s.position[0], w = s.velocity[0];
    return 0.5 * m * R * R * (w * w - omega * omega * std::sin(th) * std::sin(th)) - m * g * R * std::cos(th);
  };
  EXPECT_NEAR(h0, closed(sim.state()), 1e-15);
  double drift = 0.0, e_lo = 1e300, e_hi = -1e300, th_hi = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    sim.advanceTo(0.1 * i);
    const Dynamics d = sim.dynamics();
    drift = std::max(drift, std::abs(d.jacobi_integral - h0));
    e_lo = std::min(e_lo, d.kinetic_energy + d.potential_energy);
    e_hi = std::max(e_hi, d.kinetic_energy + d.potential_energy);
    th_hi = std::max(th_hi, sim.state().position[0]);
    EXPECT_NEAR(d.jacobi_integral, closed(sim.state()), 1e-12);
  }
  EXPECT_LE(drift, 1e-8);
  EXPECT_GT(e_hi - e_lo, 0.05);  // T + U is not conserved: the motor's work
  // It climbs past the off-bottom equilibrium (cos th* = 0.545, th* = 0.994) and comes back: an oscillation about it.
  EXPECT_GT(th_hi, std::acos(g / (R * omega * omega)));
}

// A pendulum in its bob's Cartesian coordinates with the rod kept as a constraint
// (system_files/cartesian_pendulum.yaml), integrated by IDA, against the same pendulum in its angle from a file with no
// constraint (CVODE): the bob's position to 1e-9 m over 5 s, the rod's reported force against the tension m (g cos th +
// l th'^2) to 1e-8 N, f(q) held to 1e-11 m and the energy to 1e-9 J (measured: 7e-11, 6e-10, 7e-13, 2e-10). The printed
// equations carry the multiplier lambda_rod.
TEST(SystemFile, ConstraintsAreKeptWithMultipliers)
{
  const double m = 1.0, l = 1.0, g = 9.81;
  const SystemFile cartesian = readSystemFile(file("cartesian_pendulum.yaml"));
  EXPECT_EQ(cartesian.derivation.holonomic_constraints, 1);  // 2N - n + the kept one
  EXPECT_NE(toText(cartesian.derivation.rhs[0]).find("lambda_rod"), std::string::npos);
  const auto model = compileSystemModel(cartesian);
  ASSERT_EQ(model->constraintCount(), 1);
  EXPECT_EQ(model->description().formulation, "constrained");
  const std::string angle =
      "name: angle_pendulum\nparameters: {m: 1.0, l: 1.0, g: 9.81}\n"
      "coordinates: [{name: th}]\n"
      "particles: [{name: bob, mass: m, position: [l*sin(th), -l*cos(th)]}]\n"
      "potential: -m*g*l*cos(th)\ninitial_position: [0.5]\n";
  const auto minimal = compileSystemModel(parseSystemFile(angle, "angle.yaml"));

  IntegratorOptions dae;
  dae.type = IntegratorType::kIda;
  Simulation constrained(model, dae, State{vector({l * std::sin(0.5), -l * std::cos(0.5)}), vector({0.0, 0.0})});
  Simulation reference(minimal, IntegratorOptions{}, State{vector({0.5}), vector({0.0})});
  const double e0 = totalEnergy(constrained);
  double position = 0.0, tension = 0.0, residual = 0.0, energy = 0.0;
  for (int i = 1; i <= 50; ++i)
  {
    constrained.advanceTo(0.1 * i);
    reference.advanceTo(0.1 * i);
    const double th = reference.state().position[0], w = reference.state().velocity[0];
    const Eigen::Vector2d bob = constrained.state().position;
    position = std::max(position, (bob - Eigen::Vector2d(l * std::sin(th), -l * std::cos(th))).norm());
    const ConstrainedAcceleration c = constrained.constraintForces();
    ASSERT_EQ(c.forces.size(), 1);
    tension = std::max(tension, std::abs(c.forces[0] - m * (g * std::cos(th) + l * w * w)));
    residual = std::max(residual, std::abs(c.residuals[0]));
    energy = std::max(energy, std::abs(totalEnergy(constrained) - e0));
  }
  EXPECT_LE(position, 1e-9);
  EXPECT_LE(tension, 1e-8);
  EXPECT_LE(residual, 1e-11);
  EXPECT_LE(energy, 1e-9);
  EXPECT_GT(std::abs(reference.state().position[0] - 0.5), 1e-2);  // it swung

  // The ODE integrators cannot hold a constraint; a state off it, or moving off it, is refused by the constraint's
  // name.
  expectInvalid(
      [&] {
        Simulation(model, IntegratorOptions{}, State{vector({0.0, -1.0}), vector({0.0, 0.0})});
      },
      {"cartesian_pendulum", "holonomic constraints", "'ida' or 'variational'"});
  expectInvalid(
      [&] {
        model->checkState(State{vector({0.0, -1.1}), vector({0.0, 0.0})});
      },
      {"off the constraint 'rod'", "f = "});
  expectInvalid(
      [&] {
        model->checkState(State{vector({0.0, -1.0}), vector({0.0, 0.5})});
      },
      {"velocity leaves the constraint 'rod'"});

  // A file's constraint errors, by name and place.
  std::ifstream in(file("cartesian_pendulum.yaml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto bad = [&](const std::string& from, const std::string& to, std::initializer_list<std::string> words)
  {
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    std::string changed = text;
    changed.replace(at, from.size(), to);
    expectInvalid([&] { parseSystemFile(changed, "bad.yaml"); }, words);
  };
  bad("[0.479425538604203,", "[0.48,", {"bad.yaml:24:", "initial_position is off the constraint 'rod'", "f = "});
  bad("initial_velocity: [0.0, 0.0]", "initial_velocity: [0.0, 1.0]",
      {"bad.yaml:25:", "initial_velocity leaves the constraint 'rod'"});
  bad("f: (l^2", "f: x_dot + (l^2", {"bad.yaml:19:", "constraint 'rod': f", "unknown symbol 'x_dot'"});
  bad("{name: rod, f:", "{name: rod}\n  - {name: rod2, f:", {"bad.yaml:19:", "constraint 'rod' has no f"});
  bad("constraints:           # f(q) = 0, each kept with its multiplier lambda_<name>\n",
      "constraints:\n  - {name: x_is_y, f: x - y}\n", {"2 constraints on 2 coordinates leave no freedom"});
  bad("{name: rod, f:", "{name: bob, f:", {"bad.yaml:19:", "'bob' is used twice"});
}

// One meaning of a constraint force: d . G^T lambda along the direction the file gives (force_direction), the unit
// normal grad f / |grad f| by default. The rod written as f = |r| - l, whose normal points away from the pivot,
// reports the tension with the built-in constrained cart pendulum's sign (positive when the rod pulls) once the file
// says the force acts towards the pivot, and its negative by default; the motion is the same either way.
TEST(SystemFile, AConstraintsForceIsReportedAlongTheDirectionTheFileGives)
{
  const double m = 1.0, l = 1.0, g = 9.81;
  const std::string text =
      "name: pendulum_norm\nparameters: {m: 1.0, l: 1.0, g: 9.81}\n"
      "coordinates: [{name: x}, {name: y}]\n"
      "particles: [{name: bob, mass: m, position: [x, y]}]\npotential: m*g*y\n"
      "initial_position: [0.479425538604203, -0.8775825618903728]\n"
      "constraints:\n  - {name: rod, f: sqrt(x^2 + y^2) - l";
  const std::string towards_pivot =
      ", force_direction: [-x/sqrt(x^2 + y^2), -y/sqrt(x^2 + y^2)], force: \"the rod's tension, N\"}\n";
  const auto along = compileSystemModel(parseSystemFile(text + towards_pivot, "norm.yaml"));
  const auto normal = compileSystemModel(parseSystemFile(text + "}\n", "norm.yaml"));
  EXPECT_EQ(along->description().constraints[0].force, "the rod's tension, N");
  EXPECT_NE(normal->description().constraints[0].force.find("unit normal"), std::string::npos);
  IntegratorOptions dae;
  dae.type = IntegratorType::kIda;
  const State start{vector({l * std::sin(0.5), -l * std::cos(0.5)}), vector({0.0, 0.0})};
  Simulation a(along, dae, start), b(normal, dae, start);
  double tension = 0.0, opposite = 0.0;
  for (int i = 1; i <= 20; ++i)
  {
    a.advanceTo(0.1 * i);
    b.advanceTo(0.1 * i);
    ASSERT_EQ(a.state().position, b.state().position);
    const Eigen::Vector2d r = a.state().position, v = a.state().velocity;
    const double expected = m * (-g * r.y() / l + v.squaredNorm() / l);  // m (g cos(theta) + l theta'^2)
    tension = std::max(tension, std::abs(a.constraintForces().forces[0] - expected));
    opposite = std::max(opposite, std::abs(b.constraintForces().forces[0] + expected));
  }
  EXPECT_LE(tension, 1e-8);
  EXPECT_LE(opposite, 1e-8);
  expectInvalid([&] { parseSystemFile(text + ", force_direction: [1]}\n", "norm.yaml"); },
                {"norm.yaml:8:", "constraint 'rod': force_direction must list 2 components"});
}

// The variational integrator's RATTLE step runs a file's constraints too (order 2, 1 ms steps: f held to 1e-10, the
// energy to 1e-5 J over 5 s), and the services that need minimal coordinates refuse a constrained file by name.
TEST(SystemFile, ConstrainedFilesRunVariationallyAndRefuseMinimalAlgorithms)
{
  const auto model = compileSystemModel(readSystemFile(file("cartesian_pendulum.yaml")));
  IntegratorOptions rattle;
  rattle.type = IntegratorType::kVariational;
  rattle.variational_order = 2;
  rattle.variational_step = 1e-3;
  const State start{vector({std::sin(0.5), -std::cos(0.5)}), vector({0.0, 0.0})};
  Simulation sim(model, rattle, start);
  const double e0 = totalEnergy(sim);
  double residual = 0.0, energy = 0.0;
  for (int i = 1; i <= 50; ++i)
  {
    sim.advanceTo(0.1 * i);
    residual = std::max(residual, std::abs(sim.constraintForces().residuals[0]));
    energy = std::max(energy, std::abs(totalEnergy(sim) - e0));
  }
  EXPECT_LE(residual, 1e-10);
  EXPECT_LE(energy, 1e-5);
  EXPECT_GT(energy, 0.0);
  expectInvalid([&] { findEquilibrium(*model, start.position, model->zeroInput()); },
                {"cartesian_pendulum keeps 1 constraint", "stationary_point"});
  expectInvalid([&] { linearize(*model, 0.0, start, model->zeroInput()); },
                {"cartesian_pendulum keeps 1 constraint", "minimal coordinates"});
}

// Every example in system_files/ reads, compiles and runs for 2 s from its own initial state (IDA for one with
// constraints of either kind, as the node chooses), keeping its Jacobi integral (none of them has an explicit t in L)
// to 1e-7 J less what its impacts took, and under constant inputs changing it by their work, to 1e-7 J.
TEST(SystemFile, EveryExampleFileRuns)
{
  const std::string dir = std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files";
  int examples = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
  {
    if (entry.path().extension() != ".yaml")
      continue;
    ++examples;
    SCOPED_TRACE(entry.path().string());
    const SystemFile f = readSystemFile(entry.path().string());
    const auto model = compileSystemModel(f);
    IntegratorOptions options;
    if (model->keepsConstraints())
      options.type = IntegratorType::kIda;
    const State start{Eigen::Map<const Eigen::VectorXd>(f.initial_position.data(), model->coordinateCount()),
                      Eigen::Map<const Eigen::VectorXd>(f.initial_velocity.data(), model->coordinateCount())};
    Simulation sim(model, options, start);
    const double h0 = sim.dynamics().jacobi_integral;
    sim.advanceTo(2.0);
    EXPECT_NEAR(sim.dynamics().jacobi_integral, h0 - sim.impactLosses(), 1e-7);
    // Under constant inputs (forces on particles and on bodies' points, torques, generalised forces) it changes by
    // their work W = int Q . q' dt.
    if (model->inputCount() > 0)
    {
      Simulation pushed(model, options, start);
      pushed.setInput(Input{Eigen::VectorXd::Constant(model->inputCount(), 0.3), Eigen::VectorXd()});
      const double before = pushed.dynamics().jacobi_integral;
      pushed.advanceTo(2.0);
      EXPECT_GT(std::abs(pushed.inputWork()), 1e-4);  // the inputs did work (the Cartesian pendulum least, 7e-4 J)
      EXPECT_NEAR(pushed.dynamics().jacobi_integral - before, pushed.inputWork() - pushed.impactLosses(), 1e-7);
    }
  }
  EXPECT_EQ(examples, 23);
}
