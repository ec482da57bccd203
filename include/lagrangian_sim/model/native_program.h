// An ExpressionProgram translated into x86-64 machine code once (with Xbyak, an assembler in a header: no compiler
// at run time), so that evaluating it dispatches nothing: each instruction becomes the one or two scalar
// instructions it stands for, its values held in xmm registers, and sin/cos, exp, log, tan and pow call the very libm
// functions the interpreter calls. The same operations in the same order, each rounded once as in the interpreter: the
// same bits. Where there is no Xbyak, no x86-64, or the system refuses executable memory, there is no native code and
// the interpreter runs.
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

  /// The instructions it is written in: SSE2 (every x86-64), AVX (three-operand forms), AVX-512 (the same, with
  /// 32 xmm registers to hold values where 16 are), or the best this processor has.
  enum class Encoding
  {
    kBest,
    kSse2,
    kAvx,
    kAvx512,
  };

  /// The program as machine code; null where that cannot be made (see above), or this processor lacks `encoding`.
  static std::shared_ptr<const NativeProgram> translate(const ExpressionProgram& program,
                                                        Encoding encoding = Encoding::kBest);
  /// Whether this build can make machine code at all (x86-64 with Xbyak).
  static bool supported();
  /// Whether it can make it in `encoding` on this processor.
  static bool supported(Encoding encoding);

  virtual ~NativeProgram() = default;
  Function function() const { return function_; }

protected:
  Function function_ = nullptr;
};

}  // namespace lagrangian_sim
