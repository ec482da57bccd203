// The notes' derivation done symbolically (GiNaC), from the same system definitions that are integrated: the
// definition is instantiated with GiNaC::ex as its scalar, so r_i(q), U and F_i come from the very code that is
// simulated, and the printed equations cannot disagree with the motion.
//
// In the notes' order: coordinates and the DOF count; positions r_i(q, t); velocities
// r_i' = sum_j dr_i/dq_j q_j' + dr_i/dt;
// T = sum_i m_i |r_i'|^2 / 2; U; L = T - U (+ dG/dt with a gauge term G(q)); dL/dq_j', dL/dq_j, d/dt dL/dq_j';
// Q_j = sum_i F_i . dr_i/dq_j; and the Euler-Lagrange equations d/dt(dL/dq_j') - dL/dq_j = Q_j (docs/errata.md items 4,
// 9).
#pragma once

#include <array>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <ginac/ginac.h>

#include "lagrangian_sim/symbolic/equation_text.h"
#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
struct SymbolicOptions
{
  /// Values for parameters, by symbol (m_p) or parameter name (bob_mass), substituted into every expression.
  std::map<std::string, double> values;
  /// Non-numeric options of the system (spring_model), by name; unset ones take their defaults.
  std::map<std::string, std::string> options;
  /// A gauge function G(q) in GiNaC syntax over the coordinates ("x*sin(theta)"); dG/dt is added to L.
  std::string gauge;
};

/// The most characters of one expression printed whole (a screen or two), and of all of a derivation's together: a
/// 20-link chain written point by point has equations of tens of thousands of characters each, which no reader reads
/// and no service should send.
constexpr std::size_t kPrintedLength = 4000;
constexpr std::size_t kPrintedTotal = 65536;
/// The longest expression printed whole among expressions of `lengths` characters (plain text): `limit` while they
/// come to at most `total` together; else the longest give way first, to a summary each, until the rest fit.
std::size_t printedShare(const std::vector<std::size_t>& lengths, std::size_t limit = kPrintedLength,
                         std::size_t total = kPrintedTotal);

struct SymbolicDerivation
{
  std::string system;
  std::string title;  ///< what the notes call the system
  std::string formulation;
  std::vector<std::string> particle_names;
  /// m_i of the points, the particles' and then the bodies' (as given to completeDerivation).
  std::vector<GiNaC::ex> masses;
  int particles = 0, holonomic_constraints = 0, nonholonomic_constraints = 0;
  /// Coordinates beyond the points' 2N + 3B (3N + 6B in space): those a system file's `lagrangian` term brings with
  /// its own kinetic energy (a rolling disk's angle about its axle), or redundant ones that kept constraints tie (a
  /// unit quaternion's fourth): E in M = 2N + 3B + E - K_H - K_S.
  int lagrangian_coordinates = 0;
  /// Planar rigid bodies (a system file's `bodies:`): each one's name, angle phi_b(q, t) and moment of inertia I_b
  /// about its centre of mass, whose position follows the particles' in `positions` (and its mass theirs in the
  /// masses given to completeDerivation). T gains I_b phi_b'^2 / 2 per body.
  std::vector<std::string> body_names;
  std::vector<GiNaC::ex> body_angles, body_inertias;
  /// Rigid bodies in space (dimension 3), in place of the angles and moments: each one's rotation R_b(q, t)
  /// (row-major; its columns are the body's axes in world axes), its angular velocity Omega_b in body axes
  /// (R^T R' = [Omega_b]x, linear in q') and its inertia tensor I_b about its centre of mass in body axes (row-major,
  /// symmetric). T gains Omega_b^T I_b Omega_b / 2 per body; for a rotation given as a matrix (a file's `rotation`)
  /// the same in the form tr(R' J_b R'^T) / 2, J_b = tr(I_b) / 2 - I_b the body's second moment of mass, which equals
  /// it wherever R is a rotation and stays positive off them: a unit quaternion's coordinates, whose norm a kept
  /// constraint holds, then have a nonsingular mass matrix.
  std::vector<std::array<GiNaC::ex, 9>> body_rotations, body_inertia_tensors;
  std::vector<std::array<GiNaC::ex, 3>> body_angular_velocities;
  std::vector<bool> body_rotation_matrices;  ///< R_b given as a matrix (true) or as a sequence of turns (false)

