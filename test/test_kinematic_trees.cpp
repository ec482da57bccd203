// Kinematic trees and their traced programs (tape.h, kinematic_tree.h, tree_programs.h): the tape's folding and
// derivatives against closed forms; a tree's q'', T and U against the symbolic route's for the same system written
// as a system file (the heavy top, the 3-D rod pendulum, a planar chain) at 1,000 random states; M, h and the
// gravity terms against KDL (an independent rigid-body library) for a 7-joint arm with tilted axes, offsets and full
// inertia tensors; and the tree's energy conserved under the integrator.
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/model/inertia.h"
#include "lagrangian_sim/model/native_program.h"
#include "lagrangian_sim/model/tape.h"
#include "lagrangian_sim/model/tree_dynamics.h"
#include "lagrangian_sim/model/tree_programs.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::uniform;

namespace
{
std::string exampleFile(const std::string& name)
{
  return std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/system_files/" + name;
}

std::string scientific(double v)
{
  std::ostringstream out;
  out.precision(2);
  out << std::scientific << v;
  return out.str();
}

double evaluate(const ExpressionProgram& p, const std::vector<double>& inputs, int output = 0)
{
  std::vector<double> registers(p.registerCount()), outputs(p.outputCount());
  p.evaluate(inputs.data(), outputs.data(), registers.data());
  return outputs[output];
}

TEST(Tape, FoldsConstantsAndNumbersValues)
{
  Tape tape(2);
  const TapeValue x(&tape, 0), y(&tape, 1);
  // Identities and annihilators cost nothing; the same operation on the same operands is the same node.
  EXPECT_EQ((x * 1.0 + 0.0).nodeOn(tape), 0);
  EXPECT_TRUE((x * 0.0).isConstant());
  EXPECT_EQ((x * 0.0).constantValue(), 0.0);
  EXPECT_EQ((x * y).nodeOn(tape), (y * x).nodeOn(tape));
  EXPECT_EQ(sin(x).nodeOn(tape), sin(x).nodeOn(tape));
  EXPECT_EQ((x - x).constantValue(), 0.0);
  EXPECT_EQ((-(-x)).nodeOn(tape), 0);
  int operations = 0;  // x y, sin(x) and -x: nothing else reached the tape but the constants 0 and 1
  for (int i = 0; i < tape.size(); ++i)
    operations += tape.node(i).op != Tape::Op::kInput && !tape.isConstant(i);
  EXPECT_EQ(operations, 3);
  // sin and cos of one argument are one pair in the program.
  const ExpressionProgram p = tape.program({sin(x).nodeOn(tape), cos(x).nodeOn(tape)});
  int pairs = 0;
  for (const auto& in : p.instructions())
    pairs += in.op == ExpressionProgram::Op::kSinCos;
  EXPECT_EQ(pairs, 1);
  EXPECT_EQ(evaluate(p, {0.3, 0.0}, 1), std::cos(0.3));
}

TEST(Tape, DerivativesEqualTheirClosedForms)
{
  // f = sin(x y) / sqrt(x) + x^2 cos(y): df/dx and df/dy written out, at 200 random points, to 1e-14 relative.
  Tape tape(2);
  const TapeValue x(&tape, 0), y(&tape, 1);
  const TapeValue f = sin(x * y) / sqrt(x) + x * x * cos(y);
  const int fx = tape.derivative(f.nodeOn(tape), 0), fy = tape.derivative(f.nodeOn(tape), 1);
  const ExpressionProgram p = tape.program({f.nodeOn(tape), fx, fy});
  std::mt19937_64 rng(7);
  for (int k = 0; k < 200; ++k)
  {
    const double a = uniform(rng, 0.1, 3.0), b = uniform(rng, -3.0, 3.0);
    const double dx =
        b * std::cos(a * b) / std::sqrt(a) - 0.5 * std::sin(a * b) / std::pow(a, 1.5) + 2.0 * a * std::cos(b);
    const double dy = a * std::cos(a * b) / std::sqrt(a) - a * a * std::sin(b);
    EXPECT_NEAR(evaluate(p, {a, b}, 1), dx, 1e-14 * (1.0 + std::abs(dx)));
    EXPECT_NEAR(evaluate(p, {a, b}, 2), dy, 1e-14 * (1.0 + std::abs(dy)));
  }
}

TreeLink link(const std::string& name, const std::string& joint, int parent, std::array<double, 3> axis)
{
  TreeLink l;
  l.name = name;
  l.joint = joint;
  l.parent = parent;
  l.axis = axis;
  return l;
}

// q'', T and U of the tree's model and of a file's at `states` random states, the file's coordinates being the
// tree's in the order `order` (file coordinate k is tree coordinate order[k]), to `tolerance` relative.
void expectSameDynamics(const Model& tree, const Model& file, const std::vector<int>& order, double tolerance,
                        double speed)
{
  const int n = tree.coordinateCount();
  ASSERT_EQ(file.coordinateCount(), n);
  std::mt19937_64 rng(42);
  double worst = 0.0, worst_energy = 0.0;
  for (int k = 0; k < 1000; ++k)
  {
    State a{Eigen::VectorXd(n), Eigen::VectorXd(n)}, b = a;
    for (int j = 0; j < n; ++j)
    {
      b.position[j] = uniform(rng, 0.2, 2.9);  // inside every file's domain (the top's theta in (0, pi))
      b.velocity[j] = uniform(rng, -speed, speed);
      a.position[order[j]] = b.position[j];
      a.velocity[order[j]] = b.velocity[j];
    }
    const Dynamics t = tree.dynamics(a, 0.0, tree.zeroInput());
    const Dynamics f = file.dynamics(b, 0.0, file.zeroInput());
    Eigen::VectorXd permuted(n);
    for (int j = 0; j < n; ++j)
      permuted[j] = t.acceleration[order[j]];
    worst = std::max(worst, relativeError(permuted, f.acceleration));
    const double scale = std::abs(f.kinetic_energy) + std::abs(f.potential_energy);
    worst_energy = std::max(
        worst_energy,
        (std::abs(t.kinetic_energy - f.kinetic_energy) + std::abs(t.potential_energy - f.potential_energy)) / scale);
  }
  EXPECT_LE(worst, tolerance);
  EXPECT_LE(worst_energy, tolerance);
  ::testing::Test::RecordProperty("worst_acceleration_error", scientific(worst));
  ::testing::Test::RecordProperty("worst_energy_error", scientific(worst_energy));
}

TEST(KinematicTree, HeavyTopEqualsItsSystemFile)
{
  // Z-X-Z Euler angles as three joints, the first two links massless; the file's parameters.
  KinematicTree tree;
  tree.name = "heavy_top_tree";
  tree.links = {link("precession", "psi", -1, {0, 0, 1}), link("nutation", "theta", 0, {1, 0, 0}),
                link("top", "phi", 1, {0, 0, 1})};
  tree.links[2].mass = 0.5;
  tree.links[2].center = {0, 0, 0.05};
  tree.links[2].inertia = {3.125e-4, 3.125e-4, 6.25e-4, 0, 0, 0};
  const auto model = treeModel(tree);
  const auto file = compileSystemModel(readSystemFile(exampleFile("heavy_top.yaml")));
  expectSameDynamics(*model, *file, {0, 1, 2}, 1e-13, 20.0);
}

TEST(KinematicTree, RodPendulumEqualsItsSystemFile)
{
  // The file's orientation [{z: phi}, {y: -theta}] as a turn about z and one about -y; the rod along its z axis.
  KinematicTree tree;
  tree.name = "rod_pendulum_tree";
  tree.links = {link("azimuth", "phi", -1, {0, 0, 1}), link("rod", "theta", 0, {0, -1, 0})};
  tree.links[1].mass = 1.0;
  tree.links[1].center = {0, 0, -0.5};
  tree.links[1].inertia = {1.0 / 12.0, 1.0 / 12.0, 0, 0, 0, 0};
  const auto model = treeModel(tree);
  const auto file = compileSystemModel(readSystemFile(exampleFile("rod_pendulum_3d.yaml")));
  expectSameDynamics(*model, *file, {1, 0}, 1e-13, 3.0);
}

// A planar chain of n point bobs in relative angles: a file's positions (sums of sines of partial sums) against the
// tree of turns about world -y (the plane's positive sense, its (x, y) the world's (x, z)).
std::string planarChainFile(int n)
{
  std::ostringstream f;
  f << "name: chain\nparameters: {m: {value: 1.0, unit: kg}, l: {value: 0.5, unit: m}, g: {value: 9.81, unit: m/s^2}}\n"
    << "coordinates:\n";
  for (int i = 1; i <= n; ++i)
    f << "  - {name: q_" << i << ", unit: rad}\n";
  f << "particles:\n";
  std::string x, y, angle, potential;
  for (int k = 1; k <= n; ++k)
  {
    angle += (k > 1 ? "+q_" : "q_") + std::to_string(k);
    x += (k > 1 ? " + " : "") + std::string("l*sin(") + angle + ")";
    y += (k > 1 ? " - " : "-") + std::string("l*cos(") + angle + ")";
    potential += " + m*g*(" + y + ")";
    f << "  - {name: bob_" << k << ", mass: m, position: [" << x << ", " << y << "]}\n";
  }
  f << "potential: 0" << potential << "\n";
  return f.str();
}

KinematicTree planarChainTree(int n)
{
  KinematicTree tree;
  tree.name = "chain_tree";
  for (int k = 0; k < n; ++k)
  {
    TreeLink l = link("bob_" + std::to_string(k + 1), "q_" + std::to_string(k + 1), k - 1, {0, -1, 0});
    l.origin_translation = {0, 0, k == 0 ? 0.0 : -0.5};
    l.mass = 1.0;
    l.center = {0, 0, -0.5};
    tree.links.push_back(l);
  }
  return tree;
}

TEST(KinematicTree, PlanarChainEqualsItsSystemFile)
{
  const int n = 5;
  const auto model = treeModel(planarChainTree(n));
  const auto file = compileSystemModel(parseSystemFile(planarChainFile(n), "chain"));
  std::vector<int> order(n);
  for (int j = 0; j < n; ++j)
    order[j] = j;
  expectSameDynamics(*model, *file, order, 1e-13, 3.0);  // measured 4.4e-14
}

// A 7-joint arm (URDF-like: each joint frame at an offset and a turn from its parent's, axes not along the frame's
// axes for two joints, a prismatic joint, every link with an off-centre mass and a full inertia tensor).
KinematicTree arm()
{
  KinematicTree tree;
  tree.name = "arm";
  const std::array<std::array<double, 3>, 7> axes{
      {{0, 0, 1}, {0, 1, 0}, {0.6, 0.0, 0.8}, {0, 1, 0}, {0, 0, 1}, {0.0, 0.28, 0.96}, {1, 0, 0}}};
  for (int k = 0; k < 7; ++k)
  {
    TreeLink l = link("link_" + std::to_string(k + 1), "joint_" + std::to_string(k + 1), k - 1, axes[k]);
    if (k == 4)
      l.type = TreeLink::Joint::kPrismatic;
    l.origin_translation = {0.02 * k, -0.01 * k, k == 0 ? 0.1 : 0.3};
    const double a = 0.3 * (k + 1);  // a turn of the joint frame about x, then y
    const double c = std::cos(a), s = std::sin(a), c2 = std::cos(0.5 * a), s2 = std::sin(0.5 * a);
    l.origin_rotation = {c2, s2 * s, s2 * c, 0, c, -s, -s2, c2 * s, c2 * c};
    l.mass = 1.0 + 0.25 * k;
    l.center = {0.01 * k, 0.02, 0.12 - 0.01 * k};
    l.inertia = {0.02 + 0.001 * k, 0.025, 0.015 + 0.002 * k, 0.001, -0.002, 0.0015};
    tree.links.push_back(l);
  }
  return tree;
}

KDL::Chain kdlChain(const KinematicTree& tree)
{
  // kdl_parser's mapping of a URDF joint: the joint about (or along) its axis in the parent's frame, through the
  // origin; the segment's tip the origin's transform; the inertia in the link's (the tip's) frame.
  KDL::Chain chain;
  for (const TreeLink& l : tree.links)
  {
    const auto& r = l.origin_rotation;
    const KDL::Rotation rotation(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
    const KDL::Vector origin(l.origin_translation[0], l.origin_translation[1], l.origin_translation[2]);
    const KDL::Vector axis = rotation * KDL::Vector(l.axis[0], l.axis[1], l.axis[2]);
    const KDL::Joint joint(l.joint, origin, axis,
                           l.type == TreeLink::Joint::kRevolute ? KDL::Joint::RotAxis : KDL::Joint::TransAxis);
    const auto& i = l.inertia;
    const KDL::RigidBodyInertia inertia(l.mass, KDL::Vector(l.center[0], l.center[1], l.center[2]),
                                        KDL::RotationalInertia(i[0], i[1], i[2], i[3], i[4], i[5]));
    chain.addSegment(KDL::Segment(l.name, joint, KDL::Frame(rotation, origin), inertia));
  }
  return chain;
}

TEST(KinematicTree, ArmEqualsKdl)
{
  // M, the velocity terms C q' and the gravity terms G against KDL's ChainDynParam, and M q'' + C q' + G against its
  // recursive Newton-Euler solver, at 200 random states: 1e-12 relative (both are sums of a few hundred rounded
  // terms; measured 2.8e-14).
  const KinematicTree tree = arm();
  const auto model = treeModel(tree);
  const KDL::Chain chain = kdlChain(tree);
  KDL::ChainDynParam parameters(chain, KDL::Vector(0, 0, -9.81));
  KDL::ChainIdSolver_RNE newton_euler(chain, KDL::Vector(0, 0, -9.81));
  const int n = 7;
  std::mt19937_64 rng(3);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k)
  {
    KDL::JntArray q(n), qd(n), qdd(n), coriolis(n), gravity(n), torques(n);
    KDL::JntSpaceInertiaMatrix mass(n);
    State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int j = 0; j < n; ++j)
    {
      q(j) = s.position[j] = uniform(rng, -3.0, 3.0);
      qd(j) = s.velocity[j] = uniform(rng, -2.0, 2.0);
    }
    ASSERT_EQ(parameters.JntToMass(q, mass), 0);
    ASSERT_EQ(parameters.JntToCoriolis(q, qd, coriolis), 0);
    ASSERT_EQ(parameters.JntToGravity(q, gravity), 0);
    const Dynamics d = model->dynamics(s, 0.0, model->zeroInput());
    const Eigen::MatrixXd m = mass.data;
    worst = std::max(worst, (d.mass_matrix - m).lpNorm<Eigen::Infinity>() / m.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, relativeError(d.bias, coriolis.data + gravity.data));
    for (int j = 0; j < n; ++j)
      qdd(j) = d.acceleration[j];
    const KDL::Wrenches external(n, KDL::Wrench::Zero());
    ASSERT_EQ(newton_euler.CartToJnt(q, qd, qdd, external, torques), 0);
    worst = std::max(worst, torques.data.lpNorm<Eigen::Infinity>() / d.bias.lpNorm<Eigen::Infinity>());
  }
  EXPECT_LE(worst, 1e-12);
  RecordProperty("worst_relative_error", scientific(worst));
}

