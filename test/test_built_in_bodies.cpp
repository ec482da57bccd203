// Rigid bodies and velocity constraints written as built-in systems (C++ definitions, built_in_body_systems.h) rather
// than as system files: each derives the same equations and the same model as its file (the knife edge, the rolling
// disk, the physical pendulum; in space the heavy top, the 3-D rod pendulum and a spherical pendulum), the knife edge
// follows its closed form, and a built-in velocity constraint that is integrable, or a default state that breaks one,
// is refused by name when the model is built.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "built_in_body_systems.h"
#include "lagrangian_sim/integrators/constrained_dynamics.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "test_support.h"
#include "velocity_constraint_references.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
SystemFile exampleFile(const std::string& name)
{
  return readSystemFile(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name + ".yaml");
}

// a = b, symbolically: sin(-x) = -sin(x) and cos(-x) = cos(x) first (GiNaC keeps a file's turn by -theta as it is).
bool same(const GiNaC::ex& a, const GiNaC::ex& b)
{
  const GiNaC::ex x = GiNaC::wild();
  const GiNaC::lst even_odd{GiNaC::sin(-x) == -GiNaC::sin(x), GiNaC::cos(-x) == GiNaC::cos(x)};
  return simplifyTrig(GiNaC::normal((a - b).subs(even_odd))).is_zero();
}

// The built-in's derivation against the file's, expression by expression (the symbols of a name are one symbol):
// the counts, T, U, L, each Euler-Lagrange equation with its generalised forces and multipliers, the bodies' angles
// and inertias, and the velocity constraints with their force directions. The file's inputs the built-in does not
// have are set to zero.
void expectSameDerivation(const SymbolicDerivation& built_in, const SymbolicDerivation& given)
{
  GiNaC::exmap unmatched;
  for (const GiNaC::symbol& u : given.inputs)
    if (std::none_of(built_in.inputs.begin(), built_in.inputs.end(),
                     [&](const GiNaC::symbol& v) { return v.get_name() == u.get_name(); }))
      unmatched[u] = 0;
  SymbolicDerivation file = given;
  for (auto* group : {&file.generalized_forces, &file.lhs, &file.rhs})
    for (GiNaC::ex& e : *group)
      e = e.subs(unmatched);
  EXPECT_EQ(built_in.lagrangian_coordinates, file.lagrangian_coordinates);
  EXPECT_EQ(built_in.particles, file.particles);
  EXPECT_EQ(built_in.bodies(), file.bodies());
  EXPECT_EQ(built_in.body_names, file.body_names);
  EXPECT_EQ(built_in.holonomic_constraints, file.holonomic_constraints);
  EXPECT_EQ(built_in.nonholonomic_constraints, file.nonholonomic_constraints);
  EXPECT_EQ(built_in.velocity_constraint_names, file.velocity_constraint_names);
  EXPECT_TRUE(same(built_in.kinetic + built_in.extra_lagrangian, file.kinetic + file.extra_lagrangian));
  EXPECT_TRUE(same(built_in.potential, file.potential));
  EXPECT_TRUE(same(built_in.lagrangian, file.lagrangian));
  ASSERT_EQ(built_in.lhs.size(), file.lhs.size());
  for (std::size_t j = 0; j < file.lhs.size(); ++j)
  {
    EXPECT_TRUE(same(built_in.generalized_forces[j], file.generalized_forces[j])) << "Q_" << j;
    EXPECT_TRUE(same((built_in.lhs[j] - built_in.rhs[j]) * built_in.divided_by[j],
                     (file.lhs[j] - file.rhs[j]) * file.divided_by[j]))
        << "equation " << j;
  }
  ASSERT_EQ(built_in.body_angles.size(), file.body_angles.size());
  for (std::size_t b = 0; b < file.body_angles.size(); ++b)
  {
    EXPECT_TRUE(same(built_in.body_angles[b], file.body_angles[b]));
    EXPECT_TRUE(same(built_in.body_inertias[b], file.body_inertias[b]));
  }
  EXPECT_EQ(built_in.dimension, file.dimension);
  ASSERT_EQ(built_in.body_rotations.size(), file.body_rotations.size());
  for (std::size_t b = 0; b < file.body_rotations.size(); ++b)
    for (int k = 0; k < 9; ++k)
    {
      EXPECT_TRUE(same(built_in.body_rotations[b][k], file.body_rotations[b][k]))
          << "R_" << b << "[" << k << "]: " << built_in.body_rotations[b][k] << " against "
          << file.body_rotations[b][k];
      EXPECT_TRUE(same(built_in.body_inertia_tensors[b][k], file.body_inertia_tensors[b][k]))
          << built_in.body_inertia_tensors[b][k] << " against " << file.body_inertia_tensors[b][k];
    }
  ASSERT_EQ(built_in.positions.size(), file.positions.size());
  for (std::size_t i = 0; i < file.positions.size(); ++i)
    for (int c = 0; c < 3; ++c)
      EXPECT_TRUE(same(built_in.positions[i][c], file.positions[i][c])) << "r_" << i << "[" << c << "]";
  for (std::size_t k = 0; k < file.velocity_constraint_names.size(); ++k)
  {
    EXPECT_TRUE(same(built_in.velocityConstraint(k), file.velocityConstraint(k))) << file.velocity_constraint_names[k];
    for (std::size_t j = 0; j < file.q.size(); ++j)
      EXPECT_TRUE(
          same(built_in.velocity_constraint_force_directions[k][j], file.velocity_constraint_force_directions[k][j]));
  }
}

