#include "lagrangian_sim/model/expression_program.h"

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
bool fused(Op op)
{
  return op == Op::kMultiplyAdd || op == Op::kMultiplySubtract || op == Op::kSubtractProduct || op == Op::kScaleAdd ||
         op == Op::kScaleSubtract;
}
bool readsB(Op op)
{
  return op == Op::kAdd || op == Op::kSubtract || op == Op::kMultiply || op == Op::kDivide || op == Op::kMultiplyAdd ||
         op == Op::kMultiplySubtract || op == Op::kSubtractProduct;
}
bool readsC(Op op)
{
  return fused(op);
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
    if ((readsA(in.op) && (in.a < 0 || in.a >= self)) || (readsB(in.op) && (in.b < 0 || in.b >= self)) ||
        (readsC(in.op) && (in.c < 0 || in.c >= self)))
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
  native_ = NativeProgram::translate(*this);
  native_function_ = native_ ? native_->function() : nullptr;
}

void ExpressionProgram::evaluate(const double* inputs, double* outputs, double* registers) const
{
  for (int k = 0; k < inputs_; ++k)
    registers[k] = inputs[k];
  evaluateInPlace(registers, outputs);
}

void ExpressionProgram::interpret(double* registers, double* outputs) const
{
  double* r = registers;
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
      case Op::kMultiplyAdd:
        w[i] = r[in.a] * r[in.b] + r[in.c];
        break;
      case Op::kMultiplySubtract:
        w[i] = r[in.a] * r[in.b] - r[in.c];
        break;
      case Op::kSubtractProduct:
        w[i] = r[in.c] - r[in.a] * r[in.b];
        break;
      case Op::kScaleAdd:
        w[i] = in.value * r[in.a] + r[in.c];
        break;
      case Op::kScaleSubtract:
        w[i] = r[in.c] - in.value * r[in.a];
        break;
    }
  }
  for (std::size_t k = 0; k < outputs_.size(); ++k)
    outputs[k] = r[outputs_[k]];
}

ExpressionProgram ExpressionProgram::fuseProducts() const
{
  const int n = static_cast<int>(instructions_.size());
  // How often each register is read (an output counts as a read).
  std::vector<int> uses(static_cast<std::size_t>(registerCount()), 0);
  for (const Instruction& in : instructions_)
  {
    if (readsA(in.op))
      ++uses[in.a];
    if (readsB(in.op))
      ++uses[in.b];
    if (readsC(in.op))
      ++uses[in.c];
  }
  for (int r : outputs_)
    ++uses[r];
  const auto instruction = [&](int reg) -> const Instruction*
  { return reg >= inputs_ ? &instructions_[reg - inputs_] : nullptr; };
  // A product or scaled value read once, by this sum or difference: folded into it, and then not computed alone.
  const auto foldable = [&](int reg)
  {
    const Instruction* d = instruction(reg);
    return d && uses[reg] == 1 && (d->op == Op::kMultiply || d->op == Op::kScale);
  };
  std::vector<Instruction> code = instructions_;
  std::vector<bool> dead(static_cast<std::size_t>(n), false);
  for (int i = 0; i < n; ++i)
  {
    Instruction& in = code[i];
    if (in.op != Op::kAdd && in.op != Op::kSubtract)
      continue;
    // a + b: either operand may be the product (IEEE addition commutes exactly); a - b: p - c or c - p.
    int product = -1, other = -1;
    bool product_first = true;
    if (foldable(in.b))
      product = in.b, other = in.a, product_first = false;
    else if (foldable(in.a))
      product = in.a, other = in.b;
    if (product < 0)
      continue;
    const Instruction p = instructions_[product - inputs_];
    const bool scale = p.op == Op::kScale;
    if (in.op == Op::kAdd)
      in = Instruction{scale ? Op::kScaleAdd : Op::kMultiplyAdd, p.a, p.b, p.value, other};
    else if (!product_first)  // other - product
      in = Instruction{scale ? Op::kScaleSubtract : Op::kSubtractProduct, p.a, p.b, p.value, other};
    else if (!scale)  // product - other
      in = Instruction{Op::kMultiplySubtract, p.a, p.b, 0.0, other};
    else
      continue;  // value * a - c: no instruction for it
    dead[product - inputs_] = true;
  }
  // Renumber: registers keep their order, so every operand still comes before its reader.
  std::vector<int> renumbered(static_cast<std::size_t>(registerCount()), -1);
  for (int k = 0; k < inputs_; ++k)
    renumbered[k] = k;
  std::vector<Instruction> kept;
  for (int i = 0; i < n; ++i)
  {
    if (dead[i])
      continue;
    renumbered[inputs_ + i] = inputs_ + static_cast<int>(kept.size());
    Instruction in = code[i];
    if (readsA(in.op))
      in.a = renumbered[in.a];
    if (readsB(in.op))
      in.b = renumbered[in.b];
    if (readsC(in.op))
      in.c = renumbered[in.c];
    kept.push_back(in);
  }
  std::vector<int> outputs;
  for (int r : outputs_)
    outputs.push_back(renumbered[r]);
  return ExpressionProgram(inputs_, std::move(kept), std::move(outputs));
}

std::string ExpressionProgram::listing() const
{
  static const char* const names[] = {"const",  "add",    "sub",    "mul",    "div",    "scale",    "offset",
                                      "square", "sincos", "cos",    "sqrt",   "exp",    "log",      "tan",
                                      "abs",    "pow",    "muladd", "mulsub", "submul", "scaleadd", "scalesub"};
  std::ostringstream out;
  out.precision(17);
  for (std::size_t i = 0; i < instructions_.size(); ++i)
  {
    const Instruction& in = instructions_[i];
    out << "r" << inputs_ + static_cast<int>(i) << " = " << names[static_cast<int>(in.op)];
    if (in.op == Op::kConstant || in.op == Op::kScale || in.op == Op::kOffset || in.op == Op::kPower ||
        in.op == Op::kScaleAdd || in.op == Op::kScaleSubtract)
      out << " " << in.value;
    if (readsA(in.op))
      out << " r" << in.a;
    if (readsB(in.op))
      out << " r" << in.b;
    if (readsC(in.op))
      out << " r" << in.c;
    out << "\n";
  }
  out << "outputs:";
  for (int k : outputs_)
    out << " r" << k;
  out << "\n";
  return out.str();
}

}  // namespace lagrangian_sim
