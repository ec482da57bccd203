#include "lagrangian_sim/expression_program.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
using Op = ExpressionProgram::Op;
// The registers an instruction reads: a (all but a constant and the cosine of a pair), and b (the binary ones).
bool readsA(Op op)
{
  return op != Op::kConstant && op != Op::kCosOfPrevious;
}
bool readsB(Op op)
{
  return op == Op::kAdd || op == Op::kSubtract || op == Op::kMultiply || op == Op::kDivide;
}
}  // namespace

ExpressionProgram::ExpressionProgram(int inputs, std::vector<Instruction> instructions, std::vector<int> outputs)
    : inputs_(inputs), instructions_(std::move(instructions)), outputs_(std::move(outputs))
{
  // Checked once here, so that evaluate() needs no check: every operand is an earlier register.
  for (std::size_t i = 0; i < instructions_.size(); ++i)
  {
    const int self = inputs_ + static_cast<int>(i);
    const Instruction& in = instructions_[i];
    if ((readsA(in.op) && (in.a < 0 || in.a >= self)) || (readsB(in.op) && (in.b < 0 || in.b >= self)))
      throw std::invalid_argument("ExpressionProgram: instruction " + std::to_string(i) +
                                  " reads a register that is not written before it");
    if (in.op == Op::kSinCos && (i + 1 >= instructions_.size() || instructions_[i + 1].op != Op::kCosOfPrevious))
      throw std::invalid_argument("ExpressionProgram: a sine-cosine pair without its cosine register");
    if (in.op == Op::kCosOfPrevious && (i == 0 || instructions_[i - 1].op != Op::kSinCos))
      throw std::invalid_argument("ExpressionProgram: a cosine register without its sine-cosine pair");
  }
  for (int r : outputs_)
    if (r < 0 || r >= registerCount())
      throw std::invalid_argument("ExpressionProgram: an output register out of range");
}

void ExpressionProgram::evaluate(const double* inputs, double* outputs, double* registers) const
{
  double* r = registers;
  for (int k = 0; k < inputs_; ++k)
    r[k] = inputs[k];
  double* w = r + inputs_;
  const std::size_t n = instructions_.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Instruction& in = instructions_[i];
    switch (in.op)
    {
      case Op::kConstant:
        w[i] = in.value;
        break;
      case Op::kAdd:
        w[i] = r[in.a] + r[in.b];
        break;
      case Op::kSubtract:
        w[i] = r[in.a] - r[in.b];
        break;
      case Op::kMultiply:
        w[i] = r[in.a] * r[in.b];
        break;
      case Op::kDivide:
        w[i] = r[in.a] / r[in.b];
        break;
      case Op::kScale:
        w[i] = in.value * r[in.a];
        break;
      case Op::kOffset:
        w[i] = in.value + r[in.a];
        break;
      case Op::kSquare:
        w[i] = r[in.a] * r[in.a];
        break;
      case Op::kSinCos:
        // The pair from one argument (the compiler pairs sin(a) and cos(a)): one call for both (glibc's sincos;
        // GCC does not merge std::sin and std::cos here).
        ::sincos(r[in.a], &w[i], &w[i + 1]);
        ++i;
        break;
      case Op::kCosOfPrevious:
        break;  // written with its sine
      case Op::kSqrt:
        w[i] = std::sqrt(r[in.a]);
        break;
      case Op::kExp:
        w[i] = std::exp(r[in.a]);
        break;
      case Op::kLog:
        w[i] = std::log(r[in.a]);
        break;
      case Op::kTan:
        w[i] = std::tan(r[in.a]);
        break;
      case Op::kAbs:
        w[i] = std::abs(r[in.a]);
        break;
      case Op::kPower:
        w[i] = std::pow(r[in.a], in.value);
        break;
    }
  }
  for (std::size_t k = 0; k < outputs_.size(); ++k)
    outputs[k] = r[outputs_[k]];
}

std::string ExpressionProgram::listing() const
{
  static const char* const names[] = {"const",  "add", "sub",  "mul", "div", "scale", "offset", "square",
                                      "sincos", "cos", "sqrt", "exp", "log", "tan",   "abs",    "pow"};
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < instructions_.size(); ++i)
  {
    const Instruction& in = instructions_[i];
    out << "r" << inputs_ + static_cast<int>(i) << " = " << names[static_cast<int>(in.op)];
    if (in.op == Op::kConstant || in.op == Op::kScale || in.op == Op::kOffset || in.op == Op::kPower)
      out << " " << in.value;
    if (readsA(in.op))
      out << " r" << in.a;
    if (readsB(in.op))
      out << " r" << in.b;
    out << "\n";
  }
  out << "outputs:";
  for (int k : outputs_)
    out << " r" << k;
  out << "\n";
  return out.str();
}

}  // namespace lagrangian_sim
