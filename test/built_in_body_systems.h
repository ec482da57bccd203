// Built-in definitions (C++ templates over their scalar, as in built_in_systems/) of the system files' examples: the
// knife edge (a body, a force at a point, a torque and a velocity constraint), the vertical rolling disk (a body, two
// velocity constraints and a Lagrangian term of the disk's spin), the physical pendulum (a rod on a pivot pushed at
// its free end), and in space Lagrange's top (turns about its own axes, torques in world and body axes), the 3-D rod
// pendulum (a rotation matrix, a force at a point) and a spherical pendulum (a particle in space). test_built_in_bodies
// checks that each derives the same model as its file, through the same derivation and evaluator; and two knife edges
// that must be refused: one whose velocity constraint is integrable, one whose default state breaks its constraint.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "lagrangian_sim/model/system.h"

namespace lagrangian_sim
{
namespace testing
{
/// A built-in system with no particles: the parts of the vocabulary they would fill, empty (in the plane, or in space
/// for kDimension 3).
template <class P, int kDof, int kDimension = 2>
struct WithoutParticles
{
  template <class S>
  using Point = std::conditional_t<kDimension == 3, Vec3<S>, Vec2<S>>;
  static constexpr int kParticles = 0;
  static const std::array<ParticleInfo, 0>& particles()
  {
    static const std::array<ParticleInfo, 0> p{};
    return p;
  }
  std::array<P, 0> masses() const { return {}; }
  template <class S>
  std::array<Point<S>, 0> positions(const std::array<S, kDof>& /*q*/) const
  {
    return {};
  }
  template <class S, std::size_t kInputs>
  std::array<Point<S>, 0> appliedForces(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                        const std::array<S, kInputs>& /*u*/) const
  {
    return {};
  }
  static std::string domainViolation(const std::array<double, kDof>& /*q*/) { return {}; }
};

/// system_files/knife_edge.yaml: a skate on an incline, its blade kept from sliding sideways.
template <class P = double>
struct KnifeEdge : WithoutParticles<P, 3>
{
  static constexpr const char* kName = "knife_edge";
  static constexpr const char* kTitle = "Knife edge on an inclined plane";
  static constexpr int kDof = 3;
  static constexpr int kInputs = 2;
  static constexpr int kEliminatedConstraints = 0;
  static constexpr int kBodies = 1;
  static constexpr int kVelocityConstraints = 1;
  static constexpr const char* kDefaultStateDescription = "moving downhill at 1 m/s, turning at 2 rad/s";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.0, 0.0, 0.0}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{1.0, 0.0, 2.0}};

  P mass, inertia, incline, gravity;

