// The interactive markers' pull, through rviz's protocol: feedback messages as rviz publishes them (a drag from mouse
// down through pose updates to mouse up, menu selections) sent to a node on its own /clock.
// - The drag, started and ended while the node is paused, moves the system exactly as the offline Simulation under
//   the same pull (model/point_pull.h evaluated at each output boundary), and the energy ledger E - E(0) = W holds at
//   every sample; while paused the drag moves the marker and nothing else.
// - Hostile feedback (an unknown marker, a non-finite pose, a pose 1e300 m away, another frame, a menu entry the menu
//   does not have) is refused with a warning naming why, and the node goes on unharmed.
// - The menu pauses, resumes, resets, and holds the system at rest with the point at the marker, or refuses to where
//   the point cannot go.
// The test node's private parameters: ~ns (the node's namespace), ~system (a built-in system's name; empty: the
// node's ~system_file, or else the URDF in <ns>/robot_description), ~marker (the particle or body to pull), ~drag
// (the marker's move, m, world x y z).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include <rosgraph_msgs/Log.h>
#include <visualization_msgs/InteractiveMarkerFeedback.h>
#include <visualization_msgs/InteractiveMarkerUpdate.h>
#include <visualization_msgs/Marker.h>

#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/GetEnergy.h"
#include "lagrangian_sim/model/point_pull.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/symbolic/urdf_system_file.h"
#include "lagrangian_sim/urdf/urdf_robot.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;
using visualization_msgs::InteractiveMarkerFeedback;

namespace
{
std::string testParam(const std::string& name)
{
  std::string value;
  ros::NodeHandle("~").getParam(name, value);
  return value;
}

/// Everything a test needs of the node under test, rebuilt as the node builds it.
struct NodeUnderTest
{
  std::string ns, node;
  Formulations models;
  NodeSettings settings;
  double dt = 0.0;
  int point = -1;  // the pulled marker's
  std::string marker;
  Eigen::Vector3d drag = Eigen::Vector3d::Zero();

  NodeUnderTest()
  {
    ns = testParam("ns");
    node = ns + "/simulator";
    ParameterReader params{ros::NodeHandle(node)};
    const std::string system = testParam("system");
    std::string system_file;
    if (!system.empty())
      models = makeFormulations(system, params);
    else if (ros::param::get(node + "/system_file", system_file))
    {
      SystemFile file = readSystemFile(system_file);
      readParameterValues(file, params);
      models = compileSystemFormulations(file);
    }
    else
    {
      std::string xml;
      EXPECT_TRUE(ros::param::get(ns + "/robot_description", xml));
      SystemFile file = urdfSystemFile(readUrdf(xml, "robot_description"), "robot_description");
      readParameterValues(file, params);
      models = compileSystemFormulations(file);
    }
    settings = readNodeSettings(params, *models.minimal);
    dt = 1.0 / settings.publish_rate;
    marker = testParam("marker");
    const SystemDescription& d = models.minimal->description();
    std::vector<std::string> names;
    for (const ParticleInfo& p : d.particles)
      names.push_back(p.name);
    for (const BodyInfo& b : d.bodies)
      names.push_back(b.name);
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == marker)
        point = static_cast<int>(i);
    std::vector<double> offset;
    ros::NodeHandle("~").getParam("drag", offset);
    if (offset.size() == 3)
      drag = Eigen::Vector3d(offset[0], offset[1], offset[2]);
  }
  Eigen::Vector3d pointAt(const Eigen::VectorXd& q) const
  {
    return models.minimal->pointsInWorld(q, 0.0)[static_cast<std::size_t>(point)];
  }
};

