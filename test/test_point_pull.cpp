// The pull of the rviz interactive markers (model/point_pull.h): each point's Jacobian against difference quotients
// of its position, for built-in systems, planar and spatial system files and a URDF; the pull on a free particle in
// space against the closed form of a spring-damper held over each output step; the force's cap; E - E(0) = W while
// pulling; the same pull in both formulations moving the system alike; and "hold here" reaching what can be reached
// and saying how far off the rest is.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/model/point_pull.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/symbolic/urdf_system_file.h"
#include "test_support.h"

using namespace lagrangian_sim;

namespace
{
std::string sourcePath(const std::string& relative)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/" + relative;
}

// A particle of 2 kg free in space, without gravity: the pull is the only force.
constexpr const char* kFreeParticle = R"(
name: free_particle
dimension: 3
parameters:
  m: {value: 2.0, unit: kg, min: 0}
coordinates:
  - {name: x, unit: m}
  - {name: y, unit: m}
  - {name: z, unit: m}
particles:
  - {name: p, mass: m, position: [x, y, z]}
potential: 0
initial_position: [0.0, 0.0, 0.0]
initial_velocity: [0.0, 0.0, 0.0]
)";

// dr_i/dq by central differences of pointsInWorld, h = 1e-6 (truncation ~1e-12 m, rounding ~1e-10 relative).
void expectJacobiansMatchDifferences(const Model& model, const Eigen::VectorXd& q, double t, const std::string& what)
{
  const double h = 1e-6;
  const int points = static_cast<int>(model.pointsInWorld(q, t).size());
  ASSERT_GT(points, 0) << what;
  for (int i = 0; i < points; ++i)
  {
    const Eigen::MatrixXd j = model.pointJacobianInWorld(q, t, i);
    for (int c = 0; c < q.size(); ++c)
    {
      Eigen::VectorXd up = q, down = q;
      up[c] += h;
      down[c] -= h;
      const Eigen::Vector3d difference = (model.pointsInWorld(up, t)[i] - model.pointsInWorld(down, t)[i]) / (2 * h);
      EXPECT_LT((j.col(c) - difference).lpNorm<Eigen::Infinity>(), 1e-8) << what << ": point " << i << ", q_" << c;
    }
  }
  EXPECT_THROW(model.pointJacobianInWorld(q, t, points), std::out_of_range) << what;
}
}  // namespace

TEST(PointPull, JacobiansAreThePointsDerivatives)
{
  DefaultParameters defaults;
  std::mt19937_64 rng(7);
  for (const char* name : {"cart_pendulum", "spring_pendulum", "atwood_machine"})
  {
    const Formulations f = makeFormulations(name, defaults);
    for (const auto& model : {f.minimal, f.constrained})
    {
      Eigen::VectorXd q = lagrangian_sim::testing::toEigen(model->description().default_position);
      for (int k = 0; k < q.size(); ++k)
        q[k] += lagrangian_sim::testing::uniform(rng, -0.2, 0.2);
      expectJacobiansMatchDifferences(*model, q, 0.0, name);
    }
  }
  for (const char* file : {"system_files/double_rod_pendulum.yaml", "system_files/heavy_top.yaml",
                           "system_files/rotating_hoop.yaml", "urdf/seven_joint_arm.urdf"})
  {
    const SystemFile system =
        isUrdfPath(file) ? readUrdfSystemFile(sourcePath(file)) : readSystemFile(sourcePath(file));
    const auto model = compileSystemModel(system);
    Eigen::VectorXd q = lagrangian_sim::testing::toEigen(model->description().default_position);
    for (int k = 0; k < q.size(); ++k)
      q[k] += lagrangian_sim::testing::uniform(rng, -0.1, 0.1);
    expectJacobiansMatchDifferences(*model, q, 0.3, file);  // t = 0.3 s: the hoop has turned
  }
}

