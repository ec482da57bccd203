#include "lagrangian_sim/symbolic/symbolic_derivation.h"

#include "lagrangian_sim/symbolic/expression_parser.h"
#include "lagrangian_sim/built_in_systems/registry.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>

#include <Eigen/Dense>

namespace lagrangian_sim
{
using GiNaC::ex;

namespace detail
{
namespace
{
const char* const kGreek[] = {"alpha", "beta",  "gamma",  "delta", "epsilon", "zeta",  "eta", "theta",
                              "iota",  "kappa", "lambda", "mu",    "nu",      "xi",    "rho", "sigma",
                              "tau",   "phi",   "chi",    "psi",   "omega",   "varphi"};

std::string latexBase(const std::string& name)
{
  for (const char* g : kGreek)
    if (name == g)
      return std::string("\\") + g;
  const auto underscore = name.find('_');
  if (underscore == std::string::npos)
    return name;
  return latexBase(name.substr(0, underscore)) + "_{" + name.substr(underscore + 1) + "}";
}

bool endsWith(const std::string& s, const std::string& tail)
{
  return s.size() > tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}
}  // namespace

GiNaC::symbol makeSymbol(const std::string& name)
{
  // GiNaC symbols are equal by identity, not by name: one symbol per name (the factory GiNaC's manual recommends)
  // makes expressions from different derivations, and from the parser, comparable.
  static std::mutex mutex;
  static std::map<std::string, GiNaC::symbol> symbols;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto it = symbols.find(name);
  if (it != symbols.end())
    return it->second;
  std::string tex;
  if (endsWith(name, "_ddot"))
    tex = "\\ddot{" + latexBase(name.substr(0, name.size() - 5)) + "}";
  else if (endsWith(name, "_dot"))
    tex = "\\dot{" + latexBase(name.substr(0, name.size() - 4)) + "}";
  else
    tex = latexBase(name);
  return symbols.emplace(name, GiNaC::symbol(name, tex)).first->second;
}
}  // namespace detail

namespace
{
// The size of e's tree: its nodes, counted the same whatever order GiNaC keeps the operands in (a printed length is
// not: "a-b" and "-b+a" differ), so that simplifyTrig chooses the same form in every process.
size_t complexity(const ex& e)
{
  size_t nodes = 0;
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    ++nodes;
  return nodes;
}

// The rational a user meant by a decimal: 0.2 -> 1/5, 9.81 -> 981/100 (continued fractions, to 1e-12 relative and
// denominators up to 1e9); a float only when no such rational exists.
GiNaC::numeric rational(double v)
{
  if (!std::isfinite(v))
    throw std::invalid_argument("parameter value " + std::to_string(v) + " is not finite");
  long long p0 = 0, p1 = 1, q0 = 1, q1 = 0;  // convergents p_{n-2}/q_{n-2}, p_{n-1}/q_{n-1}
  double x = std::abs(v);
  for (int i = 0; i < 40; ++i)
  {
    const double a = std::floor(x);
    if (a > 1e15)
      break;
    const long long ai = static_cast<long long>(a);
    const long long p = ai * p1 + p0, q = ai * q1 + q0;
    if (q > 1000000000LL)
      break;
    p0 = p1;
    p1 = p;
    q0 = q1;
    q1 = q;
    if (std::abs(static_cast<double>(p) / static_cast<double>(q) - std::abs(v)) <= 1e-12 * std::abs(v) || x == a)
      return GiNaC::numeric(v < 0 ? -p : p, q);
    x = 1.0 / (x - a);
  }
  return GiNaC::numeric(v);
}

}  // namespace

double realValueAt(const ex& e, const GiNaC::exmap& point)
{
  try
  {
    const ex v = GiNaC::evalf(e.subs(point));
    if (GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_real())
      return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  }
  catch (const std::exception&)
  {
  }
  return std::numeric_limits<double>::quiet_NaN();
}

GiNaC::numeric exactValue(double v)
{
  if (!std::isfinite(v))
    throw std::invalid_argument("the value " + std::to_string(v) + " is not finite");
  if (v == 0.0)
    return 0;
  int exponent = 0;
  const double fraction = std::frexp(v, &exponent);  // v = fraction 2^exponent, 0.5 <= |fraction| < 1
  const auto mantissa = static_cast<long long>(std::ldexp(fraction, 53));
  return GiNaC::numeric(mantissa) * GiNaC::numeric(2).power(exponent - 53);
}

ex exactNumbers(const ex& e)
{
  if (GiNaC::is_a<GiNaC::numeric>(e))
  {
    const GiNaC::numeric& n = GiNaC::ex_to<GiNaC::numeric>(e);
    return n.is_rational() || !n.is_real() ? e : ex(exactValue(n.to_double()));
  }
  if (e.nops() == 0)
    return e;
  return e.map(exactNumbers);
}

namespace
{
ex mapAll(const ex& e, const GiNaC::exmap& values)
{
  return values.empty() ? e : simplifyTrig(e.subs(values));
}

// "c*q_ddot" terms first, in coordinate order, then the rest: the order a person writes M q'' + h.
template <class Print>
std::string ordered(const ex& e, const std::vector<GiNaC::symbol>& qdd, Print print, const char* times)
{
  ex rest = GiNaC::expand(e);
  std::vector<std::string> terms;
  for (const auto& a : qdd)
  {
    const ex raw = rest.coeff(a, 1);
    ex c = raw;
    try
    {
      c = GiNaC::factor(raw);  // (m_Q + m_p), not m_Q + m_p spread over two terms
    }
    catch (const std::exception&)
    {
      c = raw;
    }
    if (c.is_zero())
      continue;
    rest = GiNaC::expand(rest - c * a);
    std::string cs = print(c);
    if (c.is_equal(1))
      cs.clear();
    else if (c.is_equal(-1))
      cs = "-";
    else
    {
      if (GiNaC::is_a<GiNaC::add>(c))
        cs = "(" + cs + ")";
      cs += times;
    }
    terms.push_back(cs + print(a));
  }
  rest = simplifyTrig(rest);
  if (!rest.is_zero() || terms.empty())
    terms.push_back(print(rest));
  std::string out;
  for (const auto& t : terms)
  {
    if (out.empty())
      out = t;
    else if (!t.empty() && t[0] == '-')
      out += " - " + t.substr(t.find_first_not_of(' ', 1));
    else
      out += " + " + t;
  }
  return out;
}
}  // namespace

ex simplifyTrig(const ex& e)
{
  using GiNaC::wild;
  const ex a = GiNaC::expand(e);
  // sin^2 + cos^2 = 1, applied in whichever direction shortens the expression (algebraic: also inside sin^4), to
  // every argument at once. A wildcard pattern would replace one argument's square in a product of two (sin(a)^2
  // sin(b)^2), the one GiNaC's operand order puts first; that order follows hash values that differ from process to
  // process, and so would the equations' form and their rounding.
  GiNaC::exset arguments;
  (void)a.find(GiNaC::sin(wild()), arguments);
  (void)a.find(GiNaC::cos(wild()), arguments);
  GiNaC::exmap to_cos, to_sin;
  for (const ex& f : arguments)
  {
    const ex x = f.op(0);
    to_cos[GiNaC::pow(GiNaC::sin(x), 2)] = 1 - GiNaC::pow(GiNaC::cos(x), 2);
    to_sin[GiNaC::pow(GiNaC::cos(x), 2)] = 1 - GiNaC::pow(GiNaC::sin(x), 2);
  }
  const ex b = GiNaC::expand(a.subs(to_cos, GiNaC::subs_options::algebraic));
  const ex c = GiNaC::expand(a.subs(to_sin, GiNaC::subs_options::algebraic));
  ex best = a;
  for (const ex& x : {b, c})
    if (complexity(x) < complexity(best))
      best = x;
  return best;
}

std::string toText(const ex& e)
{
  std::ostringstream s;
  s << GiNaC::dflt << e;
  return s.str();
}

std::string toLatex(const ex& e)
{
  std::ostringstream s;
  s << GiNaC::latex << e << GiNaC::dflt;
  std::string t = s.str();
  // \cos(\theta)^{2} -> \cos^{2}\theta and \cos(\theta) -> \cos\theta, for a single-symbol argument.
  static const std::regex power(R"(\\(sin|cos|tan)\((\\?[A-Za-z]+(?:_\{[^}]*\})?)\)\^\{([^}]*)\})");
  static const std::regex plain(R"(\\(sin|cos|tan)\((\\?[A-Za-z]+(?:_\{[^}]*\})?)\))");
  t = std::regex_replace(t, power, "\\$1^{$3}$2");
  t = std::regex_replace(t, plain, "\\$1$2");
  // Leave one space between factors (GiNaC writes two after \frac{}{}).
  static const std::regex spaces("  +");
  t = std::regex_replace(t, spaces, " ");
  while (!t.empty() && t.front() == ' ')
    t.erase(t.begin());
  return t;
}

GiNaC::symtab SymbolicDerivation::symbols() const
{
  GiNaC::symtab t;
  for (const auto* group : {&q, &qd, &qdd, &parameters, &inputs, &multipliers, &velocity_multipliers})
    for (const auto& s : *group)
      t[s.get_name()] = s;
  return t;
}

std::vector<std::vector<ex>> SymbolicDerivation::massMatrix() const
{
  const int n = coordinateCount();
  std::vector<std::vector<ex>> m(n, std::vector<ex>(n));
  for (int j = 0; j < n; ++j)
  {
    const ex e = GiNaC::expand(lhs[j] - rhs[j]);
    for (int k = 0; k < n; ++k)
      m[j][k] = e.coeff(qdd[k], 1);
  }
  return m;
}

std::vector<ex> SymbolicDerivation::equationsOfMotion() const
{
  std::vector<ex> outputs;
  for (const auto& row : massMatrix())
    outputs.insert(outputs.end(), row.begin(), row.end());
  const std::vector<ex> b = remainder();
  outputs.insert(outputs.end(), b.begin(), b.end());
  return outputs;
}

std::vector<ex> SymbolicDerivation::remainder() const
{
  std::vector<ex> b;
  for (int j = 0; j < coordinateCount(); ++j)
  {
    ex e = GiNaC::expand(lhs[j] - rhs[j]);
    for (const auto& a : qdd)
      e = GiNaC::expand(e - e.coeff(a, 1) * a);
    b.push_back(e);
  }
  return b;
}

void completeDerivation(SymbolicDerivation& d, const std::vector<ex>& masses,
                        const std::vector<std::array<ex, 3>>& forces, const SymbolicOptions& options,
                        const std::vector<ex>& direct)
{
  const size_t n = d.q.size();
  const GiNaC::symbol t = timeSymbol();
  d.masses = masses;

  // Numeric values for parameters, by symbol or by parameter name.
  GiNaC::exmap values;
  for (const auto& [name, value] : options.values)
  {
    bool found = false;
    for (size_t i = 0; i < d.parameters.size(); ++i)
      if (d.parameters[i].get_name() == name || d.parameter_names[i] == name)
      {
        values[d.parameters[i]] = rational(value);
        found = true;
      }
    if (!found)
      throw std::invalid_argument(d.system + " has no parameter '" + name + "'");
  }

  // The gauge function G(q): parsed over the coordinates only, so that a typo is an error, not a new symbol.
  ex gauge = 0;
  if (!options.gauge.empty())
  {
    GiNaC::symtab coordinates;
    for (const auto& s : d.q)
      coordinates[s.get_name()] = s;
    for (const auto& s : d.parameters)
      coordinates[s.get_name()] = s;
    try
    {
      GiNaC::parser reader(coordinates, true);
      gauge = parseExpression(reader, options.gauge);
    }
    catch (const std::invalid_argument& e)
    {
      throw std::invalid_argument("gauge 'G(q) = " + expressionExcerpt(options.gauge) +
                                  "': not an expression in the coordinates and parameters (" + e.what() + ")");
    }
  }

  // Velocities r_i' = sum_j dr_i/dq_j q_j' + dr_i/dt and T = sum_i m_i |r_i'|^2 / 2.
  ex kinetic = 0;
  for (size_t i = 0; i < d.positions.size(); ++i)
  {
    std::array<ex, 3> v;
    for (int c = 0; c < 3; ++c)
    {
      ex s = d.positions[i][c].diff(t);
      for (size_t j = 0; j < n; ++j)
        s += d.positions[i][c].diff(d.q[j]) * d.qd[j];
      v[c] = simplifyTrig(s);
    }
    d.velocities.push_back(v);
    kinetic += masses[i] * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / 2;
  }
  // A rigid body's turning: I_b phi_b'^2 / 2 about its centre of mass (its translation is the point above).
  for (size_t b = 0; b < d.body_angles.size(); ++b)
  {
    ex rate = d.body_angles[b].diff(t);
    for (size_t j = 0; j < n; ++j)
      rate += d.body_angles[b].diff(d.q[j]) * d.qd[j];
    kinetic += d.body_inertias[b] * rate * rate / 2;
  }
  // A body in space: Omega_b^T I_b Omega_b / 2, Omega_b its angular velocity in body axes; or, for a rotation matrix,
  // tr(R' J R'^T) / 2 with J = tr(I) / 2 - I.
  for (size_t b = 0; b < d.body_rotations.size(); ++b)
  {
    const auto& inertia = d.body_inertia_tensors[b];
    if (b < d.body_rotation_matrices.size() && d.body_rotation_matrices[b])
    {
      std::array<ex, 9> rate, second_moment;
      for (int k = 0; k < 9; ++k)
      {
        rate[k] = timeDerivative(d.body_rotations[b][k], d);
        second_moment[k] = (k % 4 == 0 ? (inertia[0] + inertia[4] + inertia[8]) / 2 : ex(0)) - inertia[k];
      }
      for (int r = 0; r < 3; ++r)
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            kinetic += rate[3 * r + i] * second_moment[3 * i + j] * rate[3 * r + j] / 2;
      continue;
    }
    const auto& w = d.body_angular_velocities[b];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        kinetic += w[r] * inertia[3 * r + c] * w[c] / 2;
  }
  d.kinetic = simplifyTrig(kinetic);
  d.potential = simplifyTrig(d.potential);
  ex gauge_rate = 0;
  for (size_t j = 0; j < n; ++j)
    gauge_rate += gauge.diff(d.q[j]) * d.qd[j];
  d.gauge_term = simplifyTrig(gauge_rate);
  d.lagrangian = simplifyTrig(d.kinetic - d.potential + d.gauge_term + d.extra_lagrangian);

  // Masses, for the one simplification the notes make: dividing a homogeneous equation by a common mass factor.
  std::vector<GiNaC::symbol> mass_symbols;
  for (size_t i = 0; i < d.parameters.size(); ++i)
    if (d.parameter_units[i] == "kg")
      mass_symbols.push_back(d.parameters[i]);

  for (size_t j = 0; j < n; ++j)
  {
    const ex p = simplifyTrig(d.lagrangian.diff(d.qd[j]));
    ex rate = p.diff(t);
    for (size_t k = 0; k < n; ++k)
      rate += p.diff(d.q[k]) * d.qd[k] + p.diff(d.qd[k]) * d.qdd[k];
    d.dL_dqd.push_back(p);
    d.dL_dq.push_back(simplifyTrig(d.lagrangian.diff(d.q[j])));
    d.ddt_dL_dqd.push_back(simplifyTrig(rate));

    ex q = j < direct.size() ? direct[j] : ex(0);
    for (size_t i = 0; i < forces.size(); ++i)
      for (int c = 0; c < 3; ++c)
        q += forces[i][c] * d.positions[i][c].diff(d.q[j]);
    d.generalized_forces.push_back(simplifyTrig(q));

    ex lhs = simplifyTrig(d.ddt_dL_dqd[j] - d.dL_dq[j]);
    ex constraint_force = 0;  // sum_k lambda_k df_k/dq_j
    for (size_t k = 0; k < d.constraints.size(); ++k)
      constraint_force += d.multipliers[k] * d.constraints[k].diff(d.q[j]);
    for (size_t k = 0; k < d.velocity_constraint_names.size(); ++k)  // nu_k a_kj (Lagrange-d'Alembert)
      constraint_force += d.velocity_multipliers[k] * d.velocity_constraint_coefficients[k][j];
    // Not expanded: lambda_rod (x_P - x_Q) / sqrt((x_P - x_Q)^2 + (y_P - y_Q)^2) reads as the rod's direction.
    ex factor = 1;
    if (d.generalized_forces[j].is_zero() && constraint_force.is_zero())
    {
      for (const auto& m : mass_symbols)
        factor *= GiNaC::pow(m, lhs.ldegree(m));
      lhs = simplifyTrig(lhs / factor);
    }
    d.divided_by.push_back(factor);
    d.lhs.push_back(lhs);
    d.rhs.push_back(d.generalized_forces[j] + constraint_force);
  }

  // Numeric parameter values, substituted last so that the printed structure is the notes'.
  for (auto& r : d.positions)
    for (auto& c : r)
      c = mapAll(c, values);
  for (auto& v : d.velocities)
    for (auto& c : v)
      c = mapAll(c, values);
  for (ex* e : {&d.kinetic, &d.potential, &d.gauge_term, &d.lagrangian})
    *e = mapAll(*e, values);
  for (auto* group : {&d.dL_dqd, &d.dL_dq, &d.ddt_dL_dqd, &d.generalized_forces, &d.lhs, &d.rhs, &d.divided_by,
                      &d.constraints, &d.body_angles, &d.body_inertias, &d.velocity_constraint_terms})
    for (auto& e : *group)
      e = mapAll(e, values);
  for (auto& a : d.velocity_constraint_coefficients)
    for (auto& e : a)
      e = mapAll(e, values);
  for (auto* group : {&d.body_rotations, &d.body_inertia_tensors})
    for (auto& m : *group)
      for (auto& e : m)
        e = mapAll(e, values);
  for (auto& w : d.body_angular_velocities)
    for (auto& e : w)
      e = mapAll(e, values);
}

std::array<ex, 9> elementaryRotation(int axis, const ex& angle)
{
  const ex c = GiNaC::cos(angle), s = GiNaC::sin(angle);
  switch (axis)
  {
    case 0:
      return {1, 0, 0, 0, c, -s, 0, s, c};
    case 1:
      return {c, 0, s, 0, 1, 0, -s, 0, c};
    default:
      return {c, -s, 0, s, c, 0, 0, 0, 1};
  }
}

std::array<ex, 9> rotationProduct(const std::array<ex, 9>& a, const std::array<ex, 9>& b)
{
  std::array<ex, 9> out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 * r + c] = a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c];
  return out;
}