/// Feedback as rviz sends it, and what the node says back: its warnings on /rosout, its markers' poses on
/// pull/update, its pull's arrow on pull_force.
class Rviz
{
public:
  explicit Rviz(const NodeUnderTest& n) : n_(n)
  {
    feedback_ = nh_.advertise<InteractiveMarkerFeedback>(n.ns + "/pull/feedback", 100);
    log_ = nh_.subscribe<rosgraph_msgs::Log>("/rosout", 1000,
                                             [this](const rosgraph_msgs::LogConstPtr& m)
                                             {
                                               if (m->name != n_.node)
                                                 return;
                                               std::lock_guard<std::mutex> lock(mutex_);
                                               warnings_.push_back(m->msg);
                                             });
    update_ = nh_.subscribe<visualization_msgs::InteractiveMarkerUpdate>(
        n.ns + "/pull/update", 1000,
        [this](const visualization_msgs::InteractiveMarkerUpdateConstPtr& m)
        {
          std::lock_guard<std::mutex> lock(mutex_);
          for (const auto& p : m->poses)
            if (p.name == n_.marker)
              poses_.emplace_back(p.pose.position.x, p.pose.position.y, p.pose.position.z);
        });
    arrow_ = nh_.subscribe<visualization_msgs::Marker>(n.ns + "/pull_force", 1000,
                                                       [this](const visualization_msgs::MarkerConstPtr& m)
                                                       {
                                                         std::lock_guard<std::mutex> lock(mutex_);
                                                         arrows_.push_back(*m);
                                                       });
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while ((feedback_.getNumSubscribers() == 0 || update_.getNumPublishers() == 0 || arrow_.getNumPublishers() == 0 ||
            log_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline)
      ros::WallDuration(0.05).sleep();
  }
  ~Rviz()
  {
    log_.shutdown();
    update_.shutdown();
    arrow_.shutdown();
  }

  void send(uint8_t type, const Eigen::Vector3d& at, const std::string& marker, uint32_t menu_entry = 0,
            const std::string& frame = "world")
  {
    InteractiveMarkerFeedback f;
    f.header.frame_id = frame;
    f.client_id = "/rviz/InteractiveMarkers";
    f.marker_name = marker;
    f.control_name = "pull";
    f.event_type = type;
    f.pose.position.x = at.x();
    f.pose.position.y = at.y();
    f.pose.position.z = at.z();
    f.pose.orientation.w = 1.0;
    f.menu_entry_id = menu_entry;
    f.mouse_point_valid = type != InteractiveMarkerFeedback::MENU_SELECT;
    feedback_.publish(f);
  }
  /// rviz's drag of n's marker from `from` to `to`: mouse down, five pose updates along the way.
  void drag(const Eigen::Vector3d& from, const Eigen::Vector3d& to)
  {
    send(InteractiveMarkerFeedback::MOUSE_DOWN, from, n_.marker);
    for (int i = 1; i <= 5; ++i)
      send(InteractiveMarkerFeedback::POSE_UPDATE, from + (to - from) * (i / 5.0), n_.marker);
  }

  /// Whether a log line of the node's containing `text` arrives (or has arrived since the last call that found one)
  /// within `timeout` wall s.
  bool logged(const std::string& text, double timeout = 5.0)
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < deadline)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (; seen_warnings_ < warnings_.size(); ++seen_warnings_)
          if (warnings_[seen_warnings_].find(text) != std::string::npos)
          {
            ++seen_warnings_;
            return true;
          }
      }
      ros::WallDuration(0.01).sleep();
    }
    return false;
  }
  /// The node's log lines so far, one a line (for failure messages).
  std::string lines()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string out;
    for (const std::string& w : warnings_)
      out += "\n  " + w;
    return out;
  }
  /// Whether the marker is shown at `at` (1e-12 m) within `timeout` wall s.
  bool shownAt(const Eigen::Vector3d& at, double timeout = 5.0)
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < deadline)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const Eigen::Vector3d& p : poses_)
          if ((p - at).norm() < 1e-12)
            return true;
      }
      ros::WallDuration(0.01).sleep();
    }
    return false;
  }
  /// The first arrow from index `since` on with `action` (ADD or DELETE), or nullopt after `timeout` wall s.
  std::optional<visualization_msgs::Marker> arrow(std::size_t since, int action, double timeout = 5.0)
  {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < deadline)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (std::size_t i = since; i < arrows_.size(); ++i)
          if (arrows_[i].action == action)
            return arrows_[i];
      }
      ros::WallDuration(0.01).sleep();
    }
    return std::nullopt;
  }
  std::size_t arrows()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return arrows_.size();
  }