  std::vector<GiNaC::symbol> q, qd, qdd;     ///< q_j, q_j', q_j''
  std::vector<GiNaC::symbol> parameters;     ///< the notes' symbols: m_Q, m_p, l, g, ...
  std::vector<std::string> parameter_units;  ///< SI unit of each parameter symbol
  std::vector<std::string> parameter_names;  ///< ROS parameter name of each (bob_mass, ...)
  std::vector<GiNaC::symbol> inputs;         ///< F, or F_x, F_y

  /// 2 for the notes' plane, 3 for a spatial system (a system file's `dimension: 3`), in which case e_z = e_x x e_y.
  int dimension = 2;
  /// r_i, r_i' in (e_x, e_y, e_z) (the e_z components zero in the plane), of the particles and then of the bodies'
  /// centres of mass; they may depend on time t (a rheonomic system: a system file's bead on a spinning hoop), the
  /// symbol named "t".
  std::vector<std::array<GiNaC::ex, 3>> positions, velocities;
  GiNaC::ex kinetic, potential, gauge_term, lagrangian;  ///< T, U, dG/dt (0 without a gauge), L
  /// A term added to L as given (a system file's `lagrangian:`, any function of q, q' and t): L = T - U + dG/dt + it.
  GiNaC::ex extra_lagrangian = 0;
  std::vector<GiNaC::ex> dL_dqd, dL_dq, ddt_dL_dqd;
  std::vector<GiNaC::ex> generalized_forces;  ///< Q_j
  std::vector<GiNaC::ex> lhs, rhs;            ///< equation j: lhs_j = rhs_j (rhs_j = Q_j, or 0 when Q_j is)
  std::vector<GiNaC::ex> divided_by;          ///< a common mass factor divided out of equation j (1 if none)
  /// The constraints the coordinates keep (the constrained formulation): f_k(q) = 0, each with its multiplier
  /// lambda_<name>, which enters equation j as lambda_k df_k/dq_j on the right (L' = L + lambda^T f).
  std::string formulation_kind = "minimal";  ///< "minimal" or "constrained"
  std::vector<std::string> constraint_names;
  std::vector<GiNaC::ex> constraints;
  std::vector<GiNaC::symbol> multipliers;
  /// The direction d_k(q) (n components, in the coordinates) along which constraint k's generalised force
  /// G_k^T lambda_k is reported as its physical force (the rod's tension, the rail's normal force):
  /// force_k = d_k . G_k^T lambda_k. An empty entry (or none at all): the unit normal grad f_k / |grad f_k|, so that
  /// force_k = lambda_k |grad f_k|.
  std::vector<std::vector<GiNaC::ex>> constraint_force_directions;
  /// The velocity (non-holonomic) constraints the system keeps, sum_j a_kj(q, t) q_j' + a0_k(q, t) = 0, each with its
  /// multiplier nu_<name>, which enters equation j as nu_k a_kj on the right (the Lagrange-d'Alembert principle:
  /// the constraint forces do no work in any velocity the constraints allow). Force directions as for the holonomic
  /// ones: force_k = nu_k d_k . a_k, or nu_k |a_k| where none is given.
  std::vector<std::string> velocity_constraint_names;
  std::vector<std::vector<GiNaC::ex>> velocity_constraint_coefficients;
  std::vector<GiNaC::ex> velocity_constraint_terms;
  std::vector<GiNaC::symbol> velocity_multipliers;
  std::vector<std::vector<GiNaC::ex>> velocity_constraint_force_directions;
  /// The one-sided (unilateral) constraints f_k(q) >= 0: kept as holonomic constraints while active (f_k = 0, their
  /// multiplier pushing), released when the multiplier reaches zero, and met with an impact of restitution e_k (an
  /// expression in the parameters, 0 to 1) when f_k reaches 0 from above.
  std::vector<std::string> unilateral_names;
  std::vector<GiNaC::ex> unilateral_constraints;
  std::vector<GiNaC::ex> restitutions;
  /// Each one's force_direction d_k (n entries, or none: the unit normal), as constraint_force_directions.
  std::vector<std::vector<GiNaC::ex>> unilateral_force_directions;
  /// sum_j a_kj q_j' + a0_k, the left-hand side of velocity constraint k.
  GiNaC::ex velocityConstraint(std::size_t k) const;