ex timeDerivative(const ex& e, const SymbolicDerivation& d)
{
  ex rate = e.diff(timeSymbol());
  for (size_t j = 0; j < d.q.size(); ++j)
    rate += e.diff(d.q[j]) * d.qd[j];
  return rate;
}

std::array<ex, 3> sequenceAngularVelocity(const std::vector<std::pair<int, ex>>& sequence, const SymbolicDerivation& d)
{
  std::array<ex, 3> omega{ex(0), ex(0), ex(0)};
  std::array<ex, 9> after = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // R_i+1 ... R_k, built from the last rotation back
  for (auto it = sequence.rbegin(); it != sequence.rend(); ++it)
  {
    const ex rate = timeDerivative(it->second, d);
    // (R_i+1 ... R_k)^T e_axis: row `axis` of the product, read as a column.
    for (int c = 0; c < 3; ++c)
      omega[c] += after[3 * it->first + c] * rate;
    after = rotationProduct(elementaryRotation(it->first, it->second), after);
  }
  for (ex& w : omega)
    w = simplifyTrig(w);
  return omega;
}

std::array<ex, 3> matrixAngularVelocity(const std::array<ex, 9>& rotation, const SymbolicDerivation& d)
{
  std::array<ex, 9> rate;
  for (int k = 0; k < 9; ++k)
    rate[k] = timeDerivative(rotation[k], d);
  // W = R^T R', and Omega = (W_zy - W_yz, W_xz - W_zx, W_yx - W_xy) / 2.
  const auto w = [&](int r, int c)
  { return rotation[r] * rate[c] + rotation[3 + r] * rate[3 + c] + rotation[6 + r] * rate[6 + c]; };
  return {simplifyTrig((w(2, 1) - w(1, 2)) / 2), simplifyTrig((w(0, 2) - w(2, 0)) / 2),
          simplifyTrig((w(1, 0) - w(0, 1)) / 2)};
}

