// lagrangian_node on a robot's URDF (~robot_description naming the parameter that holds it), the shipped
// seven-joint arm:
// - its joint_states are named as the URDF's movable joints, and get_equations reports the joints' limits;
// - gravity and a joint's damping reconfigure live;
// - linearize's B block is [0; M(q)^-1], M from KDL (kdl_parser's tree from the same text, its Newton-Euler solver)
//   at states away from rest, to 1e-9 relative;
// - under /clock, its trajectory with efforts published by joint name on `effort` (a joint not named keeping its
//   effort) and in joint order on `generalized_force` equals the offline engine's integration of the same model
//   with the same schedule, bit for bit; efforts naming an unknown joint, or not finite, change nothing;
// - robot_state_publisher with the same URDF and the node's joint_states gives the node's own frames to 1e-9
//   (urdf_frames.test), and so for test/urdf/gripper.urdf's mimic joints, which joint_states lists after the
//   coordinates with their values (urdf_mimic.test).
// The states set and linearised at lie inside the joints' limits, which the node holds as one-sided constraints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include <dynamic_reconfigure/DoubleParameter.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <kdl/tree.hpp>
#include <kdl/treeidsolver_recursive_newton_euler.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "lagrangian_sim/GetEquations.h"
#include "lagrangian_sim/Linearize.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/symbolic/urdf_system_file.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
// The robot's namespace: the test's private parameter ~ns (urdf_mimic.test's gripper), or the arm's.
std::string kNs = "/arm", kNode = "/arm/simulator";
const std::vector<std::string> kJoints{"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "joint_7"};

std::string urdfText()
{
  std::string xml;
  EXPECT_TRUE(ros::param::get(kNs + "/robot_description", xml));
  return xml;
}

// Each coordinate's range: its joint's limits, inside which the node holds it (one-sided constraints), less `margin`
// at each end; [-pi, pi] for a joint without limits.
std::vector<std::pair<double, double>> coordinateRanges(double margin)
{
  const UrdfRobot robot = readUrdf(urdfText(), "robot_description");
  std::vector<std::pair<double, double>> ranges;
  for (std::size_t j = 0; j < robot.joints.size(); ++j)
    if (robot.tree.links[j].mimic < 0)
      ranges.push_back(robot.joints[j].limited
                           ? std::make_pair(robot.joints[j].lower + margin, robot.joints[j].upper - margin)
                           : std::make_pair(-M_PI, M_PI));
  return ranges;
}

// A random position with each coordinate in its range (coordinateRanges).
Eigen::VectorXd randomPosition(std::mt19937_64& rng, double margin)
{
  const auto ranges = coordinateRanges(margin);
  Eigen::VectorXd q(static_cast<Eigen::Index>(ranges.size()));
  for (std::size_t j = 0; j < ranges.size(); ++j)
    q[static_cast<Eigen::Index>(j)] = std::uniform_real_distribution<double>(ranges[j].first, ranges[j].second)(rng);
  return q;
}

// The node's model, rebuilt here as the node builds it: the URDF its ~robot_description names, with its private
// parameters over the URDF's values.
std::shared_ptr<const CompiledModel> modelOfUrdfNode()
{
  ParameterReader params{ros::NodeHandle(kNode)};
  SystemFile file = urdfSystemFile(readUrdf(urdfText(), "robot_description"), "robot_description");
  readParameterValues(file, params);
  return compileSystemModel(file);
}

std::string text(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

// Joint j's damping b_j, the model's parameter value.
double dampingOf(const Model& model, int j)
{
  const std::string name = dampingParameterName(model.description().coordinates[static_cast<std::size_t>(j)].name);
  for (const ParameterDescription& p : model.description().parameters)
    if (p.name == name)
      return p.value;
  ADD_FAILURE() << "no parameter " << name;
  return 0.0;
}

void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& qd)
{
  SetState srv;
  srv.request.position.assign(q.data(), q.data() + q.size());
  srv.request.velocity.assign(qd.data(), qd.data() + qd.size());
  srv = call(kNs + "/set_state", srv);
  ASSERT_TRUE(srv.response.success) << srv.response.message;
}

// M(q) by KDL: its Newton-Euler solver without gravity at rest, each column the torques of a unit acceleration.
Eigen::MatrixXd kdlMassMatrix(const KDL::Tree& tree, const std::vector<int>& index, const Eigen::VectorXd& q)
{
  const int n = static_cast<int>(q.size());
  KDL::TreeIdSolver_RNE solver(tree, KDL::Vector::Zero());
  KDL::JntArray position(n), zero(n), acceleration(n), torque(n);
  for (int k = 0; k < n; ++k)
    position(index[k]) = q[k];
  Eigen::MatrixXd m(n, n);
  for (int c = 0; c < n; ++c)
  {
    SetToZero(acceleration);
    acceleration(index[c]) = 1.0;
    EXPECT_GE(solver.CartToJnt(position, zero, acceleration, KDL::WrenchMap(), torque), 0);
    for (int r = 0; r < n; ++r)
      m(r, c) = torque(index[r]);
  }
  return m;
}

TEST(UrdfNode, NamesLimitsAndEquationsComeFromTheUrdf)
{
  const auto js = waitFor<sensor_msgs::JointState>(kNs + "/joint_states");
  ASSERT_TRUE(js);
  EXPECT_EQ(js->name, kJoints);
  const auto eq = call<GetEquations>(kNs + "/get_equations");
  EXPECT_EQ(eq.response.system, "seven_joint_arm");
  EXPECT_EQ(eq.response.coordinates, kJoints);
  EXPECT_EQ(eq.response.bodies, 7);
  EXPECT_EQ(eq.response.degrees_of_freedom, 7);
  ASSERT_EQ(eq.response.equations.size(), 7u);
  EXPECT_NE(eq.response.equations[0].find("joint 'joint_1'"), std::string::npos) << eq.response.equations[0];
}

TEST(UrdfNode, LinearizationsInputBlockIsTheInverseOfKdlsMassMatrix)
{
  const std::string xml = urdfText();
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(xml, tree));
  std::vector<int> index(kJoints.size(), -1);
  for (const auto& [name, element] : tree.getSegments())
    for (std::size_t k = 0; k < kJoints.size(); ++k)
      if (GetTreeElementSegment(element).getJoint().getName() == kJoints[k])
        index[k] = static_cast<int>(GetTreeElementQNr(element));
  for (int i : index)
    ASSERT_GE(i, 0);
  const int n = static_cast<int>(kJoints.size());
  std::mt19937_64 rng(36);
  std::uniform_real_distribution<double> rate(-1.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 5; ++k)
  {
    Linearize srv;
    const Eigen::VectorXd q = randomPosition(rng, 0.1);
    for (int j = 0; j < n; ++j)
    {
      srv.request.position.push_back(q[j]);
      srv.request.velocity.push_back(rate(rng));
    }
    srv = call(kNs + "/linearize", srv);
    ASSERT_TRUE(srv.response.success) << srv.response.message;
    ASSERT_EQ(srv.response.b.size(), static_cast<std::size_t>(2 * n * n));  // no force inputs: n generalised forces
    const Eigen::MatrixXd b = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        srv.response.b.data(), 2 * n, n);
    const Eigen::MatrixXd inverse = kdlMassMatrix(tree, index, vec(srv.request.position)).inverse();
    EXPECT_EQ(b.topRows(n).norm(), 0.0);
    const double error = (b.bottomRows(n) - inverse).norm() / inverse.norm();
    worst = std::max(worst, error);
    EXPECT_LE(error, 1e-9) << "at q = " << vec(srv.request.position).transpose();
  }
  ::testing::Test::RecordProperty("worst_relative_error", text(worst));
}