  /// n, the number of coordinates q (the degrees of freedom M are EquationText::degrees_of_freedom).
  int coordinateCount() const { return static_cast<int>(q.size()); }
  int bodies() const { return static_cast<int>(body_names.size()); }
  /// The name of positions[i]: a particle's, or a body's (its centre of mass).
  std::string pointName(std::size_t i) const;
  /// Every symbol by its plain-text name, for GiNaC's parser.
  GiNaC::symtab symbols() const;
  /// The mass matrix and the rest of the equations: lhs - rhs = sum_k M_jk q_k'' + b_j.
  std::vector<std::vector<GiNaC::ex>> massMatrix() const;
  std::vector<GiNaC::ex> remainder() const;
  /// M row-major, then b: the outputs a compiled program of the equations of motion M q'' + b = 0 writes.
  std::vector<GiNaC::ex> equationsOfMotion() const;
  /// The text forms (plain and LaTeX) of everything a user asks for, each expression whose plain text is longer than
  /// its printedShare of `limit` and `total` replaced by its size (printedText); T, L and the Euler-Lagrange
  /// equations then in the named quantities they are made of (1/2 m |v_bob|^2 + ..., T - U,
  /// d/dt(dL/dq_j_dot) - dL/dq_j = Q_j).
  EquationText text(std::size_t limit = kPrintedLength, std::size_t total = kPrintedTotal) const;
  /// The plain-text lengths of the expressions text() prints (T, U, L, each Q_j and equation, the constraints).
  std::vector<std::size_t> printedLengths() const;
};

/// e as plain text or LaTeX, or, where its plain text is longer than `limit`, what it is: "[1,234 terms, 56,789
/// characters: past the 4,000 printed]".
std::string printedText(const GiNaC::ex& e, bool latex, std::size_t limit = kPrintedLength);

/// Simplifies as a person would: expands, then applies sin^2 + cos^2 = 1 where it shortens the expression.
GiNaC::ex simplifyTrig(const GiNaC::ex& e);
/// A double's exact value as a rational (its mantissa times a power of two). Numbers go into expressions so: GiNaC
/// collects like terms in its operands' order, which follows hash values that differ from process to process, and
/// floating-point coefficients added in another order round differently, while exact ones do not. The compiled
/// programs then round each constant once, and the same in every process (the node and an offline run agree bit for
/// bit).
GiNaC::numeric exactValue(double v);
/// e at `point` as a real number, NaN where it is none (outside its domain, or a division by zero).
double realValueAt(const GiNaC::ex& e, const GiNaC::exmap& point);
/// e with every floating-point number in it replaced by its exactValue (a file's decimal literals).
GiNaC::ex exactNumbers(const GiNaC::ex& e);
/// Plain text in GiNaC's infix syntax (readable back by GiNaC's parser; SymPy with convert_xor for ^).
std::string toText(const GiNaC::ex& e);
/// LaTeX, with \dot{x}, \cos\theta, m_{p}.
std::string toLatex(const GiNaC::ex& e);
/// The Euler-Lagrange part of a derivation, once positions, potential, forces, the gauge and any constraints are set.
/// `direct`: generalised forces given as such, one per coordinate (none: zero), added to Q_j = sum_i F_i . dr_i/dq_j.
/// Time t (timeSymbol()) may appear anywhere; d/dt dL/dq_j' then has its explicit part d2L/dq_j'dt.
void completeDerivation(SymbolicDerivation& d, const std::vector<GiNaC::ex>& masses,
                        const std::vector<std::array<GiNaC::ex, 3>>& forces, const SymbolicOptions& options,
                        const std::vector<GiNaC::ex>& direct = {});

/// Adds to the generalised forces `direct` (Q_j, one per coordinate) those of a load on body `body` of `d` (whose
/// positions and body angles are set): a force (world components) at `point`, given in the body's own axes from its
/// centre of mass, r_P = r_c + R(phi) p, Q_j += F . dr_P/dq_j; and a torque about its centre, Q_j += tau dphi/dq_j.
void addBodyLoad(const SymbolicDerivation& d, std::size_t body, const std::array<GiNaC::ex, 2>& force,
                 const std::array<GiNaC::ex, 2>& point, const GiNaC::ex& torque, std::vector<GiNaC::ex>& direct);

