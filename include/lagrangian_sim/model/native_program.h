// An ExpressionProgram translated into x86-64 machine code once (with Xbyak, an assembler in a header: no compiler
// at run time), so that evaluating it dispatches nothing: each instruction becomes the two or three SSE2 scalar
// instructions it stands for, and sin/cos, exp, log, tan and pow call the very libm functions the interpreter calls.
// The same operations in the same order, each rounded once as in the interpreter: the same bits. Where there is no
// Xbyak, no x86-64, or the system refuses executable memory, there is no native code and the interpreter runs.
#pragma once

#include <memory>

namespace lagrangian_sim
{
class ExpressionProgram;

class NativeProgram
{
public:
  /// registers: the program's register array, inputs in place; outputs: its outputs.
  using Function = void (*)(double* registers, double* outputs);

  /// The program as machine code; null where that cannot be made (see above).
  static std::shared_ptr<const NativeProgram> translate(const ExpressionProgram& program);
  /// Whether this build can make machine code at all (x86-64 with Xbyak).
  static bool supported();

  virtual ~NativeProgram() = default;
  Function function() const { return function_; }

protected:
  Function function_ = nullptr;
};

}  // namespace lagrangian_sim
