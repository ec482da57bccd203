// equations: the Lagrangian derivation of a system, done symbolically from the definition the simulator integrates.
//
//   rosrun lagrangian_sim equations SYSTEM [--latex] [--full] [--param NAME=VALUE ...] [--option NAME=VALUE ...]
//                                          [--spring-model MODEL] [--gauge "G(q)"]
//
// SYSTEM is cart_pendulum, spring_pendulum or atwood_machine, or a system file (FILE.yaml, see the README's "Your
// own system"; its options are its parameters). --param substitutes a value (by the notes' symbol, m_p,
// or the parameter name, bob_mass); --option sets a non-numeric option of the system by name; --spring-model picks the
// spring pendulum's formulation (potential or applied_force); --gauge adds dG/dt to L, which changes L and the momenta
// but not the equations. --latex writes a complete LaTeX document (scripts/equations_pdf turns it into a PDF). An
// expression longer than kPrintedLength characters is printed as its size, and T, L and the equations as what they
// are made of, unless --full asks for every one whole. No ROS master is needed.
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "lagrangian_sim/symbolic/symbolic_derivation.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "system_arguments.h"

using namespace lagrangian_sim;

namespace
{
const char* const kUsage =
    "usage: equations SYSTEM [--latex] [--full] [--param NAME=VALUE ...] [--option NAME=VALUE ...]\n"
    "                        [--spring-model potential|applied_force] [--gauge \"G(q)\"]\n"
    "  SYSTEM: cart_pendulum, spring_pendulum or atwood_machine, or a system file FILE.yaml\n";

SymbolicDerivation derive(const std::string& system, const SymbolicOptions& options)
{
  return withSystem(system, [&](auto tag) { return deriveSymbolic<decltype(tag)::template Type>(options); });
}

// One printer for both renderings: plain text (GiNaC syntax) or LaTeX (inside align*).
struct Printer
{
  bool latex;
  std::ostream& out;
  std::size_t limit;  // the longest expression printed whole (printedText)

