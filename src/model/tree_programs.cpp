#include "lagrangian_sim/model/tree_programs.h"

#include <limits>
#include <utility>

#include "lagrangian_sim/model/tape.h"
#include "lagrangian_sim/model/tree_dynamics.h"

namespace lagrangian_sim
{
namespace
{
// Everything the programs are made of, traced once on one tape over (q, q', t, tau), so that what two programs
// share (the links' transforms, above all) is one set of nodes. tau, the generalised forces the articulated-body
// algorithm takes, is read by the forward-dynamics programs alone.
struct TreeTrace
{
  explicit TreeTrace(const KinematicTree& tree)
      : n(tree.coordinateCount()), width(2 * n), tape(3 * n + 1), zero(tape.constant(0.0)), mimics(tree.hasMimics())
  {
    std::vector<TapeValue> q, qd, tau;
    const std::vector<int> coordinate = tree.coordinateOf();
    // Q_j = -b_j q_j' (a joint's damping; a mimic's, -b a^2 q_j' on its leader's coordinate by virtual work), and
    // the articulated-body algorithm's forces are tau_j + Q_j.
    std::vector<double> damping(n, 0.0);
    for (std::size_t i = 0; i < tree.links.size(); ++i)
      damping[coordinate[i]] += tree.links[i].damping * tree.links[i].multiplier * tree.links[i].multiplier;
    for (int j = 0; j < n; ++j)
    {
      q.emplace_back(&tape, j);
      qd.emplace_back(&tape, n + j);
      force.push_back(damping[j] == 0.0 ? zero : tape.multiply(tape.constant(-damping[j]), n + j));
      tau.push_back(TapeValue(&tape, width + 1 + j) + TapeValue(&tape, force.back()));
    }
    // Every link's joint value and rate: a mimic's from its leader's coordinate.
    const std::vector<TapeValue> values = jointValues(tree, q.data()), rates = jointValues(tree, qd.data(), true);
    const auto x = linkTransforms(tree, values.data());
    poses = linkPoses(tree, values.data());
    const std::vector<TapeValue> full_mass = massMatrix(tree, x);
    std::vector<TapeValue> h(tree.links.size());
    inverseDynamics(tree, x, rates.data(), static_cast<const TapeValue*>(nullptr), true, h.data());
    // Onto the coordinates by the mimics' constant Jacobian J (dq_link/dq = multiplier e_c): M = J^T M_links J,
    // h = J^T h_links; the identity without mimics.
    mass = project(tree, coordinate, full_mass);
    const std::vector<int> bias_links = projectVector(tree, coordinate, h);
    for (int j = 0; j < n; ++j)  // b = h - Q
      bias.push_back(tape.subtract(bias_links[j], force[j]));
    // q'' by the articulated-body algorithm where every joint is a coordinate; with mimics, M q'' = tau - b solved.
    if (!mimics)
      for (const TapeValue& a : forwardDynamics(tree, x, qd.data(), tau.data()))
        acceleration.push_back(a.nodeOn(tape));
    kinetic = kineticEnergy(tree, x, rates.data()).nodeOn(tape);
    potential = potentialEnergy(tree, poses).nodeOn(tape);
    lagrangian = tape.subtract(kinetic, potential);
    jacobi = tape.add(kinetic, potential);  // no explicit t: p . q' - L = 2 T - L = T + U
  }