TEST(KinematicTree, BranchedTreeKeepsItsEnergy)
{
  // Two arms on one base turning about z: E constant to 1e-9 relative over 5 s (CVODE at 1e-12), and L about the
  // vertical through the base constant as well (the base's turn is cyclic).
  KinematicTree tree = arm();
  tree.links.resize(4);
  tree.links[3].parent = 1;  // a second branch from link 2
  tree.links[0].axis = {0, 0, 1};
  tree.links[0].origin_rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const auto model = treeModel(tree);
  State start{Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4)};
  start.position << 0.0, 0.4, -0.3, 0.8;
  start.velocity << 1.0, 0.0, 0.5, -0.7;
  Simulation simulation(model, IntegratorOptions{}, start);
  const auto integrals = [&]
  {
    const State s = simulation.state();
    const Dynamics d = model->dynamics(s, 0.0, model->zeroInput());
    MomentumTerms terms;
    model->momentumTerms(s.position.data(), s.velocity.data(), 0.0, nullptr, nullptr, false, terms);
    return std::pair<double, double>{d.kinetic_energy + d.potential_energy, terms.momentum[0]};
  };
  const auto [e0, p0] = integrals();
  simulation.advanceTo(5.0);
  const auto [e, p] = integrals();
  EXPECT_NEAR(e, e0, 1e-9 * std::abs(e0));
  EXPECT_NEAR(p, p0, 1e-9 * std::abs(p0));
}

