// Rigid bodies and velocity constraints written as built-in systems (C++ definitions, built_in_body_systems.h) rather
// than as system files: each derives the same equations and the same model as its file (the knife edge, the rolling
// disk, the physical pendulum), the knife edge follows its closed form, and a built-in velocity constraint that is
// integrable, or a default state that breaks one, is refused by name when the model is built.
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

bool same(const GiNaC::ex& a, const GiNaC::ex& b)
{
  return simplifyTrig(GiNaC::normal(a - b)).is_zero();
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
      file.velocityConstraints(*file_workspace, 0.0, q.data(), w.data(), c.data(), a.data(), gamma.data(), dc.data());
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
