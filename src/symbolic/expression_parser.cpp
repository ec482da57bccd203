#include "lagrangian_sim/symbolic/expression_parser.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
// The measuring reader: GiNaC's infix grammar (sums, products, right-associative powers, signs, calls, parentheses),
// recursing only through nesting, which it counts before it recurses. It builds nothing; of each part it knows only
// whether it is a constant and, if so, its size in decimal digits (an upper bound), which is what a power of numbers
// costs GiNaC to compute exactly.
class Measure
{
public:
  explicit Measure(const std::string& text) : text_(text) {}

  std::string violation()
  {
    try
    {
      sum(0);
      skipSpace();
      // Anything left over is a syntax error, for GiNaC's parser to name.
    }
    catch (const Refused& r)
    {
      return r.why;
    }
    catch (const NotFollowed&)
    {
    }
    return {};
  }

private:
  struct Refused
  {
    std::string why;
  };
  struct NotFollowed
  {
  };
  // What is known of a part: constant or not, its magnitude's decimal digits, and whether it is an integer.
  struct Part
  {
    bool constant = false;
    double digits = 0.0;
    std::optional<double> value;  // while it is representable
  };

  [[noreturn]] void refuse(const std::string& what) const
  {
    std::ostringstream msg;
    msg << what << " at character " << pos_ + 1;
    throw Refused{msg.str()};
  }
  void deeper(int depth) const
  {
    if (depth >= kMaxExpressionDepth)
    {
      std::ostringstream msg;
      msg << "nested more than " << kMaxExpressionDepth
          << " levels deep (parentheses, arguments, signs in a row and exponents count; the limit is "
          << kMaxExpressionDepth << ")";
      refuse(msg.str());
    }
  }
  void skipSpace()
  {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_])))
      ++pos_;
  }
  bool take(char c)
  {
    skipSpace();
    if (pos_ < text_.size() && text_[pos_] == c)
    {
      ++pos_;
      return true;
    }
    return false;
  }

  Part sum(int depth)
  {
    Part p = product(depth);
    while (true)
    {
      skipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '+' && text_[pos_] != '-'))
        return p;
      const bool minus = text_[pos_++] == '-';
      const Part q = product(depth);
      p = combine(
          p, q, [minus](double a, double b) { return minus ? a - b : a + b; }, std::max(p.digits, q.digits) + 1.0);
    }
  }
  Part product(int depth)
  {
    Part p = unary(depth);
    while (true)
    {
      skipSpace();
      if (pos_ >= text_.size() || (text_[pos_] != '*' && text_[pos_] != '/'))
        return p;
      const bool divide = text_[pos_++] == '/';
      const Part q = unary(depth);
      p = combine(
          p, q, [divide](double a, double b) { return divide ? a / b : a * b; }, p.digits + q.digits);
    }
  }
  template <class Op>
  static Part combine(const Part& a, const Part& b, Op op, double digits)
  {
    Part out;
    out.constant = a.constant && b.constant;
    out.digits = out.constant ? digits : 0.0;
    if (out.constant && a.value && b.value)
      out.value = op(*a.value, *b.value);
    return out;
  }
  Part unary(int depth)
  {
    skipSpace();
    if (pos_ < text_.size() && (text_[pos_] == '-' || text_[pos_] == '+'))
    {
      deeper(depth);
      const bool minus = text_[pos_++] == '-';
      Part p = unary(depth + 1);
      if (minus && p.value)
        p.value = -*p.value;
      return p;
    }
    return power(depth);
  }
  Part power(int depth)
  {
    Part base = primary(depth);
    skipSpace();
    if (pos_ >= text_.size() || text_[pos_] != '^')
      return base;
    const std::size_t at = pos_++;
    deeper(depth);
    const Part exponent = unary(depth + 1);
    if (!exponent.constant)
      return Part{};
    const std::size_t end = pos_;
    pos_ = at;
    // An exponent whose value is not representable is beyond every limit below.
    const double n = exponent.value ? *exponent.value : HUGE_VAL;
    if (std::abs(n) > kMaxIntegerExponent && (!exponent.value || n == std::floor(n)))
    {
      std::ostringstream msg;
      msg << "an integer power beyond " << kMaxIntegerExponent << " (the limit on |n| in a^n)";
      refuse(msg.str());
    }
    Part out;
    if (base.constant)
    {
      out.constant = true;
      out.digits = base.digits * std::abs(n);
      if (out.digits > kMaxConstantDigits)
      {
        std::ostringstream msg;
        msg << "a power of numbers with more than " << kMaxConstantDigits << " digits";
        refuse(msg.str());
      }
      if (base.value)
        out.value = std::pow(*base.value, n);
    }
    pos_ = end;
    return out;
  }
  Part primary(int depth)
  {
    skipSpace();
    if (pos_ >= text_.size())
      throw NotFollowed{};
    const char c = text_[pos_];
    if (c == '(')
    {
      deeper(depth);
      ++pos_;
      Part p = sum(depth + 1);
      if (!take(')'))
        throw NotFollowed{};
      return p;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.')
      return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_')
    {
      while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_'))
        ++pos_;
      if (take('('))
      {
        deeper(depth);
        if (!take(')'))
          do
            sum(depth + 1);
          while (take(','));
        if (!take(')'))
          throw NotFollowed{};
      }
      return Part{};  // a symbol or a function's value: not a number GiNaC computes exactly
    }
    throw NotFollowed{};
  }
  Part number()
  {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && (std::isdigit(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '.'))
      ++pos_;
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E'))
    {
      std::size_t e = pos_ + 1;
      if (e < text_.size() && (text_[e] == '+' || text_[e] == '-'))
        ++e;
      if (e < text_.size() && std::isdigit(static_cast<unsigned char>(text_[e])))
      {
        pos_ = e;
        while (pos_ < text_.size() && std::isdigit(static_cast<unsigned char>(text_[pos_])))
          ++pos_;
      }
    }
    const std::string token = text_.substr(start, pos_ - start);
    Part p;
    p.constant = true;
    const double v = std::strtod(token.c_str(), nullptr);
    // The digits of the integer part as written (a float's exponent included): what an exact power multiplies.
    p.digits = v != 0.0 && std::isfinite(v) ? std::abs(std::log10(std::abs(v))) + 1.0 : double(token.size());
    if (std::isfinite(v))
      p.value = v;
    return p;
  }

  const std::string& text_;
  std::size_t pos_ = 0;
};
}  // namespace