// A tree's programs are long, with many values alive at once and hundreds of outputs: their machine code, in every
// encoding this processor has, gives the interpreter's bits (the arm's programs and their derivatives, and a 20-link
// chain in space's q'', at 100 random inputs each).
TEST(KinematicTree, MachineCodeGivesTheInterpretersBits)
{
  using Encoding = NativeProgram::Encoding;
  KinematicTree chain;
  for (int k = 0; k < 20; ++k)
  {
    TreeLink l = link("rod_" + std::to_string(k), "q_" + std::to_string(k), k - 1,
                      k % 2 ? std::array<double, 3>{1, 0, 0} : std::array<double, 3>{0, 1, 0});
    l.origin_translation = {0, 0, k ? -0.5 : 0.0};
    l.mass = 1.0;
    l.center = {0, 0, -0.25};
    l.inertia = {0.02, 0.02, 0.001, 0, 0, 0};
    chain.links.push_back(l);
  }
  CompiledSystem a = compileTree(arm(), describeTree(arm()));
  a.derivatives(a);
  const std::vector<std::pair<std::string, ExpressionProgram>> programs{
      {"arm forward_dynamics", a.forward_dynamics},
      {"arm equations", a.equations},
      {"arm terms", a.terms},
      {"arm momentum", a.momentum},
      {"arm kinematics", a.kinematics},
      {"arm terms_derivatives", a.terms_derivatives},
      {"arm forward_dynamics_derivatives", a.forward_dynamics_derivatives},
      {"chain forward_dynamics", compileTree(chain, describeTree(chain)).forward_dynamics}};
  std::mt19937_64 rng(5);
  for (const auto& [name, p] : programs)
    for (Encoding e : {Encoding::kSse2, Encoding::kAvx, Encoding::kAvx512})
    {
      if (!NativeProgram::supported(e))
        continue;
      const auto native = NativeProgram::translate(p, e);
      ASSERT_TRUE(native) << name;
      std::vector<double> registers(static_cast<std::size_t>(p.registerCount()));
      std::vector<double> interpreted(static_cast<std::size_t>(p.outputCount())), machine(interpreted.size());
      for (int trial = 0; trial < 100; ++trial)
      {
        for (int k = 0; k < p.inputCount(); ++k)
          registers[k] = uniform(rng, -3.0, 3.0);
        p.interpret(registers.data(), interpreted.data());
        native->function()(registers.data(), machine.data());
        ASSERT_EQ(0, std::memcmp(interpreted.data(), machine.data(), machine.size() * sizeof(double)))
            << name << ", encoding " << static_cast<int>(e);
      }
    }
}

