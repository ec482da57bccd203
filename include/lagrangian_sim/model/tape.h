// A value-numbering tape: the programs of a system whose equations come from recursions (kinematic_tree.h) rather
// than from expanded symbolic expressions. An algorithm templated on its scalar runs once with TapeValue, and every
// operation it performs becomes a node of the tape: a node equal to an earlier one (the same operation on the same
// operands) is that node, and operations on constants are folded (0 x = 0, 1 x = x, 0 + x = x), so that what a
// recursion computes is shared, and what the system's structure makes zero costs nothing. Derivatives are taken on
// the tape itself (forward mode, each node's derivative once per variable, sharing the nodes it is made of), never by
// expanding. Plain C++, in the core.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "lagrangian_sim/model/expression_program.h"

namespace lagrangian_sim
{
class Tape
{
public:
  enum class Op : std::uint8_t
  {
    kInput,
    kConstant,
    kAdd,
    kSubtract,
    kMultiply,
    kDivide,
    kNegate,
    kSin,
    kCos,
    kSqrt,
  };
  struct Node
  {
    Op op;
    int a = -1, b = -1;
    double value = 0.0;  ///< a constant's value; an input's index
  };

  /// A tape whose first `inputs` nodes are the inputs 0 to inputs - 1.
  explicit Tape(int inputs);

  int inputCount() const { return inputs_; }
  int size() const { return static_cast<int>(nodes_.size()); }
  const Node& node(int i) const { return nodes_[i]; }
  /// Whether node i is a constant, and its value.
  bool isConstant(int i) const { return nodes_[i].op == Op::kConstant; }
  double constantValue(int i) const { return nodes_[i].value; }

  int constant(double v);
  int add(int a, int b);
  int subtract(int a, int b);
  int multiply(int a, int b);
  int divide(int a, int b);
  int negate(int a);
  int sin(int a);
  int cos(int a);
  int sqrt(int a);

  /// d(node)/d(input k), a node of this tape.
  int derivative(int node, int input);

  /// The program computing `outputs` (nodes) from the first `inputs` inputs (all: -1): only the nodes they need, in
  /// tape order (the sines and cosines of inputs first), each sine with its cosine as one pair, products used once
  /// fused into their sums (ExpressionProgram::fuseProducts). Throws std::invalid_argument when an output needs a later
  /// input.
  ExpressionProgram program(const std::vector<int>& outputs, int inputs = -1) const;

private:
  struct Key
  {
    Op op;
    int a, b;
    std::uint64_t bits;
    bool operator==(const Key& o) const { return op == o.op && a == o.a && b == o.b && bits == o.bits; }
  };
  struct KeyHash
  {
    std::size_t operator()(const Key& k) const;
  };
  int make(Op op, int a, int b = -1, double value = 0.0);
  bool negated(int i) const { return nodes_[i].op == Op::kNegate; }

  int inputs_;
  std::vector<Node> nodes_;
  std::unordered_map<Key, int, KeyHash> index_;
  std::vector<std::unordered_map<int, int>> derivatives_;  ///< per input: node -> its derivative's node
};

/// A scalar that records onto a Tape: either a node of `tape` or a plain constant (tape null), so that algorithms
/// templated on their scalar fold what is constant before it reaches the tape.
class TapeValue
{
public:
  TapeValue(double v = 0.0) : constant_(v) {}  // NOLINT: implicit, as double is
  TapeValue(Tape* tape, int node) : tape_(tape), node_(node) {}

  bool isConstant() const { return tape_ == nullptr || tape_->isConstant(node_); }
  double constantValue() const { return tape_ == nullptr ? constant_ : tape_->constantValue(node_); }
  /// This value's node on `tape` (a constant becomes one).
  int nodeOn(Tape& tape) const { return tape_ == nullptr ? tape.constant(constant_) : node_; }
  Tape* tape() const { return tape_; }

  friend TapeValue operator+(const TapeValue& a, const TapeValue& b);
  friend TapeValue operator-(const TapeValue& a, const TapeValue& b);
  friend TapeValue operator*(const TapeValue& a, const TapeValue& b);
  friend TapeValue operator/(const TapeValue& a, const TapeValue& b);
  friend TapeValue operator-(const TapeValue& a);
  TapeValue& operator+=(const TapeValue& b) { return *this = *this + b; }
  TapeValue& operator-=(const TapeValue& b) { return *this = *this - b; }
  TapeValue& operator*=(const TapeValue& b) { return *this = *this * b; }

  friend TapeValue sin(const TapeValue& a);
  friend TapeValue cos(const TapeValue& a);
  friend TapeValue sqrt(const TapeValue& a);

private:
  Tape* tape_ = nullptr;
  int node_ = -1;
  double constant_ = 0.0;
};

}  // namespace lagrangian_sim
