// The URDF front end (urdf_robot.h, urdf_system_file.h) against ROS's own reading of a URDF into KDL (kdl_parser) and
// KDL's dynamics: a 7-joint arm written here for it (joint origins turned by rpy, axes off the frames' axes, a
// prismatic joint, inertial frames turned by rpy with off-diagonal inertias, a massive link fixed mid-chain and a tool
// fixed at the end) and the three robots the package ships (a chain, a four-legged tree, a 30-joint humanoid), whose
// M, C q' + G and link frames equal KDL's at random states; the URDF as a tree file; energy conserved without
// damping and taken by it as the ledger says; and bad URDFs refused with the element named.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/model/tree_programs.h"
#include "lagrangian_sim/symbolic/urdf_system_file.h"
#include "lagrangian_sim/urdf/urdf_robot.h"
#include "test_support.h"

using namespace lagrangian_sim;
using lagrangian_sim::testing::relativeError;
using lagrangian_sim::testing::uniform;

namespace
{
std::string link(const std::string& name, double mass, const std::string& origin, const std::string& inertia)
{
  return "<link name=\"" + name + "\"><inertial><origin " + origin + "/><mass value=\"" + std::to_string(mass) +
         "\"/><inertia " + inertia + "/></inertial></link>\n";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& origin, const std::string& axis)
{
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin " + origin + "/>" + (axis.empty() ? "" : "<axis xyz=\"" + axis + "\"/>") +
         (type == "revolute" || type == "prismatic" ? "<limit lower=\"-2\" upper=\"2\" effort=\"50\" velocity=\"3\"/>"
                                                    : "") +
         "<dynamics damping=\"0.1\" friction=\"0.2\"/></joint>\n";
}

// The arm: base (fixed to the world, its inertia ignored) and seven moving links; link_4 carries a fixed camera with
// mass, link_7 a fixed tool.
std::string armUrdf()
{
  const std::string tensor = "ixx=\"0.021\" iyy=\"0.025\" izz=\"0.017\" ixy=\"0.001\" ixz=\"-0.002\" iyz=\"0.0015\"";
  std::string u = "<robot name=\"test_arm\">\n" + link("base", 5.0, "xyz=\"0 0 0.05\"", tensor);
  const char* axes[7] = {"0 0 1", "0 1 0", "0.6 0 0.8", "0 1 0", "0 0 1", "0 0.28 0.96", "1 0 0"};
  std::string parent = "base";
  for (int k = 1; k <= 7; ++k)
  {
    const std::string name = "link_" + std::to_string(k);
    const std::string rpy = std::to_string(0.3 * k) + " " + std::to_string(-0.2 * k) + " " + std::to_string(0.1 * k);
    u += link(name, 1.0 + 0.25 * k,
              "xyz=\"" + std::to_string(0.01 * k) + " 0.02 " + std::to_string(0.12 - 0.01 * k) + "\" rpy=\"0.2 " +
                  std::to_string(0.1 * k) + " -0.3\"",
              tensor);
    u += joint("joint_" + std::to_string(k),
               k == 5   ? "prismatic"
               : k == 3 ? "continuous"
                        : "revolute",
               parent, name,
               "xyz=\"" + std::to_string(0.02 * k) + " " + std::to_string(-0.01 * k) + " 0.3\" rpy=\"" + rpy + "\"",
               axes[k - 1]);
    parent = name;
  }
  u += link("camera", 0.4, "xyz=\"0.01 0 0.02\" rpy=\"0 0.5 0\"", tensor);
  u += joint("camera_mount", "fixed", "link_4", "camera", "xyz=\"0.05 0.02 0.1\" rpy=\"0.4 0 0.7\"", "");
  u += link("tool", 0.3, "xyz=\"0 0 0.04\"", tensor);
  u += joint("tool_mount", "fixed", "link_7", "tool", "xyz=\"0 0 0.08\" rpy=\"0 0 1.2\"", "");
  return u + "</robot>\n";
}