TEST(KinematicTree, ArticulatedBodyEqualsCompositeRigidBody)
{
  // q'' by the articulated-body algorithm (Model::forwardDynamics's program) against M^-1 (tau - h) with M by the
  // composite-rigid-body algorithm and h by Newton-Euler (Model::dynamics), with direct generalised forces, at 1,000
  // random states of the arm and of a branched tree: 1e-12 relative (measured 5.3e-15).
  for (KinematicTree tree : {arm(), []
                             {
                               KinematicTree t = arm();
                               t.links[3].parent = 1;
                               t.links[5].parent = 2;
                               return t;
                             }()})
  {
    const auto model = treeModel(tree);
    const int n = model->coordinateCount();
    const auto workspace = model->makeWorkspace();
    std::mt19937_64 rng(11);
    double worst = 0.0;
    for (int k = 0; k < 1000; ++k)
    {
      State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
      Input u = model->zeroInput();
      u.generalized = Eigen::VectorXd(n);
      for (int j = 0; j < n; ++j)
      {
        s.position[j] = uniform(rng, -3.0, 3.0);
        s.velocity[j] = uniform(rng, -2.0, 2.0);
        u.generalized[j] = uniform(rng, -5.0, 5.0);
      }
      Eigen::VectorXd qdd(n), force(n);
      double lagrangian = 0.0;
      model->forwardDynamics(*workspace, s.position.data(), s.velocity.data(), 0.0, nullptr, u.generalized.data(),
                             qdd.data(), force.data(), &lagrangian);
      worst = std::max(worst, relativeError(qdd, model->dynamics(s, 0.0, u).acceleration));
    }
    EXPECT_LE(worst, 1e-12) << tree.name;
    ::testing::Test::RecordProperty("worst_relative_error", scientific(worst));
  }
}