void addSpatialBodyLoad(const SymbolicDerivation& d, std::size_t body, const std::array<ex, 3>& force,
                        const std::array<ex, 3>& point, const std::array<ex, 3>& torque,
                        const std::array<ex, 3>& body_torque, std::vector<ex>& direct)
{
  const std::array<ex, 3>& centre = d.positions.at(d.particle_names.size() + body);
  const std::array<ex, 9>& rotation = d.body_rotations.at(body);
  const std::array<ex, 3>& omega_body = d.body_angular_velocities.at(body);
  std::array<ex, 3> at, omega;
  for (int r = 0; r < 3; ++r)
  {
    at[r] = centre[r] + rotation[3 * r] * point[0] + rotation[3 * r + 1] * point[1] + rotation[3 * r + 2] * point[2];
    omega[r] =
        rotation[3 * r] * omega_body[0] + rotation[3 * r + 1] * omega_body[1] + rotation[3 * r + 2] * omega_body[2];
  }
  for (std::size_t j = 0; j < d.q.size(); ++j)
  {
    ex q = 0;
    for (int r = 0; r < 3; ++r)
      q += force[r] * at[r].diff(d.q[j]) + torque[r] * omega[r].diff(d.qd[j]) +
           body_torque[r] * omega_body[r].diff(d.qd[j]);
    direct.at(j) += q;
  }
}