  KnifeEdge() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{
        {{"x", "m", "the contact point down the slope"},
         {"y", "m", "the contact point across the slope"},
         {"theta", "rad", "the blade's heading from the downhill direction"}}};
    return c;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{
        {{"tau", "N m", "steering torque about the plane's normal"}, {"push", "N", "push along the blade"}}};
    return u;
  }
  static const std::array<ParameterInfo<KnifeEdge, P>, 4>& parameters()
  {
    static const std::array<ParameterInfo<KnifeEdge, P>, 4> t{{
        {"m", "m", "kg", 1.0, ParameterDomain::kPositive, "the skate's mass", &KnifeEdge::mass},
        {"I_c", "I_c", "kg m^2", 0.01, ParameterDomain::kPositive, "its moment of inertia about the normal",
         &KnifeEdge::inertia},
        {"alpha", "alpha", "rad", 0.3, ParameterDomain::kFinite, "the incline's angle", &KnifeEdge::incline},
        {"g", "g", "m/s^2", 9.81, ParameterDomain::kFinite, "", &KnifeEdge::gravity},
    }};
    return t;
  }
  static const std::array<ParticleInfo, kBodies>& bodies()
  {
    static const std::array<ParticleInfo, kBodies> b{{{"skate", ""}}};
    return b;
  }
  std::array<BodyInertia<P>, kBodies> bodyInertias() const { return {{{mass, inertia}}}; }
  template <class S>
  std::array<BodyPlacement<S>, kBodies> bodyPlacements(const std::array<S, kDof>& q) const
  {
    return {{{{q[0], q[1]}, q[2]}}};
  }
  template <class S>
  std::array<BodyLoad<S>, kBodies> bodyLoads(const std::array<S, kDof>& q, const std::array<S, kDof>& /*qd*/,
                                             const std::array<S, kInputs>& u) const
  {
    using std::cos;
    using std::sin;
    return {{{{u[1] * cos(q[2]), u[1] * sin(q[2])}, {S(0), S(0)}, u[0]}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::sin;
    return -mass * gravity * sin(incline) * q[0];
  }
  static const std::array<ConstraintInfo, kVelocityConstraints>& velocityConstraintInfo()
  {
    static const std::array<ConstraintInfo, kVelocityConstraints> c{
        {{"blade", "the blade does not slide sideways",
          "the plane's lateral force on the blade, N, along its left normal (-sin(theta), cos(theta))"}}};
    return c;
  }
  template <class S>
  std::array<VelocityConstraint<S, kDof>, kVelocityConstraints> velocityConstraints(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    return {{{{-sin(q[2]), cos(q[2]), S(0)}, S(0)}}};
  }
  template <class S>
  std::array<std::array<S, kDof>, kVelocityConstraints> velocityConstraintForceDirections(
      const std::array<S, kDof>& q) const
  {
    return {{velocityConstraints(q)[0].coefficients}};
  }
  void validate() const { validateParameters(*this); }
};

/// system_files/rolling_disk.yaml, steered by a torque about the vertical (the file's tau_steer; its torque about the
/// axle is a generalised force on phi, which a built-in system writes as a Lagrangian or not at all).
template <class P = double>
struct RollingDisk : WithoutParticles<P, 4>
{
  static constexpr const char* kName = "rolling_disk";
  static constexpr const char* kTitle = "Vertical disk rolling on a plane";
  static constexpr int kDof = 4;
  static constexpr int kInputs = 1;
  static constexpr int kEliminatedConstraints = 0;
  static constexpr int kBodies = 1;
  static constexpr int kVelocityConstraints = 2;
  static constexpr const char* kDefaultStateDescription = "rolling at 5 rad/s, turning at 1 rad/s: a circle of 1.5 m";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.0, 0.0, 0.0, 0.0}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{1.5, 0.0, 1.0, 5.0}};

  P mass, radius;

  RollingDisk() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"x", "m", "the contact point along e_x"},
                                                     {"y", "m", "the contact point along e_y"},
                                                     {"theta", "rad", "the heading from e_x"},
                                                     {"phi", "rad", "the rolling angle"}}};
    return c;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{{{"tau_steer", "N m", "torque about the vertical"}}};
    return u;
  }
  static const std::array<ParameterInfo<RollingDisk, P>, 2>& parameters()
  {
    static const std::array<ParameterInfo<RollingDisk, P>, 2> t{{
        {"m", "m", "kg", 1.0, ParameterDomain::kPositive, "the disk's mass", &RollingDisk::mass},
        {"R", "R", "m", 0.3, ParameterDomain::kPositive, "its radius", &RollingDisk::radius},
    }};
    return t;
  }
  static const std::array<ParticleInfo, kBodies>& bodies()
  {
    static const std::array<ParticleInfo, kBodies> b{{{"disk", ""}}};
    return b;
  }
  std::array<BodyInertia<P>, kBodies> bodyInertias() const { return {{{mass, mass * radius * radius / 4}}}; }
  template <class S>
  std::array<BodyPlacement<S>, kBodies> bodyPlacements(const std::array<S, kDof>& q) const
  {
    return {{{{q[0], q[1]}, q[2]}}};
  }
  template <class S>
  std::array<BodyLoad<S>, kBodies> bodyLoads(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                             const std::array<S, kInputs>& u) const
  {
    return {{{{S(0), S(0)}, {S(0), S(0)}, u[0]}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& /*q*/) const
  {
    return S(0);
  }
  // The spin about the axle, which no planar point or body carries: (m R^2 / 2) phi'^2 / 2.
  template <class S>
  S extraLagrangian(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& qd, const S& /*t*/) const
  {
    return mass * radius * radius / 4 * qd[3] * qd[3];
  }
  static const std::array<ConstraintInfo, kVelocityConstraints>& velocityConstraintInfo()
  {
    static const std::array<ConstraintInfo, kVelocityConstraints> c{
        {{"roll_x", "rolling without slipping, along e_x", "the ground's friction force on the disk along e_x, N"},
         {"roll_y", "rolling without slipping, along e_y", "the ground's friction force on the disk along e_y, N"}}};
    return c;
  }
  template <class S>
  std::array<VelocityConstraint<S, kDof>, kVelocityConstraints> velocityConstraints(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    return {{{{S(1), S(0), S(0), -radius * cos(q[2])}, S(0)}, {{S(0), S(1), S(0), -radius * sin(q[2])}, S(0)}}};
  }
  template <class S>
  std::array<std::array<S, kDof>, kVelocityConstraints> velocityConstraintForceDirections(
      const std::array<S, kDof>& /*q*/) const
  {
    return {{{S(1), S(0), S(0), S(0)}, {S(0), S(1), S(0), S(0)}}};
  }
  void validate() const { validateParameters(*this); }
};

/// system_files/physical_pendulum.yaml: a uniform rod on a pivot at its top end, its angle from the downward vertical.
template <class P = double>
struct PhysicalPendulum : WithoutParticles<P, 1>
{
  static constexpr const char* kName = "physical_pendulum";
  static constexpr const char* kTitle = "Physical pendulum (a uniform rod on a pivot)";
  static constexpr int kDof = 1;
  static constexpr int kInputs = 2;
  static constexpr int kEliminatedConstraints = 2;  // the pivot holds the rod's top end
  static constexpr int kBodies = 1;
  static constexpr const char* kDefaultStateDescription = "released at rest 0.3 rad from hanging";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.3}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0}};

  P mass, length, gravity;

  PhysicalPendulum() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"theta", "rad", "the rod's angle from the downward vertical"}}};
    return c;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{
        {{"tau", "N m", "torque on the rod"}, {"push", "N", "horizontal push at the free end"}}};
    return u;
  }
  static const std::array<ParameterInfo<PhysicalPendulum, P>, 3>& parameters()
  {
    static const std::array<ParameterInfo<PhysicalPendulum, P>, 3> t{{
        {"m", "m", "kg", 1.0, ParameterDomain::kPositive, "the rod's mass", &PhysicalPendulum::mass},
        {"L", "L", "m", 1.0, ParameterDomain::kPositive, "the rod's length", &PhysicalPendulum::length},
        {"g", "g", "m/s^2", 9.81, ParameterDomain::kFinite, "", &PhysicalPendulum::gravity},
    }};
    return t;
  }
  static const std::array<ParticleInfo, kBodies>& bodies()
  {
    static const std::array<ParticleInfo, kBodies> b{{{"rod", ""}}};
    return b;
  }
  // A uniform rod: m L^2 / 12 about its centre.
  std::array<BodyInertia<P>, kBodies> bodyInertias() const { return {{{mass, mass * length * length / 12}}}; }
  template <class S>
  std::array<BodyPlacement<S>, kBodies> bodyPlacements(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    return {{{{length / 2 * sin(q[0]), -length / 2 * cos(q[0])}, q[0]}}};
  }
  template <class S>
  std::array<BodyLoad<S>, kBodies> bodyLoads(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                             const std::array<S, kInputs>& u) const
  {
    return {{{{u[1], S(0)}, {S(0), -length / 2}, u[0]}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::cos;
    return -mass * gravity * length / 2 * cos(q[0]);
  }
  void validate() const { validateParameters(*this); }
};

/// system_files/heavy_top.yaml: Lagrange's heavy symmetric top in space, its tip on a fixed pivot, Z-X-Z Euler angles
/// about its own axes, a torque about the vertical (world axes) and one about its symmetry axis (its own).
template <class P = double>
struct HeavyTop : WithoutParticles<P, 3, 3>
{
  static constexpr const char* kName = "heavy_top";
  static constexpr const char* kTitle = "Lagrange's heavy symmetric top";
  static constexpr int kDimension = 3;
  static constexpr int kDof = 3;
  static constexpr int kInputs = 2;
  static constexpr int kEliminatedConstraints = 3;  // the pivot holds the tip
  static constexpr int kBodies = 1;
  static constexpr const char* kDefaultStateDescription = "tilted 0.5 rad, spinning at 150 rad/s";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.0, 0.5, 0.0}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0, 0.0, 150.0}};

  P mass, length, transverse, axial, gravity;

  HeavyTop() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{{{"psi", "rad", "precession about the vertical"},
                                                     {"theta", "rad", "tilt of the symmetry axis from the vertical"},
                                                     {"phi", "rad", "spin about the symmetry axis"}}};
    return c;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{{{"tau_z", "N m", "torque about the vertical (world z)"},
                                                   {"tau_spin", "N m", "torque about the symmetry axis"}}};
    return u;
  }
  static const std::array<ParameterInfo<HeavyTop, P>, 5>& parameters()
  {
    static const std::array<ParameterInfo<HeavyTop, P>, 5> t{{
        {"m", "m", "kg", 0.5, ParameterDomain::kPositive, "mass of the top", &HeavyTop::mass},
        {"l", "l", "m", 0.05, ParameterDomain::kPositive, "pivot to centre of mass", &HeavyTop::length},
        {"I_1", "I_1", "kg m^2", 3.125e-4, ParameterDomain::kPositive, "transverse moment", &HeavyTop::transverse},
        {"I_3", "I_3", "kg m^2", 6.25e-4, ParameterDomain::kPositive, "axial moment", &HeavyTop::axial},
        {"g", "g", "m/s^2", 9.81, ParameterDomain::kFinite, "", &HeavyTop::gravity},
    }};
    return t;
  }
  static const std::array<ParticleInfo, kBodies>& bodies()
  {
    static const std::array<ParticleInfo, kBodies> b{{{"top", ""}}};
    return b;
  }
  std::array<SpatialBodyInertia<P>, kBodies> bodyInertias() const
  {
    return {{{mass, {transverse, transverse, axial, P(0), P(0), P(0)}}}};
  }
  // Its centre at R (0, 0, l), R = R_z(psi) R_x(theta) R_z(phi).
  template <class S>
  std::array<SpatialBodyPlacement<S>, kBodies> bodyPlacements(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    SpatialBodyPlacement<S> top;
    top.centre = {length * sin(q[0]) * sin(q[1]), -length * cos(q[0]) * sin(q[1]), length * cos(q[1])};
    top.turns = {{2, q[0]}, {0, q[1]}, {2, q[2]}};
    return {{top}};
  }
  template <class S>
  std::array<SpatialBodyLoad<S>, kBodies> bodyLoads(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                                    const std::array<S, kInputs>& u) const
  {
    const Vec3<S> zero{S(0), S(0), S(0)};
    return {{{zero, zero, {S(0), S(0), u[0]}, {S(0), S(0), u[1]}}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::cos;
    return mass * gravity * length * cos(q[1]);
  }
  void validate() const { validateParameters(*this); }
};

/// system_files/rod_pendulum_3d.yaml: a uniform rod on a pivot at its top end, free to swing in space, its
/// orientation given as a matrix (R_z(phi) R_y(-theta)), pushed along world x at its free end.
template <class P = double>
struct RodPendulum3d : WithoutParticles<P, 2, 3>
{
  static constexpr const char* kName = "rod_pendulum_3d";
  static constexpr const char* kTitle = "Rod pendulum in 3-D";
  static constexpr int kDimension = 3;
  static constexpr int kDof = 2;
  static constexpr int kInputs = 1;
  static constexpr int kEliminatedConstraints = 4;  // the pivot, and no turn about the rod's own axis
  static constexpr int kBodies = 1;
  static constexpr const char* kDefaultStateDescription = "a conical swing at 0.6 rad";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.6, 0.0}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0, 4.222453155222535}};

  P mass, length, gravity;

  RodPendulum3d() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{
        {{"theta", "rad", "the rod's angle from the downward vertical"}, {"phi", "rad", "its azimuth"}}};
    return c;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{{{"F", "N", "push along world x at the free end"}}};
    return u;
  }
  static const std::array<ParameterInfo<RodPendulum3d, P>, 3>& parameters()
  {
    static const std::array<ParameterInfo<RodPendulum3d, P>, 3> t{{
        {"m", "m", "kg", 1.0, ParameterDomain::kPositive, "the rod's mass", &RodPendulum3d::mass},
        {"L", "L", "m", 1.0, ParameterDomain::kPositive, "the rod's length", &RodPendulum3d::length},
        {"g", "g", "m/s^2", 9.81, ParameterDomain::kFinite, "", &RodPendulum3d::gravity},
    }};
    return t;
  }
  static const std::array<ParticleInfo, kBodies>& bodies()
  {
    static const std::array<ParticleInfo, kBodies> b{{{"rod", ""}}};
    return b;
  }
  // A thin rod along its z axis: m L^2 / 12 about the transverse axes, nothing about its own.
  std::array<SpatialBodyInertia<P>, kBodies> bodyInertias() const
  {
    const P transverse = mass * length * length / 12;
    return {{{mass, {transverse, transverse, P(0), P(0), P(0), P(0)}}}};
  }
  template <class S>
  std::array<SpatialBodyPlacement<S>, kBodies> bodyPlacements(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    const S ct = cos(q[0]), st = sin(q[0]), cp = cos(q[1]), sp = sin(q[1]);
    SpatialBodyPlacement<S> rod;
    rod.centre = {length / 2 * st * cp, length / 2 * st * sp, -length / 2 * ct};
    rod.rotation = {cp * ct, -sp, -cp * st, sp * ct, cp, -sp * st, st, S(0), ct};  // R_z(phi) R_y(-theta)
    return {{rod}};
  }
  template <class S>
  std::array<SpatialBodyLoad<S>, kBodies> bodyLoads(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                                    const std::array<S, kInputs>& u) const
  {
    const Vec3<S> zero{S(0), S(0), S(0)};
    return {{{{u[0], S(0), S(0)}, {S(0), S(0), -length / 2}, zero, zero}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::cos;
    return -mass * gravity * length / 2 * cos(q[0]);
  }
  void validate() const { validateParameters(*this); }
};

/// A spherical pendulum: a bob in space on a massless rod from a fixed pivot, pushed along world y; its file is in
/// test_built_in_bodies.
template <class P = double>
struct SphericalPendulum
{
  static constexpr const char* kName = "spherical_pendulum";
  static constexpr const char* kTitle = "Spherical pendulum";
  static constexpr int kDimension = 3;
  static constexpr int kDof = 2;
  static constexpr int kParticles = 1;
  static constexpr int kInputs = 1;
  static constexpr int kEliminatedConstraints = 1;  // the rod
  static constexpr const char* kDefaultStateDescription = "a conical swing at 0.6 rad";
  static constexpr std::array<double, kDof> kDefaultPosition{{0.6, 0.0}};
  static constexpr std::array<double, kDof> kDefaultVelocity{{0.0, 4.0}};

  P mass, length, gravity;

  SphericalPendulum() { applyDefaults(*this); }

  static const std::array<CoordinateInfo, kDof>& coordinates()
  {
    static const std::array<CoordinateInfo, kDof> c{
        {{"theta", "rad", "the rod's angle from the downward vertical"}, {"phi", "rad", "its azimuth"}}};
    return c;
  }
  static const std::array<ParticleInfo, kParticles>& particles()
  {
    static const std::array<ParticleInfo, kParticles> p{{{"bob", ""}}};
    return p;
  }
  static const std::array<InputInfo, kInputs>& inputs()
  {
    static const std::array<InputInfo, kInputs> u{{{"F", "N", "push on the bob along world y"}}};
    return u;
  }
  static const std::array<ParameterInfo<SphericalPendulum, P>, 3>& parameters()
  {
    static const std::array<ParameterInfo<SphericalPendulum, P>, 3> t{{
        {"m", "m", "kg", 1.0, ParameterDomain::kPositive, "the bob's mass", &SphericalPendulum::mass},
        {"l", "l", "m", 1.0, ParameterDomain::kPositive, "the rod's length", &SphericalPendulum::length},
        {"g", "g", "m/s^2", 9.81, ParameterDomain::kFinite, "", &SphericalPendulum::gravity},
    }};
    return t;
  }
  std::array<P, kParticles> masses() const { return {mass}; }
  template <class S>
  std::array<Vec3<S>, kParticles> positions(const std::array<S, kDof>& q) const
  {
    using std::cos;
    using std::sin;
    return {{{length * sin(q[0]) * cos(q[1]), length * sin(q[0]) * sin(q[1]), -length * cos(q[0])}}};
  }
  template <class S>
  std::array<Vec3<S>, kParticles> appliedForces(const std::array<S, kDof>& /*q*/, const std::array<S, kDof>& /*qd*/,
                                                const std::array<S, kInputs>& u) const
  {
    return {{{S(0), u[0], S(0)}}};
  }
  template <class S>
  S potential(const std::array<S, kDof>& q) const
  {
    using std::cos;
    return -mass * gravity * length * cos(q[0]);
  }
  void validate() const { validateParameters(*this); }
  static std::string domainViolation(const std::array<double, kDof>& /*q*/) { return {}; }
};

/// A knife edge whose heading is held, theta' = 0: the time derivative of theta, integrable, so refused.
template <class P = double>
struct HeldHeading : KnifeEdge<P>
{
  static constexpr std::array<double, 3> kDefaultVelocity{{1.0, 0.0, 0.0}};
  template <class S>
  std::array<VelocityConstraint<S, 3>, 1> velocityConstraints(const std::array<S, 3>& /*q*/) const
  {
    return {{{{S(0), S(0), S(1)}, S(0)}}};
  }
  template <class S>
  std::array<std::array<S, 3>, 1> velocityConstraintForceDirections(const std::array<S, 3>& /*q*/) const
  {
    return {{{S(0), S(0), S(1)}}};
  }
};

/// A knife edge whose default state slides sideways, across its blade.
template <class P = double>
struct SkiddingKnifeEdge : KnifeEdge<P>
{
  static constexpr std::array<double, 3> kDefaultVelocity{{0.0, 1.0, 0.0}};
};

/// One frame at each particle, one at each body's centre of mass turned by its orientation, and no shapes: enough for
/// a model.
template <class System>
struct BodyFrames
{
  static std::vector<FrameInfo> frames(const System&)
  {
    std::vector<FrameInfo> out;
    for (int i = 0; i < System::kParticles; ++i)
      out.push_back({System::particles()[i].name, "", i, FrameInfo::kParticle, -1, {{0, 0, 0}}, {{0, 0, 0}}});
    if constexpr (BodyCount<System>::value > 0)
      for (int b = 0; b < System::kBodies; ++b)
      {
        FrameInfo frame{
            System::bodies()[b].name, "", System::kParticles + b, FrameInfo::kParticle, -1, {{0, 0, 0}}, {{0, 0, 0}}};
        frame.body = b;
        out.push_back(frame);
      }
    return out;
  }
  static std::vector<VisualInfo> visuals(const System&, double /*density*/) { return {}; }
};

}  // namespace testing

template <>
struct SystemGeometry<testing::KnifeEdge<double>> : testing::BodyFrames<testing::KnifeEdge<double>>
{
};
template <>
struct SystemGeometry<testing::RollingDisk<double>> : testing::BodyFrames<testing::RollingDisk<double>>
{
};
template <>
struct SystemGeometry<testing::PhysicalPendulum<double>> : testing::BodyFrames<testing::PhysicalPendulum<double>>
{
};
template <>
struct SystemGeometry<testing::HeavyTop<double>> : testing::BodyFrames<testing::HeavyTop<double>>
{
};
template <>
struct SystemGeometry<testing::RodPendulum3d<double>> : testing::BodyFrames<testing::RodPendulum3d<double>>
{
};
template <>
struct SystemGeometry<testing::SphericalPendulum<double>> : testing::BodyFrames<testing::SphericalPendulum<double>>
{
};
template <>
struct SystemGeometry<testing::HeldHeading<double>> : testing::BodyFrames<testing::HeldHeading<double>>
{
};
template <>
struct SystemGeometry<testing::SkiddingKnifeEdge<double>> : testing::BodyFrames<testing::SkiddingKnifeEdge<double>>
{
};

}  // namespace lagrangian_sim