TEST(KinematicTree, DerivativesEqualCentralDifferences)
{
  // dq''/d(q, q') from the tape (made on first use) against central differences of q'' (step 1e-6): 1e-7 relative,
  // with the joints damped (Q = -b q', so dQ/dq' = -diag(b), exactly).
  KinematicTree tree = arm();
  for (std::size_t k = 0; k < tree.links.size(); ++k)
    tree.links[k].damping = 0.05 * static_cast<double>(k + 1);
  const auto model = treeModel(tree);
  const int n = model->coordinateCount();
  State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
  std::mt19937_64 rng(5);
  for (int j = 0; j < n; ++j)
  {
    s.position[j] = uniform(rng, -2.0, 2.0);
    s.velocity[j] = uniform(rng, -1.0, 1.0);
  }
  ForwardDynamicsDerivatives d;
  model->forwardDynamicsDerivatives(s.position.data(), s.velocity.data(), 0.0, nullptr, nullptr, d);
  const double h = 1e-6;
  Eigen::MatrixXd numeric(n, 2 * n);
  for (int c = 0; c < 2 * n; ++c)
  {
    State plus = s, minus = s;
    (c < n ? plus.position[c] : plus.velocity[c - n]) += h;
    (c < n ? minus.position[c] : minus.velocity[c - n]) -= h;
    numeric.col(c) = (model->dynamics(plus, 0.0, model->zeroInput()).acceleration -
                      model->dynamics(minus, 0.0, model->zeroInput()).acceleration) /
                     (2 * h);
  }
  EXPECT_LE((d.acceleration - numeric).lpNorm<Eigen::Infinity>() / numeric.lpNorm<Eigen::Infinity>(), 1e-7);
  Eigen::MatrixXd force = Eigen::MatrixXd::Zero(n, 2 * n);
  for (int j = 0; j < n; ++j)
    force(j, n + j) = -tree.links[j].damping;
  EXPECT_EQ(d.generalized_force, force);
}