namespace
{

// Whether the 1-forms w_k = sum_j a_kj dq_j + a0_k dt (the rows of `forms`, over (q, t)) with exterior derivatives
// dw_k (`derivatives[k]`, (i, j) = d_i w_kj - d_j w_ki) satisfy Frobenius' condition at a point: dw_k vanishes on
// every pair of directions all the forms annihilate. Then their distribution is integrable there.
bool frobeniusHolds(const Eigen::MatrixXd& forms, const std::vector<Eigen::MatrixXd>& derivatives)
{
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(forms, Eigen::ComputeFullV);
  const Eigen::VectorXd sv = svd.singularValues();
  const Eigen::Index rank = (sv.array() > 1e-12 * std::max(1.0, sv.maxCoeff())).count();
  const Eigen::MatrixXd kernel = svd.matrixV().rightCols(forms.cols() - rank);
  for (const Eigen::MatrixXd& w : derivatives)
    if (!((kernel.transpose() * w * kernel).cwiseAbs().maxCoeff() <=
          1e-9 * std::max(1.0, w.cwiseAbs().maxCoeff()) * std::max(1.0, forms.cwiseAbs().maxCoeff())))
      return false;
  return true;
}

}  // namespace

void checkVelocityConstraints(const SymbolicDerivation& d, const GiNaC::exmap& at,
                              const std::vector<double>& initial_position, const std::vector<double>& initial_velocity,
                              const std::vector<std::array<double, 2>>& domains,
                              const std::function<void(std::size_t, const std::string&)>& fail)
{
  const std::size_t n = d.q.size(), s = d.velocity_constraint_names.size();
  const GiNaC::symbol t = timeSymbol();
  std::vector<GiNaC::symbol> variables = d.q;
  variables.push_back(t);
  // w_kj (j = n: a0_k) and their derivatives along every variable.
  std::vector<std::vector<ex>> forms(s);
  for (std::size_t k = 0; k < s; ++k)
  {
    forms[k] = d.velocity_constraint_coefficients[k];
    forms[k].push_back(d.velocity_constraint_terms[k]);
  }
  std::vector<std::vector<std::vector<ex>>> derivative(s, std::vector<std::vector<ex>>(n + 1));
  for (std::size_t k = 0; k < s; ++k)
    for (std::size_t i = 0; i <= n; ++i)
      for (std::size_t j = 0; j <= n; ++j)
        derivative[k][i].push_back(forms[k][j].diff(variables[i]) - forms[k][i].diff(variables[j]));
  // The holonomic constraints the system keeps, as their exact forms df_i (d(df_i) = 0): the velocity constraints are
  // judged on the level sets of f, where the motion is. One integrable there (theta' - y x' = 0 beside y = 0) is as
  // holonomic as one integrable everywhere.
  const std::size_t m = d.constraints.size();
  std::vector<std::vector<ex>> exact(m);
  for (std::size_t i = 0; i < m; ++i)
    for (const GiNaC::symbol& v : variables)
      exact[i].push_back(d.constraints[i].diff(v));
  const auto exactAt = [&](const GiNaC::exmap& point)
  {
    Eigen::MatrixXd g(m, n + 1);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j <= n; ++j)
        g(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = realValueAt(exact[i][j], point);
    return g;
  };
  const auto stacked = [](const Eigen::MatrixXd& top, const Eigen::MatrixXd& bottom)
  {
    Eigen::MatrixXd out(top.rows() + bottom.rows(), bottom.cols());
    out << top, bottom;
    return out;
  };
  std::vector<bool> single(s, true);
  bool set = true;
  int points = 0;
  for (int p = 0; p < 6; ++p)
  {
    GiNaC::exmap point = at;
    bool inside = true;
    for (std::size_t j = 0; j < n; ++j)
    {
      const double q0 = initial_position[j];
      const double q =
          p == 0 ? q0 : q0 + 0.2 * std::sin(1.3 * p + 0.7 * static_cast<double>(j) + 0.4) * (1.0 + std::abs(q0));
      inside = inside && q >= domains[j][0] && q <= domains[j][1];
      point[d.q[j]] = q;
    }
    point[t] = 0.37 * p;
    if (!inside)
      continue;
    Eigen::MatrixXd w(s, n + 1);
    std::vector<Eigen::MatrixXd> dw(s, Eigen::MatrixXd(n + 1, n + 1));
    const Eigen::MatrixXd g = exactAt(point);
    bool finite = g.allFinite();
    for (std::size_t k = 0; k < s; ++k)
      for (std::size_t i = 0; i <= n; ++i)
      {
        w(k, i) = realValueAt(forms[k][i], point);
        for (std::size_t j = 0; j <= n; ++j)
          dw[k](i, j) = realValueAt(derivative[k][i][j], point);
        finite = finite && std::isfinite(w(k, i)) && dw[k].row(i).allFinite();
      }
    if (!finite)
      continue;
    ++points;
    for (std::size_t k = 0; k < s; ++k)
      single[k] = single[k] && frobeniusHolds(stacked(g, w.row(k)), {dw[k]});
    set = set && frobeniusHolds(stacked(g, w), dw);
  }
  const std::string disguise =
      " (Frobenius' condition holds: up to a factor it is df/dt = 0 for some f(q, t), which fixes f(q, t) = f(q0, 0) "
      "and so removes a coordinate, not only a velocity): a holonomic constraint in disguise, not counted in K_S; "
      "write it under constraints as f(q) = 0, or choose coordinates that eliminate it";
  for (std::size_t k = 0; k < s && points > 0; ++k)
    if (single[k])
      fail(k, "velocity constraint '" + d.velocity_constraint_names[k] + "' is integrable" + disguise);
  if (set && points > 0)
    fail(s, "the velocity constraints together are integrable" + disguise);
  Eigen::MatrixXd a(s, n);
  for (std::size_t k = 0; k < s; ++k)
  {
    const std::string& name = d.velocity_constraint_names[k];
    double value = 0.0, scale = 0.0;
    for (std::size_t j = 0; j <= n; ++j)
    {
      const double w = realValueAt(forms[k][j], at);
      if (!std::isfinite(w))
        fail(k, "velocity constraint '" + name + "' is not defined at the initial state (" +
                    (j < n ? "its coefficient of " + d.qd[j].get_name() : std::string("its term")) + ")");
      const double rate = j < n ? initial_velocity[j] : 1.0;
      value += w * rate;
      scale += std::abs(w * rate);
      if (j < n)
        a(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = w;
    }
    if (!(std::abs(value) <= kInitialStateTolerance * std::max(1.0, scale)))
    {
      std::ostringstream msg;
      msg << "the initial velocity breaks the velocity constraint '" << name << "': A q' + a0 = " << value
          << " (a system with velocity constraints starts moving as they allow)";
      fail(k, msg.str());
    }
  }
  // Independent of each other and of the holonomic constraints' gradients G: [G; A] of full rank.
  const Eigen::MatrixXd all = stacked(exactAt(at).leftCols(n), a);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(all);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv.minCoeff() > 1e-12 * sv.maxCoeff()))
    fail(s, "the velocity constraints' coefficients are dependent at the initial state (" +
                std::string(m > 0 ? "[G; A], with the holonomic constraints' gradients G," : "A") + " has rank " +
                std::to_string((sv.array() > 1e-12 * sv.maxCoeff()).count()) + " of " + std::to_string(m + s) +
                "): their multipliers would not be determined");
}

