// Planar rigid bodies in system files (`bodies:`): the examples in system_files/ against closed forms written out
// here independently (the physical pendulum, the cart-pole of Florian 2007 and Gym, a double pendulum of two rods,
// the ladder on a wall), their energy over 100 s, the frames' orientation, and every bad input named with its place.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::testing;

namespace
{
std::string file(const char* name)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name;
}

// q'' from the file's model at (q, q', u), against `closed`, at random states: the worst relative difference.
template <class Closed>
double worstAcceleration(const Model& model, std::initializer_list<std::array<double, 2>> ranges, Closed closed,
                         unsigned seed)
{
  std::mt19937_64 rng(seed);
  const int n = model.coordinateCount(), m = model.inputCount();
  double worst = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    Eigen::VectorXd q(n), qd(n), u(m), qdd(n), force(n);
    auto range = ranges.begin();
    for (int j = 0; j < n; ++j)
      q[j] = uniform(rng, (*range)[0], (*range)[1]), ++range;
    for (int j = 0; j < n; ++j)
      qd[j] = uniform(rng, -4.0, 4.0);
    for (int k = 0; k < m; ++k)
      u[k] = uniform(rng, -2.0, 2.0);
    double l = 0.0;
    model.forwardDynamics(q.data(), qd.data(), 0.0, u.data(), nullptr, qdd.data(), force.data(), &l);
    const Eigen::VectorXd expected = closed(q, qd, u);
    worst = std::max(worst, (qdd - expected).lpNorm<Eigen::Infinity>() / (1.0 + expected.lpNorm<Eigen::Infinity>()));
  }
  return worst;
}

// The largest |E(t) - E(0)| over `seconds`, sampled every 0.1 s, without inputs.
double energyDrift(const std::shared_ptr<const Model>& model, const IntegratorOptions& options, const State& start,
                   double seconds)
{
  Simulation sim(model, options, start);
  const double e0 = totalEnergy(sim);
  double drift = 0.0;
  for (int i = 1; i <= static_cast<int>(std::lround(10.0 * seconds)); ++i)
  {
    sim.advanceTo(0.1 * i);
    drift = std::max(drift, std::abs(totalEnergy(sim) - e0));
  }
  return drift;
}

State fileState(const SystemFile& f)
{
  const auto n = static_cast<Eigen::Index>(f.initial_position.size());
  return State{Eigen::Map<const Eigen::VectorXd>(f.initial_position.data(), n),
               Eigen::Map<const Eigen::VectorXd>(f.initial_velocity.data(), n)};
}

// A uniform rod (m = 1 kg, L = 1 m) on a pivot, I = m L^2 / 3 about it: theta'' = (tau + push L cos(theta) -
// m g L/2 sin(theta)) / (m L^2 / 3), with tau a torque and push a horizontal force at the free end. Small oscillations:
// omega^2 = 3 g / (2 L), the period 2 pi sqrt(2 L / (3 g)). Measured: q'' to 6e-16, the energy over 100 s from 0.3 rad
// to 2e-11 J.
TEST(RigidBodies, PhysicalPendulumMatchesItsClosedForm)
{
  const double m = 1.0, L = 1.0, g = 9.81;
  const SystemFile f = readSystemFile(file("physical_pendulum.yaml"));
  EXPECT_EQ(f.derivation.particles, 0);
  EXPECT_EQ(f.derivation.bodies(), 1);
  EXPECT_EQ(f.derivation.holonomic_constraints, 2);  // 3B - n
  const auto model = compileSystemModel(f);
  EXPECT_LE(worstAcceleration(
                *model, {{-3.0, 3.0}},
                [&](const Eigen::VectorXd& q, const Eigen::VectorXd&, const Eigen::VectorXd& u)
                {
                  return Eigen::VectorXd::Constant(
                      1, (u[0] + u[1] * L * std::cos(q[0]) - m * g * L / 2 * std::sin(q[0])) / (m * L * L / 3));
                },
                1),
            1e-12);
  const Linearization lin = linearize(*model, 0.0, State{vector({0.0}), vector({0.0})}, model->zeroInput());
  const double period = 2.0 * M_PI / std::abs(lin.eigenvalues[0].imag());
  EXPECT_NEAR(period, 2.0 * M_PI * std::sqrt(2.0 * L / (3.0 * g)), 1e-12);
  EXPECT_LE(energyDrift(model, IntegratorOptions{}, fileState(f), 100.0), 1e-9);

  // The same rod with its inertia given instead of its shape: the same equations.
  const std::string given =
      "name: given\nparameters: {m: 1.0, L: 1.0, g: 9.81}\ncoordinates: [{name: theta}]\n"
      "bodies: [{name: rod, mass: m, position: [L/2*sin(theta), -L/2*cos(theta)], angle: theta, inertia: m*L^2/12}]\n"
      "potential: -m*g*L/2*cos(theta)\n";
  EXPECT_EQ(toText(parseSystemFile(given, "given.yaml").derivation.kinetic), toText(f.derivation.kinetic));
}