// A tree file's model (the recursions) against the same file's symbolic route (L derived and compiled: the old
// route, kept as the oracle) at 1,000 random states: q'', T, U and the derivatives' programs (measured: M q'' solve
// 6.7e-15, T and U 7.4e-16, the articulated-body q'' 2.7e-14, dq''/dz 1.8e-14).
TEST(KinematicTree, TreeFileEqualsItsDerivation)
{
  SystemFile f = readSystemFile(exampleFile("three_link_arm.yaml"));
  EXPECT_FALSE(f.derived);
  EXPECT_THROW(compileDerivedModel(f), std::invalid_argument);
  deriveTreeFile(f);
  ASSERT_TRUE(f.derived);
  const auto tree = compileSystemModel(f);
  const auto derived = compileDerivedModel(f);
  std::vector<int> order{0, 1, 2};
  expectSameDynamics(*tree, *derived, order, 1e-13, 3.0);
  // forwardDynamics (the articulated-body program) and the Jacobians too.
  std::mt19937_64 rng(9);
  const int n = 3;
  double worst = 0.0, worst_jacobian = 0.0;
  for (int k = 0; k < 1000; ++k)
  {
    Eigen::VectorXd q(n), qd(n), a(n), b(n), fa(n), fb(n);
    for (int j = 0; j < n; ++j)
    {
      q[j] = uniform(rng, -3.0, 3.0);
      qd[j] = uniform(rng, -3.0, 3.0);
    }
    double la = 0.0, lb = 0.0;
    tree->forwardDynamics(q.data(), qd.data(), 0.0, nullptr, nullptr, a.data(), fa.data(), &la);
    derived->forwardDynamics(q.data(), qd.data(), 0.0, nullptr, nullptr, b.data(), fb.data(), &lb);
    worst = std::max(worst, relativeError(a, b));
    if (k % 10 == 0)
    {
      ForwardDynamicsDerivatives da, db;
      tree->forwardDynamicsDerivatives(q.data(), qd.data(), 0.0, nullptr, nullptr, da);
      derived->forwardDynamicsDerivatives(q.data(), qd.data(), 0.0, nullptr, nullptr, db);
      worst_jacobian = std::max(worst_jacobian, (da.acceleration - db.acceleration).lpNorm<Eigen::Infinity>() /
                                                    db.acceleration.lpNorm<Eigen::Infinity>());
    }
  }
  EXPECT_LE(worst, 1e-13);
  EXPECT_LE(worst_jacobian, 1e-13);
  ::testing::Test::RecordProperty("worst_forward_dynamics_error", scientific(worst));
  ::testing::Test::RecordProperty("worst_jacobian_error", scientific(worst_jacobian));
}

