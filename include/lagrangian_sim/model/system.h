// The vocabulary a system definition is written in: the notes' terms, nothing else.
//
// A system is a stateless description, templated on the scalar type P of its physical parameters (double for
// simulation, a symbol type for printed equations). It provides, in the notes' plane (e_x, e_y) with e_y up:
//   kName, kTitle, kDof (generalised coordinates n), kParticles (point masses N), kInputs (applied-force inputs),
//   kEliminatedConstraints (K_H: holonomic constraints removed by the choice of coordinates; n = 2N + 3B - K_H),
//   coordinates(), particles(), inputs(), parameters()      metadata with names and SI units
//   a default constructor that calls applyDefaults(*this)   the parameters' defaults come from parameters() only
//   masses()                                                m_i of each particle, kg
//   positions(q)           -> std::array<Vec2<S>, kParticles>     r_i(q), m
//   potential(q)           -> S                                    U(q), J
//   appliedForces(q, q', u)-> std::array<Vec2<S>, kParticles>     F_i, N (mapped to Q_j = sum_i F_i . dr_i/dq_j)
//   kDefaultPosition, kDefaultVelocity, kDefaultStateDescription   an initial state (SI units) and what it does
//   validate()             throws std::invalid_argument naming a bad parameter
//   domainViolation(q)     empty, or why q is outside the coordinates' domain
// and optionally extraLagrangian(q, q', t) -> S, a term added to L = T - U (any L(q, q', t) can be written so),
// options(), a table of non-numeric settings, and kConstraints with constraints(q) -> std::array<S, kConstraints>,
// the holonomic constraints f(q) = 0 the coordinates keep rather than eliminate (notes, "Lagrange multipliers"),
// with constraintInfo() (their names and the force each carries) and constraintForceDirections(q) (see below).
// Planar rigid bodies, optionally: kBodies with
//   bodies()               -> std::array<ParticleInfo, kBodies>        each body's name and description
//   bodyInertias()         -> std::array<BodyInertia<P>, kBodies>      its mass and moment about its centre of mass
//   bodyPlacements(q)      -> std::array<BodyPlacement<S>, kBodies>    its centre r_c(q) and angle phi(q)
//   bodyLoads(q, q', u)    -> std::array<BodyLoad<S>, kBodies>         a force at a point of it, and a torque
// (T gains m |r_c'|^2 / 2 + I phi'^2 / 2 per body; SystemGeometry's frames put a kParticle frame with `body` set at
// its centre, the particle index kParticles + b). In space, optionally: kDimension = 3, and then world axes with z up
// (a system file's `dimension: 3`), Vec3 for Vec2 in positions(q) and appliedForces, n = 3N + 6B - K_H, and bodies
//   bodyInertias()         -> std::array<SpatialBodyInertia<P>, kBodies>    its mass and inertia tensor (URDF's names)
//   bodyPlacements(q)      -> std::array<SpatialBodyPlacement<S>, kBodies>  its centre and orientation R(q)
//   bodyLoads(q, q', u)    -> std::array<SpatialBodyLoad<S>, kBodies>       a force at a point, torques in either axes
// (T gains Omega^T I Omega / 2 per body, Omega its angular velocity in its own axes). Velocity (non-holonomic)
// constraints, optionally:
// kVelocityConstraints with
//   velocityConstraintInfo()              -> std::array<ConstraintInfo, kVelocityConstraints>
//   velocityConstraints(q)                -> std::array<VelocityConstraint<S, kDof>, kVelocityConstraints>
//   velocityConstraintForceDirections(q)  -> std::array<std::array<S, kDof>, kVelocityConstraints>
// sum_j a_j(q) q_j' + a_0(q) = 0, each kept with a multiplier nu_<name> (the Lagrange-d'Alembert principle) and
// counted in K_S; an integrable one is refused when the model is built, as a system file's is (velocityConstraints
// in symbolic_derivation.h), and so is a default state whose velocity breaks one.
// A system's constrained formulation (all Cartesian coordinates of its particles, every constraint kept) derives
// from its minimal one, sharing its parameters, particles and inputs, and names itself in the minimal one's
// ConstrainedFormulation alias; the two must describe the same physics (test_formulations checks it).
// Everything else (T, L, M(q), the Euler-Lagrange equations, q'') is derived from it (symbolic/model_compiler.h). Its
// tf frames and rviz shapes are not physics: SystemGeometry<System> holds them, in built_in_systems/<name>_geometry.h.
// Write constants as integers or ratios of integers (S(0), x / 2): the same code runs on doubles, on dual numbers and
// on GiNaC expressions, where 0.5 would print as a float.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace lagrangian_sim
{
/// A vector in the notes' plane: x along e_x, y along e_y (up). In ROS this is world x and world z (REP-103).
template <class S>
struct Vec2
{
  S x{};
  S y{};
};

/// A generalised coordinate: its name in the notes, its SI unit, what it measures.
struct CoordinateInfo
{
  std::string name;
  std::string unit;
  std::string description;
};

/// A point mass of the system.
struct ParticleInfo
{
  std::string name;
  std::string description;
};

/// A planar rigid body: its centre of mass moves as a particle of its mass (T = m |r_c'|^2 / 2 + I phi'^2 / 2), so
/// the model lists its centre after the particles (Model::particlePositions), and its angle phi(q, t) turns its frame
/// about the plane's normal. The shape is what rviz draws and, when the file gives no inertia, where I comes from:
/// a rod along the body's y axis (angle 0: a vertical rod), a disk in the plane, a box with its edges along the body's
/// axes.
struct BodyInfo
{
  enum Shape
  {
    kNone,      ///< the inertia given as numbers: drawn as a sphere of its mass
    kRod,       ///< size[0] = length; planar: along the body's y axis, I = m L^2 / 12; in space: along its z axis
    kDisk,      ///< size[0] = radius, I = m R^2 / 2; in space its axle along the body's z axis
    kBox,       ///< planar: size = (width along x, height along y), I = m (w^2 + h^2) / 12; in space: (a, b, c)
    kCylinder,  ///< in space: size = (radius, length along the body's z axis)
    kSphere,    ///< in space: size[0] = radius
  };
  std::string name;
  std::string description;
  Shape shape = kNone;
  std::array<double, 3> size{{0.0, 0.0, 0.0}};  ///< m, at the parameters' values
  bool spatial = false;                         ///< a body in space (an orientation), or in the notes' plane (an angle)
};

/// A built-in rigid body's mass (kg) and its moment of inertia about its centre of mass (kg m^2).
template <class P>
struct BodyInertia
{
  P mass;
  P moment;
};

/// Where a built-in rigid body is: its centre of mass r_c(q) and its angle phi(q) about the plane's normal (rad).
template <class S>
struct BodyPlacement
{
  Vec2<S> centre;
  S angle;
};

/// What the inputs do to a built-in rigid body: a force (world components, N) at a point given in the body's own axes
/// from its centre of mass (m), and a torque about its centre (N m, counterclockwise about e_z). Any set of forces on
/// a body comes to one force at its centre and one torque.
template <class S>
struct BodyLoad
{
  Vec2<S> force;
  Vec2<S> point;
  S torque;
};

/// A vector in space, in world axes (z up): a system of kDimension 3.
template <class S>
struct Vec3
{
  S x{};
  S y{};
  S z{};
};

/// A built-in rigid body in space: its mass (kg) and its inertia tensor about its centre of mass in its own axes
/// (kg m^2), {ixx, iyy, izz, ixy, ixz, iyz} as URDF names them (the tensor's entries: I_xy = ixy, not -ixy).
template <class P>
struct SpatialBodyInertia
{
  P mass;
  std::array<P, 6> tensor;
};

/// One turn of an orientation: about the body's own axis `axis` (0, 1, 2: x, y, z) by `angle` (rad).
template <class S>
struct BodyTurn
{
  int axis;
  S angle;
};

/// Where a built-in rigid body in space is: its centre of mass (world axes, m) and its orientation R(q), either as
/// turns about the body's own axes in turn (intrinsic: {{2, psi}, {0, theta}, {2, phi}} for Z-X-Z Euler angles) or,
/// where `turns` is empty, as the matrix `rotation` (row-major; its columns are the body's axes in world axes).
template <class S>
struct SpatialBodyPlacement
{
  Vec3<S> centre;
  std::vector<BodyTurn<S>> turns;
  std::array<S, 9> rotation{};
};

/// What the inputs do to a built-in rigid body in space: a force (world components, N) at a point in the body's own
/// axes from its centre of mass (m), a torque in world axes and a torque in the body's own axes (N m).
template <class S>
struct SpatialBodyLoad
{
  Vec3<S> force;
  Vec3<S> point;
  Vec3<S> torque;
  Vec3<S> body_torque;
};

/// A velocity constraint's left-hand side sum_j a_j(q) q_j' + a_0(q): the coefficients a_j and the term a_0.
template <class S, int kDof>
struct VelocityConstraint
{
  std::array<S, kDof> coefficients;
  S term;
};

/// A holonomic constraint f_k(q) = 0 a formulation keeps: its name, what it says, and the physical force that holds
/// it (the rod's tension, the rail's normal force), which the node reports on constraint_forces. That force is
/// force_k = d_k . (G_k^T lambda_k), the constraint's generalised force G_k^T lambda_k measured along a direction d_k
/// in the coordinates that the system gives (constraintForceDirections): writing f_k as -f_k flips G_k and lambda_k
/// and leaves the force as it is.
struct ConstraintInfo
{
  std::string name;
  std::string description;
  std::string force;  ///< what constraint_forces.forces reports for it, with its sign convention
};

/// An applied-force input (a component of u in appliedForces(q, q', u)).
struct InputInfo
{
  std::string name;
  std::string unit;
  std::string description;
};

/// A tf frame of the system and the joint that attaches it to its parent, in URDF's terms (so that the node's tf and
/// robot_state_publisher with the generated URDF give the same frames). The frame sits at `origin` in its parent's
/// axes and then slides along `axis` (prismatic) or turns about it (revolute, right-handed) by the joint value
/// multiplier * q[coordinate] + offset. Vectors are in ROS axes (x, y, z): for a planar system the notes' plane
/// (e_x, e_y) is the world x-z plane, so translations lie in x-z and rotations are about +-y. A frame with a
/// particle has that particle's r_i(q) as its origin (test_frames checks it against positions(q) for every system).
/// Parents come before their children.
struct FrameInfo
{
  enum Joint
  {
    kFixed,
    kPrismatic,
    kRevolute,
    /// At its particle's r_i(q) itself, in the root frame's axes (parent: the root): a system file's particles,
    /// whose positions are any functions of q and so no chain of one-coordinate joints (and no URDF).
    kParticle,
  };
  std::string name;
  std::string parent;  ///< empty: the root frame (the node's frame_id)
  int particle;        ///< index of the particle at the frame's origin, or -1
  Joint joint;
  int coordinate;                ///< index into q that drives the joint, -1 for a fixed joint
  std::array<double, 3> origin;  ///< joint origin in the parent frame, m
  std::array<double, 3> axis;    ///< unit joint axis in the parent frame (unused for a fixed joint)
  /// The joint value's range (URDF <limit>): the coordinate's domain, infinite where it is unbounded. Informative:
  /// the simulation checks the domain itself (domainViolation).
  std::array<double, 2> limits{{-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()}};
  /// Joint value = multiplier * q[coordinate] + offset. The first frame driven by a coordinate with multiplier 1 and
  /// offset 0 is that coordinate's joint and carries its name; any other one is a URDF <mimic> of it.
  double multiplier = 1.0;
  double offset = 0.0;  ///< m or rad
  /// For a kParticle frame at a rigid body's centre: the body's index (its orientation from
  /// Model::bodyRotationsInWorld turns the frame); -1 for a particle's frame, which keeps the root frame's axes.
  int body = -1;
  /// The joint frame's axes in the parent frame (row-major; URDF's origin rpy), which the axis is in: identity for
  /// the built-in systems, whose frames keep the plane's axes.
  std::array<double, 9> rotation{{1, 0, 0, 0, 1, 0, 0, 0, 1}};
};

/// A shape that draws part of the system in rviz. It sits at the origin of `frame` (empty: the root frame) and so
/// moves with tf; a link or spring runs from its frame's origin to the origin of `to_frame` (empty for other shapes).
struct VisualInfo
{
  enum Kind
  {
    kBox,            ///< size = edge lengths (x, y, z), m
    kSphere,         ///< size[0] = diameter, m
    kCylinder,       ///< size[0] = diameter, size[2] = length along world y (the axle of a wheel), m
    kAxialCylinder,  ///< size[0] = diameter, size[2] = length along its frame's z axis, m
    kLink,           ///< a straight line to to_frame; size[0] = line width, m
    kSpring,         ///< a zig-zag to to_frame whose coils stretch with the length; size = (width, amplitude, coils)
    kRope,  ///< from frame up over a wheel of diameter size[1] at their parent's origin, down to to_frame; size[0] =
            ///< width
  };
  std::string name;
  Kind kind;
  std::string frame;
  std::string to_frame;
  std::array<double, 3> size;
  std::array<float, 4> color;  ///< RGBA, 0..1
  bool trail;                  ///< draw the path of this frame's origin (with ~trail_length)
};

/// A system's tf frames and rviz shapes, apart from its physics: built_in_systems/<name>_geometry.h specialises it for
/// System<double> with
///   static std::vector<FrameInfo> frames(const System&)                    sized from the parameters
///   static std::vector<VisualInfo> visuals(const System&, double density)  bodies of their mass at `density`
/// Declared only, so that a model built for a system whose geometry header is not included does not compile.
template <class System>
struct SystemGeometry;

/// The diameter of a sphere of mass m (kg) and density rho (kg/m^3), m: visual sizes follow the physical parameters.
inline double sphereDiameter(double mass, double density)
{
  return 2.0 * std::cbrt(3.0 * mass / (4.0 * M_PI * density));
}

/// A non-numeric setting with a fixed set of values (the spring pendulum's spring_model, say).
template <class System>
struct OptionInfo
{
  const char* name;
  const char* default_value;
  const char* allowed;  ///< the allowed values, for messages and docs
  const char* description;
  void (*set)(System&, const std::string&);  ///< throws std::invalid_argument naming the option on a bad value
  const char* (*get)(const System&);
};

/// Detects an optional static options() table.
template <class System, class = void>
struct HasOptions : std::false_type
{
};
template <class System>
struct HasOptions<System, std::void_t<decltype(System::options())>> : std::true_type
{
};

/// What values a physical parameter may take.
enum class ParameterDomain
{
  kPositive,     ///< > 0 and finite (masses, lengths, stiffnesses)
  kNonNegative,  ///< >= 0 and finite (rest lengths, gravity)
  kFinite,       ///< any finite value (a system file's parameter with no min)
};

/// A physical parameter: its ROS parameter name, the notes' symbol, SI unit, default, domain and the member it sets.
template <class System, class P>
struct ParameterInfo
{
  const char* name;
  const char* symbol;
  const char* unit;
  double default_value;
  ParameterDomain domain;
  const char* description;
  P System::*member;
};

/// Whether `value` lies in `domain`: the one test, for physical parameters and for any other positive setting.
inline bool inDomain(double value, ParameterDomain domain)
{
  return std::isfinite(value) && (domain == ParameterDomain::kPositive      ? value > 0.0
                                  : domain == ParameterDomain::kNonNegative ? value >= 0.0
                                                                            : true);
}
/// "positive and finite" or "non-negative and finite", for messages.
inline const char* domainText(ParameterDomain domain)
{
  return domain == ParameterDomain::kPositive      ? "positive and finite"
         : domain == ParameterDomain::kNonNegative ? "non-negative and finite"
                                                   : "finite";
}

/// Throws std::invalid_argument naming the parameter unless its value is in its domain.
inline void checkParameter(const char* system, const char* name, const char* symbol, const char* unit, double value,
                           ParameterDomain domain)
{
  if (inDomain(value, domain))
    return;
  std::ostringstream msg;
  msg << system << ": parameter '" << name << "' (" << symbol << ", " << unit << ") must be " << domainText(domain)
      << ", got " << value;
  throw std::invalid_argument(msg.str());
}

/// Validates every parameter of a system instantiated with double parameters, from its parameter table.
template <class System>
void validateParameters(const System& system)
{
  for (const auto& p : System::parameters())
    checkParameter(System::kName, p.name, p.symbol, p.unit, system.*(p.member), p.domain);
}

/// Sets every parameter of `system` to value(spec) and every option to option(spec) (its text): the one place a
/// system's tables are applied, wherever the values come from (the defaults, ROS parameters, a yaml file, symbols).
template <class System, class ValueOf, class OptionOf>
void applyParameters(System& system, const ValueOf& value, const OptionOf& option)
{
  for (const auto& spec : System::parameters())
    system.*(spec.member) = value(spec);
  if constexpr (HasOptions<System>::value)
    for (const auto& spec : System::options())
      spec.set(system, option(spec));
}

/// Every parameter and option at the default its table gives: a system's default constructor.
template <class System>
void applyDefaults(System& system)
{
  using P = std::decay_t<decltype(system.*(System::parameters()[0].member))>;
  applyParameters(
      system, [](const auto& spec) { return P(spec.default_value); },
      [](const auto& spec) { return std::string(spec.default_value); });
}

/// Detects an optional extraLagrangian(q, q', t) member, the hook for Lagrangians that are not T - U of particles.
template <class System, class S, class = void>
struct HasExtraLagrangian : std::false_type
{
};
template <class System, class S>
struct HasExtraLagrangian<System, S,
                          std::void_t<decltype(std::declval<const System&>().extraLagrangian(
                              std::declval<const std::array<S, System::kDof>&>(),
                              std::declval<const std::array<S, System::kDof>&>(), std::declval<const S&>()))>>
    : std::true_type
{
};

/// m, the number of holonomic constraints a system keeps: System::kConstraints, or 0 when it declares none.
template <class System, class = void>
struct ConstraintCount : std::integral_constant<int, 0>
{
};
template <class System>
struct ConstraintCount<System, std::void_t<decltype(System::kConstraints)>>
    : std::integral_constant<int, System::kConstraints>
{
};

/// B, the number of planar rigid bodies of a system: System::kBodies, or 0 when it declares none.
template <class System, class = void>
struct BodyCount : std::integral_constant<int, 0>
{
};
template <class System>
struct BodyCount<System, std::void_t<decltype(System::kBodies)>> : std::integral_constant<int, System::kBodies>
{
};

/// A system's dimension: System::kDimension (3: in space), or 2, the notes' plane, when it declares none.
template <class System, class = void>
struct DimensionOf : std::integral_constant<int, 2>
{
};
template <class System>
struct DimensionOf<System, std::void_t<decltype(System::kDimension)>> : std::integral_constant<int, System::kDimension>
{
};

/// K_S, the number of velocity constraints a system keeps: System::kVelocityConstraints, or 0 when it declares none.
template <class System, class = void>
struct VelocityConstraintCount : std::integral_constant<int, 0>
{
};
template <class System>
struct VelocityConstraintCount<System, std::void_t<decltype(System::kVelocityConstraints)>>
    : std::integral_constant<int, System::kVelocityConstraints>
{
};

/// Detects a constrained formulation: a system with a Minimal alias (the minimal formulation it derives from).
template <class System, class = void>
struct IsConstrainedFormulation : std::false_type
{
};
template <class System>
struct IsConstrainedFormulation<System, std::void_t<typename System::Minimal>> : std::true_type
{
};

}  // namespace lagrangian_sim