// The cart-pole with Gym's parameters (m_c = 1, m_p = 0.1 kg, half-length l = 0.5 m, g = 9.8), theta from upright:
// the corrected closed form of Florian (2007), frictionless, which is what Gym's cartpole.py integrates:
//   theta'' = (g sin(theta) - cos(theta) (F + m_p l theta'^2 sin(theta)) / (m_c + m_p))
//             / (l (4/3 - m_p cos^2(theta) / (m_c + m_p))),
//   x'' = (F + m_p l (theta'^2 sin(theta) - theta'' cos(theta))) / (m_c + m_p).
// Measured: q'' to 5e-16; the energy over 1000 s from rest at 0.1 rad, with the default integrator (CVODE Adams at
// 1e-12), to 2e-10 J, where Gym's explicit Euler at 0.02 s gains 48 J (bench/cart_pole_euler.py).
TEST(RigidBodies, CartPoleMatchesFloriansClosedForm)
{
  const double mc = 1.0, mp = 0.1, l = 0.5, g = 9.8;
  const SystemFile f = readSystemFile(file("cart_pole.yaml"));
  EXPECT_EQ(f.derivation.particles, 1);
  EXPECT_EQ(f.derivation.bodies(), 1);
  EXPECT_EQ(f.derivation.holonomic_constraints, 3);  // 2N + 3B - n = 2 + 3 - 2
  const auto model = compileSystemModel(f);
  EXPECT_LE(worstAcceleration(
                *model, {{-5.0, 5.0}, {-3.0, 3.0}},
                [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u)
                {
                  const double th = q[1], w = qd[1], F = u[0], total = mc + mp;
                  const double temp = (F + mp * l * w * w * std::sin(th)) / total;
                  const double thdd = (g * std::sin(th) - std::cos(th) * temp) /
                                      (l * (4.0 / 3.0 - mp * std::cos(th) * std::cos(th) / total));
                  return vector({temp - mp * l * thdd * std::cos(th) / total, thdd});
                },
                2),
            1e-12);
  EXPECT_LE(energyDrift(model, IntegratorOptions{}, fileState(f), 1000.0), 1e-9);
}

// Two uniform rods (m1 = 1, m2 = 0.5 kg, L1 = 1, L2 = 0.8 m), angles from the downward vertical, d = theta1 - theta2:
//   (m1/3 + m2) L1^2 th1'' + m2 L1 L2/2 cos(d) th2'' + m2 L1 L2/2 sin(d) th2'^2 + (m1/2 + m2) g L1 sin(th1) = tau1,
//   m2 L1 L2/2 cos(d) th1'' + m2 L2^2/3 th2'' - m2 L1 L2/2 sin(d) th1'^2 + m2 g L2/2 sin(th2) = 0.
TEST(RigidBodies, DoubleRodPendulumMatchesItsClosedForm)
{
  const double m1 = 1.0, m2 = 0.5, L1 = 1.0, L2 = 0.8, g = 9.81;
  const SystemFile f = readSystemFile(file("double_rod_pendulum.yaml"));
  const auto model = compileSystemModel(f);
  EXPECT_LE(worstAcceleration(
                *model, {{-3.0, 3.0}, {-3.0, 3.0}},
                [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u)
                {
                  const double d = q[0] - q[1], c = m2 * L1 * L2 / 2;
                  Eigen::Matrix2d mass;
                  mass << (m1 / 3 + m2) * L1 * L1, c * std::cos(d), c * std::cos(d), m2 * L2 * L2 / 3;
                  const Eigen::Vector2d rhs(
                      u[0] - c * std::sin(d) * qd[1] * qd[1] - (m1 / 2 + m2) * g * L1 * std::sin(q[0]),
                      c * std::sin(d) * qd[0] * qd[0] - m2 * g * L2 / 2 * std::sin(q[1]));
                  return Eigen::VectorXd(mass.partialPivLu().solve(rhs));
                },
                3),
            1e-12);
  // Chaotic from (1.5, 0.5) rad, E = -2.4 J: measured q'' to 6e-15, the energy over 100 s to 1.6e-8 J.
  EXPECT_LE(energyDrift(model, IntegratorOptions{}, fileState(f), 100.0), 5e-8);
}

