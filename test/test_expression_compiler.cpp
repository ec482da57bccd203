// The expression compiler: programs agree with GiNaC's own evaluation of the expressions, share what they should,
// refuse what they cannot compile by name; and each built-in system's equations of motion, derived symbolically and
// compiled, give the engine's q'' at random states.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "lagrangian_sim/symbolic/expression_compiler.h"
#include "lagrangian_sim/symbolic/symbolic_derivation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::vector<double> run(const ExpressionProgram& p, const std::vector<double>& in)
{
  std::vector<double> out(static_cast<std::size_t>(p.outputCount())),
      registers(static_cast<std::size_t>(p.registerCount()));
  p.evaluate(in.data(), out.data(), registers.data());
  return out;
}

// The inputs of a compiled program of a system's equations of motion: q, q', u and the parameters.
std::vector<GiNaC::symbol> equationInputs(const SymbolicDerivation& d)
{
  std::vector<GiNaC::symbol> inputs;
  for (const auto* group : {&d.q, &d.qd, &d.inputs, &d.parameters})
    inputs.insert(inputs.end(), group->begin(), group->end());
  return inputs;
}

std::vector<SymbolicDerivation> builtInDerivations()
{
  return {deriveSymbolic<CartPendulum>(), deriveSymbolic<SpringPendulum>(), deriveSymbolic<AtwoodMachine>()};
}

int count(const ExpressionProgram& p, ExpressionProgram::Op op)
{
  int n = 0;
  for (const auto& i : p.instructions())
    n += i.op == op ? 1 : 0;
  return n;
}

TEST(ExpressionCompiler, AgreesWithGiNaCsEvaluation)
{
  const GiNaC::symbol x("x"), y("y"), z("z");
  const std::vector<GiNaC::ex> outputs{x * y + GiNaC::pow(GiNaC::sin(x), 2) + GiNaC::cos(x),
                                       2 * x - 3 * y / z,
                                       GiNaC::pow(x + 1, -2),
                                       GiNaC::sqrt(x) - 1 / GiNaC::sqrt(z),
                                       GiNaC::pow(x, GiNaC::numeric(5, 2)),
                                       GiNaC::exp(x) * GiNaC::log(y) + GiNaC::tan(z) - GiNaC::abs(y - 4),
                                       GiNaC::pow(y, 7) - GiNaC::pow(y, 4),
                                       GiNaC::pow(x, y),
                                       GiNaC::ex(GiNaC::numeric(-7, 4)),
                                       -x};
  const ExpressionProgram p = compileExpressions(outputs, {x, y, z});
  std::mt19937_64 rng(7);
  for (int k = 0; k < 100; ++k)
  {
    const std::vector<double> in{uniform(rng, 0.1, 3.0), uniform(rng, 0.1, 3.0), uniform(rng, 0.1, 1.5)};
    const std::vector<double> out = run(p, in);
    const GiNaC::exmap at{{x, in[0]}, {y, in[1]}, {z, in[2]}};
    for (std::size_t j = 0; j < outputs.size(); ++j)
    {
      const double expected = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(outputs[j].subs(at))).to_double();
      EXPECT_NEAR(out[j], expected, 1e-13 * (1.0 + std::abs(expected)))
          << outputs[j] << " at " << in[0] << ", " << in[1];
    }
  }
}

TEST(ExpressionCompiler, SharesSubexpressionsAndSineCosinePairs)
{
  const GiNaC::symbol q("q"), r("r");
  // sin(q) and cos(q) in several outputs: one pair; (r^2)^2 and r^2: one square each; q r twice: once.
  const ExpressionProgram p = compileExpressions({GiNaC::sin(q) * GiNaC::pow(r, 4), GiNaC::cos(q) * q * r,
                                                  GiNaC::pow(r, 2) + GiNaC::cos(q), q * r * GiNaC::sin(q)},
                                                 {q, r});
  EXPECT_EQ(count(p, ExpressionProgram::Op::kSinCos), 1) << p.listing();
  EXPECT_EQ(count(p, ExpressionProgram::Op::kSquare), 2) << p.listing();
  const std::vector<double> out = run(p, {0.3, 1.7});
  EXPECT_NEAR(out[0], std::sin(0.3) * std::pow(1.7, 4), 1e-14);
  EXPECT_NEAR(out[3], 0.3 * 1.7 * std::sin(0.3), 1e-15);
}

TEST(ExpressionCompiler, RefusesWhatItCannotCompileByName)
{
  const GiNaC::symbol x("x"), unknown("omega");
  expectInvalid([&] { compileExpressions({x * unknown}, {x}); }, {"omega", "not an input"});
  expectInvalid([&] { compileExpressions({GiNaC::atan(x)}, {x}); }, {"atan", "sin, cos"});
  expectInvalid([&] { compileExpressions({x * GiNaC::I}, {x}); }, {"complex"});
  expectInvalid([&] { compileExpressions({x}, {x, x}); }, {"'x'", "twice"});
}

