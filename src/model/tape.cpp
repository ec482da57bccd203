#include "lagrangian_sim/model/tape.h"

#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>

namespace lagrangian_sim
{
namespace
{
std::uint64_t bitsOf(double v)
{
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}
}  // namespace

std::size_t Tape::KeyHash::operator()(const Key& k) const
{
  std::uint64_t h = static_cast<std::uint64_t>(k.op) * 0x9E3779B97F4A7C15ULL;
  for (std::uint64_t v : {static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.a)),
                          static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.b)), k.bits})
    h = (h ^ v) * 0xBF58476D1CE4E5B9ULL + (h >> 29);
  return static_cast<std::size_t>(h);
}

Tape::Tape(int inputs) : inputs_(inputs), derivatives_(inputs)
{
  if (inputs < 0)
    throw std::invalid_argument("Tape: a negative number of inputs");
  for (int k = 0; k < inputs; ++k)
    nodes_.push_back(Node{Op::kInput, -1, -1, static_cast<double>(k)});
}

int Tape::make(Op op, int a, int b, double value)
{
  const Key key{op, a, b, bitsOf(value)};
  const auto found = index_.find(key);
  if (found != index_.end())
    return found->second;
  nodes_.push_back(Node{op, a, b, value});
  const int i = static_cast<int>(nodes_.size()) - 1;
  index_.emplace(key, i);
  return i;
}

int Tape::constant(double v)
{
  return make(Op::kConstant, -1, -1, v == 0.0 ? 0.0 : v);  // -0 and 0 one node: both are the sums' identity
}

// Each operation folds what its constant operands decide exactly (an identity or an annihilator), so that the
// program computes the same values as the unfolded one, to the bit, with fewer instructions.
int Tape::add(int a, int b)
{
  if (isConstant(a) && isConstant(b))
    return constant(constantValue(a) + constantValue(b));
  if (isConstant(a) && constantValue(a) == 0.0)
    return b;
  if (isConstant(b) && constantValue(b) == 0.0)
    return a;
  // Negations move outward, where they cancel or become a subtraction (exact: a negation does not round).
  if (negated(a) && negated(b))
    return negate(add(nodes_[a].a, nodes_[b].a));
  if (negated(b))
    return subtract(a, nodes_[b].a);
  if (negated(a))
    return subtract(b, nodes_[a].a);
  return a < b ? make(Op::kAdd, a, b) : make(Op::kAdd, b, a);  // a + b = b + a, to the bit
}

int Tape::subtract(int a, int b)
{
  if (isConstant(a) && isConstant(b))
    return constant(constantValue(a) - constantValue(b));
  if (isConstant(b) && constantValue(b) == 0.0)
    return a;
  if (isConstant(a) && constantValue(a) == 0.0)
    return negate(b);
  if (a == b)
    return constant(0.0);
  if (negated(b))
    return add(a, nodes_[b].a);
  if (negated(a))
    return negate(add(nodes_[a].a, b));
  return make(Op::kSubtract, a, b);
}

int Tape::multiply(int a, int b)
{
  if (isConstant(a) && isConstant(b))
    return constant(constantValue(a) * constantValue(b));
  for (const auto& [c, x] : {std::pair<int, int>{a, b}, std::pair<int, int>{b, a}})
    if (isConstant(c))
    {
      if (constantValue(c) == 0.0)
        return constant(0.0);
      if (constantValue(c) == 1.0)
        return x;
      if (constantValue(c) == -1.0)
        return negate(x);
    }
  if (negated(a) || negated(b))
  {
    const int product = multiply(negated(a) ? nodes_[a].a : a, negated(b) ? nodes_[b].a : b);
    return negated(a) != negated(b) ? negate(product) : product;
  }
  return a < b ? make(Op::kMultiply, a, b) : make(Op::kMultiply, b, a);
}

int Tape::divide(int a, int b)
{
  if (isConstant(b) && constantValue(b) == 0.0)
    throw std::invalid_argument("Tape: a division by the constant 0");
  if (isConstant(a) && isConstant(b))
    return constant(constantValue(a) / constantValue(b));
  if (isConstant(a) && constantValue(a) == 0.0)
    return constant(0.0);
  if (isConstant(b) && constantValue(b) == 1.0)
    return a;
  if (negated(a) || negated(b))
  {
    const int quotient = divide(negated(a) ? nodes_[a].a : a, negated(b) ? nodes_[b].a : b);
    return negated(a) != negated(b) ? negate(quotient) : quotient;
  }
  return make(Op::kDivide, a, b);
}

int Tape::negate(int a)
{
  if (isConstant(a))
    return constant(-constantValue(a));
  if (nodes_[a].op == Op::kNegate)
    return nodes_[a].a;
  return make(Op::kNegate, a);
}