// Both models at random states (on the velocity constraints: q' = (I - A^+ A) w + the least-norm solution) and inputs
// (the file's `file_input` columns of the built-in's): q'', the multipliers and constraint forces, T, U, the bodies'
// centres and angles, the constraint values, each to 1e-12 relative.
void expectSameModel(const Model& built_in, const Model& file, const std::vector<int>& file_input)
{
  ASSERT_EQ(built_in.coordinateCount(), file.coordinateCount());
  EXPECT_EQ(built_in.velocityConstraintCount(), file.velocityConstraintCount());
  EXPECT_EQ(built_in.description().bodies.size(), file.description().bodies.size());
  ASSERT_EQ(built_in.description().velocity_constraints.size(), file.description().velocity_constraints.size());
  for (std::size_t k = 0; k < file.description().velocity_constraints.size(); ++k)
    EXPECT_EQ(built_in.description().velocity_constraints[k].name, file.description().velocity_constraints[k].name);
  const int n = file.coordinateCount(), s = file.velocityConstraintCount();
  const auto built_in_workspace = built_in.makeWorkspace();
  const auto file_workspace = file.makeWorkspace();
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial)
  {
    Eigen::VectorXd q(n), w(n);
    for (int j = 0; j < n; ++j)
    {
      q[j] = uniform(rng, -2, 2);
      w[j] = uniform(rng, -2, 2);
    }
    Eigen::VectorXd qd = w;
    if (s > 0)
    {
      Eigen::VectorXd c(s), gamma(s);
      Eigen::MatrixXd a(s, n), dc(s, n);
      file.velocityConstraints(*file_workspace, q.data(), w.data(), 0.0, c.data(), a.data(), gamma.data(), dc.data());
      qd = w - a.completeOrthogonalDecomposition().solve(c);
    }
    Eigen::VectorXd u(built_in.inputCount()), v = Eigen::VectorXd::Zero(file.inputCount());
    for (int k = 0; k < built_in.inputCount(); ++k)
    {
      u[k] = uniform(rng, -2, 2);
      v[file_input[k]] = u[k];
    }
    const State state{q, qd};
    const ConstrainedAcceleration a = constrainedDynamics(built_in, 0.0, state, Input{u, {}});
    const ConstrainedAcceleration b = constrainedDynamics(file, 0.0, state, Input{v, {}});
    worst = std::max({worst, relativeError(a.acceleration, b.acceleration),
                      s > 0 ? relativeError(a.multipliers, b.multipliers) : 0.0,
                      s > 0 ? relativeError(a.forces, b.forces) : 0.0,
                      s > 0 ? relativeError(a.velocity_residuals, b.velocity_residuals) : 0.0,
                      std::abs(built_in.kineticEnergy(state, 0.0) - file.kineticEnergy(state, 0.0)) /
                          std::max(1.0, std::abs(file.kineticEnergy(state, 0.0))),
                      std::abs(built_in.potentialEnergy(q, 0.0) - file.potentialEnergy(q, 0.0)) /
                          std::max(1.0, std::abs(file.potentialEnergy(q, 0.0)))});
    const auto centres = built_in.particlePositions(q), file_centres = file.particlePositions(q);
    ASSERT_EQ(centres.size(), file_centres.size());
    for (std::size_t i = 0; i < centres.size(); ++i)
      worst = std::max({worst, std::abs(centres[i].x - file_centres[i].x), std::abs(centres[i].y - file_centres[i].y)});
    // In space, every point in world axes and the bodies' rotations; in the plane, the bodies' angles.
    const auto points = built_in.pointsInWorld(q, 0.0), file_points = file.pointsInWorld(q, 0.0);
    ASSERT_EQ(points.size(), file_points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      worst = std::max(worst, (points[i] - file_points[i]).lpNorm<Eigen::Infinity>());
    const auto& bodies = file.description().bodies;
    if (std::any_of(bodies.begin(), bodies.end(), [](const BodyInfo& b) { return b.spatial; }))
    {
      const auto rotations = built_in.bodyRotationsInWorld(q, 0.0), file_rotations = file.bodyRotationsInWorld(q, 0.0);
      ASSERT_EQ(rotations.size(), file_rotations.size());
      for (std::size_t b = 0; b < rotations.size(); ++b)
        worst = std::max(worst, (rotations[b] - file_rotations[b]).lpNorm<Eigen::Infinity>());
      continue;
    }
    const auto angles = built_in.bodyAngles(q, 0.0), file_angles = file.bodyAngles(q, 0.0);
    ASSERT_EQ(angles.size(), file_angles.size());
    for (std::size_t b = 0; b < angles.size(); ++b)
      worst = std::max(worst, std::abs(angles[b] - file_angles[b]));
  }
  EXPECT_LE(worst, 1e-12);
}
}  // namespace