  std::vector<int> project(const KinematicTree& tree, const std::vector<int>& coordinate,
                           const std::vector<TapeValue>& full)
  {
    const std::size_t links = tree.links.size();
    std::vector<TapeValue> m(static_cast<std::size_t>(n * n), TapeValue(0.0));
    for (std::size_t i = 0; i < links; ++i)
      for (std::size_t l = 0; l < links; ++l)
      {
        const TapeValue& e = full[i * links + l];
        const double a = tree.links[i].multiplier * tree.links[l].multiplier;
        TapeValue& to = m[static_cast<std::size_t>(coordinate[i] * n + coordinate[l])];
        to = mimics ? to + TapeValue(a) * e : e;
      }
    std::vector<int> out;
    for (const TapeValue& e : m)
      out.push_back(e.nodeOn(tape));
    return out;
  }
  std::vector<int> projectVector(const KinematicTree& tree, const std::vector<int>& coordinate,
                                 const std::vector<TapeValue>& full)
  {
    std::vector<TapeValue> v(static_cast<std::size_t>(n), TapeValue(0.0));
    for (std::size_t i = 0; i < tree.links.size(); ++i)
    {
      TapeValue& to = v[static_cast<std::size_t>(coordinate[i])];
      to = mimics ? to + TapeValue(tree.links[i].multiplier) * full[i] : full[i];
    }
    std::vector<int> out;
    for (const TapeValue& e : v)
      out.push_back(e.nodeOn(tape));
    return out;
  }

  std::vector<int> gradient(int node, int from, int count)
  {
    std::vector<int> out;
    for (int k = from; k < from + count; ++k)
      out.push_back(tape.derivative(node, k));
    return out;
  }
  void append(std::vector<int>& to, const std::vector<int>& what) { to.insert(to.end(), what.begin(), what.end()); }
  ExpressionProgram program(const std::vector<int>& outputs) { return tape.program(outputs, width + 1); }