private:
  const NodeUnderTest& n_;
  ros::NodeHandle nh_;
  ros::Publisher feedback_;
  ros::Subscriber log_, update_, arrow_;
  std::mutex mutex_;
  std::vector<std::string> warnings_;  // the node's /rosout lines
  std::size_t seen_warnings_ = 0;
  std::vector<Eigen::Vector3d> poses_;
  std::vector<visualization_msgs::Marker> arrows_;
};

std::string text(double v)
{
  std::ostringstream out;
  out << v;
  return out.str();
}

Eigen::Vector3d toEigen(const geometry_msgs::Point& p)
{
  return Eigen::Vector3d(p.x, p.y, p.z);
}

/// The energy samples by output step, T + U and the input work.
class EnergyRecorder
{
public:
  EnergyRecorder(const std::string& ns, double dt) : dt_(dt)
  {
    sub_ = nh_.subscribe<Energy>(ns + "/energy", 100000,
                                 [this](const EnergyConstPtr& m)
                                 {
                                   std::lock_guard<std::mutex> lock(mutex_);
                                   samples_[std::lround(m->header.stamp.toSec() / dt_)] = *m;
                                 });
  }
  ~EnergyRecorder() { sub_.shutdown(); }
  std::map<long, Energy> samples()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return samples_;
  }

private:
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  double dt_;
  std::mutex mutex_;
  std::map<long, Energy> samples_;
};
}  // namespace

TEST(Pull, ADragMovesTheSystemAsTheOfflineRunUnderTheSamePull)
{
  const NodeUnderTest n;
  ASSERT_GE(n.point, 0) << "no particle or body called '" << n.marker << "'";
  ASSERT_TRUE(n.settings.publish_clock);
  ASSERT_TRUE(n.settings.interactive_markers);
  Rviz rviz(n);
  StepRecorder recorder(n.ns, n.dt);
  EnergyRecorder energy(n.ns, n.dt);
  recordFromReset(n.ns, recorder);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);

  // Paused: the drag moves the marker, and the pull is held, but nothing moves.
  const Eigen::Vector3d start = n.pointAt(n.settings.initial.position), target = start + n.drag;
  const auto energyNow = [&] { return call<GetEnergy>(n.ns + "/get_energy").response.energy; };
  const Energy before = energyNow();
  const std::size_t arrows_before = rviz.arrows();
  rviz.drag(start, target);
  const auto added = rviz.arrow(arrows_before, visualization_msgs::Marker::ADD);
  ASSERT_TRUE(added) << "no pull arrow after the drag";
  // At rest the pull is k (target - r), uncapped here: the arrow runs from the point to the marker.
  ASSERT_EQ(added->points.size(), 2u);
  EXPECT_LT((toEigen(added->points[0]) - start).norm(), 1e-12);
  EXPECT_LT((toEigen(added->points[1]) - target).norm(), 1e-12);
  EXPECT_TRUE(rviz.shownAt(target)) << "the server did not move the marker to the drag's end";
  ros::WallDuration(0.3).sleep();
  const Energy paused = energyNow();
  EXPECT_EQ(paused.header.stamp, before.header.stamp) << "a drag on a paused node moved time on";
  EXPECT_EQ(paused.kinetic, before.kinetic) << "a drag on a paused node moved the system";
  EXPECT_EQ(paused.potential, before.potential) << "a drag on a paused node moved the system";
  EXPECT_EQ(paused.input_work, 0.0);
  EXPECT_EQ(recorder.latest(), -1) << "a paused node published a sample";

  // Pulled from step 0 to t >= 1 s, released while paused, free to t >= 2 s.
  setPaused(n.ns, false);
  ASSERT_TRUE(recorder.waitUntil(1.0, deadline));
  setPaused(n.ns, true);
  ros::WallDuration(0.1).sleep();
  const long release_step = recorder.latest();
  const std::size_t arrows_held = rviz.arrows();
  rviz.send(InteractiveMarkerFeedback::MOUSE_UP, target, n.marker);
  ASSERT_TRUE(rviz.arrow(arrows_held, visualization_msgs::Marker::DELETE)) << "the pull's arrow stayed";
  setPaused(n.ns, false);
  ASSERT_TRUE(recorder.waitUntil(2.0, deadline)) << "the node did not reach t = 2 s";
  setPaused(n.ns, true);
  ros::WallDuration(0.2).sleep();

  // Offline: the same models, formulation, integrator and initial state; the pull at each boundary before the
  // release, evaluated where the system then is.
  PointPull pull;
  pull.point = n.point;
  pull.target = target;
  pull.stiffness = n.settings.pull_stiffness;
  pull.damping = n.settings.pull_damping;
  pull.max_force = n.settings.pull_max_force;
  Simulation offline(n.models, n.settings.formulation, n.settings.integrator, n.settings.initial);
  Simulation unpulled(n.models, n.settings.formulation, n.settings.integrator, n.settings.initial);
  const auto samples = recorder.samples();
  double worst = 0.0, pulled_off = 0.0;
  long compared = 0;
  for (long k = 0; k <= samples.rbegin()->first; ++k)
  {
    const Model& model = offline.integratedModel();
    Input input{Eigen::VectorXd::Zero(model.inputCount()), Eigen::VectorXd::Zero(model.coordinateCount())};
    if (k < release_step)
      input.generalized = pullForce(model, offline.integratedState(), offline.time(), pull).generalized;
    offline.setInput(input);
    if (const auto it = samples.find(k); it != samples.end())
    {
      worst = std::max({worst, (it->second.q - offline.state().position).lpNorm<Eigen::Infinity>(),
                        (it->second.qd - offline.state().velocity).lpNorm<Eigen::Infinity>()});
      pulled_off = std::max(pulled_off, (it->second.q - unpulled.state().position).lpNorm<Eigen::Infinity>());
      ++compared;
    }
    offline.advanceTo(static_cast<double>(k + 1) * n.dt);
    unpulled.advanceTo(static_cast<double>(k + 1) * n.dt);
  }
  EXPECT_GE(compared, 30) << "too few samples received to compare";
  EXPECT_EQ(worst, 0.0) << compared << " samples, released at step " << release_step;
  EXPECT_GT(pulled_off, 1e-3) << "the pull made no difference";
  RecordProperty("max_deviation", text(worst));
  RecordProperty("samples_compared", std::to_string(compared));

  // The ledger: E - E(0) = W at every sample, the pull's work included.
  const auto energies = energy.samples();
  const double e0 = before.total;
  double ledger = 0.0, work = 0.0;
  for (const auto& [k, e] : energies)
    if (k >= 0 && samples.count(k))
    {
      ledger = std::max(ledger, std::abs(e.total - e0 - e.input_work - e.reconfiguration_work + e.impact_losses));
      work = std::max(work, std::abs(e.input_work));
    }
  EXPECT_LT(ledger, 1e-8);
  EXPECT_GT(work, 1e-3) << "the pull did no work";
  RecordProperty("ledger_error_J", text(ledger));
  RecordProperty("input_work_J", text(work));
}