std::string refusal(const std::string& xml)
{
  try
  {
    readUrdf(xml, "bad.urdf");
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "(accepted)";
}

// M and h = C q' + G against KDL's tree solver of Newton-Euler on kdl_parser's tree from the same text (fixed links
// included; kdl_parser ignores <mimic>, so a mimic joint is one of KDL's joints): with J the constant map from the
// coordinates to the joints (q_joints = J q + c; J = I without mimics), M = J^T M_KDL J and h = J^T h_KDL at the
// joints' values, h as KDL's torques at q'' = 0 and M_KDL's column j as those at q'' = e_j less G; Q = -J^T b J q';
// q'' against M^-1 (Q - h), to 1e-14 relative per unit of M's condition number, which it carries; T + U against
// q'^T M q' / 2 and -sum m g . c over KDL's segments (their centres by KDL's forward kinematics); and every URDF
// link's frame (a moving link's, or one fixed to it) against KDL's forward kinematics, at 1,000 random states (joints
// with limits inside them): 1e-12 relative.
void expectSameAsKdl(const std::string& xml, const UrdfRobot& robot)
{
  KDL::Tree kdl_tree;
  ASSERT_TRUE(kdl_parser::treeFromString(xml, kdl_tree));
  const int links = static_cast<int>(robot.tree.links.size()), n = robot.tree.coordinateCount();
  ASSERT_EQ(kdl_tree.getNrOfJoints(), static_cast<unsigned>(links));
  // KDL's joint numbers by joint name, to the tree's order.
  std::vector<int> kdl_index(links, -1);
  for (const auto& [name, element] : kdl_tree.getSegments())
  {
    const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
    for (int k = 0; k < links; ++k)
      if (j.getType() != KDL::Joint::None && j.getName() == robot.tree.links[k].joint)
        kdl_index[k] = static_cast<int>(GetTreeElementQNr(element));
  }
  for (int k = 0; k < links; ++k)
    ASSERT_GE(kdl_index[k], 0) << robot.tree.links[k].joint;
  const std::vector<int> coordinate = robot.tree.coordinateOf();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(links, n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(links), b(links);
  for (int k = 0; k < links; ++k)
  {
    j(k, coordinate[k]) = robot.tree.links[k].multiplier;
    c[k] = robot.tree.links[k].offset;
    b[k] = robot.tree.links[k].damping;
  }
  // A coordinate's range: its joint's limits where it has them, else [-2, 2].
  std::vector<std::pair<double, double>> range(n, {-2.0, 2.0});
  for (int k = 0; k < links; ++k)
    if (robot.tree.links[k].mimic < 0 && robot.joints[k].limited)
      range[coordinate[k]] = {std::max(-2.0, robot.joints[k].lower), std::min(2.0, robot.joints[k].upper)};
  KDL::TreeIdSolver_RNE newton_euler(kdl_tree, KDL::Vector(0, 0, -9.81));
  KDL::TreeFkSolverPos_recursive kinematics(kdl_tree);
  std::set<std::string> fixed_to_root;
  for (const UrdfLinkFrame& link : robot.frames)
    if (link.body < 0)
      fixed_to_root.insert(link.name);
  const auto model = treeModel(robot.tree);
  std::mt19937_64 rng(7);
  double worst = 0.0, frames = 0.0;
  const auto kdlJoints = [&](const Eigen::VectorXd& v)
  {
    KDL::JntArray out(links);
    for (int k = 0; k < links; ++k)
      out(kdl_index[k]) = v[k];
    return out;
  };
  const auto torques = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd)
  {
    KDL::JntArray out(links);
    EXPECT_GE(newton_euler.CartToJnt(kdlJoints(q), kdlJoints(qd), kdlJoints(qdd), KDL::WrenchMap(), out), 0);
    Eigen::VectorXd tau(links);
    for (int k = 0; k < links; ++k)
      tau[k] = out(kdl_index[k]);
    return tau;
  };
  double accelerations = 0.0, energies = 0.0, worst_acceleration = 0.0, worst_condition = 0.0;
  for (int trial = 0; trial < 1000; ++trial)
  {
    State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int k = 0; k < n; ++k)
    {
      s.position[k] = uniform(rng, range[k].first, range[k].second);
      s.velocity[k] = uniform(rng, -2.0, 2.0);
    }
    const Eigen::VectorXd q = j * s.position + c, qd = j * s.velocity, zero = Eigen::VectorXd::Zero(links);
    const Dynamics d = model->dynamics(s, 0.0, model->zeroInput());
    const Eigen::VectorXd gravity = torques(q, zero, zero);
    Eigen::MatrixXd m_joints(links, links);
    for (int k = 0; k < links; ++k)
      m_joints.col(k) = torques(q, zero, Eigen::VectorXd::Unit(links, k)) - gravity;
    const Eigen::MatrixXd m = j.transpose() * m_joints * j;
    const Eigen::VectorXd h = j.transpose() * torques(q, qd, zero);
    worst = std::max(worst, (d.mass_matrix - m).lpNorm<Eigen::Infinity>() / m.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, relativeError(d.bias, h));  // h: no damping in it
    const Eigen::VectorXd damping = -(j.transpose() * b.asDiagonal() * j) * s.velocity;
    if (robot.tree.hasMimics())
      EXPECT_LE(relativeError(d.generalized_force, damping), 1e-15);
    else
      EXPECT_EQ(d.generalized_force, damping);  // Q = -b q', exactly
    // q'' carries M's condition number: both sides solve M q'' = Q - h, with M and h equal to rounding.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(m);
    const double condition = spectrum.eigenvalues().maxCoeff() / spectrum.eigenvalues().minCoeff();
    const double error = relativeError(d.acceleration, m.ldlt().solve(damping - h));
    accelerations = std::max(accelerations, error / condition);
    worst_acceleration = std::max(worst_acceleration, error);
    worst_condition = std::max(worst_condition, condition);
    // T + U from KDL: its M, and its segments' centres of mass (the root's, and those of links fixed to it, which do
    // not move, left out).
    double potential = 0.0;
    for (const auto& [name, element] : kdl_tree.getSegments())
    {
      const KDL::Segment& segment = GetTreeElementSegment(element);
      KDL::Frame frame;
      if (name == kdl_tree.getRootSegment()->first || fixed_to_root.count(name) != 0 ||
          kinematics.JntToCart(kdlJoints(q), frame, name) < 0)
        continue;
      potential -= segment.getInertia().getMass() * -9.81 * (frame * segment.getInertia().getCOG()).z();
    }
    const double kinetic = 0.5 * s.velocity.dot(m * s.velocity);
    energies = std::max(energies, std::abs(d.kinetic_energy + d.potential_energy - kinetic - potential) /
                                      (std::abs(kinetic) + std::abs(potential)));
    // Each link: its body's pose by the tree, then its fixed offset, against KDL's frame of the segment.
    const std::vector<LinkPose<double>> poses = linkPoses(robot.tree, q.data());
    const KDL::JntArray kdl_q = kdlJoints(q);
    for (const UrdfLinkFrame& link : robot.frames)
    {
      if (link.body < 0)
        continue;
      const LinkPose<double>& body = poses[link.body];
      KDL::Frame expected;
      ASSERT_GE(kinematics.JntToCart(kdl_q, expected, link.name), 0) << link.name;
      for (int a = 0; a < 3; ++a)
      {
        double p = body.origin[a];
        for (int e = 0; e < 3; ++e)
        {
          p += body.rotation[3 * a + e] * link.translation[e];
          double r = 0.0;
          for (int f = 0; f < 3; ++f)
            r += body.rotation[3 * a + f] * link.rotation[3 * f + e];
          frames = std::max(frames, std::abs(r - expected.M(a, e)));
        }
        frames = std::max(frames, std::abs(p - expected.p(a)));
      }
    }
  }
  EXPECT_LE(worst, 1e-12);
  EXPECT_LE(accelerations, 1e-14);  // relative, per unit of M's condition number
  EXPECT_LE(energies, 1e-12);
  EXPECT_LE(frames, 1e-12);
  std::printf(
      "%s (%d joints, %d coordinates), 1,000 states against KDL: M, C q' + G %.1e relative; q'' %.1e (%.1e per unit "
      "of M's condition number, which reaches %.1e); T + U %.1e; the links' frames %.1e\n",
      robot.tree.name.c_str(), links, n, worst, worst_acceleration, accelerations, worst_condition, energies, frames);
}

