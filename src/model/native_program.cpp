#include "lagrangian_sim/model/native_program.h"

#include "lagrangian_sim/model/expression_program.h"

#if LAGRANGIAN_SIM_HAVE_XBYAK
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#define XBYAK_NO_OP_NAMES
#include <xbyak/xbyak.h>
#include <xbyak/xbyak_util.h>
#endif

namespace lagrangian_sim
{
#if LAGRANGIAN_SIM_HAVE_XBYAK
namespace
{
using Op = ExpressionProgram::Op;
using Encoding = NativeProgram::Encoding;

std::uint64_t bitsOf(double v)
{
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

bool callsLibrary(Op op)
{
  return op == Op::kSinCos || op == Op::kExp || op == Op::kLog || op == Op::kTan || op == Op::kPower;
}

// The System V AMD64 calling convention: the registers pointer in rdi, the outputs pointer in rsi, doubles in xmm0
// and xmm1. Both pointers are kept in callee-saved rbx and r12 across the library calls. Values live in xmm2 to
// xmm15 (to xmm31 with AVX-512); one goes to its register in memory only when it must (its xmm register is needed
// while the value is still to be read, or a library call, which may change every xmm register, comes before its last
// read), and an output is written to the outputs where it is computed. The xmm register to give up is the one whose
// value is read again last, or never: Belady's rule, which a straight-line program lets us apply exactly. A value in
// memory takes a slot after the inputs for as long as it is still to be read, and the slot is then another's: a few
// cache lines, where the interpreter's one register per instruction spans the whole array.
class Translation final : public NativeProgram, private Xbyak::CodeGenerator
{
public:
  Translation(const ExpressionProgram& p, Encoding encoding)
      // Bounded above: the longest instruction (the absolute value: a load, a 64-bit mask, two moves, an and) is under
      // 64 bytes with its constant in the pool, each spill, load or output write under 16, and a call spills at most
      // the 30 registers that hold values.
      : Xbyak::CodeGenerator(160 * p.instructions().size() + 16 * p.outputCount() + 512 * calls(p) + 256,
                             Xbyak::DontSetProtectRWE),
        inputs_(p.inputCount()),
        vex_(encoding != Encoding::kSse2),
        last_(encoding == Encoding::kAvx512 ? 31 : 15)
  {
    std::fill(std::begin(held_), std::end(held_), -1);
    planReads(p);
    using namespace Xbyak::util;
    push(rbx);
    push(r12);
    push(rbp);  // three pushes after the return address: rsp 16-byte aligned at each call, as the ABI wants
    mov(rbx, rdi);
    mov(r12, rsi);
    const std::vector<ExpressionProgram::Instruction>& code = p.instructions();
    for (std::size_t i = 0; i < code.size(); ++i)
    {
      position_ = static_cast<int>(i);
      releaseSlots();
      if (code[i].op == Op::kSinCos)
      {
        sinCos(code[i], inputs_ + position_);
        ++i;  // the cosine's instruction: written with the sine
      }
      else
        translate(code[i], inputs_ + position_);
    }
    for (int k = 0; k < p.outputCount(); ++k)
      if (p.outputs()[k] < inputs_)  // an input as an output: copied from its register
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
  static constexpr int kFirst = 2;  // the first xmm register that holds values; xmm0 and xmm1 are scratch
  static constexpr int kNever = std::numeric_limits<int>::max();
  using Xmm = Xbyak::Xmm;
  using Busy = std::initializer_list<Xmm>;

  static std::size_t calls(const ExpressionProgram& p)
  {
    return static_cast<std::size_t>(std::count_if(p.instructions().begin(), p.instructions().end(),
                                                  [](const ExpressionProgram::Instruction& in)
                                                  { return callsLibrary(in.op); }));
  }
  // The registers instruction `in` reads, each once (f(register)).
  template <class F>
  static void forEachRead(const ExpressionProgram::Instruction& in, F f)
  {
    if (in.op != Op::kConstant && in.op != Op::kCosOfPrevious)
      f(in.a);
    const bool b = in.op == Op::kAdd || in.op == Op::kSubtract || in.op == Op::kMultiply || in.op == Op::kDivide ||
                   in.op == Op::kMultiplyAdd || in.op == Op::kMultiplySubtract || in.op == Op::kSubtractProduct;
    const bool c = in.op == Op::kMultiplyAdd || in.op == Op::kMultiplySubtract || in.op == Op::kSubtractProduct ||
                   in.op == Op::kScaleAdd || in.op == Op::kScaleSubtract;
    if (b && in.b != in.a)
      f(in.b);
    if (c && in.c != in.a && (!b || in.c != in.b))
      f(in.c);
  }
  // Where each register is read (the instructions, ascending, of register k in reads_[read_start_[k]] to
  // reads_[read_start_[k + 1] - 1]) and which outputs it is.
  void planReads(const ExpressionProgram& p)
  {
    const auto registers = static_cast<std::size_t>(p.registerCount());
    const std::vector<ExpressionProgram::Instruction>& code = p.instructions();
    read_start_.assign(registers + 1, 0);
    for (const ExpressionProgram::Instruction& in : code)
      forEachRead(in, [&](int r) { ++read_start_[r + 1]; });
    for (std::size_t k = 0; k < registers; ++k)
      read_start_[k + 1] += read_start_[k];
    reads_.resize(static_cast<std::size_t>(read_start_[registers]));
    cursor_.assign(read_start_.begin(), read_start_.end() - 1);
    for (std::size_t i = 0; i < code.size(); ++i)
      forEachRead(code[i], [&](int r) { reads_[cursor_[r]++] = static_cast<int>(i); });
    cursor_.assign(read_start_.begin(), read_start_.end() - 1);
    first_output_.assign(registers, -1);
    next_output_.assign(static_cast<std::size_t>(p.outputCount()), -1);
    for (int k = p.outputCount() - 1; k >= 0; --k)
    {
      next_output_[k] = first_output_[p.outputs()[k]];
      first_output_[p.outputs()[k]] = k;
    }
    in_memory_.assign(registers, false);
    std::fill(in_memory_.begin(), in_memory_.begin() + inputs_, true);
    slot_.assign(registers, -1);
  }
  // The first instruction after `at` that reads register k (kNever: none); `at` never decreases from call to call.
  int nextReadAfter(int k, int at)
  {
    int& c = cursor_[k];
    while (c < read_start_[k + 1] && reads_[c] <= at)
      ++c;
    return c < read_start_[k + 1] ? reads_[c] : kNever;
  }
  int lastRead(int k) const { return read_start_[k + 1] > read_start_[k] ? reads_[read_start_[k + 1] - 1] : -1; }
  // f(output) for each output that register k is.
  template <class F>
  void forEachOutput(int k, F f) const
  {
    for (int slot = first_output_[k]; slot >= 0; slot = next_output_[slot])
      f(slot);
  }

  void translate(const ExpressionProgram::Instruction& in, int self)
  {
    switch (in.op)
    {
      case Op::kConstant:
      {
        const Xmm d = result({});
        load(d, constant(in.value));
        define(d, self);
        return;
      }
      case Op::kAdd:
      case Op::kSubtract:
      case Op::kMultiply:
      case Op::kDivide:
      {
        const Xmm a = value(in.a, {});
        const Xmm b = value(in.b, {a});
        const Xmm d = result({a, b});
        arithmetic(in.op, d, a, b);
        define(d, self);
        return;
      }
      case Op::kScale:   // value * a, as the interpreter writes it (a product is commutative, bit for bit)
      case Op::kOffset:  // value + a
      {
        const Xmm a = value(in.a, {});
        const Xmm d = result({a});
        arithmetic(in.op == Op::kScale ? Op::kMultiply : Op::kAdd, d, a, constant(in.value));
        define(d, self);
        return;
      }
      case Op::kSquare:
      case Op::kSqrt:  // correctly rounded in both
      case Op::kAbs:   // the sign bit cleared, as fabs does
      {
        const Xmm a = value(in.a, {});
        const Xmm d = result({a});
        if (in.op == Op::kSquare)
          arithmetic(Op::kMultiply, d, a, a);
        else if (in.op == Op::kSqrt)
          vex_ ? vsqrtsd(d, a, a) : sqrtsd(d, a);
        else
          absolute(d, a);
        define(d, self);
        return;
      }
      case Op::kExp:
      case Op::kLog:
      case Op::kTan:
      {
        using Function1 = double (*)(double);
        const Function1 f = in.op == Op::kExp   ? static_cast<Function1>(&std::exp)
                            : in.op == Op::kLog ? static_cast<Function1>(&std::log)
                                                : static_cast<Function1>(&std::tan);
        copy(Xbyak::util::xmm0, value(in.a, {}));
        call(reinterpret_cast<const void*>(f));
        defineFromCall(self);
        return;
      }
      case Op::kPower:
        copy(Xbyak::util::xmm0, value(in.a, {}));
        load(Xbyak::util::xmm1, constant(in.value));
        call(reinterpret_cast<const void*>(static_cast<double (*)(double, double)>(&std::pow)));
        defineFromCall(self);
        return;
      case Op::kMultiplyAdd:       // (a * b) + c, two roundings
      case Op::kMultiplySubtract:  // (a * b) - c
      {
        const Xmm a = value(in.a, {});
        const Xmm b = value(in.b, {a});
        const Xmm c = value(in.c, {a, b});
        const Xmm d = result({a, b, c});
        arithmetic(Op::kMultiply, d, a, b);
        arithmetic(in.op == Op::kMultiplyAdd ? Op::kAdd : Op::kSubtract, d, d, c);
        define(d, self);
        return;
      }
      case Op::kSubtractProduct:  // c - (a * b)
      {
        const Xmm a = value(in.a, {});
        const Xmm b = value(in.b, {a});
        const Xmm c = value(in.c, {a, b});
        const Xmm d = result({a, b, c});
        arithmetic(Op::kMultiply, Xbyak::util::xmm1, a, b);
        arithmetic(Op::kSubtract, d, c, Xbyak::util::xmm1);
        define(d, self);
        return;
      }
      case Op::kScaleAdd:       // (value * a) + c
      case Op::kScaleSubtract:  // c - (value * a)
      {
        const Xmm a = value(in.a, {});
        const Xmm c = value(in.c, {a});
        const Xmm d = result({a, c});
        arithmetic(Op::kMultiply, Xbyak::util::xmm1, a, constant(in.value));
        if (in.op == Op::kScaleAdd)
          arithmetic(Op::kAdd, d, Xbyak::util::xmm1, c);
        else
          arithmetic(Op::kSubtract, d, c, Xbyak::util::xmm1);
        define(d, self);
        return;
      }
      case Op::kSinCos:
      case Op::kCosOfPrevious:
        return;  // sinCos
    }
  }
  // glibc's sincos(a, &sin, &cos), as the interpreter calls it: both values land in their registers in memory.
  void sinCos(const ExpressionProgram::Instruction& in, int self)
  {
    using namespace Xbyak::util;
    copy(xmm0, value(in.a, {}));
    lea(rdi, home(self));
    lea(rsi, home(self + 1));
    call(reinterpret_cast<const void*>(static_cast<void (*)(double, double*, double*)>(&::sincos)));
    for (int k : {self, self + 1})
    {
      in_memory_[k] = true;
      forEachOutput(k,
                    [&](int slot)
                    {
                      mov(rax, home(k));
                      mov(qword[r12 + 8 * slot], rax);
                    });
    }
  }

  // The instructions, in the build's encoding: SSE2's two-operand forms (a copy first where d is not a), or AVX's
  // three-operand ones; the same IEEE operations either way.
  void arithmetic(Op op, const Xmm& d, const Xmm& a, const Xbyak::Operand& b)
  {
    if (vex_)
    {
      if (op == Op::kAdd)
        vaddsd(d, a, b);
      else if (op == Op::kSubtract)
        vsubsd(d, a, b);
      else if (op == Op::kMultiply)
        vmulsd(d, a, b);
      else
        vdivsd(d, a, b);
      return;
    }
    if (d.getIdx() != a.getIdx())
      movapd(d, a);
    if (op == Op::kAdd)
      addsd(d, b);
    else if (op == Op::kSubtract)
      subsd(d, b);
    else if (op == Op::kMultiply)
      mulsd(d, b);
    else
      divsd(d, b);
  }
  void absolute(const Xmm& d, const Xmm& a)
  {
    using namespace Xbyak::util;
    mov(rax, 0x7fffffffffffffffULL);
    if (vex_)
    {
      vmovq(xmm1, rax);
      vandpd(d, a, xmm1);
      return;
    }
    movq(xmm1, rax);
    movapd(d, a);
    andpd(d, xmm1);
  }
  void copy(const Xmm& d, const Xmm& a) { vex_ ? vmovsd(d, a, a) : movapd(d, a); }
  void load(const Xmm& d, const Xbyak::Address& m) { vex_ ? vmovsd(d, m) : movsd(d, m); }
  void store(const Xbyak::Address& m, const Xmm& x) { vex_ ? vmovsd(m, x) : movsd(m, x); }

  Xbyak::Address reg(int k) { return Xbyak::util::qword[rbx + 8 * k]; }
  // Where register k's value is kept in memory: an input in its own register, any other in a slot, taken here the
  // first time and given back after the value's last read.
  Xbyak::Address home(int k)
  {
    if (k < inputs_)
      return reg(k);
    if (slot_[k] < 0)
    {
      if (free_slots_.empty())
        free_slots_.push_back(slots_++);
      slot_[k] = free_slots_.back();
      free_slots_.pop_back();
      releases_.emplace(std::max(lastRead(k), position_) + 1, slot_[k]);
    }
    return reg(inputs_ + slot_[k]);
  }
  void releaseSlots()
  {
    for (; !releases_.empty() && releases_.top().first <= position_; releases_.pop())
      free_slots_.push_back(releases_.top().second);
  }
  // A constant, from the pool after the code (each distinct value once, 8 bytes: a scalar operand needs no alignment).
  Xbyak::Address constant(double v)
  {
    const std::uint64_t b = bitsOf(v);
    auto it = pool_.find(b);
    if (it == pool_.end())
      it = pool_.emplace(b, std::make_unique<Xbyak::Label>()).first;
    return Xbyak::util::qword[Xbyak::util::rip + *it->second];
  }
  // A call: every value read after it that is only in an xmm register goes to memory first, for the library may
  // change any xmm register. Its argument is in xmm0 (and xmm1) already.
  void call(const void* f)
  {
    for (int x = kFirst; x <= last_; ++x)
      if (held_[x] >= 0 && !in_memory_[held_[x]] && next_[x] != kNever)
        spill(x);
    mov(rax, reinterpret_cast<std::uint64_t>(f));
    Xbyak::CodeGenerator::call(rax);
    std::fill(std::begin(held_), std::end(held_), -1);
  }
  // The xmm register holding register k's value, loaded from memory into one not in `busy` if none does.
  Xmm value(int k, Busy busy)
  {
    for (int x = kFirst; x <= last_; ++x)
      if (held_[x] == k)
      {
        next_[x] = nextReadAfter(k, position_);
        return Xmm(x);
      }
    if (!in_memory_[k])  // cannot happen: a value given up while still to be read was stored
      throw std::logic_error("NativeProgram: register " + std::to_string(k) + " read before it is stored");
    const Xmm x = result(busy);
    load(x, home(k));
    held_[x.getIdx()] = k;
    next_[x.getIdx()] = nextReadAfter(k, position_);
    return x;
  }
  // An xmm register for a new value, never one in `busy`: a free one, else one whose value is read no more, else the
  // one whose value is read again last (stored first, if only it holds that value).
  Xmm result(Busy busy)
  {
    int best = -1, best_read = -1;
    for (int x = kFirst; x <= last_; ++x)
    {
      if (std::any_of(busy.begin(), busy.end(), [x](const Xmm& b) { return b.getIdx() == x; }))
        continue;
      const int next = held_[x] < 0 ? kNever : next_[x];
      if (next > best_read)
        best = x, best_read = next;
      if (next == kNever)
        break;
    }
    if (held_[best] >= 0 && best_read != kNever && !in_memory_[held_[best]])
      spill(best);
    held_[best] = -1;
    return Xmm(best);
  }
  void spill(int x)
  {
    store(home(held_[x]), Xmm(x));
    in_memory_[held_[x]] = true;
  }
  // Register `self` is computed, in x: held there, and written to the outputs it is.
  void define(const Xmm& x, int self)
  {
    held_[x.getIdx()] = self;
    next_[x.getIdx()] = nextReadAfter(self, position_);
    forEachOutput(self, [&](int slot) { store(Xbyak::util::qword[Xbyak::util::r12 + 8 * slot], x); });
  }
  // The same for a library call's result, in xmm0: moved to a register that holds values.
  void defineFromCall(int self)
  {
    const Xmm d = result({});
    copy(d, Xbyak::util::xmm0);
    define(d, self);
  }

  const int inputs_;
  const bool vex_;                       // AVX's encoding (VEX, or EVEX for xmm16 to xmm31)
  const int last_;                       // the last xmm register that holds values
  int position_ = 0;                     // the instruction being translated
  std::vector<int> read_start_, reads_;  // the instructions that read each register (planReads)
  std::vector<int> cursor_;              // per register: its first read not yet passed
  std::vector<int> first_output_;        // per register: the first output it is, -1 none
  std::vector<int> next_output_;         // per output: the next that is the same register, -1 none
  std::vector<bool> in_memory_;          // per register: whether its value is in memory (as read last)
  std::vector<int> slot_;                // per register: its slot in memory, -1 none
  std::priority_queue<std::pair<int, int>, std::vector<std::pair<int, int>>, std::greater<>>
      releases_;  // (the instruction from which it is free, a slot)
  std::vector<int> free_slots_;
  int slots_ = 0;
  std::map<std::uint64_t, std::unique_ptr<Xbyak::Label>> pool_;
  int held_[32];  // per xmm register: the register whose value it holds, -1 none
  int next_[32];  // per xmm register: the next instruction that reads its value (kNever: none)
};

bool cpuHas(Encoding encoding)
{
  using Cpu = Xbyak::util::Cpu;
  static const Cpu cpu;
  switch (encoding)
  {
    case Encoding::kSse2:
      return true;  // x86-64's baseline
    case Encoding::kAvx:
      return cpu.has(Cpu::tAVX);
    case Encoding::kAvx512:
      // Scalar arithmetic on xmm16 to xmm31 needs AVX-512F; the 128-bit and and the moves there, VL and DQ.
      return cpu.has(Cpu::tAVX) && cpu.has(Cpu::tAVX512F) && cpu.has(Cpu::tAVX512VL) && cpu.has(Cpu::tAVX512DQ);
    case Encoding::kBest:
      return true;
  }
  return false;
}
}  // namespace

bool NativeProgram::supported()
{
  return true;
}

bool NativeProgram::supported(Encoding encoding)
{
  return cpuHas(encoding);
}

std::shared_ptr<const NativeProgram> NativeProgram::translate(const ExpressionProgram& program, Encoding encoding)
{
  if (encoding == Encoding::kBest)
    encoding = cpuHas(Encoding::kAvx512) ? Encoding::kAvx512
               : cpuHas(Encoding::kAvx)  ? Encoding::kAvx
                                         : Encoding::kSse2;
  if (!cpuHas(encoding))
    return nullptr;
  try
  {
    return std::make_shared<const Translation>(program, encoding);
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

bool NativeProgram::supported(Encoding)
{
  return false;
}

std::shared_ptr<const NativeProgram> NativeProgram::translate(const ExpressionProgram&, Encoding)
{
  return nullptr;
}
#endif

}  // namespace lagrangian_sim