void addBodyLoad(const SymbolicDerivation& d, std::size_t body, const std::array<ex, 2>& force,
                 const std::array<ex, 2>& point, const ex& torque, std::vector<ex>& direct)
{
  const std::array<ex, 3>& centre = d.positions.at(d.particle_names.size() + body);
  const ex& phi = d.body_angles.at(body);
  // r_P = r_c + R(phi) p.
  const ex x = centre[0] + GiNaC::cos(phi) * point[0] - GiNaC::sin(phi) * point[1];
  const ex y = centre[1] + GiNaC::sin(phi) * point[0] + GiNaC::cos(phi) * point[1];
  for (std::size_t j = 0; j < d.q.size(); ++j)
    direct.at(j) += force[0] * x.diff(d.q[j]) + force[1] * y.diff(d.q[j]) + torque * phi.diff(d.q[j]);
}

GiNaC::ex SymbolicDerivation::velocityConstraint(std::size_t k) const
{
  ex c = velocity_constraint_terms.at(k);
  for (std::size_t j = 0; j < qd.size(); ++j)
    c += velocity_constraint_coefficients.at(k)[j] * qd[j];
  return c;
}

std::string SymbolicDerivation::pointName(std::size_t i) const
{
  return i < particle_names.size() ? particle_names[i] : body_names.at(i - particle_names.size());
}