// Gravity and a joint's damping reconfigured live (dynamic_reconfigure's set_parameters): at a state set while
// paused, get_equations' Q and h follow them (h at rest is the weight's torques, zero without gravity; Q_2 = -b q_2'),
// and reconfiguring back restores them.
TEST(UrdfNode, GravityAndDampingReconfigureLive)
{
  const auto reconfigure = [](const std::string& name, double value)
  {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
    EXPECT_TRUE(ros::service::waitForService(kNode + "/set_parameters", ros::Duration(10.0)));
    EXPECT_TRUE(ros::service::call(kNode + "/set_parameters", srv)) << name;
  };
  setPaused(kNs, true);
  // 0.2 to 0.8 rad, each inside its joint's limits.
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(7, 0.2, 0.8);
  const auto ranges = coordinateRanges(0.1);
  for (int j = 0; j < 7; ++j)
    q[j] = std::clamp(q[j], ranges[j].first, ranges[j].second);
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd moving = rest;
  moving[1] = 1.5;
  const auto equationsAt = [&](const Eigen::VectorXd& qd)
  {
    setState(q, qd);
    return call<GetEquations>(kNs + "/get_equations");
  };
  const GetEquations weighed = equationsAt(rest);
  ASSERT_EQ(weighed.response.bias.size(), 7u);
  EXPECT_GT(vec(weighed.response.bias).norm(), 1.0);  // the arm's weight at q
  reconfigure("gravity", 0.0);
  reconfigure("joint_2_damping", 3.0);
  EXPECT_LE(vec(equationsAt(rest).response.bias).norm(), 1e-12);
  EXPECT_NEAR(equationsAt(moving).response.generalized_force[1], -3.0 * 1.5, 1e-12);
  reconfigure("gravity", 9.81);
  reconfigure("joint_2_damping", 0.5);
  EXPECT_LE((vec(equationsAt(rest).response.bias) - vec(weighed.response.bias)).norm(), 1e-12);
  EXPECT_NEAR(equationsAt(moving).response.generalized_force[1], -0.5 * 1.5, 1e-12);
  call<std_srvs::Empty>(kNs + "/reset");
  setPaused(kNs, false);
}