// M q'' + b = 0 from the symbolic derivation (lhs - rhs of the Euler-Lagrange equations), compiled with q, q', u and
// the parameters as inputs, solved for q'' and compared with the engine.
template <template <class> class SystemT>
void expectEngineAccelerations(const char* name)
{
  const SymbolicDerivation d = deriveSymbolic<SystemT>();
  const int n = d.coordinateCount();
  const std::vector<GiNaC::symbol> inputs = equationInputs(d);
  const ExpressionProgram p = compileExpressions(d.equationsOfMotion(), inputs);

  DefaultParameters defaults;
  const std::shared_ptr<const Model> model = makeModel(name, defaults);
  const SystemDescription& description = model->description();
  std::vector<double> parameters;
  for (const GiNaC::symbol& s : d.parameters)
  {
    bool found = false;
    for (const auto& info : description.parameters)
      if (s.get_name() == info.symbol)
      {
        parameters.push_back(info.default_value);
        found = true;
      }
    ASSERT_TRUE(found) << s.get_name();
  }
  std::mt19937_64 rng(11);
  const int inputs_n = model->inputCount();
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};  // about the default state, inside every system's domain
    for (int j = 0; j < n; ++j)
    {
      s.position[j] = description.default_position[static_cast<std::size_t>(j)] + uniform(rng, -0.5, 0.5);
      s.velocity[j] = uniform(rng, -3.0, 3.0);
    }
    Eigen::VectorXd u(inputs_n);
    for (int k = 0; k < inputs_n; ++k)
      u[k] = uniform(rng, -2.0, 2.0);
    std::vector<double> in(s.position.data(), s.position.data() + n);
    in.insert(in.end(), s.velocity.data(), s.velocity.data() + n);
    in.insert(in.end(), u.data(), u.data() + inputs_n);
    in.insert(in.end(), parameters.begin(), parameters.end());
    const std::vector<double> out = run(p, in);
    // Row-major, and not symmetric where an equation had a common mass factor divided out.
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> mass(out.data(), n,
                                                                                                        n);
    const Eigen::Map<const Eigen::VectorXd> b(out.data() + n * n, n);
    const Eigen::VectorXd compiled = mass.partialPivLu().solve(-b);
    Eigen::VectorXd engine(n), q_force(n);
    double lagrangian = 0.0;
    model->forwardDynamics(s.position.data(), s.velocity.data(), 0.0, u.data(), nullptr, engine.data(), q_force.data(),
                           &lagrangian);
    worst = std::max(worst, (compiled - engine).lpNorm<Eigen::Infinity>() / (1.0 + engine.lpNorm<Eigen::Infinity>()));
  }
  EXPECT_LE(worst, 1e-12) << name;
  ::testing::Test::RecordProperty(std::string(name) + "_worst_relative",
                                  [&]
                                  {
                                    char buffer[32];
                                    std::snprintf(buffer, sizeof buffer, "%.2e", worst);
                                    return std::string(buffer);
                                  }());
  ::testing::Test::RecordProperty(std::string(name) + "_instructions", std::to_string(p.instructions().size()));
}

TEST(ExpressionCompiler, BuiltInSystemsEquationsGiveTheEnginesAccelerations)
{
  expectEngineAccelerations<CartPendulum>("cart_pendulum");
  expectEngineAccelerations<SpringPendulum>("spring_pendulum");
  expectEngineAccelerations<AtwoodMachine>("atwood_machine");
}

}  // namespace