TEST(BuiltInBodies, TheKnifeEdgeWrittenInCIsItsFile)
{
  const SystemFile f = exampleFile("knife_edge");
  const SymbolicDerivation d = deriveSymbolic<KnifeEdge>();
  expectSameDerivation(d, f.derivation);
  // The notes' count: N = 0, B = 1, K_H = 0, K_S = 1: M = 2 velocities free, 3 coordinates.
  const EquationText text = d.text();
  EXPECT_EQ(text.bodies, 1);
  EXPECT_EQ(text.nonholonomic_constraints, 1);
  EXPECT_EQ(text.degrees_of_freedom, 3);
  const auto model = compileBuiltIn<KnifeEdge>(KnifeEdge<double>());
  ASSERT_EQ(model->description().bodies.size(), 1u);
  EXPECT_EQ(model->description().bodies[0].name, "skate");
  expectSameModel(*model, *compileSystemModel(f), {0, 1});
}

TEST(BuiltInBodies, TheRollingDiskWrittenInCIsItsFile)
{
  const SystemFile f = exampleFile("rolling_disk");
  expectSameDerivation(deriveSymbolic<RollingDisk>(), f.derivation);
  expectSameModel(*compileBuiltIn<RollingDisk>(RollingDisk<double>()), *compileSystemModel(f), {1});
}

TEST(BuiltInBodies, ThePhysicalPendulumWrittenInCIsItsFile)
{
  const SystemFile f = exampleFile("physical_pendulum");
  expectSameDerivation(deriveSymbolic<PhysicalPendulum>(), f.derivation);
  expectSameModel(*compileBuiltIn<PhysicalPendulum>(PhysicalPendulum<double>()), *compileSystemModel(f), {0, 1});
}