TEST(UrdfNode, EffortsByNameMoveItAsTheOfflineSimulationBitForBit)
{
  const auto model = modelOfUrdfNode();
  const NodeSettings settings = settingsOfNode(*model, kNode);
  ASSERT_TRUE(settings.publish_clock);
  const double dt = 1.0 / settings.publish_rate;
  const int n = model->coordinateCount();

  ros::NodeHandle nh;
  StepRecorder recorder(kNs, dt);
  const auto effort = nh.advertise<sensor_msgs::JointState>(kNs + "/effort", 10);
  const auto generalized = nh.advertise<std_msgs::Float64MultiArray>(kNs + "/generalized_force", 10);
  while (effort.getNumSubscribers() == 0 || generalized.getNumSubscribers() == 0 || !recorder.connected())
    ros::Duration(0.05).sleep();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  const auto sendEfforts = [&](const std::vector<std::string>& names, const std::vector<double>& efforts)
  {
    sensor_msgs::JointState m;
    m.name = names;
    m.effort = efforts;
    effort.publish(m);
  };
  // get_equations evaluates Q at the node's state and held input: Q = tau - b q', q' the paused step's.
  const auto holds = [&](const Eigen::VectorXd& tau)
  {
    return untilGeneralizedForce(kNs, deadline,
                                 [&](const std::vector<double>& q)
                                 {
                                   const StepSample last = recorder.last();
                                   Eigen::VectorXd expected = tau;
                                   for (int j = 0; j < n && last.qd.size() == n; ++j)
                                     expected[j] -= dampingOf(*model, j) * last.qd[j];
                                   return q.size() == static_cast<std::size_t>(n) && (vec(q) - expected).norm() < 1e-9;
                                 });
  };

  recordFromReset(kNs, recorder);
  // Phase 1: two joints by name. Phase 2: one more by name (the others keep theirs), after two refused messages;
  // then all of them in joint order on generalized_force.
  Eigen::VectorXd first = Eigen::VectorXd::Zero(n);
  first[0] = 5.0;
  first[3] = -8.0;
  sendEfforts({"joint_1", "joint_4"}, {5.0, -8.0});
  ASSERT_TRUE(holds(first));
  setPaused(kNs, false);
  ASSERT_TRUE(recorder.waitUntil(0.8, deadline));
  setPaused(kNs, true);
  ros::WallDuration(0.1).sleep();
  const long second_step = recorder.latest();
  sendEfforts({"joint_1", "elbow"}, {1.0, 1.0});                         // refused: no joint 'elbow'
  sendEfforts({"joint_2"}, {std::numeric_limits<double>::quiet_NaN()});  // refused: not finite
  ros::WallDuration(0.2).sleep();
  sendEfforts({"joint_6"}, {2.0});
  Eigen::VectorXd second = first;  // the refused messages left joint_1 at 5 and joint_2 at 0
  second[5] = 2.0;
  ASSERT_TRUE(holds(second));
  setPaused(kNs, false);
  ASSERT_TRUE(recorder.waitUntil(1.6, deadline)) << "the node did not reach t = 1.6 s";
  setPaused(kNs, true);
  ros::WallDuration(0.1).sleep();
  const long third_step = recorder.latest();
  const Eigen::VectorXd third = Eigen::VectorXd::LinSpaced(n, -3.0, 3.0);
  std_msgs::Float64MultiArray m;
  m.data.assign(third.data(), third.data() + n);
  generalized.publish(m);
  ASSERT_TRUE(holds(third));
  setPaused(kNs, false);
  ASSERT_TRUE(recorder.waitUntil(2.2, deadline)) << "the node did not reach t = 2.2 s";
  setPaused(kNs, true);
  ros::WallDuration(0.2).sleep();

  const OfflineComparison c =
      compareWithOffline(recorder.samples(), model, settings,
                         [&](long k) {
                           return Input{Eigen::VectorXd(), k < second_step ? first : k < third_step ? second : third};
                         });
  EXPECT_GE(c.compared, 30) << "too few samples received to compare";
  EXPECT_EQ(c.worst, 0.0) << c.compared << " of " << recorder.latest() + 1 << " samples, efforts switched at steps "
                          << second_step << " and " << third_step << ", first deviation at step " << c.first_deviation;
  EXPECT_GT((recorder.last().q - settings.initial.position).norm(), 1e-3);  // it moved
}