// GiNaC orders a sum's terms and a product's factors by hash values, which follow the order in which the process
// created its symbols; the compiler takes operands in an order of its own, so that the same expressions give the
// same program (and the same rounding) in every process: the generic node and an offline run of one system file
// agree bit for bit. Built twice with the symbols created in opposite orders: GiNaC's order differs, the programs
// do not. (GiNaC may also write a sum in a product with the opposite sign, a - d as -(d - a): exact in floating
// point, so not tested here.)
TEST(ExpressionCompiler, TheProgramDoesNotDependOnSymbolCreationOrder)
{
  const auto build = [](bool reversed)
  {
    std::vector<GiNaC::symbol> s;
    for (const char* name : {"a", "b", "c", "d"})
      s.push_back(GiNaC::symbol(name));
    if (reversed)
    {
      std::vector<GiNaC::symbol> r;
      for (const char* name : {"d", "c", "b", "a"})
        r.push_back(GiNaC::symbol(name));
      s = {r[3], r[2], r[1], r[0]};
    }
    const GiNaC::symbol &a = s[0], &b = s[1], &c = s[2], &d = s[3];
    const GiNaC::ex e = a * GiNaC::sin(b) + b * c - 3 * a * c * GiNaC::cos(b) + GiNaC::pow(a, 2) * d + c * d / a +
                        (a + b + c + d) * (a + 2 * d) * c;
    std::ostringstream text;
    text << e;
    return std::make_pair(text.str(), compileExpressions({e}, s).listing());
  };
  std::vector<std::pair<std::string, std::string>> forward, backward;
  for (int i = 0; i < 4; ++i)
  {
    forward.push_back(build(false));
    backward.push_back(build(true));
  }
  bool ginac_differs = false;
  for (int i = 0; i < 4; ++i)
  {
    ginac_differs = ginac_differs || forward[i].first != backward[i].first;
    EXPECT_EQ(forward[i].second, backward[i].second);
    EXPECT_EQ(forward[i].second, forward[0].second);
  }
  EXPECT_TRUE(ginac_differs) << "GiNaC printed the same order both ways: the test no longer shows what it guards";
}

// Fusing each product (or scaled value) that one sum or difference reads into it (a * b + c, c - a * b, v a + c,
// ...) gives the same outputs to the bit as the unfused program, in fewer instructions, for the equations of every
// built-in system at 1,000 random points, and for a handmade set covering every fused form.
TEST(ExpressionCompiler, FusedProductsGiveTheSameBits)
{
  const GiNaC::symbol x("x"), y("y"), z("z");
  // Each product in one sum only (one that several outputs share is computed once, not fused): a sum's negative
  // first term is subtracted from a positive one, not negated and added.
  const std::vector<GiNaC::ex> forms{x * y + z,
                                     z - x * z,
                                     y * z - x,
                                     3 * x + z,
                                     z - 4 * y,
                                     5 * z - x,
                                     x * x * y + x * y * z + 2 * y * y - 7 * x,
                                     GiNaC::sin(x) * y - GiNaC::cos(x) * z};
  const ExpressionProgram plain = compileExpressions(forms, {x, y, z}, false),
                          fused = compileExpressions(forms, {x, y, z});
  EXPECT_LT(fused.instructions().size(), plain.instructions().size()) << fused.listing();
  int fused_instructions = 0;
  for (const auto op : {ExpressionProgram::Op::kMultiplyAdd, ExpressionProgram::Op::kSubtractProduct,
                        ExpressionProgram::Op::kMultiplySubtract, ExpressionProgram::Op::kScaleAdd,
                        ExpressionProgram::Op::kScaleSubtract})
    fused_instructions += count(fused, op);
  EXPECT_GE(fused_instructions, 6) << fused.listing();
  for (const auto op : {ExpressionProgram::Op::kMultiplyAdd, ExpressionProgram::Op::kSubtractProduct,
                        ExpressionProgram::Op::kMultiplySubtract, ExpressionProgram::Op::kScaleAdd,
                        ExpressionProgram::Op::kScaleSubtract})
    EXPECT_GE(count(fused, op), 1) << fused.listing();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> value(-10.0, 10.0);
  for (int trial = 0; trial < 1000; ++trial)
  {
    const std::vector<double> in{value(rng), value(rng), value(rng)};
    EXPECT_EQ(run(plain, in), run(fused, in));
  }
  for (const SymbolicDerivation& d : builtInDerivations())
  {
    const std::vector<GiNaC::symbol> inputs = equationInputs(d);
    const std::vector<GiNaC::ex> outputs = d.equationsOfMotion();
    const ExpressionProgram a = compileExpressions(outputs, inputs, false), b = compileExpressions(outputs, inputs);
    EXPECT_LT(b.instructions().size(), a.instructions().size()) << d.system;
    for (int trial = 0; trial < 1000; ++trial)
    {
      std::vector<double> in(inputs.size());
      for (double& v : in)
        v = value(rng) / 5.0 + 2.5;  // positive: the spring pendulum's r and every parameter
      ASSERT_EQ(run(a, in), run(b, in)) << d.system;
    }
  }
}