// A chain of n rods as a tree file, each link's frame at its joint, turned about y from its parent.
std::string chainTreeFile(int n)
{
  std::ostringstream f;
  f << "name: rod_chain\nparameters: {m: {value: 1.0, unit: kg}, L: {value: 0.5, unit: m}}\ntree:\n";
  for (int k = 1; k <= n; ++k)
    f << "  - {joint: q_" << k << ", link: rod_" << k << (k > 1 ? ", parent: rod_" + std::to_string(k - 1) : "")
      << (k > 1 ? ", origin: {xyz: [0, 0, -L]}" : "") << ", axis: [0, 1, 0], mass: m, center: [0, 0, -L/2], "
      << "shape: {rod: L}}\n";
  f << "initial_position: [";
  for (int k = 1; k <= n; ++k)
    f << (k > 1 ? ", " : "") << 0.1 * k;
  f << "]\n";
  return f.str();
}

TEST(KinematicTree, LargeTreeFilePrintsItsRecursions)
{
  // Past kDerivedTreeJoints: the printed equations a few lines per joint, not derived from L; E conserved.
  const SystemFile f = parseSystemFile(chainTreeFile(50), "rod_chain");
  EXPECT_FALSE(f.derived);
  const EquationText t = systemFileEquationText(f);
  ASSERT_EQ(t.equations.size(), 50u);
  std::size_t size = t.kinetic_energy.size() + t.potential_energy.size();
  for (const auto& e : t.equations)
    size += e.size();
  EXPECT_LT(size, 20000u);
  EXPECT_EQ(t.degrees_of_freedom, 50);
  EXPECT_THROW(compileDerivedModel(f), std::invalid_argument);
  const auto model = compileSystemModel(f);
  Simulation simulation(model, IntegratorOptions{},
                        {Eigen::Map<const Eigen::VectorXd>(f.initial_position.data(), 50), Eigen::VectorXd::Zero(50)});
  const auto energy = [&]
  {
    const Dynamics d = model->dynamics(simulation.state(), 0.0, model->zeroInput());
    return d.kinetic_energy + d.potential_energy;
  };
  const double e0 = energy();
  simulation.advanceTo(0.5);
  EXPECT_NEAR(energy(), e0, 1e-9 * std::abs(e0));
}

