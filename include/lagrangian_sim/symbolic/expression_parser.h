// Every expression a user writes (a system file's masses, positions, potential, forces, constraints; --gauge; --cost
// and --constraint) is read here. GiNaC's parser recurses on the depth of what it reads and evaluates exact numbers as
// it goes, so some texts would end the process or never return: sin(sin(...(x)...)) 20,000 deep overflows the stack,
// 2^1000000000 computes a number of 300 million digits, and expanding (x + y)^100000 exhausts the memory. So each
// text is first read by a small parser of our own that only measures (its own depth bounded), against limits far above
// any real system's; only then does GiNaC's parser build the expression, and the result is checked once more.
#pragma once

#include <cstddef>
#include <string>

#include <ginac/ginac.h>

namespace lagrangian_sim
{
/// Characters in one expression's text.
constexpr std::size_t kMaxExpressionLength = 20000;
/// Levels of nesting in one expression: parentheses, function arguments, signs in a row (- - x) and exponents.
constexpr int kMaxExpressionDepth = 100;
/// The largest |n| of an integer power n, as written and after GiNaC's own evaluation ((x^20)^10 is x^200).
constexpr long kMaxIntegerExponent = 100;
/// The largest constant a power of numbers may make, in decimal digits (10^1000).
constexpr double kMaxConstantDigits = 1000.0;

/// Why `text` is refused before GiNaC parses it (too long, nested too deep, too large an integer exponent or constant
/// power; with the limit and the character where it is exceeded, counted from 1), or empty. A text this reader cannot
/// follow is not refused here: GiNaC's parser then gives its own message.
std::string expressionTextViolation(const std::string& text);

/// Why a parsed expression is refused (an integer power beyond kMaxIntegerExponent, naming it), or empty.
std::string expressionViolation(const GiNaC::ex& e);

/// `text` as messages quote it: whole up to 80 characters, else its start and its length.
std::string expressionExcerpt(const std::string& text);

/// `text` parsed by `reader` once both checks pass. Throws std::invalid_argument with the reason: a limit, or the
/// parser's own message for a syntax error.
GiNaC::ex parseExpression(GiNaC::parser& reader, const std::string& text);

}  // namespace lagrangian_sim