TEST(Pull, HostileFeedbackIsRefusedAndTheNodeGoesOn)
{
  const NodeUnderTest n;
  Rviz rviz(n);
  JointStateRecorder states(n.ns);
  setPaused(n.ns, false);
  const Eigen::Vector3d here = n.pointAt(n.settings.initial.position);
  const double inf = std::numeric_limits<double>::infinity();
  const std::size_t arrows_before = rviz.arrows();
  struct Hostile
  {
    std::string marker;
    Eigen::Vector3d at;
    std::string frame;
    uint32_t menu_entry;
    const char* reason;
  };
  const std::vector<Hostile> cases{
      {"no_such_body", here, "world", 0, "no marker is called 'no_such_body'"},
      {n.marker, Eigen::Vector3d(NAN, 0.0, 0.0), "world", 0, "its pose is not finite"},
      {n.marker, Eigen::Vector3d(inf, 0.0, 0.0), "world", 0, "its pose is not finite"},
      {n.marker, Eigen::Vector3d(1e300, 0.0, 0.0), "world", 0, "its pose is 1e+300 m from the origin"},
      {n.marker, here, "map", 0, "its pose is in frame 'map'"},
      {n.marker, here, "world", 9, "menu entry 9, which the menu does not have"},
  };
  for (const Hostile& h : cases)
  {
    const uint8_t type = h.menu_entry ? InteractiveMarkerFeedback::MENU_SELECT : InteractiveMarkerFeedback::MOUSE_DOWN;
    rviz.send(type, h.at, h.marker, h.menu_entry, h.frame);
    EXPECT_TRUE(rviz.logged(h.reason)) << "no warning '" << h.reason << "'";
    ros::WallDuration(1.1).sleep();  // the warning is throttled to one a second
  }
  // No pull started, and the node runs on.
  EXPECT_FALSE(rviz.arrow(arrows_before, visualization_msgs::Marker::ADD, 0.5)) << "a hostile message pulled";
  const auto before = states.next();
  ASSERT_TRUE(before);
  const auto after =
      states.next([&](const sensor_msgs::JointState& s) { return s.header.stamp > before->header.stamp; });
  ASSERT_TRUE(after) << "the node stopped";
  for (double q : after->position)
    EXPECT_TRUE(std::isfinite(q));
  setPaused(n.ns, true);
}