/// The rotation about body axis `axis` (0, 1, 2: x, y, z) by `angle`, row-major.
std::array<GiNaC::ex, 9> elementaryRotation(int axis, const GiNaC::ex& angle);
/// A row-major 3x3 product.
std::array<GiNaC::ex, 9> rotationProduct(const std::array<GiNaC::ex, 9>& a, const std::array<GiNaC::ex, 9>& b);
/// de/dt along the motion: sum_j de/dq_j q_j' + de/dt, over the coordinates of `d`.
GiNaC::ex timeDerivative(const GiNaC::ex& e, const SymbolicDerivation& d);
/// The angular velocity in body axes of R = R_1(a_1) R_2(a_2) ... R_k(a_k), elementary rotations about the body's
/// own axes in turn (intrinsic; `sequence` holds each one's axis and angle(q, t)): Omega = sum_i (R_i+1 ... R_k)^T
/// e_axis_i a_i', which needs no trigonometric simplification.
std::array<GiNaC::ex, 3> sequenceAngularVelocity(const std::vector<std::pair<int, GiNaC::ex>>& sequence,
                                                 const SymbolicDerivation& d);
/// The angular velocity in body axes of any rotation R(q, t): the axial vector of the skew part of R^T R'.
std::array<GiNaC::ex, 3> matrixAngularVelocity(const std::array<GiNaC::ex, 9>& rotation, const SymbolicDerivation& d);

/// Adds to `direct` the generalised forces of a load on body `body` in space (its rotation and angular velocity set):
/// a force (world components) at `point` in the body's axes from its centre of mass, Q_j += F . dr_P/dq_j with
/// r_P = r_c + R p; a torque in world axes, Q_j += tau . domega/dq_j' (omega = R Omega, the angular velocity in world
/// axes); and a torque in the body's axes, Q_j += tau_b . dOmega/dq_j'.
void addSpatialBodyLoad(const SymbolicDerivation& d, std::size_t body, const std::array<GiNaC::ex, 3>& force,
                        const std::array<GiNaC::ex, 3>& point, const std::array<GiNaC::ex, 3>& torque,
                        const std::array<GiNaC::ex, 3>& body_torque, std::vector<GiNaC::ex>& direct);

/// How closely an initial state must satisfy its constraints (f(q0) = 0, G q0' = 0, A q0' + a0 = 0), relative to the
/// size of their terms.
constexpr double kInitialStateTolerance = 1e-9;

/// Checks the velocity constraints of `d` at an initial state (q0, and t = 0, with the parameters' values `at`):
/// defined there, satisfied by the initial velocity, independent of each other and of the kept holonomic
/// constraints' gradients ([G; A] of full rank), and none integrable; calls fail(k, why) for constraint k (k = their
/// count: the set). An integrable one is a holonomic constraint in disguise, (a factor of) df/dt = 0 for some f(q, t):
/// it fixes f(q, t) = f(q0, 0), which removes a coordinate and not only a velocity, so it is refused rather than
/// counted in K_S. Frobenius' condition (w ^ dw = 0 for one constraint, with w = sum_j a_j dq_j + a0 dt; dw_k = 0 on
/// the common kernel for the set; the kept holonomic constraints' df_i among the forms, so that it is judged on their
/// level sets) is judged numerically at the initial state and five points near it, skipping any outside the
/// coordinates' `domains`: integrable at every one of them is integrable. A combination of the constraints being
/// integrable while the set is not (partial integrability) is not detected.
void checkVelocityConstraints(const SymbolicDerivation& d, const GiNaC::exmap& at,
                              const std::vector<double>& initial_position, const std::vector<double>& initial_velocity,
                              const std::vector<std::array<double, 2>>& domains,
                              const std::function<void(std::size_t, const std::string&)>& fail);