// Bodies in space written in C++: Lagrange's top (turns about its own axes, a torque in world axes and one in its
// own), the 3-D rod pendulum (its orientation as a matrix, a force at its free end), and a spherical pendulum (a
// particle in space), each against its file.
TEST(BuiltInBodies, TheHeavyTopWrittenInCIsItsFile)
{
  const SystemFile f = exampleFile("heavy_top");
  const SymbolicDerivation d = deriveSymbolic<HeavyTop>();
  expectSameDerivation(d, f.derivation);
  // The notes' count in space: N = 0, B = 1, K_H = 3 (the pivot): M = 3N + 6B - K_H = 3.
  const EquationText text = d.text();
  EXPECT_EQ(text.bodies, 1);
  EXPECT_EQ(text.degrees_of_freedom, 3);
  const auto model = compileBuiltIn<HeavyTop>(HeavyTop<double>());
  ASSERT_EQ(model->description().bodies.size(), 1u);
  EXPECT_TRUE(model->description().bodies[0].spatial);
  expectSameModel(*model, *compileSystemModel(f), {0, 1});
}

TEST(BuiltInBodies, TheRodPendulumInSpaceWrittenInCIsItsFile)
{
  const SystemFile f = exampleFile("rod_pendulum_3d");
  expectSameDerivation(deriveSymbolic<RodPendulum3d>(), f.derivation);
  expectSameModel(*compileBuiltIn<RodPendulum3d>(RodPendulum3d<double>()), *compileSystemModel(f), {0});
}

TEST(BuiltInBodies, TheSphericalPendulumWrittenInCIsItsFile)
{
  const SystemFile f = parseSystemFile(
      "name: spherical_pendulum\ndimension: 3\n"
      "parameters: {m: {value: 1.0}, l: {value: 1.0}, g: {value: 9.81}}\n"
      "coordinates: [{name: theta}, {name: phi}]\n"
      "particles: [{name: bob, mass: m, position: [l*sin(theta)*cos(phi), l*sin(theta)*sin(phi), -l*cos(theta)]}]\n"
      "potential: -m*g*l*cos(theta)\n"
      "inputs: [{name: F, particle: bob, force: [0, F, 0]}]\n"
      "initial_position: [0.6, 0.0]\ninitial_velocity: [0.0, 4.0]\n",
      "spherical_pendulum.yaml");
  const SymbolicDerivation d = deriveSymbolic<SphericalPendulum>();
  expectSameDerivation(d, f.derivation);
  EXPECT_EQ(d.text().degrees_of_freedom, 2);  // M = 3N - K_H
  expectSameModel(*compileBuiltIn<SphericalPendulum>(SphericalPendulum<double>()), *compileSystemModel(f), {0});
}

// The built-in knife edge against the closed form of velocity_constraint_references.h over 10 s, as its file is in
// test_velocity_constraints.
TEST(BuiltInBodies, TheBuiltInKnifeEdgeDriftsAcrossTheIncline)
{
  const KnifeEdgeReference reference;
  IntegratorOptions o;
  o.type = IntegratorType::kIda;
  Simulation sim(compileBuiltIn<KnifeEdge>(KnifeEdge<double>()), o,
                 makeState({0.0, 0.0, 0.0}, {reference.v0, 0.0, reference.w}));
  double position = 0.0, force = 0.0;
  for (int i = 1; i <= 1000; ++i)
  {
    const double t = 0.01 * i;
    sim.advanceTo(t);
    position = std::max(position, (sim.state().position - reference.position(t)).lpNorm<Eigen::Infinity>());
    force = std::max(force, std::abs(sim.constraintForces().forces[0] - reference.lateralForce(t)));
  }
  EXPECT_LE(position, 1e-9);
  EXPECT_LE(force, 1e-8);
}

TEST(BuiltInBodies, AnIntegrableOrBrokenVelocityConstraintIsRefusedByName)
{
  const auto message = [](const auto& build)
  {
    try
    {
      build();
    }
    catch (const std::invalid_argument& e)
    {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string held = message([] { compileBuiltIn<HeldHeading>(HeldHeading<double>()); });
  EXPECT_NE(held.find("knife_edge: velocity constraint 'blade' is integrable"), std::string::npos) << held;
  const std::string skidding = message([] { compileBuiltIn<SkiddingKnifeEdge>(SkiddingKnifeEdge<double>()); });
  EXPECT_NE(skidding.find("knife_edge: the initial velocity breaks the velocity constraint 'blade'"), std::string::npos)
      << skidding;
}