  std::string ex(const GiNaC::ex& e) const { return printedText(e, latex, limit); }
  std::string sym(const GiNaC::symbol& s) const { return ex(s); }
  void heading(const std::string& h) const
  {
    if (latex)
      out << "\\section*{" << h << "}\n";
    else
      out << "\n" << h << "\n";
  }
  void text(const std::string& t) const { out << (latex ? "" : "  ") << t << (latex ? "\n\n" : "\n"); }
  void begin() const
  {
    if (latex)
      out << "\\begin{align*}\n";
  }
  void end() const
  {
    if (latex)
      out << "\\end{align*}\n";
  }
  // lhs = rhs as one line (an align* row in LaTeX).
  void line(const std::string& lhs, const std::string& rhs) const
  {
    if (latex)
      out << "  " << lhs << " &= " << rhs << " \\\\\n";
    else
      out << "  " << lhs << " = " << rhs << "\n";
  }
  std::string partial(const char* top, const std::string& var) const
  {
    return latex ? std::string("\\frac{\\partial ") + top + "}{\\partial " + var + "}"
                 : std::string("d") + top + "/d" + var;
  }
};

// The plain-text lengths of every expression print() prints: what the derivation's text has, and the kinematics and
// the partial derivatives.
std::vector<std::size_t> printedLengths(const SymbolicDerivation& d)
{
  std::vector<std::size_t> out = d.printedLengths();
  for (const auto* points : {&d.positions, &d.velocities})
    for (const auto& r : *points)
      for (const GiNaC::ex& c : r)
        out.push_back(toText(c).size());
  for (const auto* partials : {&d.dL_dqd, &d.dL_dq, &d.ddt_dL_dqd})
    for (const GiNaC::ex& e : *partials)
      out.push_back(toText(e).size());
  return out;
}

void print(const SymbolicDerivation& d, bool latex, std::size_t limit, const SymbolicOptions& options,
           std::ostream& out)
{
  if (limit != std::string::npos)
    limit = printedShare(printedLengths(d), limit);
  const Printer p{latex, out, limit};
  const EquationText t = d.text(limit, std::string::npos);
  const size_t n = d.q.size();
  if (latex)
    out << "\\documentclass{article}\n\\usepackage{amsmath}\n\\usepackage[margin=2cm]{geometry}\n"
        << "\\begin{document}\n\\section*{" << d.title << " (\\texttt{"
        << [&]
    {
      std::string s = d.system;
      for (size_t i = s.find('_'); i != std::string::npos; i = s.find('_', i + 2))
        s.replace(i, 1, "\\_");
      return s;
    }() << "})}\n";
  else
    out << d.title << " (" << d.system << ")\n";
  if (!d.formulation.empty())
    p.text("Formulation: " + std::string(latex ? "\\texttt{" : "") +
           [&]
           {
             std::string s = d.formulation;
             if (latex)
               for (size_t i = s.find('_'); i != std::string::npos; i = s.find('_', i + 2))
                 s.replace(i, 1, "\\_");
             return s;
           }() +
           (latex ? "}" : ""));
  if (!options.values.empty())
  {
    std::ostringstream v;
    for (const auto& [name, value] : options.values)
      v << (v.str().empty() ? "" : ", ") << name << " = " << value;
    p.text("Parameter values: " + v.str());
  }

  std::ostringstream dof;
  std::string qs;
  for (size_t j = 0; j < n; ++j)
    qs += (j ? ", " : "") + p.sym(d.q[j]);
  // The notes' count of the freedom itself; with constraints kept, q has one more coordinate per constraint.
  const int kept = static_cast<int>(d.constraints.size());
  const int velocity_kept = static_cast<int>(d.velocity_constraint_names.size());
  // M counts the velocities' freedom; with velocity constraints the configuration keeps K_S more.
  const int freedom = d.coordinateCount() - kept - velocity_kept;
  const std::string body_noun = d.bodies() == 1 ? " rigid body, " : " rigid bodies, ";
  const std::string kept_text = kept > 0 ? " (q has " + std::to_string(n) + " coordinates: " + std::to_string(kept) +
                                               " constraint" + (kept == 1 ? "" : "s") + " kept with " +
                                               (kept == 1 ? "its multiplier" : "their multipliers") + ")"
                                         : "";
  const std::string configuration = velocity_kept > 0
                                        ? "; the configuration has " + std::to_string(freedom + velocity_kept) +
                                              " (the velocity constraints remove velocities, not coordinates)"
                                        : "";
  const std::string count = std::to_string(d.dimension) + "N" +
                            (d.bodies() > 0 ? (d.dimension == 3 ? " + 6B" : " + 3B") : "") +
                            (d.lagrangian_coordinates > 0 ? " + E" : "") + " - K_H - K_S";
  const std::string extra = d.lagrangian_coordinates > 0 ? "E = " + std::to_string(d.lagrangian_coordinates) +
                                                               " beyond the points' coordinates, "
                                                         : "";
  if (latex)
  {
    dof << "Generalised coordinates $q = (" << qs << ")$; $N = " << d.particles << "$ particles, ";
    if (d.bodies() > 0)
      dof << "$B = " << d.bodies() << "$" << body_noun;
    if (d.lagrangian_coordinates > 0)
      dof << "$E = " << d.lagrangian_coordinates << "$ beyond the points' coordinates, ";
    dof << "$K_H = " << d.holonomic_constraints << "$, $K_S = " << d.nonholonomic_constraints
        << "$: degrees of freedom $M = " << count << " = " << freedom << "$" << kept_text << configuration << ".";
  }
  else
  {
    dof << "Generalised coordinates q = (" << qs << "); N = " << d.particles << " particles, ";
    if (d.bodies() > 0)
      dof << "B = " << d.bodies() << body_noun;
    dof << extra << "K_H = " << d.holonomic_constraints << ", K_S = " << d.nonholonomic_constraints
        << ": degrees of freedom M = " << count << " = " << freedom << kept_text << configuration;
  }
  p.heading("Degrees of freedom");
  p.text(dof.str());

  const auto vector = [&](const std::array<GiNaC::ex, 3>& v)
  {
    std::string out;
    for (int c = 0; c < d.dimension; ++c)
    {
      const std::string axis(1, static_cast<char>('x' + c));
      out += (c ? " + " : "") +
             (latex ? "\\left(" + p.ex(v[c]) + "\\right) \\hat{e}_" + axis : "(" + p.ex(v[c]) + ") e_" + axis);
    }
    return out;
  };
  const auto sub = [&](const std::string& base, const std::string& index)
  { return latex ? base + "_{\\mathrm{" + index + "}}" : base + "_" + index; };
  p.heading("Kinematics");
  p.begin();
  for (size_t i = 0; i < d.positions.size(); ++i)
    p.line(sub(latex ? "\\vec{r}" : "r", d.pointName(i)), vector(d.positions[i]));
  for (size_t i = 0; i < d.velocities.size(); ++i)
    p.line(sub(latex ? "\\vec{v}" : "v", d.pointName(i)), vector(d.velocities[i]));
  // A 3x3 matrix, row by row: [[a, b, c], [d, e, f], [g, h, i]].
  const auto matrix = [&](const std::array<GiNaC::ex, 9>& m)
  {
    std::string out = latex ? "\\begin{pmatrix}" : "[";
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        out += (latex ? "" : std::string(c == 0 ? "[" : "")) + p.ex(m[3 * r + c]) +
               (latex ? (c < 2   ? " & "
                         : r < 2 ? " \\\\ "
                                 : "")
                      : (c < 2   ? ", "
                         : r < 2 ? "], "
                                 : "]"));
    return out + (latex ? "\\end{pmatrix}" : "]");
  };
  for (size_t b = 0; b < d.body_angles.size(); ++b)
  {
    p.line(sub(latex ? "\\varphi" : "phi", d.body_names[b]), p.ex(d.body_angles[b]));
    p.line(sub("I", d.body_names[b]), p.ex(d.body_inertias[b]));
  }
  for (size_t b = 0; b < d.body_rotations.size(); ++b)
  {
    p.line(sub("R", d.body_names[b]), matrix(d.body_rotations[b]));
    const auto& w = d.body_angular_velocities[b];
    std::string omega;
    for (int c = 0; c < 3; ++c)
      omega += (c ? ", " : "") + p.ex(w[c]);
    p.line(sub(latex ? "\\vec{\\Omega}" : "Omega", d.body_names[b]) + (latex ? "" : " (body axes)"),
           (latex ? "\\left(" : "(") + omega + (latex ? "\\right)" : ")"));
    p.line(sub("I", d.body_names[b]) + (latex ? "" : " (body axes)"), matrix(d.body_inertia_tensors[b]));
  }
  p.end();

  // "lhs = rhs" as one aligned line, with a note after it.
  const auto equation = [&](const std::string& text, const std::string& note)
  {
    const auto split = text.rfind(" = ");
    p.line(text.substr(0, split), text.substr(split + 3) + note);
  };
  if (velocity_kept > 0)
  {
    p.heading(latex ? "Velocity constraints $\\sum_j a_j \\dot{q}_j + a_0 = 0$, with multipliers $\\nu$ "
                      "(Lagrange-d'Alembert)"
                    : "Velocity constraints sum_j a_j q_j_dot + a_0 = 0, with multipliers nu (Lagrange-d'Alembert)");
    p.begin();
    for (int k = 0; k < velocity_kept; ++k)
    {
      equation(latex ? t.velocity_constraints_latex[k] : t.velocity_constraints[k],
               (latex ? "\\qquad (" : "   (") + d.velocity_constraint_names[k] + ")");
    }
    p.end();
  }

  if (!d.unilateral_names.empty())
  {
    p.heading(latex ? "One-sided constraints $f(q) \\ge 0$: held while they push, released at zero force, an impact "
                      "of restitution $e$ where $f$ reaches 0 from above"
                    : "One-sided constraints f(q) >= 0: held while they push, released at zero force, an impact of "
                      "restitution e where f reaches 0 from above");
    p.begin();
    for (std::size_t k = 0; k < d.unilateral_names.size(); ++k)
      p.line(sub("f", d.unilateral_names[k]), p.ex(d.unilateral_constraints[k]) +
                                                  (latex ? " \\ge 0\\qquad (e = " : " >= 0   (e = ") +
                                                  p.ex(d.restitutions[k]) + ")");
    p.end();
  }

  p.heading("Energies and the Lagrangian");
  p.begin();
  p.line("T", latex ? t.kinetic_energy_latex : t.kinetic_energy);
  p.line("U", latex ? t.potential_energy_latex : t.potential_energy);
  if (!options.gauge.empty())
  {
    p.line(latex ? "\\frac{dG}{dt}" : "dG/dt",
           p.ex(d.gauge_term) + (latex ? "\\quad (G = " : "   (G = ") + options.gauge + ")");
    p.line(latex ? "L' = T - U + \\frac{dG}{dt}" : "L' = T - U + dG/dt", latex ? t.lagrangian_latex : t.lagrangian);
  }
  else
    p.line(t.lagrangian.rfind("T - U", 0) == 0 ? "L" : "L = T - U", latex ? t.lagrangian_latex : t.lagrangian);
  p.end();

  p.heading("Partial derivatives");
  p.begin();
  for (size_t j = 0; j < n; ++j)
  {
    p.line(p.partial("L", p.sym(d.qd[j])), p.ex(d.dL_dqd[j]));
    p.line(p.partial("L", p.sym(d.q[j])), p.ex(d.dL_dq[j]));
    p.line(latex ? "\\frac{d}{dt}" + p.partial("L", p.sym(d.qd[j])) : "d/dt(dL/d" + p.sym(d.qd[j]) + ")",
           p.ex(d.ddt_dL_dqd[j]));
  }
  p.end();

  p.heading(latex ? "Generalised forces $Q_j = \\sum_i \\vec{F}_i \\cdot \\partial \\vec{r}_i / \\partial q_j$"
                  : "Generalised forces Q_j = sum_i F_i . dr_i/dq_j");
  p.begin();
  for (size_t j = 0; j < n; ++j)
    p.line(latex ? "Q_{" + p.sym(d.q[j]) + "}" : "Q_" + p.sym(d.q[j]), p.ex(d.generalized_forces[j]));
  p.end();

  p.heading(latex ? "Euler-Lagrange equations $\\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot{q}_j} - "
                    "\\frac{\\partial L}{\\partial q_j} = Q_j$"
                  : "Euler-Lagrange equations d/dt(dL/dq_j_dot) - dL/dq_j = Q_j");
  p.begin();
  for (size_t j = 0; j < n; ++j)
  {
    std::string note;
    if (!d.divided_by[j].is_equal(1))
      note = latex ? "\\qquad (\\div " + p.ex(d.divided_by[j]) + ")" : "   (divided by " + p.ex(d.divided_by[j]) + ")";
    equation(latex ? t.equations_latex[j] : t.equations[j], note);
  }
  p.end();
  if (latex)
    out << "\\end{document}\n";
}
// A tree too large to derive from L: its recursions and data (treeEquationText), a few lines per joint.
void printTree(const SystemFile& f, bool latex, std::ostream& out)
{
  const Printer p{latex, out, kPrintedLength};
  const EquationText t = treeEquationText(f);
  const std::string& title = f.derivation.title;
  if (latex)
    out << "\\documentclass{article}\n\\usepackage{amsmath}\n\\usepackage[margin=2cm]{geometry}\n"
        << "\\begin{document}\n\\section*{" << title << "}\n";
  else
    out << title << " (" << t.system << ")\n";
  const std::size_t n = t.coordinates.size();
  p.heading("Degrees of freedom");
  p.text("A kinematic tree of B = " + std::to_string(n) + " links in space, each moved by one joint from its parent: " +
         "K_H = 5B = " + std::to_string(t.holonomic_constraints) + ", M = 6B - K_H = " + std::to_string(n) +
         " (more than " + std::to_string(kDerivedTreeJoints) +
         " joints: the equations are printed as the recursions that evaluate them, not expanded)");
  p.heading("Energies and the Lagrangian");
  p.begin();
  p.line("T", latex ? t.kinetic_energy_latex : t.kinetic_energy);
  p.line("U", latex ? t.potential_energy_latex : t.potential_energy);
  p.line("L", t.lagrangian);
  p.end();
  p.heading(latex ? "Euler-Lagrange equations, by the recursive Newton-Euler algorithm"
                  : "Euler-Lagrange equations d/dt(dL/dq_j_dot) - dL/dq_j = Q_j, by the recursive Newton-Euler "
                    "algorithm: joint j's axis a_j against the force (moment) its link's subtree needs");
  p.begin();
  for (std::size_t j = 0; j < n; ++j)
  {
    const std::string& e = latex ? t.equations_latex[j] : t.equations[j];
    const auto split = e.find(" = ");
    p.line(e.substr(0, split), e.substr(split + 3));
  }
  p.end();
  p.heading("Generalised forces (the joints' damping; the node's efforts are added to them)");
  p.begin();
  for (std::size_t j = 0; j < n; ++j)
    p.line((latex ? "Q_{" : "Q_") + t.coordinates[j] + (latex ? "}" : ""),
           latex ? t.generalized_forces_latex[j] : t.generalized_forces[j]);
  p.end();
  if (latex)
    out << "\\end{document}\n";
}
}  // namespace