namespace detail
{
/// The one symbol of that name, with its LaTeX form: "theta" -> \theta, "m_p" -> m_{p}, "x_dot" -> \dot{x}.
GiNaC::symbol makeSymbol(const std::string& name);

/// A built-in system's bodies in space into `d` (its coordinates and the bodies' names set): each centre of mass as a
/// point of its mass after the particles, its rotation and angular velocity (from its turns, else its matrix), its
/// inertia tensor, and its loads' generalised forces added to `direct`.
template <class System, std::size_t n, std::size_t kInputs>
void addSpatialBodies(const System& system, const std::array<GiNaC::ex, n>& q, const std::array<GiNaC::ex, n>& qd,
                      const std::array<GiNaC::ex, kInputs>& u, SymbolicDerivation& d, std::vector<GiNaC::ex>& masses,
                      std::vector<GiNaC::ex>& direct)
{
  using GiNaC::ex;
  const auto placements = system.bodyPlacements(q);
  const auto inertias = system.bodyInertias();
  for (int b = 0; b < System::kBodies; ++b)
  {
    const auto& placement = placements[b];
    d.positions.push_back({placement.centre.x, placement.centre.y, placement.centre.z});
    if (placement.turns.empty())
    {
      d.body_rotations.push_back(placement.rotation);
      d.body_angular_velocities.push_back(matrixAngularVelocity(placement.rotation, d));
    }
    else
    {
      std::vector<std::pair<int, ex>> turns;
      std::array<ex, 9> rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
      for (const auto& turn : placement.turns)
      {
        turns.emplace_back(turn.axis, turn.angle);
        rotation = rotationProduct(rotation, elementaryRotation(turn.axis, turn.angle));
      }
      d.body_rotations.push_back(rotation);
      d.body_angular_velocities.push_back(sequenceAngularVelocity(turns, d));
    }
    d.body_rotation_matrices.push_back(placement.turns.empty());
    const auto& i = inertias[b].tensor;  // ixx, iyy, izz, ixy, ixz, iyz
    d.body_inertia_tensors.push_back({i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]});
    masses.push_back(inertias[b].mass);
  }
  const auto loads = system.bodyLoads(q, qd, u);
  const auto components = [](const auto& v) { return std::array<ex, 3>{v.x, v.y, v.z}; };
  for (int b = 0; b < System::kBodies; ++b)
    addSpatialBodyLoad(d, b, components(loads[b].force), components(loads[b].point), components(loads[b].torque),
                       components(loads[b].body_torque), direct);
}
}  // namespace detail

/// Time t, the one symbol named "t".
inline GiNaC::symbol timeSymbol()
{
  return detail::makeSymbol("t");
}

