#include "lagrangian_sim/symbolic/model_compiler.h"

#include <sstream>
#include <stdexcept>

#include "lagrangian_sim/symbolic/expression_compiler.h"

namespace lagrangian_sim
{
using GiNaC::ex;

namespace
{
// Each output expanded, then compiled. GiNaC keeps a sum of products ((dp_j/dq_l) q_l', the chain rule's terms)
// grouped as its operands' order has them, which follows hash values that differ between processes, and the grouping
// decides the rounding; expanded, every output is a sum of monomials, the same in every process, so that the node
// and an offline run of the same system agree bit for bit.
ExpressionProgram compileExpanded(std::vector<ex> outputs, const std::vector<GiNaC::symbol>& inputs)
{
  for (ex& e : outputs)
    e = GiNaC::expand(e);
  return compileExpressions(outputs, inputs);
}

// Each constraint's physical force per unit multiplier from its gradient rows (k-th row: gradient[k n .. k n + n)):
// d_k . grad_k along its given direction (directions[k], n expressions, `at` applied), or |grad_k| (the unit normal)
// where it has none.
std::vector<ex> forceFactors(const std::vector<ex>& gradient, const std::vector<std::vector<ex>>& directions,
                             std::size_t count, std::size_t n, const GiNaC::exmap& at)
{
  std::vector<ex> factor(count);
  for (std::size_t k = 0; k < count; ++k)
  {
    const bool given = k < directions.size() && !directions[k].empty();
    ex along = 0;
    for (std::size_t j = 0; j < n; ++j)
      along += (given ? directions[k][j].subs(at) : gradient[k * n + j]) * gradient[k * n + j];
    factor[k] = given ? along : GiNaC::sqrt(along);
  }
  return factor;
}
}  // namespace

void compilePrograms(const SymbolicDerivation& d, const GiNaC::exmap& at, CompiledSystem& c)
{
  const std::size_t n = d.q.size();
  const auto value = [&](const ex& e) { return e.subs(at); };
  c.dimension = d.dimension;
  // z = (q, q', u): the derivatives' variables; every program reads (z, t).
  const GiNaC::symbol t = timeSymbol();
  std::vector<GiNaC::symbol> z;
  for (const auto* group : {&d.q, &d.qd, &d.inputs})
    z.insert(z.end(), group->begin(), group->end());
  std::vector<GiNaC::symbol> zt = z;
  zt.push_back(t);
  std::vector<ex> p(n), dl_dq(n), q_force(n);
  for (std::size_t j = 0; j < n; ++j)
  {
    p[j] = value(d.dL_dqd[j]);
    dl_dq[j] = value(d.dL_dq[j]);
    q_force[j] = value(d.generalized_forces[j]);
  }
  const ex lagrangian = value(d.lagrangian);
  // M = d2L/dq'2 and b = h - Q with h = (dp/dq) q' + dp/dt - dL/dq, from L itself: not from the printed equations,
  // which may be divided by a common mass.
  std::vector<ex> mass(n * n), b(n), dp_dt(n);
  for (std::size_t j = 0; j < n; ++j)
  {
    dp_dt[j] = p[j].diff(t);
    ex h = dp_dt[j] - dl_dq[j];
    for (std::size_t l = 0; l < n; ++l)
    {
      mass[j * n + l] = p[j].diff(d.qd[l]);
      h += p[j].diff(d.q[l]) * d.qd[l];
    }
    b[j] = h - q_force[j];
  }

  std::vector<ex> terms = mass;
  terms.insert(terms.end(), b.begin(), b.end());
  terms.insert(terms.end(), q_force.begin(), q_force.end());
  std::vector<ex> equations = terms;
  equations.push_back(lagrangian);
  c.equations = compileExpanded(equations, zt);
  // The Jacobi integral h = sum_j p_j q_j' - L, conserved whenever L has no explicit t. T is the particles' own
  // kinetic energy; when the file writes L (or part of it) itself, T is h - U, so that T + U is that conserved h
  // (the particles' T for L = T - U plus any term linear in q', a gauge's dG/dt or a magnetic one, which h does not
  // see).
  ex energy_function = -lagrangian;
  for (std::size_t j = 0; j < n; ++j)
    energy_function += p[j] * d.qd[j];
  terms.push_back(d.extra_lagrangian.is_zero() ? value(d.kinetic) : energy_function - value(d.potential));
  terms.push_back(value(d.potential));
  terms.push_back(lagrangian);
  terms.push_back(energy_function);
  c.terms = compileExpanded(terms, zt);

  std::vector<ex> terms_derivatives;
  for (std::size_t j = 0; j < n * n; ++j)
    for (std::size_t l = 0; l < n; ++l)
      terms_derivatives.push_back(mass[j].diff(d.q[l]));
  for (const std::vector<ex>* group : {&b, &q_force})
    for (const ex& e : *group)
      for (const auto& s : z)
        terms_derivatives.push_back(e.diff(s));
  for (const auto& s : z)
    terms_derivatives.push_back(lagrangian.diff(s));
  c.terms_derivatives = compileExpanded(terms_derivatives, zt);

  std::vector<ex> momentum = p;
  momentum.insert(momentum.end(), dl_dq.begin(), dl_dq.end());
  momentum.insert(momentum.end(), q_force.begin(), q_force.end());
  momentum.push_back(lagrangian);
  momentum.insert(momentum.end(), dp_dt.begin(), dp_dt.end());
  c.momentum = compileExpanded(momentum, zt);

  std::vector<ex> momentum_derivatives;
  for (const std::vector<ex>* group : {&p, &dl_dq, &q_force})
    for (const ex& e : *group)
    {
      for (const auto& s : d.q)
        momentum_derivatives.push_back(e.diff(s));
      for (const auto& s : d.qd)
        momentum_derivatives.push_back(e.diff(s));
    }
  c.momentum_derivatives = compileExpanded(momentum_derivatives, zt);

  std::vector<ex> kinematics;
  const auto dim = static_cast<std::size_t>(d.dimension);
  for (const auto& r : d.positions)
    for (std::size_t k = 0; k < dim; ++k)
      kinematics.push_back(value(r[k]));
  for (const auto& r : d.positions)
    for (std::size_t k = 0; k < dim; ++k)
      for (const auto& s : d.q)
        kinematics.push_back(value(r[k]).diff(s));
  for (const ex& angle : d.body_angles)
    kinematics.push_back(value(angle));
  for (const auto& rotation : d.body_rotations)
    for (const ex& e : rotation)
      kinematics.push_back(value(e));
  c.kinematics = compileExpanded(kinematics, zt);

  // The kept constraints: f, G = df/dq (m x n, row-major), (d2f/dq2)[q', q'] and the Hessians d2f_k/dq2.
  const std::size_t m = d.constraints.size();
  if (m > 0)
  {
    std::vector<ex> fk(m), jacobian, product(m, ex(0)), hessians;
    for (std::size_t k = 0; k < m; ++k)
    {
      fk[k] = value(d.constraints[k]);
      for (std::size_t j = 0; j < n; ++j)
        jacobian.push_back(fk[k].diff(d.q[j]));
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < n; ++i)
        {
          const ex h = fk[k].diff(d.q[j]).diff(d.q[i]);
          hessians.push_back(h);
          product[k] += h * d.qd[j] * d.qd[i];
        }
    }
    // Each constraint's physical force per unit multiplier, d_k . grad f_k (|grad f_k| along the unit normal).
    const std::vector<ex> force_factor = forceFactors(jacobian, d.constraint_force_directions, m, n, at);
    // What a DAE residual needs, apart from what only its Jacobian and the samples' forces need.
    std::vector<ex> constraints = fk;
    constraints.insert(constraints.end(), jacobian.begin(), jacobian.end());
    constraints.insert(constraints.end(), product.begin(), product.end());
    c.constraints = compileExpanded(constraints, zt);
    hessians.insert(hessians.end(), force_factor.begin(), force_factor.end());
    c.constraint_hessians = compileExpanded(hessians, zt);
  }