// The machine code (NativeProgram, where this build has it) gives the interpreter's outputs to the bit, in every
// encoding this processor has: for a set covering every instruction (an output given twice, an input as an output),
// the built-in systems' equations, and random programs of 400 instructions over 12 inputs (more values alive than
// there are xmm registers to hold them, each read again far from where it was made).
TEST(ExpressionCompiler, NativeCodeGivesTheInterpretersBits)
{
  using Encoding = NativeProgram::Encoding;
  // Where native is null, the interpreter's bits.
  const auto bits = [](const ExpressionProgram& p, const std::vector<double>& in, const NativeProgram* native)
  {
    std::vector<double> registers(static_cast<std::size_t>(p.registerCount())),
        out(static_cast<std::size_t>(p.outputCount()));
    std::copy(in.begin(), in.end(), registers.begin());
    if (native)
      native->function()(registers.data(), out.data());
    else
      p.interpret(registers.data(), out.data());
    std::vector<std::uint64_t> b(out.size());
    std::memcpy(b.data(), out.data(), out.size() * sizeof(double));  // NaN and -0 compared as bits too
    return b;
  };
  std::printf("machine code: %s\n", NativeProgram::supported() ? "yes (x86-64, Xbyak)" : "no: interpreted");
  std::vector<Encoding> encodings;
  for (Encoding e : {Encoding::kSse2, Encoding::kAvx, Encoding::kAvx512})
    if (NativeProgram::supported(e))
      encodings.push_back(e);
  std::printf("encodings on this processor: %zu of SSE2, AVX, AVX-512\n", encodings.size());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> value(-4.0, 4.0);
  std::vector<std::pair<std::string, ExpressionProgram>> programs;

  const GiNaC::symbol x("x"), y("y"), z("z");
  programs.emplace_back("every instruction", compileExpressions({x * y + z,
                                                                 x - y,
                                                                 x / y,
                                                                 3 * x,
                                                                 x + 2.5,
                                                                 x * x,
                                                                 GiNaC::sin(x) * GiNaC::cos(x) + y,
                                                                 GiNaC::sqrt(GiNaC::abs(z)),
                                                                 GiNaC::exp(y),
                                                                 GiNaC::log(GiNaC::abs(x) + 1),
                                                                 GiNaC::tan(z),
                                                                 GiNaC::pow(GiNaC::abs(y) + 1, GiNaC::numeric(5, 2)),
                                                                 z - x * y,
                                                                 x * y - z,
                                                                 z - 3 * y,
                                                                 2 * z + x,
                                                                 GiNaC::ex(7),
                                                                 GiNaC::sqrt(x),
                                                                 x * y + z,
                                                                 x},  // sqrt of a negative x: NaN
                                                                {x, y, z}));
  for (const SymbolicDerivation& d : builtInDerivations())
  {
    const std::vector<GiNaC::symbol> inputs = equationInputs(d);
    const std::vector<GiNaC::ex> outputs = d.equationsOfMotion();
    programs.emplace_back(d.system, compileExpressions(outputs, inputs));
  }
  for (int k = 0; k < 3; ++k)
  {
    std::vector<GiNaC::symbol> inputs;
    std::vector<GiNaC::ex> values;
    for (int i = 0; i < 12; ++i)
    {
      inputs.emplace_back("x" + std::to_string(i));
      values.push_back(inputs.back());
    }
    std::uniform_int_distribution<int> pick_op(0, 6);
    for (int i = 0; i < 400; ++i)
    {
      std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
      const GiNaC::ex a = values[pick(rng)], b = values[pick(rng)];
      switch (pick_op(rng))
      {
        case 0:
          values.push_back(a + b);
          break;
        case 1:
          values.push_back(a - 2 * b);
          break;
        case 2:
          values.push_back(a * b);
          break;
        case 3:
          values.push_back(GiNaC::sin(a) + b);
          break;
        case 4:
          values.push_back(a / (b * b + 1));
          break;
        case 5:
          values.push_back(GiNaC::cos(a) * b - a);
          break;
        default:
          values.push_back(0.5 * a + 3);
      }
    }
    std::vector<GiNaC::ex> outputs(values.end() - 40, values.end());
    programs.emplace_back("random " + std::to_string(k), compileExpressions(outputs, inputs));
    EXPECT_GT(programs.back().second.instructions().size(), 100u);
  }
  for (const auto& [name, p] : programs)
  {
    EXPECT_EQ(p.native(), NativeProgram::supported()) << name;
    std::vector<std::shared_ptr<const NativeProgram>> natives;
    for (Encoding e : encodings)
    {
      natives.push_back(NativeProgram::translate(p, e));
      ASSERT_TRUE(natives.back()) << name << ": encoding " << static_cast<int>(e);
    }
    for (int trial = 0; trial < 200; ++trial)
    {
      std::vector<double> in(static_cast<std::size_t>(p.inputCount()));
      for (double& v : in)
        v = value(rng);
      const std::vector<std::uint64_t> interpreted = bits(p, in, nullptr);
      for (std::size_t e = 0; e < natives.size(); ++e)
        ASSERT_EQ(bits(p, in, natives[e].get()), interpreted)
            << name << ", encoding " << static_cast<int>(encodings[e]) << "\n"
            << p.listing();
    }
  }
}