// Held over each output step (the node's zero-order hold), F_k = k (target - x_k) - c v_k moves a free particle by
// x_{k+1} = x_k + v_k dt + F_k dt^2 / (2 m), v_{k+1} = v_k + F_k dt / m, exactly; the cap scales F_k to max_force.
TEST(PointPull, AFreeParticleFollowsTheHeldSpringDamper)
{
  const Formulations models = compileSystemFormulations(parseSystemFile(kFreeParticle, "free_particle.yaml"));
  const double m = 2.0, dt = 0.01;
  for (const double max_force : {1e3, 1.5})
  {
    PointPull pull;
    pull.target = Eigen::Vector3d(0.4, -0.3, 1.2);
    pull.stiffness = 20.0;
    pull.damping = 3.0;
    pull.max_force = max_force;
    Simulation sim(models, Formulation::kMinimal, IntegratorOptions{},
                   State{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    Eigen::Vector3d x = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    double worst = 0.0, largest = 0.0, work = 0.0;
    for (int k = 0; k < 300; ++k)
    {
      const PullForce p = pullForce(sim.integratedModel(), sim.integratedState(), sim.time(), pull);
      Eigen::Vector3d f = pull.stiffness * (pull.target - x) - pull.damping * v;
      if (f.norm() > max_force)
        f *= max_force / f.norm();
      EXPECT_LT((p.force - f).norm(), 1e-8) << "step " << k;  // k and c times the state's 1e-9
      EXPECT_LE(p.force.norm(), max_force * (1 + 1e-15));
      largest = std::max(largest, p.force.norm());
      sim.setInput(Input{Eigen::VectorXd(), p.generalized});
      sim.advanceTo((k + 1) * dt);
      work += f.dot(v * dt + f * dt * dt / (2 * m));
      x += v * dt + f * dt * dt / (2 * m);
      v += f * dt / m;
      worst = std::max({worst, (sim.state().position - x).norm(), (sim.state().velocity - v).norm()});
    }
    EXPECT_LT(worst, 1e-9) << "max_force " << max_force;
    // E - E(0) = W: the pull's work is the input work of the ledger (W is CVODE's quadrature, restarted at each of
    // the 300 steps, at rel_tol and abs_tol 1e-12).
    const Dynamics d = sim.dynamics();
    EXPECT_NEAR(d.kinetic_energy + d.potential_energy, sim.inputWork(), 1e-9);
    EXPECT_NEAR(sim.inputWork(), work, 1e-9);
    if (max_force < 2.0)
      EXPECT_NEAR(largest, max_force, 1e-12);  // the cap was reached
    else
      EXPECT_LT((x - pull.target).norm(), 0.2 * pull.target.norm());  // damped: e^(-zeta omega 3 s) = 0.1
  }
}

// The spring pendulum's bob pulled in each formulation (a stable system: the inverted cart pendulum would amplify
// any difference). Each holds Q = J^T F over an output step in its own
// coordinates, J evaluated at the step's start, so the two differ at first order in the step: halving the step ten
// times over shrinks their difference ten times (the same pull, evaluated where the system is), and the ledger
// E - E(0) = W holds in both.
TEST(PointPull, BothFormulationsAgreeAsTheOutputStepShrinks)
{
  DefaultParameters defaults;
  const Formulations models = makeFormulations("spring_pendulum", defaults);
  PointPull pull;
  pull.point = 0;  // the bob
  pull.target = Eigen::Vector3d(0.8, 0.0, -0.5);
  pull.stiffness = 30.0;
  pull.damping = 1.0;
  pull.max_force = 20.0;
  const State initial{lagrangian_sim::testing::toEigen(models.minimal->description().default_position),
                      lagrangian_sim::testing::toEigen(models.minimal->description().default_velocity)};
  IntegratorOptions ida;
  ida.type = IntegratorType::kIda;
  const double e0 =
      lagrangian_sim::testing::totalEnergy(Simulation(models, Formulation::kMinimal, IntegratorOptions{}, initial));
  std::vector<double> differences;
  for (const double dt : {0.01, 0.001})
  {
    Simulation minimal(models, Formulation::kMinimal, IntegratorOptions{}, initial);
    Simulation constrained(models, Formulation::kConstrained, ida, initial);
    const long steps = std::lround(1.0 / dt);
    for (long k = 0; k < steps; ++k)
      for (Simulation* sim : {&minimal, &constrained})
      {
        const PullForce p = pullForce(sim->integratedModel(), sim->integratedState(), sim->time(), pull);
        sim->setInput(Input{Eigen::VectorXd::Zero(sim->integratedModel().inputCount()), p.generalized});
        sim->advanceTo(static_cast<double>(k + 1) * dt);
      }
    differences.push_back((minimal.state().position - constrained.state().position).lpNorm<Eigen::Infinity>());
    EXPECT_GT(std::abs(minimal.inputWork()), 0.1) << "dt " << dt;  // the pull did work
    // 1e-7 J of 0.5: W is each integrator's quadrature, restarted at each of up to 1,000 steps.
    for (Simulation* sim : {&minimal, &constrained})
      EXPECT_NEAR(lagrangian_sim::testing::totalEnergy(*sim) - e0, sim->inputWork(), 1e-7)
          << "dt " << dt << (sim == &minimal ? ", minimal" : ", constrained");
  }
  const double ratio = differences[0] / differences[1];
  RecordProperty("difference_10ms", std::to_string(differences[0]));
  RecordProperty("difference_1ms", std::to_string(differences[1]));
  EXPECT_GT(ratio, 7.0) << differences[0] << " at 10 ms, " << differences[1] << " at 1 ms";
  EXPECT_LT(ratio, 14.0) << differences[0] << " at 10 ms, " << differences[1] << " at 1 ms";
}

// "Hold here": the bob reaches any point within the rod's length of the rail (to rounding), and a point above that
// reach is missed by its distance from the nearest configuration, the rod pointing at it; Atwood's masses move only
// vertically, so a point beside one is missed by exactly its horizontal offset.
TEST(PointPull, HoldHereReachesWhatCanBeReached)
{
  DefaultParameters defaults;
  const Formulations cart = makeFormulations("cart_pendulum", defaults);
  const Model& model = *cart.minimal;
  const Eigen::VectorXd q0 = lagrangian_sim::testing::toEigen(model.description().default_position);
  const double length = (model.pointsInWorld(q0, 0.0)[1] - model.pointsInWorld(q0, 0.0)[0]).norm();
  const Eigen::Vector3d reachable(1.3, 0.0, -0.4 * length);
  const PointReach on = reachPoint(model, q0, 0.0, 1, reachable);
  EXPECT_LT(on.miss, 1e-12);
  EXPECT_LT((model.pointsInWorld(on.position, 0.0)[1] - reachable).norm(), 1e-12);
  const Eigen::Vector3d above = model.pointsInWorld(q0, 0.0)[0] + Eigen::Vector3d(0.0, 0.0, length + 0.5);
  const PointReach off = reachPoint(model, q0 + lagrangian_sim::testing::vector({0.0, 0.3}), 0.0, 1, above);
  EXPECT_NEAR(off.miss, 0.5, 1e-9);
  EXPECT_NEAR(std::remainder(off.position[1], 2 * M_PI), 0.0, 1e-6);  // upright, under the target

  const Formulations atwood = makeFormulations("atwood_machine", defaults);
  const Eigen::VectorXd a0 = lagrangian_sim::testing::toEigen(atwood.minimal->description().default_position);
  const Eigen::Vector3d beside = atwood.minimal->pointsInWorld(a0, 0.0)[0] + Eigen::Vector3d(0.25, 0.0, 0.1);
  EXPECT_NEAR(reachPoint(*atwood.minimal, a0, 0.0, 0, beside).miss, 0.25, 1e-12);
}