  // The velocity constraints c = A q' + a0: c, A = dc/dq', gamma = (dc/dq) q' + dc/dt, dc/dq, dA/dq, and each one's
  // physical force per unit multiplier, d_k . a_k (|a_k| along its unit normal where none is given).
  const std::size_t s = d.velocity_constraint_names.size();
  if (s > 0)
  {
    std::vector<ex> ck(s), coefficients, rate(s), c_dq, coefficient_derivatives;
    for (std::size_t k = 0; k < s; ++k)
    {
      ck[k] = value(d.velocityConstraint(k));
      rate[k] = ck[k].diff(t);
      for (std::size_t j = 0; j < n; ++j)
      {
        const ex a = value(d.velocity_constraint_coefficients[k][j]);
        coefficients.push_back(a);
        c_dq.push_back(ck[k].diff(d.q[j]));
        rate[k] += ck[k].diff(d.q[j]) * d.qd[j];
        for (std::size_t i = 0; i < n; ++i)
          coefficient_derivatives.push_back(a.diff(d.q[i]));
      }
    }
    const std::vector<ex> force_factor = forceFactors(coefficients, d.velocity_constraint_force_directions, s, n, at);
    std::vector<ex> outputs = ck;
    for (const std::vector<ex>* group : {&coefficients, &rate, &c_dq})
      outputs.insert(outputs.end(), group->begin(), group->end());
    c.velocity_constraints = compileExpanded(outputs, zt);
    coefficient_derivatives.insert(coefficient_derivatives.end(), force_factor.begin(), force_factor.end());
    c.velocity_constraint_derivatives = compileExpanded(coefficient_derivatives, zt);
  }