// The ladder (m = 10 kg, L = 3 m) from rest at theta0 = 20 degrees: its foot kept on the floor (a constraint of the
// DAE, IDA) and its top against the wall, a one-sided constraint. While it touches the wall its centre stays on the
// circle of radius L/2 about the corner, so with I = m L^2 / 12, theta'^2 = 3 g (cos(theta0) - cos(theta)) / L and
// the normal forces are
//   wall  = m x'' = 3 m g / 4 sin(theta) (3 cos(theta) - 2 cos(theta0)),
//   floor = m g + m y'' = m g - m L/2 (sin(theta) theta'' + cos(theta) theta'^2), theta'' = 3 g sin(theta) / (2 L).
// The wall's force reaches zero where cos(theta) = 2/3 cos(theta0), the top at 2/3 of its initial height, and the
// ladder leaves the wall there (the release located by IDA's root finding, 1e-9), then slides on the floor alone, its
// energy kept through the release (1e-9 of its 138 J) and its foot on the floor (1e-9 m) throughout; the forces
// before it to 1e-8 N.
TEST(RigidBodies, TheLadderLeavesTheWallAtTwoThirdsOfItsHeight)
{
  const double m = 10.0, L = 3.0, g = 9.81, th0 = 20.0 * M_PI / 180.0;
  const SystemFile f = readSystemFile(file("ladder.yaml"));
  EXPECT_EQ(f.derivation.holonomic_constraints, 1);  // 3B - n + the floor, kept
  const auto model = compileSystemModel(f);
  ASSERT_EQ(model->constraintCount(), 1);
  ASSERT_EQ(model->unilateralConstraintCount(), 1);
  IntegratorOptions dae;
  dae.type = IntegratorType::kIda;
  Simulation sim(model, dae, fileState(f));
  ASSERT_EQ(sim.contacts(), std::vector<char>{1});
  const double e0 = totalEnergy(sim);
  double force = 0.0, energy = 0.0, foot = 0.0;
  std::vector<ContactEvent> events;
  for (int i = 1; i <= 1500; ++i)
  {
    sim.advanceTo(1e-3 * i);
    for (const ContactEvent& e : sim.takeContactEvents())
      events.push_back(e);
    energy = std::max(energy, std::abs(totalEnergy(sim) - e0));
    const Eigen::VectorXd q = sim.state().position;
    foot = std::max(foot, std::abs(q[1] - L / 2 * std::cos(q[2])));
    if (!events.empty())
      continue;
    const double th = sim.state().position[2], w = sim.state().velocity[2];
    const ConstrainedAcceleration c = sim.constraintForces();
    ASSERT_EQ(c.forces.size(), 1);
    Eigen::VectorXd values, contact;
    sim.contactForces(values, contact);
    const double wall = 0.75 * m * g * std::sin(th) * (3.0 * std::cos(th) - 2.0 * std::cos(th0));
    const double floor = m * g - m * L / 2 * (std::sin(th) * 1.5 * g * std::sin(th) / L + std::cos(th) * w * w);
    force = std::max({force, std::abs(contact[0] - wall), std::abs(c.forces[0] - floor)});
    EXPECT_NEAR(w * w, 3.0 * g * (std::cos(th0) - std::cos(th)) / L, 1e-8);
  }
  EXPECT_LE(force, 1e-8);
  EXPECT_LE(energy, 1e-9 * std::abs(e0));
  EXPECT_LE(foot, 1e-9);
  ASSERT_EQ(events.size(), 1u) << "the ladder never left the wall, or met it again";
  EXPECT_EQ(events[0].kind, "release");
  EXPECT_NEAR(std::cos(events[0].state.position[2]) / std::cos(th0), 2.0 / 3.0, 1e-9);
  EXPECT_EQ(sim.contacts(), std::vector<char>{0});
  std::printf(
      "ladder: the forces within %.1e N, left the wall at cos(theta)/cos(theta0) - 2/3 = %.1e, |E - E0| within "
      "%.1e J, the foot within %.1e m\n",
      force, std::cos(events[0].state.position[2]) / std::cos(th0) - 2.0 / 3.0, energy, foot);
}