namespace
{
// 1234567 -> "1,234,567".
std::string grouped(std::size_t v)
{
  std::string s = std::to_string(v);
  for (int i = static_cast<int>(s.size()) - 3; i > 0; i -= 3)
    s.insert(static_cast<std::size_t>(i), ",");
  return s;
}

// What stands for an expression of `characters` characters printed, past `limit`.
std::string notPrinted(const ex& e, std::size_t characters, std::size_t limit, bool latex)
{
  const std::size_t terms = GiNaC::is_a<GiNaC::add>(e) ? e.nops() : 1;
  const std::string s = "[" + grouped(terms) + (terms == 1 ? " term, " : " terms, ") + grouped(characters) +
                        " characters: past the " + grouped(limit) + " printed]";
  return latex ? "\\text{" + s + "}" : s;
}

// T as the sum it is made of, over the points' velocities and the bodies' turning: 1/2*m*|v_bob|^2 + ...
std::string kineticSum(const SymbolicDerivation& d, bool latex)
{
  std::string s;
  const auto term = [&](const std::string& t) { s += (s.empty() ? "" : " + ") + t; };
  const auto name = [&](const std::string& base, const std::string& of)
  { return latex ? base + "_{\\mathrm{" + of + "}}" : base + "_" + of; };
  const auto half = latex ? std::string("\\frac{1}{2} ") : std::string("1/2*");
  const auto number = [&](const ex& e) { return latex ? toLatex(e) : toText(e); };
  for (std::size_t i = 0; i < d.masses.size(); ++i)
    term(half + number(d.masses[i]) +
         (latex ? " |" + name("\\vec{v}", d.pointName(i)) + "|^{2}" : "*|" + name("v", d.pointName(i)) + "|^2"));
  for (std::size_t b = 0; b < d.body_angles.size(); ++b)
    term(half + number(d.body_inertias[b]) +
         (latex ? " " + name("\\dot{\\varphi}", d.body_names[b]) + "^{2}"
                : "*" + name("phi", d.body_names[b]) + "_dot^2"));
  for (std::size_t b = 0; b < d.body_rotations.size(); ++b)
  {
    const std::string omega = name(latex ? "\\vec{\\Omega}" : "Omega", d.body_names[b]);
    term(half + (latex ? omega + "^{T} " + name("I", d.body_names[b]) + " " + omega
                       : omega + "." + name("I", d.body_names[b]) + "." + omega));
  }
  return s.empty() ? "0" : s;
}
}  // namespace