  compileUnilateralConstraints(d, at, c);
}

void compileUnilateralConstraints(const SymbolicDerivation& d, const GiNaC::exmap& at, CompiledSystem& c)
{
  const std::size_t n = d.q.size();
  const auto value = [&](const ex& e) { return e.subs(at); };
  std::vector<GiNaC::symbol> zt;
  for (const auto* group : {&d.q, &d.qd, &d.inputs})
    zt.insert(zt.end(), group->begin(), group->end());
  zt.push_back(timeSymbol());
  const std::size_t u = d.unilateral_names.size();
  if (u > 0)
  {
    std::vector<ex> fk(u), jacobian, product(u, ex(0)), restitution(u);
    for (std::size_t k = 0; k < u; ++k)
    {
      fk[k] = value(d.unilateral_constraints[k]);
      for (std::size_t j = 0; j < n; ++j)
      {
        const ex g = fk[k].diff(d.q[j]);
        jacobian.push_back(g);
        for (std::size_t i = 0; i < n; ++i)
          product[k] += g.diff(d.q[i]) * d.qd[j] * d.qd[i];
      }
      restitution[k] = GiNaC::evalf(value(d.restitutions[k]));
      if (!GiNaC::is_a<GiNaC::numeric>(restitution[k]) || !(GiNaC::ex_to<GiNaC::numeric>(restitution[k]) >= 0) ||
          !(GiNaC::ex_to<GiNaC::numeric>(restitution[k]) <= 1))
      {
        std::ostringstream msg;
        msg << "one-sided constraint '" << d.unilateral_names[k] << "': the restitution ";
        if (GiNaC::is_a<GiNaC::numeric>(d.restitutions[k]))
          msg << restitution[k] << " is";
        else
          msg << d.restitutions[k] << " is " << restitution[k] << " at the parameters' values,";
        msg << " not a number from 0 to 1";
        throw std::invalid_argument(msg.str());
      }
    }
    std::vector<ex> force_factor = forceFactors(jacobian, d.unilateral_force_directions, u, n, at);
    std::vector<ex> outputs = fk;
    for (const std::vector<ex>* group : {&jacobian, &product, &restitution, &force_factor})
      outputs.insert(outputs.end(), group->begin(), group->end());
    c.unilateral_constraints = compileExpanded(outputs, zt);
  }
}

std::shared_ptr<const Model> makeModel(const std::string& name, ParameterSource& source)
{
  return withSystem(
      name,
      [&](auto tag) -> std::shared_ptr<const Model>
      {
        using Tag = decltype(tag);
        return compileBuiltIn<Tag::template Type>(readSystem<typename Tag::template Type<double>>(source));
      });
}

Formulations makeFormulations(const std::string& name, ParameterSource& source)
{
  return withSystem(name,
                    [&](auto tag) -> Formulations
                    {
                      using Tag = decltype(tag);
                      using System = typename Tag::template Type<double>;
                      const System system = readSystem<System>(source);
                      typename Tag::template Constrained<double> constrained;
                      static_cast<System&>(constrained) = system;  // the same parameters and options
                      return {compileBuiltIn<Tag::template Type>(system),
                              compileBuiltIn<Tag::template Constrained>(constrained), builtInPresentation(system)};
                    });
}

}  // namespace lagrangian_sim
