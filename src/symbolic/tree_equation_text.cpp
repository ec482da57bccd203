// A large tree's printed equations: the recursions that evaluate T, U and the equations of motion, written once for
// all links with the tree's data per joint, instead of expressions whose expanded size grows without bound.
#include <iomanip>
#include <sstream>

#include "lagrangian_sim/symbolic/system_file.h"

namespace lagrangian_sim
{
namespace
{
// A number as a person reads it (0.3, not the exact rational of the double 0.3 that the tree holds); an expression
// in the parameters as it is.
std::string shown(const GiNaC::ex& e)
{
  if (!GiNaC::is_a<GiNaC::numeric>(e) || !GiNaC::ex_to<GiNaC::numeric>(e).is_real())
    return toText(e);
  std::ostringstream out;
  out << std::setprecision(6) << GiNaC::ex_to<GiNaC::numeric>(e).to_double();
  return out.str();
}

std::string vectorText(const std::array<GiNaC::ex, 3>& v)
{
  return "[" + shown(v[0]) + ", " + shown(v[1]) + ", " + shown(v[2]) + "]";
}

std::string axisText(const std::array<double, 3>& a)
{
  std::ostringstream out;
  out << "[" << a[0] << ", " << a[1] << ", " << a[2] << "]";
  return out.str();
}
}  // namespace

EquationText treeEquationText(const SystemFile& f)
{
  const SymbolicDerivation& d = f.derivation;
  EquationText t;
  t.system = d.system;
  for (const auto& s : d.q)
    t.coordinates.push_back(s.get_name());
  t.bodies = static_cast<int>(f.tree.links.size());  // a mimic joint's link too
  t.holonomic_constraints = d.holonomic_constraints;
  t.degrees_of_freedom = static_cast<int>(d.q.size());
  // Link i's velocity (w_i, v_i) in its own axes at its frame's origin, from its parent p(i)'s: E_i is its joint's
  // rotation from the parent's axes, r_i its origin in them, a_i its axis, c_i its centre of mass, I_i its inertia.
  t.kinetic_energy =
      "sum over links i of (m_i |v_i + w_i x c_i|^2 + w_i . I_i w_i) / 2, with w_i = E_i w_p(i) + a_i q_i_dot "
      "(revolute) or E_i w_p(i) (prismatic), v_i = E_i (v_p(i) + w_p(i) x r_i) (+ a_i q_i_dot, prismatic), "
      "w and v of the world 0";
  t.kinetic_energy_latex =
      "\\sum_i \\tfrac{1}{2}\\left(m_i \\lvert v_i + \\omega_i \\times c_i\\rvert^2 + \\omega_i^T I_i "
      "\\omega_i\\right),"
      "\\quad \\omega_i = E_i \\omega_{p(i)} + a_i \\dot{q}_i,\\quad v_i = E_i (v_{p(i)} + \\omega_{p(i)} \\times r_i)";
  t.potential_energy = "-sum over links i of m_i g . r_c_i(q), g = " + vectorText(f.tree.gravity) +
                       ", r_c_i the centre of mass of link i in world axes";
  t.potential_energy_latex = "-\\sum_i m_i\\, g \\cdot r_{c,i}(q)";
  t.lagrangian = "T - U";
  t.lagrangian_latex = "T - U";
  const std::vector<int> coordinate = f.tree.coordinateOf();
  std::vector<GiNaC::ex> forces(d.q.size(), GiNaC::ex(0));  // Q_j = -b_j q_j' (a mimic's -b a^2 q_j')
  for (std::size_t i = 0; i < f.tree.links.size(); ++i)
  {
    const BasicTreeLink<GiNaC::ex>& l = f.tree.links[i];
    forces[coordinate[i]] -= l.damping * exactValue(l.multiplier * l.multiplier) * d.qd[coordinate[i]];
  }
  // A mimic joint's subtree force enters its leader's equation times its multiplier (J^T f).
  std::vector<std::string> followers(d.q.size());
  for (const BasicTreeLink<GiNaC::ex>& l : f.tree.links)
    if (l.mimic >= 0)
      followers[coordinate[static_cast<std::size_t>(l.mimic)]] +=
          " + " + shown(exactValue(l.multiplier)) + " a_" + l.joint + " . " +
          (l.type == BasicTreeLink<GiNaC::ex>::Joint::kRevolute ? "n" : "f") + "(subtree of " + l.name +
          ") [mimic joint '" + l.joint + "': " + shown(exactValue(l.multiplier)) + " q + " +
          shown(exactValue(l.offset)) + "]";
  for (std::size_t i = 0; i < f.tree.links.size(); ++i)
  {
    const BasicTreeLink<GiNaC::ex>& link = f.tree.links[i];
    if (link.mimic >= 0)
      continue;
    const std::size_t j = static_cast<std::size_t>(coordinate[i]);
    const bool revolute = link.type == BasicTreeLink<GiNaC::ex>::Joint::kRevolute;
    const std::string q = d.q[j].get_name();
    const std::string parent = link.parent < 0 ? "world" : f.tree.links[link.parent].name;
    // d/dt dL/dq_j' - dL/dq_j is the part of link j's subtree's force (moment) along the joint's axis: the recursive
    // Newton-Euler algorithm's tau_j, each link's f_i = I_i a_i + w_i x* I_i w_i (a_0 = -g), summed inward.
    t.equations.push_back("a_" + q + " . " + (revolute ? "n" : "f") + "(subtree of " + link.name + ")" + followers[j] +
                          " = Q_" + q + " (joint '" + link.joint + "', " + (revolute ? "revolute" : "prismatic") +
                          " about " + axisText(link.axis) + ", from '" + parent + "' at " +
                          vectorText(link.origin_translation) + "; link '" + link.name + "': m = " + shown(link.mass) +
                          ", c = " + vectorText(link.center) + ")");
    t.equations_latex.push_back("a_{" + q + "}^T f_{\\mathrm{" + link.name + "}} = Q_{" + q + "}");
    t.generalized_forces.push_back(toText(forces[j]));
    t.generalized_forces_latex.push_back(toLatex(forces[j]));
  }
  return t;
}

EquationText systemFileEquationText(const SystemFile& f)
{
  if (f.derived)
    return f.derivation.text();
  if (f.tree.links.size() > kDerivedTreeJoints)
    return treeEquationText(f);
  SystemFile derived = f;
  deriveTreeFile(derived);
  return derived.derivation.text();
}

}  // namespace lagrangian_sim