// robot_state_publisher (with the same URDF, from the node's joint_states) and the node's own tf (prefixed
// 'reference') give every link the same pose in the root link's frame at random states, to 1e-9; both equal the
// model's frames (whose root link is at the node's frame_id).
TEST(UrdfFrames, RobotStatePublisherGivesTheNodesFrames)
{
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  const auto model = modelOfUrdfNode();
  const SystemDescription& d = model->description();
  const auto parents = frameParents(d.name, d.frames, model->coordinateCount(), d.points(), false);
  const std::string root = d.frames.front().name, reference_root = "reference/" + root;
  for (const FrameInfo& f : d.frames)
  {
    ASSERT_TRUE(buffer.canTransform(root, f.name, ros::Time(0), ros::Duration(20.0))) << f.name;
    ASSERT_TRUE(buffer.canTransform(reference_root, "reference/" + f.name, ros::Time(0), ros::Duration(20.0)))
        << f.name;
  }
  // joint_states: the coordinates, then the mimic joints at multiplier q + offset.
  const auto first = waitFor<sensor_msgs::JointState>(kNs + "/joint_states");
  ASSERT_TRUE(first);
  const std::size_t n = d.coordinates.size();
  ASSERT_EQ(first->name.size(), n + d.following_joints.size());
  for (std::size_t k = 0; k < d.following_joints.size(); ++k)
  {
    const SystemDescription::FollowingJoint& f = d.following_joints[k];
    EXPECT_EQ(first->name[n + k], f.name);
    EXPECT_EQ(first->position[n + k],
              f.multiplier * first->position[static_cast<std::size_t>(f.coordinate)] + f.offset);
  }
  setPaused(kNs, true);
  std::mt19937_64 rng(7);
  double worst = 0.0;
  for (int k = 0; k < 5; ++k)
  {
    const Eigen::VectorXd q = randomPosition(rng, 0.0);
    ASSERT_EQ(q.size(), model->coordinateCount());
    setState(q, Eigen::VectorXd::Zero(q.size()));
    sensor_msgs::JointStateConstPtr js;
    const auto holds = [&] { return js && (vec(js->position).head(q.size()) - q).norm() == 0.0; };
    for (int i = 0; i < 200 && !holds(); ++i)
      js = waitFor<sensor_msgs::JointState>(kNs + "/joint_states");
    ASSERT_TRUE(holds()) << "the node never published q = " << q.transpose();
    const auto expected = rootTransforms(d.frames, parents, q);
    for (std::size_t i = 0; i < d.frames.size(); ++i)
    {
      const std::string frame = d.frames[i].name, reference = "reference/" + frame;
      const ros::Time t = d.frames[i].joint == FrameInfo::kFixed ? ros::Time(0) : js->header.stamp;
      ASSERT_TRUE(buffer.canTransform(root, frame, t, ros::Duration(5.0))) << frame;
      ASSERT_TRUE(buffer.canTransform(reference_root, reference, t, ros::Duration(5.0))) << reference;
      const Eigen::Isometry3d a = toEigen(buffer.lookupTransform(root, frame, t).transform);
      const Eigen::Isometry3d b = toEigen(buffer.lookupTransform(reference_root, reference, t).transform);
      const double error =
          std::max({(a.translation() - b.translation()).norm(), (a.linear() - b.linear()).norm(),
                    (a.translation() - expected[i].translation()).norm(), (a.linear() - expected[i].linear()).norm()});
      worst = std::max(worst, error);
      EXPECT_LE(error, 1e-9) << frame << " at q = " << q.transpose();
    }
  }
  ::testing::Test::RecordProperty("worst_frame_error", text(worst));
  setPaused(kNs, false);
}

}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "urdf_node_test");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  if (ros::param::get("~ns", kNs))
    kNode = kNs + "/simulator";
  return RUN_ALL_TESTS();
}
