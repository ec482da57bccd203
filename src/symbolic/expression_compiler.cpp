#include "lagrangian_sim/symbolic/expression_compiler.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace lagrangian_sim
{
namespace
{
using GiNaC::ex;
using Op = ExpressionProgram::Op;
using Instruction = ExpressionProgram::Instruction;

std::string text(const ex& e)
{
  std::ostringstream out;
  out << e;
  return out.str();
}

class Compiler
{
public:
  explicit Compiler(const std::vector<GiNaC::symbol>& inputs) : inputs_(static_cast<int>(inputs.size()))
  {
    for (std::size_t k = 0; k < inputs.size(); ++k)
      if (!memo_.emplace(inputs[k], static_cast<int>(k)).second)
        throw std::invalid_argument("compileExpressions: the input '" + text(inputs[k]) + "' is given twice");
  }

  int compile(const ex& e)
  {
    const auto found = memo_.find(e);
    if (found != memo_.end())
      return found->second;
    const int r = compileNew(e);
    memo_.emplace(e, r);
    return r;
  }

  ExpressionProgram program(std::vector<int> outputs) &&
  {
    return ExpressionProgram(inputs_, std::move(code_), std::move(outputs));
  }

private:
  int emit(Op op, int a = 0, int b = 0, double value = 0.0)
  {
    code_.push_back(Instruction{op, a, b, value});
    return inputs_ + static_cast<int>(code_.size()) - 1;
  }

  int constant(double v)
  {
    const auto found = constants_.find(v);
    if (found != constants_.end())
      return found->second;
    return constants_.emplace(v, emit(Op::kConstant, 0, 0, v)).first->second;
  }

  static double real(const ex& e)
  {
    const GiNaC::numeric& n = GiNaC::ex_to<GiNaC::numeric>(e);
    if (!n.is_real())
      throw std::invalid_argument("compileExpressions: the complex number " + text(e) + " has no real value");
    return n.to_double();
  }

  int compileNew(const ex& e)
  {
    if (GiNaC::is_a<GiNaC::symbol>(e))
      throw std::invalid_argument("compileExpressions: the symbol '" + text(e) + "' is not an input");
    if (GiNaC::is_a<GiNaC::numeric>(e))
      return constant(real(e));
    if (GiNaC::is_a<GiNaC::add>(e))
      return compileSum(e);
    if (GiNaC::is_a<GiNaC::mul>(e))
      return compileProduct(e);
    if (GiNaC::is_a<GiNaC::power>(e))
      return compilePower(e.op(0), e.op(1));
    if (GiNaC::is_a<GiNaC::function>(e))
      return compileFunction(e);
    throw std::invalid_argument("compileExpressions: cannot compile '" + text(e) + "'");
  }

  // A key of e that does not depend on GiNaC's order of a sum's terms or a product's factors, which follows hash
  // values and so the order in which a process created its symbols: operands are taken in this key's order, so
  // that the same expressions compile to the same program, and round the same, in every process (the node and an
  // offline run of the same file agree bit for bit).
  const std::string& key(const ex& e)
  {
    const auto found = keys_.find(e);
    if (found != keys_.end())
      return found->second;
    std::string k;
    if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e))
    {
      std::vector<std::string> parts;
      for (std::size_t i = 0; i < e.nops(); ++i)
        parts.push_back(key(e.op(i)));
      std::sort(parts.begin(), parts.end());
      k = GiNaC::is_a<GiNaC::add>(e) ? "+(" : "*(";
      for (const std::string& part : parts)
        k += part + ",";
      k += ")";
    }
    else if (e.nops() > 0 && !GiNaC::is_a<GiNaC::symbol>(e) && !GiNaC::is_a<GiNaC::numeric>(e))
    {
      k = GiNaC::is_a<GiNaC::power>(e) ? std::string("^") : GiNaC::ex_to<GiNaC::basic>(e).class_name();
      if (GiNaC::is_a<GiNaC::function>(e))
        k = GiNaC::ex_to<GiNaC::function>(e).get_name();
      k += "(";
      for (std::size_t i = 0; i < e.nops(); ++i)
        k += key(e.op(i)) + ",";
      k += ")";
    }
    else
      k = text(e);
    return keys_.emplace(e, std::move(k)).first->second;
  }

  // e's operands in key order.
  std::vector<ex> ordered(const ex& e)
  {
    std::vector<ex> out(e.begin(), e.end());
    std::stable_sort(out.begin(), out.end(), [&](const ex& a, const ex& b) { return key(a) < key(b); });
    return out;
  }

  // A sum nested in a product, a power or a sine, as s * canonical with s = +-1: GiNaC writes c (a - b) or -c (b - a)
  // as its operands' order, and so the process, has it, and the two round differently (compileSum starts from the
  // first positive term: a - b and b - a are not each other's negation in the same operations). Of the sum and its
  // negation, the one with the smaller key.
  std::pair<double, ex> canonicalSum(const ex& sum)
  {
    ex negated = 0;
    for (const ex& term : sum)
      negated += -term;
    if (key(negated) < key(sum))
      return {-1.0, negated};
    return {1.0, sum};
  }

  // The numeric coefficient of a term (c in c * rest), and the rest.
  static std::pair<double, ex> split(const ex& term)
  {
    if (GiNaC::is_a<GiNaC::mul>(term))
    {
      const ex c = term.op(term.nops() - 1);  // GiNaC keeps a product's numeric coefficient last
      if (GiNaC::is_a<GiNaC::numeric>(c))
        return {real(c), term / c};
    }
    return {1.0, term};
  }

  int compileSum(const ex& e)
  {
    double offset = 0.0;
    std::vector<std::pair<bool, int>> terms;  // (negative, |c| b's register)
    for (const ex& t : ordered(e))
    {
      if (GiNaC::is_a<GiNaC::numeric>(t))
      {
        offset += real(t);
        continue;
      }
      const auto [c, rest] = split(t);
      // a - b for a negative coefficient; |c| b shared with every other use of it.
      terms.emplace_back(c < 0.0, c == 1.0 || c == -1.0 ? compile(rest) : compile(std::abs(c) * rest));
    }
    if (terms.empty())
      return constant(offset);
    // From the first positive term, so that a negative one before it is subtracted, not negated and added (the same
    // bits where it is the second: -a + b is b - a); negated only when every term is negative.
    std::size_t first = 0;
    while (first < terms.size() && terms[first].first)
      ++first;
    int sum;
    if (first < terms.size())
      sum = terms[first].second;
    else
    {
      first = 0;
      sum = emit(Op::kScale, terms[0].second, 0, -1.0);
    }
    for (std::size_t k = 0; k < terms.size(); ++k)
      if (k != first)
        sum = emit(terms[k].first ? Op::kSubtract : Op::kAdd, sum, terms[k].second);
    return offset == 0.0 ? sum : emit(Op::kOffset, sum, 0, offset);
  }

  int compileProduct(const ex& e)
  {
    double coefficient = 1.0;
    int numerator = -1, denominator = -1;
    const auto times = [&](int& product, int factor)
    { product = product < 0 ? factor : emit(Op::kMultiply, product, factor); };
    for (const ex& f : ordered(e))
    {
      if (GiNaC::is_a<GiNaC::numeric>(f))
        coefficient *= real(f);
      else if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) && real(f.op(1)) < 0.0)
        times(denominator, compile(GiNaC::pow(f.op(0), -f.op(1))));
      else if (GiNaC::is_a<GiNaC::add>(f))
      {
        const auto [sign, sum] = canonicalSum(f);
        coefficient *= sign;
        times(numerator, compile(sum));
      }
      else
        times(numerator, compile(f));
    }
    int r = numerator;
    if (denominator >= 0)
    {
      if (numerator < 0)
      {
        r = emit(Op::kDivide, constant(coefficient), denominator);
        coefficient = 1.0;
      }
      else
        r = emit(Op::kDivide, numerator, denominator);
    }
    if (r < 0)
      return constant(coefficient);
    return coefficient == 1.0 ? r : emit(Op::kScale, r, 0, coefficient);
  }

  int compilePower(const ex& basis, const ex& exponent)
  {
    if (!GiNaC::is_a<GiNaC::numeric>(exponent))
      return compile(GiNaC::exp(exponent * GiNaC::log(basis)));
    const GiNaC::numeric& k = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (k.is_integer() && GiNaC::is_a<GiNaC::add>(basis))
    {
      const auto [sign, sum] = canonicalSum(basis);
      if (sign < 0.0)
      {
        const int r = compilePower(sum, exponent);
        return k.is_odd() ? emit(Op::kScale, r, 0, -1.0) : r;
      }
    }
    if (k.is_integer())
    {
      const long n = k.to_long();
      if (n == 0)
        return constant(1.0);
      if (n < 0)
        return emit(Op::kDivide, constant(1.0), compile(GiNaC::pow(basis, -n)));
      if (n == 1)
        return compile(basis);
      if (n % 2 == 0)
        return emit(Op::kSquare, compile(GiNaC::pow(basis, n / 2)));
      return emit(Op::kMultiply, compile(GiNaC::pow(basis, n - 1)), compile(basis));
    }
    if (k == GiNaC::numeric(1, 2))
      return emit(Op::kSqrt, compile(basis));
    if (k == GiNaC::numeric(-1, 2))
      return emit(Op::kDivide, constant(1.0), compile(GiNaC::sqrt(basis)));
    return emit(Op::kPower, compile(basis), 0, real(exponent));
  }

  int compileFunction(const ex& e)
  {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    const ex& argument = e.op(0);
    if (name == "sin" || name == "cos")
    {
      const bool sine = name == "sin";
      if (!GiNaC::is_a<GiNaC::add>(argument))
        return sineOrCosine(sine, argument);
      // sin(-x) = -sin(x) and cos(-x) = cos(x), exactly: the argument's sign as for a nested sum.
      const auto [sign, sum] = canonicalSum(argument);
      const int r = sineOrCosine(sine, sum);
      return sine && sign < 0.0 ? emit(Op::kScale, r, 0, -1.0) : r;
    }
    static const std::map<std::string, Op> unary{
        {"tan", Op::kTan}, {"exp", Op::kExp}, {"log", Op::kLog}, {"abs", Op::kAbs}};
    const auto op = unary.find(name);
    if (op == unary.end() || e.nops() != 1)
      throw std::invalid_argument("compileExpressions: the function '" + name +
                                  "' is not one it compiles (sin, cos, tan, exp, log, abs, and powers)");
    return emit(op->second, compile(argument));
  }

  // sin(argument) or cos(argument), both from one sine-cosine pair.
  int sineOrCosine(bool sine, const ex& argument)
  {
    const auto pair = sines_.find(argument);
    if (pair != sines_.end())
      return sine ? pair->second : pair->second + 1;
    const int s = emit(Op::kSinCos, compile(argument));
    emit(Op::kCosOfPrevious);
    sines_.emplace(argument, s);
    return sine ? s : s + 1;
  }

  int inputs_;
  std::map<ex, int, GiNaC::ex_is_less> memo_;
  std::map<ex, int, GiNaC::ex_is_less> sines_;  ///< each argument's sine register (its cosine the next one)
  std::map<ex, std::string, GiNaC::ex_is_less> keys_;
  std::map<double, int> constants_;
  std::vector<Instruction> code_;
};
}  // namespace

ExpressionProgram compileExpressions(const std::vector<GiNaC::ex>& outputs, const std::vector<GiNaC::symbol>& inputs,
                                     bool fuse)
{
  Compiler compiler(inputs);
  std::vector<int> registers;
  registers.reserve(outputs.size());
  for (const ex& e : outputs)
    registers.push_back(compiler.compile(e));
  const ExpressionProgram program = std::move(compiler).program(std::move(registers));
  return fuse ? program.fuseProducts() : program;
}

}  // namespace lagrangian_sim