TEST(KinematicTree, TreeFilesRefuseWhatIsNoTree)
{
  const auto refused = [](const std::string& text, const std::string& says)
  {
    try
    {
      compileSystemModel(parseSystemFile(text, "bad"));
    }
    catch (const std::invalid_argument& e)
    {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "accepted: " << text;
  };
  const std::string head = "name: bad\n";
  refused(head + "tree:\n  - {joint: a, link: b, parent: c, axis: [0, 0, 1], mass: 1}\n", "parent link 'c'");
  refused(head + "tree:\n  - {joint: a, link: b, axis: [0, 0, 0], mass: 1}\n", "axis must not be zero");
  refused(head + "tree:\n  - {joint: a, link: b, type: ball, axis: [0, 0, 1], mass: 1}\n", "type must be");
  refused(head + "particles: []\ntree:\n  - {joint: a, link: b, axis: [0, 0, 1], mass: 1}\n", "unknown key");
  refused(head + "tree:\n  - {joint: a, link: b, axis: [0, 0, 1], mass: 1}\n", "mass matrix is singular");
  refused(head + "dimension: 2\ntree:\n  - {joint: a, link: b, axis: [0, 0, 1], mass: 1}\n", "dimension 3");
  refused(head + "tree:\n  - {joint: a, link: a, axis: [0, 0, 1], mass: 1}\n", "used twice");
  refused(head + "tree:\n  - {joint: a, link: b, axis: [0, 0, 1], mass: 1, inertia: {ixx: 1, iyy: 1, izz: 3}}\n",
          "principal moments");
}

TEST(Inertia, RefusesWhatNoBodyHas)
{
  // A thin rod along z (izz = 0), a point mass's (all 0), a flat plate's (izz = ixx + iyy), a tilted box's (products),
  // and none: a negative moment, izz above ixx + iyy, products too large for the moments, a NaN.
  for (const std::array<double, 6>& body : std::vector<std::array<double, 6>>{
           {1, 1, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0}, {1, 2, 3, 0, 0, 0}, {2, 3, 4, 0.5, -0.25, 0.1}})
    EXPECT_EQ(inertiaViolation(body), "");
  for (const std::array<double, 6>& none : std::vector<std::array<double, 6>>{
           {-1, 1, 1, 0, 0, 0}, {1, 1, 2.001, 0, 0, 0}, {1, 1, 1, 1.5, 0, 0}, {1, 1, std::nan(""), 0, 0, 0}})
    EXPECT_NE(inertiaViolation(none).find("inertia tensor"), std::string::npos);
  // The tree's own check (inertiaIndefiniteness) lets the triangle inequality go: a URDF's rounding is warned of.
  EXPECT_EQ(inertiaIndefiniteness({1, 1, 2.001, 0, 0, 0}), "");
  for (const std::array<double, 6>& indefinite :
       std::vector<std::array<double, 6>>{{-1, 1, 1, 0, 0, 0}, {1, 1, 1, 1.5, 0, 0}, {1, 1, std::nan(""), 0, 0, 0}})
    EXPECT_NE(inertiaIndefiniteness(indefinite).find("inertia tensor"), std::string::npos);
}

TEST(KinematicTree, RefusesWhatIsNoTree)
{
  KinematicTree tree = arm();
  tree.links[3].parent = 5;
  EXPECT_THROW(treeModel(tree), std::invalid_argument);
  tree = arm();
  tree.links[2].axis = {1, 1, 0};
  EXPECT_THROW(treeModel(tree), std::invalid_argument);
  tree = arm();
  tree.links[1].inertia = {1.0, 1.0, -3.0, 0, 0, 0};  // a negative principal moment
  EXPECT_THROW(treeModel(tree), std::invalid_argument);
  tree = arm();
  tree.links[4].joint = tree.links[2].joint;
  EXPECT_THROW(treeModel(tree), std::invalid_argument);
}

}  // namespace