/// The derivation of System (a template over its scalar, CartPendulum, ...) with the given options.
template <template <class> class SystemT>
SymbolicDerivation deriveSymbolic(const SymbolicOptions& options = {})
{
  using GiNaC::ex;
  using System = SystemT<ex>;
  constexpr int n = System::kDof;
  SymbolicDerivation d;
  d.system = System::kName;
  d.title = System::kTitle;
  d.particles = System::kParticles;
  d.holonomic_constraints = System::kEliminatedConstraints;

  System system;
  applyParameters(
      system,
      [&](const auto& p)
      {
        d.parameters.push_back(detail::makeSymbol(p.symbol));
        d.parameter_units.push_back(p.unit);
        d.parameter_names.push_back(p.name);
        return ex(d.parameters.back());
      },
      [&](const auto& o)
      {
        const auto it = options.options.find(o.name);
        return it == options.options.end() ? std::string(o.default_value) : it->second;
      });
  if constexpr (HasOptions<System>::value)
    for (const auto& o : System::options())
      d.formulation += (d.formulation.empty() ? "" : ", ") + std::string(o.name) + " = " + o.get(system);
  for (const auto& [name, value] : options.options)
  {
    bool known = false;
    if constexpr (HasOptions<System>::value)
      for (const auto& o : System::options())
        known = known || name == o.name;
    if (!known)
      throw std::invalid_argument(d.system + " has no option '" + name + "'");
  }
  for (const auto& c : System::coordinates())
  {
    d.q.push_back(detail::makeSymbol(c.name));
    d.qd.push_back(detail::makeSymbol(std::string(c.name) + "_dot"));
    d.qdd.push_back(detail::makeSymbol(std::string(c.name) + "_ddot"));
  }
  for (const auto& u : System::inputs())
    d.inputs.push_back(detail::makeSymbol(u.name));
  for (const auto& p : System::particles())
    d.particle_names.push_back(p.name);

  std::array<ex, n> q, qd;
  for (int j = 0; j < n; ++j)
  {
    q[j] = d.q[j];
    qd[j] = d.qd[j];
  }
  std::array<ex, System::kInputs> u;
  for (int k = 0; k < System::kInputs; ++k)
    u[k] = d.inputs[k];

  constexpr bool spatial = DimensionOf<System>::value == 3;
  static_assert(DimensionOf<System>::value == 2 || spatial, "kDimension is 2 (the notes' plane) or 3 (space)");
  d.dimension = DimensionOf<System>::value;
  for (const auto& r : system.positions(q))
    if constexpr (spatial)
      d.positions.push_back({r.x, r.y, r.z});
    else
      d.positions.push_back({r.x, r.y, 0});
  d.potential = system.potential(q);
  std::vector<std::array<ex, 3>> forces;
  for (const auto& f : system.appliedForces(q, qd, u))
    if constexpr (spatial)
      forces.push_back({f.x, f.y, f.z});
    else
      forces.push_back({f.x, f.y, 0});
  std::vector<ex> masses;
  for (const auto& m : system.masses())
    masses.push_back(m);
  std::vector<ex> direct(n, ex(0));
  if constexpr (BodyCount<System>::value > 0)
  {
    for (int b = 0; b < System::kBodies; ++b)
      d.body_names.push_back(System::bodies()[b].name);
    if constexpr (spatial)
      detail::addSpatialBodies(system, q, qd, u, d, masses, direct);
    else
    {
      // A body's centre of mass moves as a point of its mass, after the particles; its angle turns it.
      const auto placements = system.bodyPlacements(q);
      const auto inertias = system.bodyInertias();
      for (int b = 0; b < System::kBodies; ++b)
      {
        d.positions.push_back({placements[b].centre.x, placements[b].centre.y, 0});
        d.body_angles.push_back(placements[b].angle);
        d.body_inertias.push_back(inertias[b].moment);
        masses.push_back(inertias[b].mass);
      }
      const auto loads = system.bodyLoads(q, qd, u);
      for (int b = 0; b < System::kBodies; ++b)
        addBodyLoad(d, b, {loads[b].force.x, loads[b].force.y}, {loads[b].point.x, loads[b].point.y}, loads[b].torque,
                    direct);
    }
  }
  // n = 2N + 3B + E - K_H (3N + 6B + E - K_H in space; K_H those the coordinates eliminate): E, coordinates only a
  // Lagrangian term moves.
  constexpr int points = spatial ? 3 * System::kParticles + 6 * BodyCount<System>::value
                                 : 2 * System::kParticles + 3 * BodyCount<System>::value;
  if constexpr (HasExtraLagrangian<System, ex>::value)
  {
    d.extra_lagrangian = system.extraLagrangian(q, qd, ex(timeSymbol()));
    d.lagrangian_coordinates = n + System::kEliminatedConstraints - points;
  }
  else
    static_assert(n + System::kEliminatedConstraints == points,
                  "kDof, kParticles, kBodies and kEliminatedConstraints disagree: n = 2N + 3B - K_H (3N + 6B - K_H "
                  "in space)");
  if constexpr (IsConstrainedFormulation<System>::value)
    d.formulation_kind = "constrained";
  if constexpr (ConstraintCount<System>::value > 0)
  {
    const auto f = system.constraints(q);
    for (int k = 0; k < ConstraintCount<System>::value; ++k)
    {
      const std::string name = System::constraintInfo()[k].name;
      d.constraint_names.push_back(name);
      d.constraints.push_back(f[k]);
      d.multipliers.push_back(detail::makeSymbol("lambda_" + name));
    }
    for (const auto& direction : system.constraintForceDirections(q))
      d.constraint_force_directions.emplace_back(direction.begin(), direction.end());
  }
  d.holonomic_constraints += ConstraintCount<System>::value;  // K_H counts those kept as well as those eliminated
  if constexpr (VelocityConstraintCount<System>::value > 0)
  {
    const auto constraints = system.velocityConstraints(q);
    const auto directions = system.velocityConstraintForceDirections(q);
    for (int k = 0; k < System::kVelocityConstraints; ++k)
    {
      const std::string name = System::velocityConstraintInfo()[k].name;
      d.velocity_constraint_names.push_back(name);
      d.velocity_constraint_coefficients.emplace_back(constraints[k].coefficients.begin(),
                                                      constraints[k].coefficients.end());
      d.velocity_constraint_terms.push_back(constraints[k].term);
      d.velocity_multipliers.push_back(detail::makeSymbol("nu_" + name));
      d.velocity_constraint_force_directions.emplace_back(directions[k].begin(), directions[k].end());
    }
  }
  d.nonholonomic_constraints = VelocityConstraintCount<System>::value;
  completeDerivation(d, masses, forces, options, direct);
  return d;
}

}  // namespace lagrangian_sim
