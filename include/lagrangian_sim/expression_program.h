// A straight-line program over a register array: the run-time form of expressions derived symbolically (compiled by
// compileExpressions in the symbolic library), evaluated without GiNaC and without allocation. Registers 0 to
// inputs - 1 hold the inputs; instruction i writes register inputs + i (a sine-cosine pair writes two); the outputs
// are registers. Plain C++, in the core.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lagrangian_sim
{
class ExpressionProgram
{
public:
  enum class Op : std::uint8_t
  {
    kConstant,  ///< value
    kAdd,       ///< a + b
    kSubtract,  ///< a - b
    kMultiply,  ///< a * b
    kDivide,    ///< a / b
    kScale,     ///< value * a
    kOffset,    ///< value + a
    kSquare,    ///< a * a
    kSinCos,    ///< sin(a) here, cos(a) in the next register (whose instruction is kCosOfPrevious)
    kCosOfPrevious,
    kSqrt,
    kExp,
    kLog,
    kTan,
    kAbs,
    kPower,  ///< a^value (a non-integer exponent)
    // Fused from a product used once, in a sum (fuseProducts): one dispatch where there were two. Each rounds the
    // product and then the sum, exactly as the two instructions did (not a hardware fused multiply-add).
    kMultiplyAdd,       ///< a * b + c
    kMultiplySubtract,  ///< a * b - c
    kSubtractProduct,   ///< c - a * b
    kScaleAdd,          ///< value * a + c
    kScaleSubtract,     ///< c - value * a
  };
  struct Instruction
  {
    Op op;
    int a = 0, b = 0;
    double value = 0.0;
    int c = 0;  ///< the third operand of the fused instructions
  };

  ExpressionProgram() = default;
  ExpressionProgram(int inputs, std::vector<Instruction> instructions, std::vector<int> outputs);

  int inputCount() const { return inputs_; }
  int outputCount() const { return static_cast<int>(outputs_.size()); }
  int registerCount() const { return inputs_ + static_cast<int>(instructions_.size()); }
  const std::vector<Instruction>& instructions() const { return instructions_; }

  /// outputs[k] = output k at `inputs`; `registers` has registerCount() entries (the caller's, so that one program
  /// serves several threads).
  void evaluate(const double* inputs, double* outputs, double* registers) const;
  /// The same with the inputs already in registers 0 to inputCount() - 1 (no copy).
  void evaluateInPlace(double* registers, double* outputs) const;
  /// The same program with every product (or scaled value) that only one sum or difference uses fused into it
  /// (kMultiplyAdd and the rest), the instructions renumbered: the same outputs to the bit, fewer dispatches.
  ExpressionProgram fuseProducts() const;
  /// The program as text, one instruction per line (for tests and for the curious).
  std::string listing() const;

private:
  int inputs_ = 0;
  std::vector<Instruction> instructions_;
  std::vector<int> outputs_;
};

}  // namespace lagrangian_sim