int main(int argc, char** argv)
{
  urdfAsSystem(argc, argv);
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h"))
  {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string system = argv[1];
  SymbolicOptions options;
  SystemArguments system_arguments;
  bool latex = false;
  std::size_t limit = kPrintedLength;
  bool arguments_read = false;  // after that an error is the system's, not the command line's: no usage then
  try
  {
    for (int i = 2; i < argc; ++i)
    {
      const std::string a = argv[i];
      if (system_arguments.take(argc, argv, i))
        continue;
      if (a == "--latex")
        latex = true;
      else if (a == "--full")
        limit = std::string::npos;
      else if (a == "--gauge")
        options.gauge = flagValue(argc, argv, i);
      else
        throw std::invalid_argument("unknown argument '" + a + "'");
    }
    // Values by symbol or name, as the derivation takes them (it refuses a name the system does not have).
    for (const auto& [name, text] : system_arguments.params)
      options.values[name] = parseNumber("--param " + name, text);
    options.options = system_arguments.options;
    arguments_read = true;
    if (!isSystemFilePath(system))
      print(derive(system, options), latex, limit, options, std::cout);
    else
    {
      if (!options.options.empty())
        throw std::invalid_argument("a system file has no options (--option, --spring-model): " + system);
      SystemFile f = readSystemFile(system, options);
      printWarnings(f);
      if (f.tree.links.size() <= kDerivedTreeJoints)
        deriveTreeFile(f, options);
      if (f.derived)
        print(f.derivation, latex, limit, options, std::cout);
      else
        printTree(f, latex, std::cout);
    }
  }
  catch (const std::exception& e)
  {
    std::cerr << "equations: " << e.what() << "\n" << (arguments_read ? "" : kUsage);
    return 2;
  }
  return 0;
}
