// stationary_point: the notes' constrained optimisation on the command line. Finds x and lambda with
//   grad J(x) + sum_k lambda_k grad f_k(x) = 0,   f_k(x) = 0
// (the notes' sign convention), from expressions parsed symbolically so that gradients and Hessians are exact, and
// classifies the point by the Hessian of J + lambda^T f on the tangent space of the constraints.
//
//   rosrun lagrangian_sim stationary_point --cost "x^2 + y^2" --constraint "y - 2*x - 1" [--constraint ...]
//                                          [--guess x=0,y=0] [--format text|yaml]
//
// The variables are every name in the expressions, in alphabetical order; a variable the guess leaves out starts at
// 0. When J is quadratic and every f_k linear the first-order conditions are linear and are also solved exactly
// (the `exact` values). Exit status 2, with a message, for a parse error, an unknown variable in --guess, more
// constraints than variables, dependent constraints at the solution, or no convergence.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <stdexcept>
#include <sstream>
#include <string>
#include <vector>

#include <ginac/ginac.h>

#include "lagrangian_sim/analyses/stationary_point.h"
#include "lagrangian_sim/symbolic/expression_parser.h"

using namespace lagrangian_sim;
using GiNaC::ex;

namespace
{
const char* const kUsage =
    "usage: stationary_point --cost EXPR [--constraint EXPR ...] [--guess NAME=VALUE,...] [--format text|yaml]\n"
    "  finds grad J + sum_k lambda_k grad f_k = 0 with every f_k = 0, and classifies the point\n"
    "  example: stationary_point --cost \"x^2 + y^2\" --constraint \"y - 2*x - 1\"\n";

/// A failure the user can fix: message and exit status 2.
struct UsageError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// 12 significant digits: what Newton's tolerance (1e-12 relative) makes true.
std::string number(double v)
{
  std::ostringstream out;
  out << std::setprecision(12) << v;
  if (out.str() == "-0")
    return "0";
  return out.str();
}

std::string text(const ex& e)
{
  std::ostringstream out;
  out << e;
  return out.str();
}

struct Problem
{
  std::vector<GiNaC::symbol> variables;
  ex cost;
  std::vector<ex> constraints;
};

double evaluate(const ex& e, const std::vector<GiNaC::symbol>& vars, const Eigen::VectorXd& x)
{
  GiNaC::exmap at;
  for (size_t i = 0; i < vars.size(); ++i)
    at[vars[i]] = GiNaC::numeric(x[static_cast<Eigen::Index>(i)]);
  const ex v = e.subs(at).evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real())
    return std::numeric_limits<double>::quiet_NaN();  // outside the expression's real domain: Newton backs off
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

ConstrainedProblem numericProblem(const Problem& p)
{
  const int n = static_cast<int>(p.variables.size()), m = static_cast<int>(p.constraints.size());
  std::vector<ex> grad(n);
  std::vector<std::vector<ex>> hess(n, std::vector<ex>(n));
  std::vector<std::vector<ex>> jac(m, std::vector<ex>(n));
  std::vector<std::vector<std::vector<ex>>> chess(m, std::vector<std::vector<ex>>(n, std::vector<ex>(n)));
  for (int i = 0; i < n; ++i)
  {
    grad[i] = p.cost.diff(p.variables[i]);
    for (int j = 0; j < n; ++j)
      hess[i][j] = grad[i].diff(p.variables[j]);
    for (int k = 0; k < m; ++k)
    {
      jac[k][i] = p.constraints[k].diff(p.variables[i]);
      for (int j = 0; j < n; ++j)
        chess[k][i][j] = jac[k][i].diff(p.variables[j]);
    }
  }
  const auto vars = p.variables;
  ConstrainedProblem c;
  c.variables = n;
  c.constraints = m;
  c.cost = [=](const Eigen::VectorXd& x) { return evaluate(p.cost, vars, x); };
  c.cost_gradient = [=](const Eigen::VectorXd& x)
  {
    Eigen::VectorXd g(n);
    for (int i = 0; i < n; ++i)
      g[i] = evaluate(grad[i], vars, x);
    return g;
  };
  c.cost_hessian = [=](const Eigen::VectorXd& x)
  {
    Eigen::MatrixXd h(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        h(i, j) = evaluate(hess[i][j], vars, x);
    return h;
  };
  const auto constraints = p.constraints;
  c.constraint_values = [=](const Eigen::VectorXd& x)
  {
    Eigen::VectorXd f(m);
    for (int k = 0; k < m; ++k)
      f[k] = evaluate(constraints[k], vars, x);
    return f;
  };
  c.constraint_jacobian = [=](const Eigen::VectorXd& x)
  {
    Eigen::MatrixXd g(m, n);
    for (int k = 0; k < m; ++k)
      for (int i = 0; i < n; ++i)
        g(k, i) = evaluate(jac[k][i], vars, x);
    return g;
  };
  c.weighted_constraint_hessian = [=](const Eigen::VectorXd& x, const Eigen::VectorXd& w)
  {
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < m; ++k)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          h(i, j) += w[k] * evaluate(chess[k][i][j], vars, x);
    return h;
  };
  return c;
}

/// The exact solution when the first-order conditions are linear (J quadratic, every f_k linear): x, lambda, J.
struct Exact
{
  bool found = false;
  std::vector<ex> point, multipliers;
  ex cost;
};

Exact exactSolution(const Problem& p)
{
  Exact out;
  const size_t n = p.variables.size(), m = p.constraints.size();
  GiNaC::lst unknowns, equations;
  std::vector<GiNaC::symbol> lambdas;
  for (size_t k = 0; k < m; ++k)
    lambdas.emplace_back("lambda_" + std::to_string(k + 1));
  const auto is_constant = [&](const ex& e)
  {
    for (const auto& v : p.variables)
      if (e.has(v))
        return false;
    return true;
  };
  for (size_t i = 0; i < n; ++i)
  {
    ex g = p.cost.diff(p.variables[i]);
    for (size_t j = 0; j < n; ++j)
      if (!is_constant(g.diff(p.variables[j])))
        return out;  // J is not quadratic
    for (size_t k = 0; k < m; ++k)
    {
      const ex gk = p.constraints[k].diff(p.variables[i]);
      if (!is_constant(gk))
        return out;  // f_k is not linear
      g += lambdas[k] * gk;
    }
    equations.append(g == 0);
    unknowns.append(p.variables[i]);
  }
  for (size_t k = 0; k < m; ++k)
  {
    equations.append(p.constraints[k] == 0);
    unknowns.append(lambdas[k]);
  }
  ex solution;
  try
  {
    solution = GiNaC::lsolve(equations, unknowns);
  }
  catch (const std::exception&)
  {
    return out;  // singular or inconsistent: no unique exact solution
  }
  if (solution.nops() != n + m)
    return out;
  GiNaC::exmap values;
  for (size_t i = 0; i < solution.nops(); ++i)
  {
    if (!is_constant(solution.op(i).rhs()))
      return out;  // a family of solutions (a free parameter): not unique
    values[solution.op(i).lhs()] = solution.op(i).rhs();
  }
  for (size_t i = 0; i < n; ++i)
    out.point.push_back(values[p.variables[i]]);
  for (size_t k = 0; k < m; ++k)
    out.multipliers.push_back(values[lambdas[k]]);
  out.cost = p.cost.subs(values).normal();
  out.found = true;
  return out;
}

std::string list(const Eigen::VectorXd& v)
{
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out += (i ? ", " : "") + number(v[i]);
  return out + "]";
}

void print(const Problem& p, const std::vector<std::string>& constraint_text, const std::string& cost_text,
           const StationaryPoint& s, const Exact& exact, bool yaml, std::ostream& out)
{
  const size_t n = p.variables.size(), m = p.constraints.size();
  if (yaml)
  {
    out << "point:\n";
    for (size_t i = 0; i < n; ++i)
      out << "  " << p.variables[i].get_name() << ": " << number(s.point[static_cast<Eigen::Index>(i)]) << "\n";
    out << "multipliers: " << list(s.multipliers) << "\n"
        << "cost: " << number(s.cost) << "\n"
        << "tangent_hessian_eigenvalues: " << list(s.tangent_hessian_eigenvalues) << "\n"
        << "neutral_directions: " << s.neutral_directions << "\n"
        << "classification: " << toString(s.kind) << "\n";
    if (exact.found)
    {
      out << "exact:\n  point:\n";
      for (size_t i = 0; i < n; ++i)
        out << "    " << p.variables[i].get_name() << ": \"" << text(exact.point[i]) << "\"\n";
      out << "  multipliers: [";
      for (size_t k = 0; k < m; ++k)
        out << (k ? ", " : "") << "\"" << text(exact.multipliers[k]) << "\"";
      out << "]\n  cost: \"" << text(exact.cost) << "\"\n";
    }
    else
      out << "exact: null\n";
    return;
  }
  out << "Stationary point of J = " << cost_text;
  for (size_t k = 0; k < m; ++k)
    out << (k ? ", " : " subject to ") << constraint_text[k] << " = 0";
  out << "\n(grad J + sum_k lambda_k grad f_k = 0)\n";
  for (size_t i = 0; i < n; ++i)
  {
    out << "  " << p.variables[i].get_name() << " = " << number(s.point[static_cast<Eigen::Index>(i)]);
    if (exact.found)
      out << "  (" << text(exact.point[i]) << ")";
    out << "\n";
  }
  for (size_t k = 0; k < m; ++k)
  {
    out << "  lambda_" << k + 1 << " = " << number(s.multipliers[static_cast<Eigen::Index>(k)]);
    if (exact.found)
      out << "  (" << text(exact.multipliers[k]) << ")";
    out << "\n";
  }
  out << "  J = " << number(s.cost);
  if (exact.found)
    out << "  (" << text(exact.cost) << ")";
  out << "\n  Hessian of J + lambda^T f on the tangent space: eigenvalues " << list(s.tangent_hessian_eigenvalues);
  if (s.neutral_directions)
    out << ", " << s.neutral_directions << " neutral";
  out << "\n  " << toString(s.kind) << "\n";
}
}  // namespace