std::size_t printedShare(const std::vector<std::size_t>& lengths, std::size_t limit, std::size_t total)
{
  // The longest expressions give way first: the largest length that, printing every expression up to it and a
  // summary (under 80 characters) for each longer one, comes to at most `total`.
  constexpr std::size_t kSummary = 80;
  std::vector<std::size_t> sorted = lengths;
  std::sort(sorted.begin(), sorted.end());
  std::size_t all = 0;
  for (std::size_t l : sorted)
    all += l;
  if (all <= total)
    return limit;
  // Every expression of the share's length or less is printed: a share is the last of its equals.
  std::size_t share = 0, printed = 0;
  for (std::size_t k = 0; k < sorted.size(); ++k)
  {
    printed += sorted[k];
    if (k + 1 < sorted.size() && sorted[k + 1] == sorted[k])
      continue;
    if (printed + kSummary * (sorted.size() - k - 1) > total)
      break;
    share = sorted[k];
  }
  return std::min(limit, share);
}

std::vector<std::size_t> SymbolicDerivation::printedLengths() const
{
  std::vector<std::size_t> out;
  for (const ex* e : {&kinetic, &potential, &lagrangian})
    out.push_back(toText(*e).size());
  for (std::size_t j = 0; j < q.size(); ++j)
  {
    out.push_back(toText(generalized_forces[j]).size());
    out.push_back(ordered(lhs[j], qdd, toText, "*").size() + 3 + toText(rhs[j]).size());
  }
  for (const ex& c : constraints)
    out.push_back(toText(c).size());
  for (std::size_t k = 0; k < velocity_constraint_names.size(); ++k)
    out.push_back(ordered(velocityConstraint(k), qd, toText, "*").size());
  return out;
}

std::string printedText(const ex& e, bool latex, std::size_t limit)
{
  const std::string text = toText(e);
  if (text.size() <= limit)
    return latex ? toLatex(e) : text;
  return notPrinted(e, text.size(), limit, latex);
}

EquationText SymbolicDerivation::text(std::size_t limit, std::size_t total) const
{
  if (total != std::string::npos)
    limit = printedShare(printedLengths(), limit, total);
  EquationText t;
  t.system = system;
  t.formulation = formulation;
  for (const auto& s : q)
    t.coordinates.push_back(s.get_name());
  t.particles = particles;
  t.bodies = bodies();
  t.holonomic_constraints = holonomic_constraints;
  t.nonholonomic_constraints = nonholonomic_constraints;
  t.lagrangian_coordinates = lagrangian_coordinates;
  t.degrees_of_freedom = coordinateCount();
  // Each expression once as plain text, which decides whether it is printed (both forms) or summarised; the number
  // of characters, or 0 where it is printed whole.
  const auto print = [limit](const ex& e, std::string& text, std::string& latex) -> std::size_t
  {
    text = toText(e);
    if (text.size() <= limit)
    {
      latex = toLatex(e);
      return 0;
    }
    const std::size_t characters = text.size();
    latex = notPrinted(e, characters, limit, true);
    text = notPrinted(e, characters, limit, false);
    return characters;
  };
  const bool long_kinetic = print(kinetic, t.kinetic_energy, t.kinetic_energy_latex) > 0;
  print(potential, t.potential_energy, t.potential_energy_latex);
  const std::size_t long_lagrangian = print(lagrangian, t.lagrangian, t.lagrangian_latex);
  // Past the limit, T as the sum it is made of (when the points' masses are known), L as T - U and the rest.
  if (long_kinetic && masses.size() == positions.size())
  {
    t.kinetic_energy = kineticSum(*this, false) + " " + t.kinetic_energy;
    t.kinetic_energy_latex = kineticSum(*this, true) + " " + t.kinetic_energy_latex;
  }
  if (long_lagrangian > 0)
  {
    std::string extra, extra_latex;
    if (!gauge_term.is_zero())
      extra += " + dG/dt", extra_latex += " + \\frac{dG}{dt}";
    if (!extra_lagrangian.is_zero())
      extra += " + (" + printedText(extra_lagrangian, false, limit) + ")",
          extra_latex += " + \\left(" + printedText(extra_lagrangian, true, limit) + "\\right)";
    t.lagrangian = "T - U" + extra + " " + t.lagrangian;
    t.lagrangian_latex = "T - U" + extra_latex + " " + t.lagrangian_latex;
  }
  for (size_t j = 0; j < q.size(); ++j)
  {
    std::string force, force_latex;
    print(generalized_forces[j], force, force_latex);
    t.generalized_forces.push_back(force);
    t.generalized_forces_latex.push_back(force_latex);
    const std::string equation = ordered(lhs[j], qdd, toText, "*") + " = " + toText(rhs[j]);
    if (equation.size() <= limit)
    {
      t.equations.push_back(equation);
      t.equations_latex.push_back(ordered(lhs[j], qdd, toLatex, " ") + " = " + toLatex(rhs[j]));
      continue;
    }
    // The equation by what it is, and its size.
    const std::string qj = q[j].get_name(), qj_latex = toLatex(q[j]), qdj_latex = toLatex(qd[j]);
    t.equations.push_back("d/dt(dL/d" + qj + "_dot) - dL/d" + qj + " = Q_" + qj + " " +
                          notPrinted(lhs[j] - rhs[j], equation.size(), limit, false));
    t.equations_latex.push_back("\\frac{d}{dt}\\frac{\\partial L}{\\partial " + qdj_latex +
                                "} - \\frac{\\partial L}{\\partial " + qj_latex + "} = Q_{" + qj_latex + "} " +
                                notPrinted(lhs[j] - rhs[j], equation.size(), limit, true));
  }
  t.formulation_kind = formulation_kind;
  t.constraint_names = constraint_names;
  for (size_t k = 0; k < constraints.size(); ++k)
  {
    t.constraints.push_back(printedText(constraints[k], false, limit) + " = 0");
    t.constraints_latex.push_back(printedText(constraints[k], true, limit) + " = 0");
  }
  t.velocity_constraint_names = velocity_constraint_names;
  for (size_t k = 0; k < velocity_constraint_names.size(); ++k)
  {
    const ex c = velocityConstraint(k);
    const std::string text = ordered(c, qd, toText, "*");
    t.velocity_constraints.push_back((text.size() <= limit ? text : notPrinted(c, text.size(), limit, false)) + " = 0");
    t.velocity_constraints_latex.push_back(
        (text.size() <= limit ? ordered(c, qd, toLatex, " ") : notPrinted(c, text.size(), limit, true)) + " = 0");
  }
  return t;
}

