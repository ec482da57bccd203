// Expressions derived symbolically, compiled once into a straight-line ExpressionProgram that the core evaluates
// without GiNaC: the fast numeric path that a system given as data (not as C++) needs, since evaluating GiNaC's
// expression trees at run time costs microseconds where a node's step has nanoseconds.
#pragma once

#include <vector>

#include <ginac/ginac.h>

#include "lagrangian_sim/model/expression_program.h"

namespace lagrangian_sim
{
/// One program for all `outputs`, over `inputs` (registers 0 to inputs.size() - 1, in that order):
/// - every distinct subexpression is computed once, across all outputs (GiNaC's expressions compare structurally);
/// - sin(a) and cos(a) are one sine-cosine pair, whichever of the two appears;
/// - integer powers by repeated squaring (x^4 = (x^2)^2, sharing x^2), a product's negative powers as one division,
///   x^(1/2) as a square root, numeric coefficients and terms as one scale or offset;
/// - a difference where GiNaC keeps a negative coefficient (a - b, not a + (-1) b);
/// - with `fuse`, each product or scaled value that only one sum or difference reads folded into it
///   (ExpressionProgram::fuseProducts: the same outputs to the bit, fewer dispatches).
/// Throws std::invalid_argument naming what it cannot compile: a symbol that is not an input, a function other
/// than sin, cos, tan, exp, log and abs, a complex number.
ExpressionProgram compileExpressions(const std::vector<GiNaC::ex>& outputs, const std::vector<GiNaC::symbol>& inputs,
                                     bool fuse = true);

}  // namespace lagrangian_sim