int Tape::sin(int a)
{
  if (negated(a))
    return negate(sin(nodes_[a].a));  // sin(-x) = -sin(x), as the library computes it
  return isConstant(a) ? constant(std::sin(constantValue(a))) : make(Op::kSin, a);
}

int Tape::cos(int a)
{
  if (negated(a))
    return cos(nodes_[a].a);
  return isConstant(a) ? constant(std::cos(constantValue(a))) : make(Op::kCos, a);
}

int Tape::sqrt(int a)
{
  if (isConstant(a))
    return constant(std::sqrt(constantValue(a)));
  return make(Op::kSqrt, a);
}

int Tape::derivative(int node, int input)
{
  if (input < 0 || input >= inputs_)
    throw std::invalid_argument("Tape::derivative: no input " + std::to_string(input));
  auto& memo = derivatives_[input];
  // Post-order over the node's operands with an explicit stack: a recursion's depth grows with the tape's (a long
  // chain's), the stack's does not.
  std::vector<std::pair<int, bool>> stack{{node, false}};
  while (!stack.empty())
  {
    const auto [i, operands_done] = stack.back();
    stack.pop_back();
    if (memo.count(i))
      continue;
    const Node n = nodes_[i];
    if (!operands_done && n.op != Op::kInput && n.op != Op::kConstant)
    {
      stack.emplace_back(i, true);
      for (int operand : {n.a, n.b})
        if (operand >= 0 && !memo.count(operand))
          stack.emplace_back(operand, false);
      continue;
    }
    const auto d = [&](int operand) { return memo.at(operand); };
    int r;
    switch (n.op)
    {
      case Op::kInput:
        r = constant(static_cast<int>(n.value) == input ? 1.0 : 0.0);
        break;
      case Op::kConstant:
        r = constant(0.0);
        break;
      case Op::kAdd:
        r = add(d(n.a), d(n.b));
        break;
      case Op::kSubtract:
        r = subtract(d(n.a), d(n.b));
        break;
      case Op::kMultiply:
        r = add(multiply(d(n.a), n.b), multiply(n.a, d(n.b)));
        break;
      case Op::kDivide:  // (a/b)' = (a' - (a/b) b') / b
        r = divide(subtract(d(n.a), multiply(i, d(n.b))), n.b);
        break;
      case Op::kNegate:
        r = negate(d(n.a));
        break;
      case Op::kSin:
        r = multiply(cos(n.a), d(n.a));
        break;
      case Op::kCos:
        r = negate(multiply(sin(n.a), d(n.a)));
        break;
      case Op::kSqrt:
        r = divide(d(n.a), add(i, i));
        break;
      default:
        throw std::logic_error("Tape::derivative: an unknown operation");
    }
    memo.emplace(i, r);
  }
  return memo.at(node);
}