// A body's frame is at its centre of mass, turned by its angle: the physical pendulum's rod has its top end (its
// body's (0, L/2), the frame's z = L/2: the notes' plane is the world x-z plane) at the pivot, and its free end where
// the file's `point: [0, -L/2]` pushes, at every angle.
TEST(RigidBodies, FramesTurnWithTheirBodies)
{
  const double L = 1.0;
  const auto model = compileSystemModel(readSystemFile(file("physical_pendulum.yaml")));
  const SystemDescription& d = model->description();
  ASSERT_EQ(d.bodies.size(), 1u);
  EXPECT_EQ(d.bodies[0].shape, BodyInfo::kRod);
  EXPECT_EQ(d.bodies[0].size[0], L);
  const std::vector<int> parents = frameParents(d.name, d.frames, model->coordinateCount(), d.points());
  double worst = 0.0;
  for (double th : {-2.5, -0.4, 0.0, 0.7, 3.0})
  {
    const Eigen::VectorXd q = vector({th});
    const auto positions = model->pointsInWorld(q, 0.0);
    const auto angles = model->bodyAngles(q, 0.0);
    ASSERT_EQ(angles.size(), 1u);
    EXPECT_EQ(angles[0], th);
    const auto rotations = model->bodyRotationsInWorld(q, 0.0);
    const Eigen::Isometry3d rod = rootTransforms(d.frames, parents, q, &positions, &rotations)[0];
    const Eigen::Vector3d top = rod * Eigen::Vector3d(0, 0, L / 2), end = rod * Eigen::Vector3d(0, 0, -L / 2);
    worst = std::max({worst, top.norm(), (end - Eigen::Vector3d(L * std::sin(th), 0, -L * std::cos(th))).norm(),
                      std::abs(rod.linear().col(1).y() - 1.0)});  // its y axis stays world y (the marker's plane)
  }
  EXPECT_LE(worst, 1e-15);
}

TEST(RigidBodies, EveryBadBodyIsNamedWithItsPlace)
{
  const std::string head = "name: b\nparameters: {m: 1.0, L: 1.0}\ncoordinates: [{name: th}]\nbodies:\n";
  const auto bad = [&](const std::string& body, std::initializer_list<std::string> words)
  { expectInvalid([&] { parseSystemFile(head + body, "bad.yaml"); }, words); };
  bad("  - {name: rod, mass: m, position: [0, 0], shape: {rod: L}}\n", {"bad.yaml:5:", "body 'rod' has no angle"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th}\n", {"bad.yaml:5:", "neither inertia", "nor a shape"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th, shape: {cone: L}}\n",
      {"bad.yaml:5:", "body 'rod': unknown shape 'cone'", "rod (length), disk (radius) or box"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th, shape: {box: [L]}}\n",
      {"bad.yaml:5:", "shape box must be [width, height]"});
  bad("  - {name: rod, mass: m, position: [0], angle: th, shape: {rod: L}}\n",
      {"bad.yaml:5:", "body 'rod': position must be [x, y]"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th + q, shape: {rod: L}}\n",
      {"bad.yaml:5:", "body 'rod': angle", "unknown symbol 'q'"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th, shape: {rod: th}}\n",
      {"bad.yaml:5:", "body 'rod': shape rod", "unknown symbol 'th'"});
  bad("  - {name: th, mass: m, position: [0, 0], angle: th, shape: {rod: L}}\n", {"bad.yaml:5:", "'th' is used twice"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th, shape: {rod: L}}\n"
      "inputs: [{name: F, body: rod, torque: F, point: [0, 1]}]\n",
      {"bad.yaml:6:", "input 'F': point goes with force"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: th, shape: {rod: L}}\n"
      "inputs: [{name: F, body: wheel, torque: F}]\n",
      {"bad.yaml:6:", "input 'F': no body is named 'wheel'"});
  bad("  - {name: rod, mass: m, position: [0, 0], angle: 0, shape: {rod: L}}\n",
      {"bad.yaml:3:", "the mass matrix is singular", "bodies' orientations"});
  expectInvalid(
      [&]
      {
        parseSystemFile(
            "name: b\ndimension: 3\nparameters: {m: 1.0}\ncoordinates: [{name: th}]\n"
            "bodies: [{name: rod, mass: m, position: [0, 0], angle: th, inertia: m}]\n",
            "bad.yaml");
      },
      {"bad.yaml:5:", "unknown key 'angle' in body 'rod'", "orientation", "rotation"});
}

}  // namespace
