// A straight-line program over a register array: the run-time form of expressions derived symbolically (compiled by
// compileExpressions in the symbolic library), evaluated without GiNaC and without allocation. Registers 0 to
// inputs - 1 hold the inputs; instruction i writes register inputs + i (a sine-cosine pair writes two); the outputs
// are registers. Evaluated as x86-64 machine code where the build has it (NativeProgram, made once with the
// program), else interpreted; both give the same bits. Plain C++, in the core.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lagrangian_sim/model/native_program.h"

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
  const std::vector<int>& outputs() const { return outputs_; }

  /// outputs[k] = output k at `inputs`; `registers` has registerCount() entries (the caller's, so that one program
  /// serves several threads).
  void evaluate(const double* inputs, double* outputs, double* registers) const;
  /// The same with the inputs already in registers 0 to inputCount() - 1 (no copy): the program's machine code
  /// where this build and system have it (NativeProgram, translated when the program is made), else interpret().
  /// The inputs are left as they were; the other registers are scratch (machine code keeps its values elsewhere).
  void evaluateInPlace(double* registers, double* outputs) const
  {
    if (native_function_)
      native_function_(registers, outputs);
    else
      interpret(registers, outputs);
  }
  /// The same by the interpreter, one dispatch per instruction (the bits of the machine code).
  void interpret(double* registers, double* outputs) const;
  /// Whether evaluate() runs machine code.
  bool native() const { return native_function_ != nullptr; }
  /// The same program with every product (or scaled value) that only one sum or difference uses fused into it
  /// (kMultiplyAdd and the rest), the instructions renumbered: the same outputs to the bit, fewer dispatches.
  ExpressionProgram fuseProducts() const;
  /// The program as text, one instruction per line (for tests and for the curious).
  std::string listing() const;

private:
  int inputs_ = 0;
  std::vector<Instruction> instructions_;
  std::vector<int> outputs_;
  std::shared_ptr<const NativeProgram> native_;  // shared by the copies: immutable once made
  NativeProgram::Function native_function_ = nullptr;
};

}  // namespace lagrangian_sim