std::string expressionTextViolation(const std::string& text)
{
  if (text.size() > kMaxExpressionLength)
  {
    std::ostringstream msg;
    msg << "longer than " << kMaxExpressionLength << " characters (" << text.size() << ")";
    return msg.str();
  }
  return Measure(text).violation();
}

std::string expressionViolation(const GiNaC::ex& e)
{
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::power>(*it))
    {
      const GiNaC::ex n = it->op(1);
      if (GiNaC::is_a<GiNaC::numeric>(n) && GiNaC::ex_to<GiNaC::numeric>(n).is_integer() &&
          GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(n)) > kMaxIntegerExponent)
      {
        std::ostringstream msg;
        msg << "the power " << *it << " (as GiNaC combines it) has an integer exponent beyond " << kMaxIntegerExponent;
        return msg.str();
      }
    }
  return {};
}

std::string expressionExcerpt(const std::string& text)
{
  constexpr std::size_t kShown = 80;
  if (text.size() <= kShown)
    return text;
  return text.substr(0, kShown - 20) + "... (" + std::to_string(text.size()) + " characters)";
}

GiNaC::ex parseExpression(GiNaC::parser& reader, const std::string& text)
{
  if (const std::string why = expressionTextViolation(text); !why.empty())
    throw std::invalid_argument(why);
  GiNaC::ex e;
  try
  {
    e = reader(text);
  }
  catch (const std::exception& err)  // GiNaC's parse_error, or a division by zero while it evaluates (1/0)
  {
    throw std::invalid_argument(err.what());
  }
  if (const std::string why = expressionViolation(e); !why.empty())
    throw std::invalid_argument(why);
  return e;
}

}  // namespace lagrangian_sim