ExpressionProgram Tape::program(const std::vector<int>& outputs, int inputs) const
{
  const int read = inputs < 0 ? inputs_ : inputs;
  using POp = ExpressionProgram::Op;
  std::vector<char> needed(nodes_.size(), 0);
  for (int o : outputs)
  {
    if (o < 0 || o >= size())
      throw std::invalid_argument("Tape::program: an output that is not a node");
    needed[o] = 1;
  }
  for (int i = size() - 1; i >= inputs_; --i)
    if (needed[i])
      for (int operand : {nodes_[i].a, nodes_[i].b})
        if (operand >= 0)
          needed[operand] = 1;
  for (int k = read; k < inputs_; ++k)
    if (needed[k])
      throw std::invalid_argument("Tape::program: an output needs input " + std::to_string(k) + ", past the " +
                                  std::to_string(read) + " the program reads");

  std::vector<ExpressionProgram::Instruction> code;
  std::vector<int> reg(nodes_.size(), -1);
  std::map<int, int> sines;  // an argument's register -> its sine's register (the cosine's is the next)
  const auto emit = [&](POp op, int a = 0, int b = 0, double value = 0.0)
  {
    code.push_back(ExpressionProgram::Instruction{op, a, b, value});
    return read + static_cast<int>(code.size()) - 1;
  };
  for (int k = 0; k < read; ++k)
    reg[k] = k;
  // A constant gets its register when an instruction reads it, not where the tape made it: most are folded into a
  // scale or an offset, and read by none.
  const auto registerOf = [&](int node)
  {
    if (reg[node] < 0)
      reg[node] = emit(POp::kConstant, 0, 0, constantValue(node));
    return reg[node];
  };
  const auto sineCosinePair = [&](int argument)
  {
    auto pair = sines.find(argument);
    if (pair == sines.end())
    {
      pair = sines.emplace(argument, emit(POp::kSinCos, argument)).first;
      emit(POp::kCosOfPrevious);
    }
    return pair->second;
  };
  // The sines and cosines of inputs first: each pair is a library call, across which machine code keeps no value in a
  // register (native_program.h), so that calls are best made before there are values to keep.
  for (int i = inputs_; i < size(); ++i)
    if (needed[i] && (nodes_[i].op == Op::kSin || nodes_[i].op == Op::kCos) && nodes_[i].a < read)
      sineCosinePair(nodes_[i].a);
  for (int i = inputs_; i < size(); ++i)
  {
    if (!needed[i] || nodes_[i].op == Op::kConstant)
      continue;
    const Node& n = nodes_[i];
    const bool a_constant = n.a >= 0 && isConstant(n.a), b_constant = n.b >= 0 && isConstant(n.b);
    const auto binary = [&](POp op)
    {
      const int ra = registerOf(n.a), rb = registerOf(n.b);
      return emit(op, ra, rb);
    };
    // A constant operand of a product or a sum as the instruction's own value: no register, and the fused forms.
    switch (n.op)
    {
      case Op::kAdd:
        reg[i] = a_constant   ? emit(POp::kOffset, registerOf(n.b), 0, constantValue(n.a))
                 : b_constant ? emit(POp::kOffset, registerOf(n.a), 0, constantValue(n.b))
                              : binary(POp::kAdd);
        break;
      case Op::kSubtract:
        reg[i] = b_constant ? emit(POp::kOffset, registerOf(n.a), 0, -constantValue(n.b)) : binary(POp::kSubtract);
        break;
      case Op::kMultiply:
        reg[i] = a_constant   ? emit(POp::kScale, registerOf(n.b), 0, constantValue(n.a))
                 : b_constant ? emit(POp::kScale, registerOf(n.a), 0, constantValue(n.b))
                 : n.a == n.b ? emit(POp::kSquare, registerOf(n.a))
                              : binary(POp::kMultiply);
        break;
      case Op::kDivide:
        reg[i] = binary(POp::kDivide);
        break;
      case Op::kNegate:
        reg[i] = emit(POp::kScale, registerOf(n.a), 0, -1.0);
        break;
      case Op::kSin:
      case Op::kCos:
      {
        const int sine = sineCosinePair(registerOf(n.a));
        reg[i] = n.op == Op::kSin ? sine : sine + 1;
        break;
      }
      case Op::kSqrt:
        reg[i] = emit(POp::kSqrt, registerOf(n.a));
        break;
      case Op::kInput:
      case Op::kConstant:
        break;
    }
  }
  std::vector<int> out;
  out.reserve(outputs.size());
  for (int o : outputs)
    out.push_back(registerOf(o));
  return ExpressionProgram(read, std::move(code), std::move(out)).fuseProducts();
}

TapeValue operator+(const TapeValue& a, const TapeValue& b)
{
  Tape* t = a.tape_ ? a.tape_ : b.tape_;
  if (!t)
    return TapeValue(a.constant_ + b.constant_);
  return TapeValue(t, t->add(a.nodeOn(*t), b.nodeOn(*t)));
}

TapeValue operator-(const TapeValue& a, const TapeValue& b)
{
  Tape* t = a.tape_ ? a.tape_ : b.tape_;
  if (!t)
    return TapeValue(a.constant_ - b.constant_);
  return TapeValue(t, t->subtract(a.nodeOn(*t), b.nodeOn(*t)));
}

TapeValue operator*(const TapeValue& a, const TapeValue& b)
{
  Tape* t = a.tape_ ? a.tape_ : b.tape_;
  if (!t)
    return TapeValue(a.constant_ * b.constant_);
  return TapeValue(t, t->multiply(a.nodeOn(*t), b.nodeOn(*t)));
}

TapeValue operator/(const TapeValue& a, const TapeValue& b)
{
  Tape* t = a.tape_ ? a.tape_ : b.tape_;
  if (!t)
    return TapeValue(a.constant_ / b.constant_);
  return TapeValue(t, t->divide(a.nodeOn(*t), b.nodeOn(*t)));
}

TapeValue operator-(const TapeValue& a)
{
  return a.tape_ ? TapeValue(a.tape_, a.tape_->negate(a.node_)) : TapeValue(-a.constant_);
}

TapeValue sin(const TapeValue& a)
{
  return a.tape_ ? TapeValue(a.tape_, a.tape_->sin(a.node_)) : TapeValue(std::sin(a.constant_));
}

TapeValue cos(const TapeValue& a)
{
  return a.tape_ ? TapeValue(a.tape_, a.tape_->cos(a.node_)) : TapeValue(std::cos(a.constant_));
}

TapeValue sqrt(const TapeValue& a)
{
  return a.tape_ ? TapeValue(a.tape_, a.tape_->sqrt(a.node_)) : TapeValue(std::sqrt(a.constant_));
}

}  // namespace lagrangian_sim