// q'' of two models of the same robot equal bit for bit at 20 random states (q and q' in [-range, range]).
void expectSameAccelerations(const Model& a, const Model& b, double range)
{
  std::mt19937_64 rng(3);
  const int n = a.coordinateCount();
  for (int trial = 0; trial < 20; ++trial)
  {
    State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int j = 0; j < n; ++j)
    {
      s.position[j] = uniform(rng, -range, range);
      s.velocity[j] = uniform(rng, -range, range);
    }
    EXPECT_EQ(a.dynamics(s, 0.0, a.zeroInput()).acceleration, b.dynamics(s, 0.0, b.zeroInput()).acceleration);
  }
}

std::string shippedUrdf(const std::string& file)
{
  std::ifstream in(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/urdf/" + file);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(Urdf, ArmEqualsKdlParsersReading)
{
  const std::string xml = armUrdf();
  const UrdfRobot robot = readUrdf(xml, "test_arm.urdf");
  ASSERT_EQ(robot.tree.links.size(), 7u);
  EXPECT_EQ(robot.root, "base");
  EXPECT_EQ(robot.frames.size(), 10u);
  EXPECT_EQ(robot.joints[2].type, "continuous");
  EXPECT_FALSE(robot.joints[2].limited);
  EXPECT_TRUE(robot.joints[4].limited);
  EXPECT_EQ(robot.joints[4].upper, 2.0);
  EXPECT_EQ(robot.joints[0].damping, 0.1);
  expectSameAsKdl(xml, robot);
}

// The joints' damping takes energy out exactly as the ledger says: the shipped arm released from rest at q = 0.5 rad
// in every joint, E(t) - E(0) equal to the work of the damping forces (Simulation::inputWork, the integral of Q . q')
// to 1e-8 J over 3 s (E0 some 20 J), and that work negative; without damping E stays where it was (1e-8 J).
TEST(Urdf, DampingTakesTheEnergyTheLedgerSays)
{
  UrdfRobot robot = readUrdfFile(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/urdf/seven_joint_arm.urdf");
  ASSERT_GT(robot.tree.links[0].damping, 0.0);
  for (bool damped : {true, false})
  {
    KinematicTree tree = robot.tree;
    if (!damped)
      for (TreeLink& l : tree.links)
        l.damping = 0.0;
    const auto model = treeModel(tree);
    const int n = model->coordinateCount();
    Simulation simulation(model, IntegratorOptions{}, {Eigen::VectorXd::Constant(n, 0.5), Eigen::VectorXd::Zero(n)});
    const auto energy = [&] {
      return model->kineticEnergy(simulation.state(), 0.0) + model->potentialEnergy(simulation.state().position, 0.0);
    };
    const double e0 = energy();
    simulation.advanceTo(3.0);
    EXPECT_NEAR(energy() - e0, simulation.inputWork(), 1e-8) << (damped ? "damped" : "undamped");
    if (damped)
      EXPECT_LT(simulation.inputWork(), -0.1);
    else
      EXPECT_EQ(simulation.inputWork(), 0.0);
  }
}

// The robots the package ships: the arm (a chain), the quadruped (four branches of three joints from a fixed body)
// and the humanoid (30 joints: a waist, a neck, two arms and two legs).
TEST(Urdf, ShippedRobotsEqualKdlParsersReading)
{
  for (const auto& [file, joints] :
       std::map<std::string, std::size_t>{{"seven_joint_arm.urdf", 7}, {"quadruped.urdf", 12}, {"humanoid.urdf", 30}})
  {
    const std::string path = std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/urdf/" + file;
    const UrdfRobot robot = readUrdfFile(path);
    ASSERT_EQ(robot.tree.links.size(), joints) << file;
    expectSameAsKdl(shippedUrdf(file), robot);
  }
}

// Any robot's URDF, as a user checks their own: LAGRANGIAN_SIM_TEST_URDFS=ROBOT.urdf[:OTHER.urdf...] runs the
// comparison with KDL above on each, and the node's route (the URDF as a tree file, compiled) against the tree's own
// model bit for bit. Without the variable there is nothing to check, and the test says so as a skip.
TEST(Urdf, GivenRobotsEqualKdlParsersReading)
{
  const char* given = std::getenv("LAGRANGIAN_SIM_TEST_URDFS");
  if (given == nullptr || *given == '\0')
    GTEST_SKIP() << "set LAGRANGIAN_SIM_TEST_URDFS to a URDF (or several, separated by ':') to check it against KDL";
  std::stringstream paths(given);
  for (std::string path; std::getline(paths, path, ':');)
  {
    if (path.empty())
      continue;
    SCOPED_TRACE(path);
    std::ifstream in(path);
    ASSERT_TRUE(in) << "cannot read " << path;
    const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const UrdfRobot robot = readUrdf(xml, path);
    expectSameAsKdl(xml, robot);
    expectSameAccelerations(*compileSystemModel(urdfSystemFile(robot, path)), *treeModel(robot.tree), 1.0);
  }
}

// The URDF as a tree file (urdfSystemFile), as the node and the tools read it: the same model as the tree's own at
// the URDF's values, bit for bit; its parameters gravity and <joint>_damping; and, at other values, g and b as given.
TEST(Urdf, AsATreeFileItIsTheSameModel)
{
  const UrdfRobot robot = readUrdf(shippedUrdf("quadruped.urdf"), "quadruped.urdf");
  SystemFile file = urdfSystemFile(robot, "quadruped.urdf");
  ASSERT_EQ(file.parameters.size(), 14u);
  EXPECT_EQ(file.parameters[0].name, "gravity");
  EXPECT_EQ(file.parameters[1].name, "front_left_hip_roll_damping");
  EXPECT_EQ(file.parameters[13].name, "joint_limit_restitution");
  ASSERT_EQ(file.derivation.unilateral_names.size(), 24u);  // twelve joints' lower and upper limits
  EXPECT_EQ(file.derivation.unilateral_names[4], "front_left_knee_lower");
  EXPECT_EQ(file.frames.size(), robot.frames.size());
  EXPECT_NE(file.coordinates[2].description.find("limits [-2.6, -0.1] rad"), std::string::npos)
      << file.coordinates[2].description;
  EXPECT_EQ(file.initial_position[2], -0.1);  // the knee's limit nearest 0
  std::shared_ptr<const CompiledModel> model = compileSystemModel(file);
  expectSameAccelerations(*model, *treeModel(robot.tree), 2.0);
  const int n = model->coordinateCount();
  // g = 0 and b = 2 on one joint: Q of that joint -2 q', and U = 0.
  file.parameter_values[0] = 0.0;
  file.parameter_values[1] = 2.0;
  model = compileSystemModel(file);
  const State s{Eigen::VectorXd::Constant(n, 0.3), Eigen::VectorXd::Constant(n, 0.5)};
  const Dynamics d = model->dynamics(s, 0.0, model->zeroInput());
  EXPECT_EQ(d.generalized_force[0], -1.0);
  EXPECT_EQ(d.potential_energy, 0.0);
}

// Without damping the quadruped's energy stays T + U = E(0) over 100 s of its twelve joints flailing (at the
// integrator's default tolerances: 1e-9 of E's scale, its largest kinetic or potential term).
TEST(Urdf, EnergyIsConservedWithoutDamping)
{
  UrdfRobot robot = readUrdf(shippedUrdf("quadruped.urdf"), "quadruped.urdf");
  for (TreeLink& l : robot.tree.links)
    l.damping = 0.0;
  const auto model = treeModel(robot.tree);
  const int n = model->coordinateCount();
  Simulation simulation(model, IntegratorOptions{}, {Eigen::VectorXd::Constant(n, 0.4), Eigen::VectorXd::Zero(n)});
  const auto energy = [&](double& scale)
  {
    const double t = model->kineticEnergy(simulation.state(), 0.0);
    const double u = model->potentialEnergy(simulation.state().position, 0.0);
    scale = std::max({scale, std::abs(t), std::abs(u)});
    return t + u;
  };
  double scale = 0.0, worst = 0.0;
  const double e0 = energy(scale);
  for (int k = 1; k <= 100; ++k)
  {
    simulation.advanceTo(static_cast<double>(k));
    worst = std::max(worst, std::abs(energy(scale) - e0));
  }
  EXPECT_LE(worst, 1e-9 * scale);
  std::printf("quadruped, 100 s undamped: |E - E0| at most %.1e J of %.1f J\n", worst, scale);
}

// test/urdf/gripper.urdf: a gripper on a two-joint arm with <mimic> joints, finger_b mirroring finger_a (multiplier
// -1, offset 0.02 m) and elbow_twin following the elbow (0.5, 0.1 rad), so 5 joints move on 3 coordinates. Against
// KDL's dynamics of the five-joint tree without the constraints (kdl_parser ignores <mimic>): with J the constant map
// from the coordinates to the joints (q_joints = J q + c), M = J^T M_KDL J and h = J^T h_KDL at the joints' values,
// at 200 random states (1e-12 relative); the mimics' damping -b a^2 q' on their leaders; the energy kept without
// damping over 20 s; the description's coordinates, and the tree file's mimic joints for joint_states and tf.
TEST(Urdf, MimicJointsFollowTheirLeaders)
{
  std::ifstream in(std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/test/urdf/gripper.urdf");
  const std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const UrdfRobot robot = readUrdf(xml, "gripper.urdf");
  ASSERT_EQ(robot.tree.links.size(), 5u);
  ASSERT_EQ(robot.tree.coordinateCount(), 3);
  const auto model = treeModel(robot.tree);
  ASSERT_EQ(model->coordinateCount(), 3);
  EXPECT_EQ(model->description().coordinates[2].name, "finger_a");

  KDL::Tree kdl_tree;
  ASSERT_TRUE(kdl_parser::treeFromString(xml, kdl_tree));
  ASSERT_EQ(kdl_tree.getNrOfJoints(), 5u);
  const int links = 5, n = 3;
  std::vector<int> kdl_index(links, -1);
  for (const auto& [name, element] : kdl_tree.getSegments())
    for (int k = 0; k < links; ++k)
      if (GetTreeElementSegment(element).getJoint().getName() == robot.tree.links[k].joint)
        kdl_index[k] = static_cast<int>(GetTreeElementQNr(element));
  // J and c: each joint's value from the coordinates.
  const std::vector<int> coordinate = robot.tree.coordinateOf();
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(links, n);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(links);
  for (int k = 0; k < links; ++k)
  {
    j(k, coordinate[k]) = robot.tree.links[k].multiplier;
    c[k] = robot.tree.links[k].offset;
  }
  KDL::TreeIdSolver_RNE newton_euler(kdl_tree, KDL::Vector(0, 0, -9.81));
  const auto torques = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd)
  {
    KDL::JntArray a(links), b(links), e(links), out(links);
    for (int k = 0; k < links; ++k)
    {
      a(kdl_index[k]) = q[k];
      b(kdl_index[k]) = qd[k];
      e(kdl_index[k]) = qdd[k];
    }
    EXPECT_GE(newton_euler.CartToJnt(a, b, e, KDL::WrenchMap(), out), 0);
    Eigen::VectorXd tau(links);
    for (int k = 0; k < links; ++k)
      tau[k] = out(kdl_index[k]);
    return tau;
  };
  std::mt19937_64 rng(11);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial)
  {
    State s{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int k = 0; k < n; ++k)
    {
      s.position[k] = uniform(rng, -1.0, 1.0);
      s.velocity[k] = uniform(rng, -2.0, 2.0);
    }
    const Eigen::VectorXd q = j * s.position + c, qd = j * s.velocity, zero = Eigen::VectorXd::Zero(links);
    const Eigen::VectorXd gravity = torques(q, zero, zero);
    Eigen::MatrixXd m(links, links);
    for (int k = 0; k < links; ++k)
      m.col(k) = torques(q, zero, Eigen::VectorXd::Unit(links, k)) - gravity;
    const Eigen::MatrixXd expected_m = j.transpose() * m * j;
    const Eigen::VectorXd expected_h = j.transpose() * torques(q, qd, zero);
    const Dynamics d = model->dynamics(s, 0.0, model->zeroInput());
    worst =
        std::max(worst, (d.mass_matrix - expected_m).lpNorm<Eigen::Infinity>() / expected_m.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, relativeError(d.bias, expected_h));
    // Q = -(b_own + b_mimic a^2) q' per coordinate: the elbow 0.1 + 0.3 / 4, finger_a 0.1 + 0.3.
    EXPECT_NEAR(d.generalized_force[1], -(0.1 + 0.3 * 0.25) * s.velocity[1], 1e-15);
    EXPECT_NEAR(d.generalized_force[2], -(0.1 + 0.3) * s.velocity[2], 1e-15);
  }
  EXPECT_LE(worst, 1e-12);
  std::printf("mimic joints: M and h against J^T (KDL's) J: %.1e relative\n", worst);

  KinematicTree undamped = robot.tree;
  for (TreeLink& l : undamped.links)
    l.damping = 0.0;
  const auto free = treeModel(undamped);
  Simulation simulation(free, IntegratorOptions{}, {Eigen::Vector3d(0.3, 0.8, 0.05), Eigen::Vector3d(1.0, 0.0, 0.0)});
  const auto energy = [&]
  { return free->kineticEnergy(simulation.state(), 0.0) + free->potentialEnergy(simulation.state().position, 0.0); };
  const double e0 = energy();
  simulation.advanceTo(20.0);
  EXPECT_NEAR(energy(), e0, 1e-9 * std::abs(e0) + 1e-9);

  const SystemFile file = urdfSystemFile(robot, "gripper.urdf");
  ASSERT_EQ(file.coordinates.size(), 3u);
  ASSERT_EQ(file.following_joints.size(), 2u);
  for (const SystemDescription::FollowingJoint& f : file.following_joints)  // in urdfdom's order of the links
  {
    EXPECT_EQ(f.coordinate, f.name == "elbow_twin" ? 1 : 2) << f.name;
    EXPECT_EQ(f.multiplier, f.name == "elbow_twin" ? 0.5 : -1.0) << f.name;
    EXPECT_EQ(f.offset, f.name == "elbow_twin" ? 0.1 : 0.02) << f.name;
  }
  EXPECT_NE(file.coordinates[1].description.find("joint 'elbow_twin' mimics it: 0.5 elbow + 0.1"), std::string::npos)
      << file.coordinates[1].description;
  const auto compiled = compileSystemModel(file);
  const State s{Eigen::Vector3d(0.2, -0.4, 0.03), Eigen::Vector3d(0.5, 1.0, -0.2)};
  const Eigen::VectorXd qdd = model->dynamics(s, 0.0, model->zeroInput()).acceleration;
  EXPECT_EQ(compiled->dynamics(s, 0.0, compiled->zeroInput()).acceleration, qdd);
  // The same from L, derived symbolically with the mimics substituted (the recursions' oracle).
  SystemFile derived = file;
  deriveTreeFile(derived);
  const auto symbolic = compileDerivedModel(derived);
  EXPECT_LE(relativeError(symbolic->dynamics(s, 0.0, symbolic->zeroInput()).acceleration, qdd), 1e-12);
}

TEST(Urdf, BadUrdfsAreRefusedByName)
{
  const std::string head = "<robot name=\"bad\">" + link("base", 1, "xyz=\"0 0 0\"",
                                                         "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"");
  const std::string arm =
      link("arm", 1, "xyz=\"0 0 0.1\"", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"");
  const auto expect = [](const std::string& xml, const std::string& says)
  {
    const std::string message = refusal(xml);
    EXPECT_NE(message.find(says), std::string::npos) << message << "\n  expected: " << says;
  };
  expect("<robot name=\"garbage\"><link", "bad.urdf: not a URDF");
  expect(head + arm + joint("free", "floating", "base", "arm", "xyz=\"0 0 0\"", "") + "</robot>",
         "joint 'free' (floating): only revolute, continuous, prismatic and fixed joints");
  expect(head + arm + joint("slide", "planar", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") + "</robot>",
         "joint 'slide' (planar)");
  expect(head + "<link name=\"arm\"/>" + joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") +
             "</robot>",
         "link 'arm' moves (joint 'shoulder') but has no <inertial>");
  expect(head + link("arm", 1, "xyz=\"0 0 0\"", "ixx=\"-1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
             joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") + "</robot>",
         "link 'arm' (0): the inertia tensor has principal moments -1, 1, 1 kg m^2, which no body has (they must be "
         "at least 0)");
  // Moments breaking only the triangle inequality (CAD exports round them so): simulated as given, with a warning
  // naming the link, as KDL and Gazebo take them; the tree file carries the warning to the node and the tools.
  const UrdfRobot rounded = readUrdf(
      head + link("arm", 1, "xyz=\"0 0 0\"", "ixx=\"1\" iyy=\"1\" izz=\"2.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
          joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") + "</robot>",
      "rounded.urdf");
  ASSERT_EQ(rounded.warnings.size(), 1u);
  EXPECT_EQ(rounded.warnings[0],
            "rounded.urdf: link 'arm' (with the links fixed to it): the inertia tensor has principal moments 1, 1, "
            "2.01 kg m^2, which no body has (they must be at least 0, each at most the sum of the other two); it is "
            "simulated as given, as KDL and Gazebo take it");
  EXPECT_EQ(urdfSystemFile(rounded, "rounded.urdf").warnings, rounded.warnings);
  expect(head + "</robot>", "robot 'bad' has no movable joint");
  const std::string two =
      head + arm + link("hand", 1, "xyz=\"0 0 0\"", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
      joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") +
      "<joint name=\"wrist\" type=\"revolute\"><parent link=\"arm\"/><child link=\"hand\"/>"
      "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
      "<mimic joint=\"shoulder\" multiplier=\"2\"/></joint></robot>";
  EXPECT_EQ(refusal(two), "(accepted)");  // a mimic joint follows its leader
  std::string of_fixed = two;
  of_fixed.replace(of_fixed.find("<mimic joint=\"shoulder\""), 24, "<mimic joint=\"nothing\" ");
  expect(of_fixed, "joint 'wrist' (revolute) mimics joint 'nothing', which is no movable joint");
  // A mimic of a mimic: 'tip_joint' follows 'wrist' (3 q_wrist - 1), which follows 'shoulder' (2 q_shoulder): it is
  // 6 q_shoulder - 1; and mimics that follow each other in a cycle are refused by their joints.
  const std::string tip =
      link("tip", 1, "xyz=\"0 0 0.1\"", "ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
      "<joint name=\"tip_joint\" type=\"revolute\"><parent link=\"hand\"/><child link=\"tip\"/>"
      "<axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>"
      "<mimic joint=\"wrist\" multiplier=\"3\" offset=\"-1\"/></joint>";
  std::string chained = two;
  chained.insert(chained.find("</robot>"), tip);
  const UrdfRobot chain = readUrdf(chained, "chained.urdf");
  ASSERT_EQ(chain.tree.links.size(), 3u);
  EXPECT_EQ(chain.tree.coordinateCount(), 1);
  EXPECT_EQ(chain.tree.links[2].mimic, 0);
  EXPECT_EQ(chain.tree.links[2].multiplier, 6.0);
  EXPECT_EQ(chain.tree.links[2].offset, -1.0);
  EXPECT_EQ(chain.joints[2].mimics, "shoulder");
  const std::string hand =
      link("hand", 1, "xyz=\"0 0 0\"", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"");
  const std::string follows = "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" velocity=\"1\"/>";
  expect(head + arm + hand +
             link("free", 1, "xyz=\"0 0 0.1\"", "ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"") +
             joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") +
             "<joint name=\"a\" type=\"revolute\"><parent link=\"arm\"/><child link=\"hand\"/>" + follows +
             "<mimic joint=\"b\"/></joint><joint name=\"b\" type=\"revolute\"><parent link=\"hand\"/>"
             "<child link=\"free\"/>" +
             follows + "<mimic joint=\"a\"/></joint></robot>",
         "joints 'a', 'b', 'a' mimic each other in a cycle: none has a value of its own");
  expect(head + arm + arm + "</robot>", "link 'arm' is not unique");  // urdfdom's own message
  expect(head + arm + joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 1") +
             joint("back", "revolute", "arm", "base", "xyz=\"0 0 0\"", "0 0 1") + "</robot>",
         "joints 'shoulder', 'back' make a cycle (arm <- base <- arm)");
  expect(head + arm + joint("shoulder", "revolute", "base", "arm", "xyz=\"0 0 0\"", "0 0 0") + "</robot>",
         "joint 'shoulder' (revolute): its axis must not be zero");
}

namespace
{
// A slider of mass m on a vertical prismatic joint (z up, g along -z) with limits [-0.5, 0.5] m.
std::string sliderUrdf()
{
  return R"(<robot name="slider">
  <link name="world"/>
  <link name="carriage"><inertial><origin xyz="0 0 0"/><mass value="2.0"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="lift" type="prismatic"><parent link="world"/><child link="carriage"/><origin xyz="0 0 1"/>
    <axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" effort="100" velocity="2"/></joint>
</robot>
)";
}

std::size_t parameterIndex(const SystemFile& file, const std::string& name)
{
  for (std::size_t i = 0; i < file.parameters.size(); ++i)
    if (file.parameters[i].name == name)
      return i;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}
}  // namespace

// A URDF's joint limits are one-sided constraints (issue 37). The slider dropped from rest at q0 = 0.3 m falls onto
// its lower limit at t = sqrt(2 (q0 + 0.5) / g) (1e-9 s) at v = g t: with joint_limit_restitution 0 it stops dead
// there, the impact taking m v^2 / 2 (1e-9 J), and rests on the limit, which pushes; with 0.5 it bounces at v / 2.
// Without joint limits it falls through. A state past a limit is refused by the limit's name.
TEST(Urdf, AJointFallsOntoItsLimit)
{
  const UrdfRobot robot = readUrdf(sliderUrdf(), "slider.urdf");
  const double g = 9.81, m = 2.0, q0 = 0.3, t_hit = std::sqrt(2.0 * (q0 + 0.5) / g), v = g * t_hit;
  for (const double e : {0.0, 0.5})
  {
    SCOPED_TRACE(e);
    SystemFile file = urdfSystemFile(robot, "slider.urdf");
    ASSERT_EQ(file.derivation.unilateral_names, (std::vector<std::string>{"lift_lower", "lift_upper"}));
    file.parameter_values[parameterIndex(file, "joint_limit_restitution")] = e;
    const auto model = compileSystemModel(file);
    IntegratorOptions options;
    options.rel_tol = options.abs_tol = 1e-12;
    Simulation sim(model, options, {Eigen::VectorXd::Constant(1, q0), Eigen::VectorXd::Zero(1)});
    sim.advanceTo(t_hit + 1e-3);
    const std::vector<ContactEvent> events = sim.takeContactEvents();
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].constraint, "lift_lower");
    EXPECT_EQ(events[0].kind, e == 0.0 ? "contact" : "impact");
    EXPECT_NEAR(events[0].time, t_hit, 1e-9);
    EXPECT_NEAR(events[0].state.velocity[0], e * v, 1e-9);
    EXPECT_NEAR(events[0].energy_lost, 0.5 * m * v * v * (1.0 - e * e), 1e-9);
    if (e == 0.0)
    {
      EXPECT_EQ(sim.contacts(), (std::vector<char>{1, 0}));
      sim.advanceTo(1.0);
      EXPECT_NEAR(sim.state().position[0], -0.5, 1e-10);
    }
    EXPECT_THROW(sim.setState({Eigen::VectorXd::Constant(1, 0.6), Eigen::VectorXd::Zero(1)}), std::invalid_argument);
    try
    {
      sim.setState({Eigen::VectorXd::Constant(1, 0.6), Eigen::VectorXd::Zero(1)});
    }
    catch (const std::invalid_argument& error)
    {
      EXPECT_NE(std::string(error.what()).find("'lift_upper'"), std::string::npos) << error.what();
    }
  }
  const auto unlimited = compileSystemModel(urdfSystemFile(robot, "slider.urdf", false));
  EXPECT_EQ(unlimited->unilateralConstraintCount(), 0);
  Simulation falling(unlimited, IntegratorOptions{}, {Eigen::VectorXd::Constant(1, q0), Eigen::VectorXd::Zero(1)});
  falling.advanceTo(1.0);
  EXPECT_NEAR(falling.state().position[0], q0 - 0.5 * g, 1e-6);
}

// The shipped arm released from rest with every joint at 0.5 (or 0.1 inside a limit nearer) falls onto its limits: no
// joint passes a limit (1e-9), some meet theirs, and E(t) - E(0) = W (the joints' damping) - the impacts' losses
// (1e-8 J) over 3 s.
TEST(Urdf, TheArmFallsOntoItsJointLimits)
{
  const std::string path = std::string(LAGRANGIAN_SIM_SOURCE_DIR) + "/urdf/seven_joint_arm.urdf";
  const UrdfRobot robot = readUrdfFile(path);
  const auto model = compileSystemModel(urdfSystemFile(robot, path));
  const int n = model->coordinateCount(), u = model->unilateralConstraintCount();
  ASSERT_EQ(static_cast<std::size_t>(n), robot.joints.size());  // no mimics: a joint per coordinate
  ASSERT_GT(u, 0);
  Eigen::VectorXd start = Eigen::VectorXd::Constant(n, 0.5);
  for (int j = 0; j < n; ++j)
    if (robot.joints[j].limited)
      start[j] = std::clamp(0.5, robot.joints[j].lower + 0.1, robot.joints[j].upper - 0.1);
  Simulation sim(model, IntegratorOptions{}, {start, Eigen::VectorXd::Zero(n)});
  const auto energy = [&] { return sim.dynamics().kinetic_energy + sim.dynamics().potential_energy; };
  const double e0 = energy();
  auto workspace = model->makeWorkspace();
  Eigen::VectorXd f(u);
  double lowest = INFINITY;
  std::size_t events = 0;
  for (int k = 1; k <= 3000; ++k)
  {
    sim.advanceTo(k * 1e-3);
    model->unilateralConstraints(*workspace, sim.state().position.data(), nullptr, f.data(), nullptr, nullptr, nullptr);
    lowest = std::min(lowest, f.minCoeff());
    events += sim.takeContactEvents().size();
  }
  EXPECT_GE(lowest, -1e-9);
  EXPECT_GT(events, 0u);
  EXPECT_GT(sim.impactLosses(), 0.0);
  EXPECT_NEAR(energy() - e0, sim.inputWork() - sim.impactLosses(), 1e-8);
  std::printf("arm onto its limits: %zu events in 3 s, %.3f J taken by impacts, lowest f %.1e\n", events,
              sim.impactLosses(), lowest);
}