namespace
{
LinearizationText linearizationText(const SymbolicDerivation& d, const std::map<std::string, double>& at)
{
  const int n = d.coordinateCount(), m = static_cast<int>(d.inputs.size());
  GiNaC::exmap values;
  std::map<std::string, double> unused = at;
  for (int j = 0; j < n; ++j)
    for (const GiNaC::symbol& s : {d.q[j], d.qd[j]})
      if (const auto it = unused.find(s.get_name()); it != unused.end())
      {
        // A whole number exactly (theta = 0 prints as the textbook's matrices, not as 0.0 in floating point).
        const double v = it->second;
        values[s] = v == std::round(v) && std::abs(v) < 1e15 ? GiNaC::numeric(static_cast<long>(v)) : GiNaC::numeric(v);
        unused.erase(it);
      }
  if (!unused.empty())
    throw std::invalid_argument(d.system + " has no coordinate or rate '" + unused.begin()->first + "'");
  // Equation j reads M_j q'' + b_j = 0 with its common mass factor divided out: the true mass matrix's row j is
  // divided_by_j M_j, so dq''/dQ_k = (M^-1)_jk / divided_by_k.
  const std::vector<std::vector<ex>> mass = d.massMatrix();
  const std::vector<ex> rest = d.remainder();
  GiNaC::matrix mm(n, n);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k)
      mm(j, k) = mass[j][k];
  const GiNaC::matrix inverse = mm.inverse();
  std::vector<ex> qdd(n);
  for (int j = 0; j < n; ++j)
  {
    qdd[j] = 0;
    for (int k = 0; k < n; ++k)
      qdd[j] -= inverse(j, k) * rest[k];
  }
  const auto tidy = [&](const ex& e)
  {
    const ex n = GiNaC::normal(simplifyTrig(e.subs(values)));
    try
    {
      return GiNaC::factor(n);  // polynomials and rational functions of the parameters: the textbook's form
    }
    catch (const std::exception&)
    {
      return n;  // factor needs rational coefficients and no functions (sin, cos) of the symbols
    }
  };
  LinearizationText out;
  for (int j = 0; j < n; ++j)
    out.state_names.push_back(d.q[j].get_name());
  for (int j = 0; j < n; ++j)
    out.state_names.push_back(d.qd[j].get_name());
  for (const auto& u : d.inputs)
    out.input_names.push_back(u.get_name());
  for (int j = 0; j < n; ++j)
    out.input_names.push_back("Q_" + d.q[j].get_name());
  const auto add = [](std::vector<std::vector<std::string>>& text, std::vector<std::vector<std::string>>& latex,
                      const std::vector<ex>& row)
  {
    text.emplace_back();
    latex.emplace_back();
    for (const ex& e : row)
    {
      text.back().push_back(toText(e));
      latex.back().push_back(toLatex(e));
    }
  };
  for (int i = 0; i < 2 * n; ++i)
  {
    std::vector<ex> a_row, b_row;
    for (int c = 0; c < 2 * n; ++c)
      a_row.push_back(i < n ? ex(c == n + i ? 1 : 0) : tidy(qdd[i - n].diff(c < n ? d.q[c] : d.qd[c - n])));
    for (int c = 0; c < m + n; ++c)
      b_row.push_back(i < n   ? ex(0)
                      : c < m ? tidy(qdd[i - n].diff(d.inputs[c]))
                              : tidy(inverse(i - n, c - m) / d.divided_by[c - m]));
    add(out.a, out.a_latex, a_row);
    add(out.b, out.b_latex, b_row);
  }
  return out;
}
}  // namespace

LinearizationText deriveLinearizationText(const std::string& system, const std::map<std::string, std::string>& options,
                                          const std::map<std::string, double>& at)
{
  SymbolicOptions symbolic;
  symbolic.options = options;
  return withSystem(
      system, [&](auto tag) { return linearizationText(deriveSymbolic<decltype(tag)::template Type>(symbolic), at); });
}

EquationText deriveEquationText(const std::string& system, const std::map<std::string, std::string>& options,
                                Formulation formulation)
{
  SymbolicOptions symbolic;
  symbolic.options = options;
  return withSystem(system,
                    [&](auto tag)
                    {
                      using Tag = decltype(tag);
                      return formulation == Formulation::kConstrained
                                 ? deriveSymbolic<Tag::template Constrained>(symbolic).text()
                                 : deriveSymbolic<Tag::template Type>(symbolic).text();
                    });
}

}  // namespace lagrangian_sim