  int n, width;  ///< the coordinates, and (q, q')'s width
  Tape tape;
  int zero;
  bool mimics;  ///< some joint mimics another: no articulated-body program
  std::vector<LinkPose<TapeValue>> poses;
  std::vector<int> mass, bias, force, acceleration;  ///< M, b = h - Q, Q, q'' (empty with mimics)
  int kinetic = 0, potential = 0, lagrangian = 0, jacobi = 0;
};

void compileDynamics(TreeTrace& tr, CompiledSystem& c)
{
  const std::vector<int>& forces = tr.force;  // Q: the joints' damping (a tree has no applied-force inputs)
  std::vector<int> equations = tr.mass;
  tr.append(equations, tr.bias);
  tr.append(equations, forces);
  std::vector<int> terms = equations;
  equations.push_back(tr.lagrangian);
  c.equations = tr.program(equations);
  for (int e : {tr.kinetic, tr.potential, tr.lagrangian, tr.jacobi})
    terms.push_back(e);
  c.terms = tr.program(terms);
  if (tr.mimics)
    return;  // q'' from M and b
  std::vector<int> forward = tr.acceleration;
  tr.append(forward, forces);
  forward.push_back(tr.lagrangian);
  c.forward_dynamics = tr.tape.program(forward);
}

void compileMomentum(TreeTrace& tr, CompiledSystem& c)
{
  const int n = tr.n;
  std::vector<int> momentum;  // p = M q', dL/dq, Q, L, dp/dt
  for (int j = 0; j < n; ++j)
  {
    int p = tr.zero;
    for (int k = 0; k < n; ++k)
      p = tr.tape.add(p, tr.tape.multiply(tr.mass[j * n + k], n + k));
    momentum.push_back(p);
  }
  tr.append(momentum, tr.gradient(tr.lagrangian, 0, n));
  tr.append(momentum, tr.force);
  momentum.push_back(tr.lagrangian);
  momentum.insert(momentum.end(), n, tr.zero);  // no explicit t
  c.momentum = tr.program(momentum);
}

void compileKinematics(TreeTrace& tr, CompiledSystem& c)
{
  std::vector<int> kinematics;
  for (const auto& pose : tr.poses)
    for (const TapeValue& x : pose.center)
      kinematics.push_back(x.nodeOn(tr.tape));
  for (const auto& pose : tr.poses)
    for (const TapeValue& x : pose.center)
      tr.append(kinematics, tr.gradient(x.nodeOn(tr.tape), 0, tr.n));
  for (const auto& pose : tr.poses)
    for (const TapeValue& x : pose.rotation)
      kinematics.push_back(x.nodeOn(tr.tape));
  c.kinematics = tr.program(kinematics);
}

// The derivative programs, made when a model first needs them (an implicit integrator's Jacobian, linearize): their
// sizes grow as n^2 (dq''/dz) and n^3 (dM/dq), and a node that only integrates explicitly never pays for them.
void compileDerivatives(const KinematicTree& tree, CompiledSystem& c)
{
  TreeTrace tr(tree);
  const int n = tr.n;
  std::vector<int> derivatives;  // dM_jk/dq_l, db/dz, dQ/dz, dL/dz
  for (int e : tr.mass)
    tr.append(derivatives, tr.gradient(e, 0, n));
  for (int e : tr.bias)
    tr.append(derivatives, tr.gradient(e, 0, tr.width));
  for (int e : tr.force)
    tr.append(derivatives, tr.gradient(e, 0, tr.width));
  const std::vector<int> dl = tr.gradient(tr.lagrangian, 0, tr.width);
  tr.append(derivatives, dl);
  c.terms_derivatives = tr.program(derivatives);

  if (!tr.mimics)
  {
    std::vector<int> forward;  // dq''/dz, dQ/dz, dL/dz
    for (int e : tr.acceleration)
      tr.append(forward, tr.gradient(e, 0, tr.width));
    for (int e : tr.force)
      tr.append(forward, tr.gradient(e, 0, tr.width));
    tr.append(forward, dl);
    c.forward_dynamics_derivatives = tr.tape.program(forward);
  }

  std::vector<int> momentum;  // dp/d(q, q'), d(dL/dq)/d(q, q'), dQ/d(q, q')
  for (int j = 0; j < n; ++j)
  {
    for (int l = 0; l < n; ++l)  // p = M q': dp_j/dq_l = (dM_jk/dq_l) q'_k
    {
      int s = tr.zero;
      for (int k = 0; k < n; ++k)
        s = tr.tape.add(s, tr.tape.multiply(tr.tape.derivative(tr.mass[j * n + k], l), n + k));
      momentum.push_back(s);
    }
    for (int l = 0; l < n; ++l)
      momentum.push_back(tr.mass[j * n + l]);
  }
  for (int j = 0; j < n; ++j)
    tr.append(momentum, tr.gradient(dl[j], 0, tr.width));
  for (int e : tr.force)
    tr.append(momentum, tr.gradient(e, 0, tr.width));
  c.momentum_derivatives = tr.program(momentum);
}

}  // namespace

SystemDescription describeTree(const KinematicTree& tree)
{
  SystemDescription d;
  d.name = tree.name;
  d.title = "Kinematic tree '" + tree.name + "'";
  for (const TreeLink& link : tree.links)
  {
    const bool revolute = link.type == TreeLink::Joint::kRevolute;
    if (link.mimic < 0)
      d.coordinates.push_back({link.joint, revolute ? "rad" : "m",
                               std::string(revolute ? "the turn" : "the slide") + " of joint '" + link.joint +
                                   "', moving link '" + link.name + "'"});
    BodyInfo body;
    body.name = link.name;
    body.description = "link '" + link.name + "'";
    body.spatial = true;
    d.bodies.push_back(body);
  }
  d.default_position.assign(d.coordinates.size(), 0.0);
  d.default_velocity.assign(d.coordinates.size(), 0.0);
  d.default_state_description = "at rest with every joint at 0";
  return d;
}

CompiledSystem compileTree(const KinematicTree& tree, SystemDescription description)
{
  tree.validate();
  CompiledSystem c;
  c.description = std::move(description);
  c.dimension = 3;
  c.domains.assign(static_cast<std::size_t>(tree.coordinateCount()),
                   {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
  TreeTrace trace(tree);
  compileDynamics(trace, c);
  compileMomentum(trace, c);
  compileKinematics(trace, c);
  c.derivatives = [tree](CompiledSystem& s) { compileDerivatives(tree, s); };
  return c;
}

std::shared_ptr<const CompiledModel> treeModel(const KinematicTree& tree)
{
  return std::make_shared<const CompiledModel>(compileTree(tree, describeTree(tree)));
}

}  // namespace lagrangian_sim
