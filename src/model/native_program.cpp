#include "lagrangian_sim/model/native_program.h"

#include "lagrangian_sim/model/expression_program.h"

#if LAGRANGIAN_SIM_HAVE_XBYAK
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>

#define XBYAK_NO_OP_NAMES
#include <xbyak/xbyak.h>
#endif

namespace lagrangian_sim
{
#if LAGRANGIAN_SIM_HAVE_XBYAK
namespace
{
using Op = ExpressionProgram::Op;

std::uint64_t bitsOf(double v)
{
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// The System V AMD64 calling convention: the registers pointer in rdi, the outputs pointer in rsi, doubles in xmm0
// and xmm1. Both pointers are kept in callee-saved rbx and r12 across the library calls. Every value is stored to its
// register in memory (the outputs and the values read after a call come from there), and kept in one of xmm2 to
// xmm15 as long as it is among the most recently used: a value read again soon is read from there, not through a
// store and a load on its dependency chain. A library call may change any xmm register: after one, all are reloaded.
class Translation final : public NativeProgram, private Xbyak::CodeGenerator
{
public:
  explicit Translation(const ExpressionProgram& p)
      // Bounded above: the longest instruction (the absolute value: a load, a 64-bit mask, two moves, an and and a
      // store) is under 64 bytes with its constant in the pool, an output's copy under 24.
      : Xbyak::CodeGenerator(96 * (p.instructions().size() + p.outputCount()) + 256, Xbyak::DontSetProtectRWE)
  {
    using namespace Xbyak::util;
    push(rbx);
    push(r12);
    push(rbp);  // three pushes after the return address: rsp 16-byte aligned at each call, as the ABI wants
    mov(rbx, rdi);
    mov(r12, rsi);
    const std::vector<ExpressionProgram::Instruction>& code = p.instructions();
    const int inputs = p.inputCount();
    for (std::size_t i = 0; i < code.size(); ++i)
    {
      const ExpressionProgram::Instruction& in = code[i];
      const int self = inputs + static_cast<int>(i);
      switch (in.op)
      {
        case Op::kConstant:
        {
          const Xbyak::Xmm d = result({});
          movsd(d, constant(in.value));
          keep(d, self);
          continue;
        }
        case Op::kAdd:
        case Op::kSubtract:
        case Op::kMultiply:
        case Op::kDivide:
        {
          const Xbyak::Xmm a = value(in.a, {});
          const Xbyak::Xmm b = value(in.b, {a});
          const Xbyak::Xmm d = result({a, b});
          movapd(d, a);
          if (in.op == Op::kAdd)
            addsd(d, b);
          else if (in.op == Op::kSubtract)
            subsd(d, b);
          else if (in.op == Op::kMultiply)
            mulsd(d, b);
          else
            divsd(d, b);
          keep(d, self);
          continue;
        }
        case Op::kScale:   // value * a, as the interpreter writes it (a product is commutative, bit for bit)
        case Op::kOffset:  // value + a
        {
          const Xbyak::Xmm a = value(in.a, {});
          const Xbyak::Xmm d = result({a});
          movapd(d, a);
          if (in.op == Op::kScale)
            mulsd(d, constant(in.value));
          else
            addsd(d, constant(in.value));
          keep(d, self);
          continue;
        }
        case Op::kSquare:
        case Op::kSqrt:  // correctly rounded in both
        case Op::kAbs:   // the sign bit cleared, as fabs does
        {
          const Xbyak::Xmm a = value(in.a, {});
          const Xbyak::Xmm d = result({a});
          if (in.op == Op::kSquare)
          {
            movapd(d, a);
            mulsd(d, a);
          }
          else if (in.op == Op::kSqrt)
            sqrtsd(d, a);
          else
          {
            mov(rax, 0x7fffffffffffffffULL);
            movq(xmm1, rax);
            movapd(d, a);
            andpd(d, xmm1);
          }
          keep(d, self);
          continue;
        }
        case Op::kSinCos:  // glibc's sincos(a, &sin, &cos), as the interpreter calls it
          movapd(xmm0, value(in.a, {}));
          lea(rdi, reg(self));
          lea(rsi, reg(self + 1));
          call(reinterpret_cast<const void*>(static_cast<void (*)(double, double*, double*)>(&::sincos)));
          ++i;  // the cosine's register is written too, both in memory
          continue;
        case Op::kCosOfPrevious:
          continue;
        case Op::kExp:
        case Op::kLog:
        case Op::kTan:
        {
          using Function1 = double (*)(double);
          const Function1 f = in.op == Op::kExp   ? static_cast<Function1>(&std::exp)
                              : in.op == Op::kLog ? static_cast<Function1>(&std::log)
                                                  : static_cast<Function1>(&std::tan);
          movapd(xmm0, value(in.a, {}));
          call(reinterpret_cast<const void*>(f));
          keep(xmm0, self);
          continue;
        }
        case Op::kPower:
          movapd(xmm0, value(in.a, {}));
          movsd(xmm1, constant(in.value));
          call(reinterpret_cast<const void*>(static_cast<double (*)(double, double)>(&std::pow)));
          keep(xmm0, self);
          continue;
        case Op::kMultiplyAdd:       // (a * b) + c, two roundings
        case Op::kMultiplySubtract:  // (a * b) - c
        {
          const Xbyak::Xmm a = value(in.a, {});
          const Xbyak::Xmm b = value(in.b, {a});
          const Xbyak::Xmm c = value(in.c, {a, b});
          const Xbyak::Xmm d = result({a, b, c});
          movapd(d, a);
          mulsd(d, b);
          if (in.op == Op::kMultiplyAdd)
            addsd(d, c);
          else
            subsd(d, c);
          keep(d, self);
          continue;
        }
        case Op::kSubtractProduct:  // c - (a * b)
        {
          const Xbyak::Xmm a = value(in.a, {});
          const Xbyak::Xmm b = value(in.b, {a});
          const Xbyak::Xmm c = value(in.c, {a, b});
          const Xbyak::Xmm d = result({a, b, c});
          movapd(xmm1, a);
          mulsd(xmm1, b);
          movapd(d, c);
          subsd(d, xmm1);
          keep(d, self);
          continue;
        }
        case Op::kScaleAdd:       // (value * a) + c
        case Op::kScaleSubtract:  // c - (value * a)
        {
          const Xbyak::Xmm a = value(in.a, {});
          const Xbyak::Xmm c = value(in.c, {a});
          const Xbyak::Xmm d = result({a, c});
          if (in.op == Op::kScaleAdd)
          {
            movapd(d, a);
            mulsd(d, constant(in.value));
            addsd(d, c);
          }
          else
          {
            movapd(xmm1, a);
            mulsd(xmm1, constant(in.value));
            movapd(d, c);
            subsd(d, xmm1);
          }
          keep(d, self);
          continue;
        }
      }
    }
    for (int k = 0; k < p.outputCount(); ++k)
    {
      mov(rax, reg(p.outputs()[k]));
      mov(qword[r12 + 8 * k], rax);
    }
    pop(rbp);
    pop(r12);
    pop(rbx);
    ret();
    for (const auto& [bits, label] : pool_)
    {
      L(*label);
      dq(bits);
    }
    setProtectModeRE();  // written, now executable and no longer writable
    function_ = getCode<Function>();
  }

private:
  static constexpr int kFirst = 2, kLast = 15;  // the xmm registers that hold values; xmm0 and xmm1 are scratch

  Xbyak::Address reg(int k) { return qword[rbx + 8 * k]; }
  // A constant, from the pool after the code (each distinct value once, 8 bytes: a scalar operand needs no alignment).
  Xbyak::Address constant(double v)
  {
    const std::uint64_t b = bitsOf(v);
    auto it = pool_.find(b);
    if (it == pool_.end())
      it = pool_.emplace(b, std::make_unique<Xbyak::Label>()).first;
    return qword[rip + *it->second];
  }
  // A call: the library may change any xmm register.
  void call(const void* f)
  {
    mov(rax, reinterpret_cast<std::uint64_t>(f));
    Xbyak::CodeGenerator::call(rax);
    for (int& v : held_)
      v = -1;
  }
  // The xmm register holding register k's value, loaded into one not in `busy` if none does.
  Xbyak::Xmm value(int k, std::initializer_list<Xbyak::Xmm> busy)
  {
    for (int x = kFirst; x <= kLast; ++x)
      if (held_[x] == k)
      {
        used_[x] = ++clock_;
        return Xbyak::Xmm(x);
      }
    const Xbyak::Xmm x = result(busy);
    movsd(x, reg(k));
    held_[x.getIdx()] = k;
    used_[x.getIdx()] = ++clock_;
    return x;
  }
  // A register for a new value: a free one, else the least recently used, never one in `busy`.
  Xbyak::Xmm result(std::initializer_list<Xbyak::Xmm> busy)
  {
    int best = -1;
    for (int x = kFirst; x <= kLast; ++x)
    {
      bool taken = false;
      for (const Xbyak::Xmm& b : busy)
        taken = taken || b.getIdx() == x;
      // A free one first (held_ -1), then the least recently used.
      if (!taken && (best < 0 || (held_[x] < 0) > (held_[best] < 0) ||
                     ((held_[x] < 0) == (held_[best] < 0) && used_[x] < used_[best])))
        best = x;
    }
    held_[best] = -1;
    return Xbyak::Xmm(best);
  }
  // Register `self` is written: stored, and held in x (unless x is the scratch xmm0, which the next call changes).
  void keep(const Xbyak::Xmm& x, int self)
  {
    movsd(reg(self), x);
    if (x.getIdx() >= kFirst)
    {
      held_[x.getIdx()] = self;
      used_[x.getIdx()] = ++clock_;
    }
  }

  std::map<std::uint64_t, std::unique_ptr<Xbyak::Label>> pool_;
  int held_[16] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
  long used_[16] = {};
  long clock_ = 0;
};
}  // namespace

bool NativeProgram::supported()
{
  return true;
}

std::shared_ptr<const NativeProgram> NativeProgram::translate(const ExpressionProgram& program)
{
  try
  {
    return std::make_shared<const Translation>(program);
  }
  catch (const std::exception&)
  {
    return nullptr;  // no executable memory here (a hardened kernel, a full address space): the interpreter runs
  }
}
#else
bool NativeProgram::supported()
{
  return false;
}

std::shared_ptr<const NativeProgram> NativeProgram::translate(const ExpressionProgram&)
{
  return nullptr;
}
#endif

}  // namespace lagrangian_sim