int main(int argc, char** argv)
{
  std::string cost_text, format = "text", guess_text;
  std::vector<std::string> constraint_text;
  try
  {
    for (int i = 1; i < argc; ++i)
    {
      const std::string a = argv[i];
      const auto value = [&]()
      {
        if (i + 1 >= argc)
          throw UsageError(a + " needs a value");
        return std::string(argv[++i]);
      };
      if (a == "--help" || a == "-h")
      {
        std::cout << kUsage;
        return 0;
      }
      if (a == "--cost")
        cost_text = value();
      else if (a == "--constraint")
        constraint_text.push_back(value());
      else if (a == "--guess")
        guess_text = value();
      else if (a == "--format")
        format = value();
      else
        throw UsageError("unknown argument '" + a + "'");
    }
    if (cost_text.empty())
      throw UsageError("--cost is required");
    if (format != "text" && format != "yaml")
      throw UsageError("--format must be 'text' or 'yaml', got '" + format + "'");

    // One parser for every expression, so that a name means one symbol throughout.
    GiNaC::parser reader;
    Problem p;
    const auto parse = [&](const std::string& what, const std::string& t)
    {
      try
      {
        return parseExpression(reader, t);
      }
      catch (const std::invalid_argument& e)
      {
        throw UsageError("cannot parse " + what + " '" + expressionExcerpt(t) + "': " + e.what());
      }
    };
    p.cost = parse("--cost", cost_text);
    for (const std::string& t : constraint_text)
      p.constraints.push_back(parse("--constraint", t));
    std::map<std::string, GiNaC::symbol> names;  // alphabetical
    for (const auto& [name, e] : reader.get_syms())
      if (GiNaC::is_a<GiNaC::symbol>(e))
        names.emplace(name, GiNaC::ex_to<GiNaC::symbol>(e));
    for (const auto& [name, s] : names)
      p.variables.push_back(s);
    if (p.variables.empty())
      throw UsageError("the expressions have no variable");
    if (p.constraints.size() > p.variables.size())
      throw UsageError(std::to_string(p.constraints.size()) + " constraints on " + std::to_string(p.variables.size()) +
                       " variables: at most as many constraints as variables");

    Eigen::VectorXd guess = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.variables.size()));
    std::stringstream items(guess_text);
    for (std::string item; std::getline(items, item, ',');)
    {
      const size_t eq = item.find('=');
      const std::string name = item.substr(0, eq);
      if (eq == std::string::npos || name.empty())
        throw UsageError("--guess takes NAME=VALUE,..., got '" + item + "'");
      const auto it = names.find(name);
      if (it == names.end())
        throw UsageError("--guess names '" + name + "', which is not a variable of the expressions");
      std::size_t used = 0;
      double v = 0.0;
      try
      {
        v = std::stod(item.substr(eq + 1), &used);
      }
      catch (const std::exception&)
      {
      }
      if (used == 0 || used != item.size() - eq - 1 || !std::isfinite(v))
        throw UsageError("--guess " + name + " is '" + item.substr(eq + 1) + "', expected a finite number");
      guess[std::distance(names.begin(), it)] = v;
    }

    const StationaryPoint s = findStationaryPoint(numericProblem(p), guess);
    if (!s.converged)
      throw UsageError(s.message);
    print(p, constraint_text, cost_text, s, exactSolution(p), format == "yaml", std::cout);
  }
  catch (const UsageError& e)
  {
    std::cerr << "stationary_point: " << e.what() << "\n" << kUsage;
    return 2;
  }
  catch (const std::exception& e)
  {
    std::cerr << "stationary_point: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