TEST(Pull, TheMenuPausesResumesResetsAndHoldsHere)
{
  const NodeUnderTest n;
  Rviz rviz(n);
  JointStateRecorder states(n.ns);
  setPaused(n.ns, false);
  ASSERT_TRUE(states.next());
  const Eigen::Vector3d here = n.pointAt(n.settings.initial.position);
  const auto menu = [&](uint32_t entry, const Eigen::Vector3d& at)
  { rviz.send(InteractiveMarkerFeedback::MENU_SELECT, at, n.marker, entry); };
  // Output steps over `seconds` of wall time (a paused node under /clock publishes no sample).
  const auto stepsIn = [&](double seconds)
  {
    const auto first = states.last();
    ros::WallDuration(seconds).sleep();
    return std::lround((states.last()->header.stamp - first->header.stamp).toSec() / n.dt);
  };
  menu(1, here);
  ASSERT_TRUE(rviz.logged("paused at t ="));
  ros::WallDuration(0.1).sleep();
  EXPECT_EQ(stepsIn(0.3), 0) << "'pause' did not pause";
  menu(2, here);
  ASSERT_TRUE(rviz.logged("resumed at t ="));
  EXPECT_GT(stepsIn(0.3), 5) << "'resume' did not resume";
  const std::size_t mark = states.size();
  menu(3, here);
  EXPECT_TRUE(states.nextSince(mark, [](const sensor_msgs::JointState& s) { return s.header.stamp.toSec() == 0.0; }))
      << "'reset' did not go back to t = 0";

  // Hold here, paused, the marker moved from where the point is: the configuration that puts the point there, at
  // rest. A paused node publishes no sample until it resumes; the first one after is one output step from that rest,
  // as the offline Simulation from it has it.
  menu(1, here);
  ASSERT_TRUE(rviz.logged("paused at t ="));
  ros::WallDuration(0.3).sleep();
  const auto last = states.last();
  const double t = last->header.stamp.toSec();
  const Eigen::Vector3d target = n.pointAt(vec(last->position)) + n.drag;
  const PointReach reach = reachPoint(*n.models.minimal, vec(last->position), t, n.point, target);
  ASSERT_LT(reach.miss, 1e-9) << "the test's target is out of " << n.marker << "'s reach";
  menu(4, target);
  ASSERT_TRUE(rviz.logged("'" + n.marker + "' held at the marker")) << rviz.lines();
  const std::size_t before_resume = states.size();
  menu(2, here);
  const auto after = states.nextSince(before_resume, [](const sensor_msgs::JointState&) { return true; });
  ASSERT_TRUE(after);
  ASSERT_NEAR(after->header.stamp.toSec(), t + n.dt, 1e-9);
  Simulation offline(n.models, n.settings.formulation, n.settings.integrator,
                     State{reach.position, Eigen::VectorXd::Zero(reach.position.size())}, t);
  offline.advanceTo(t + n.dt);
  EXPECT_LT((vec(after->position) - offline.state().position).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((vec(after->velocity) - offline.state().velocity).lpNorm<Eigen::Infinity>(), 1e-12);

  // Where the point cannot go, the menu refuses.
  menu(1, here);
  ASSERT_TRUE(rviz.logged("paused at t ="));
  menu(4, target + Eigen::Vector3d(0.0, 0.0, 100.0));
  EXPECT_TRUE(rviz.logged("'hold here' refused: '" + n.marker + "' cannot be put at the marker"));
}

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "pull_test", 2);
}
