// A running simulator as other nodes see it: its status on /diagnostics and its live reconfiguration through the
// dynamic_reconfigure protocol. The cart pendulum publishes /clock at real time; the double pendulum's file runs
// beside it (reconfigured through the file route).
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Float64.h>

#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/SetState.h"
#include "lagrangian_sim/integrators/simulation.h"
#include "ros/ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
const std::string kNs = "/cart_pendulum";
const std::string kNode = "/cart_pendulum/simulator";

// The output of a shell command and its exit status.
std::pair<std::string, int> run(const std::string& command)
{
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe)
    return {"popen failed", -1};
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe))
    out += buffer;
  const int status = pclose(pipe);
  return {out, WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

dynamic_reconfigure::Reconfigure setDouble(const std::string& name, double value)
{
  dynamic_reconfigure::Reconfigure srv;
  dynamic_reconfigure::DoubleParameter p;
  p.name = name;
  p.value = value;
  srv.request.config.doubles.push_back(p);
  return srv;
}

double doubleIn(const dynamic_reconfigure::Config& c, const std::string& name)
{
  for (const auto& p : c.doubles)
    if (p.name == name)
      return p.value;
  ADD_FAILURE() << name << " is not in the configuration";
  return NAN;
}

// The simulator's status in the last /diagnostics message that carried it.
class DiagnosticsRecorder
{
public:
  DiagnosticsRecorder()
  {
    sub_ = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
        "/diagnostics", 100,
        [this](const diagnostic_msgs::DiagnosticArrayConstPtr& m)
        {
          for (const auto& s : m->status)
            if (s.name == kNode.substr(1) + ": simulator")  // diagnostic_updater's name: the node's, without '/'

            {
              std::lock_guard<std::mutex> lock(mutex_);
              statuses_.push_back({ros::WallTime::now(), s});
            }
        });
  }
  /// The first status at or after `since` (wall) with level `level`, waiting up to `timeout`; its arrival time.
  std::pair<ros::WallTime, diagnostic_msgs::DiagnosticStatus> first(int level, ros::WallTime since, double timeout)
  {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < end)
    {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& [t, s] : statuses_)
          if (t >= since && s.level == level)
            return {t, s};
      }
      ros::WallDuration(0.005).sleep();
    }
    ADD_FAILURE() << "no status of level " << level << " within " << timeout << " s";
    return {};
  }

  // The subscriptions end before the data their callbacks use is destroyed (members go in reverse order, the
  // subscribers last): shutdown() waits for a callback in flight in a spinner thread.
  ~DiagnosticsRecorder() { sub_.shutdown(); }

private:
  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::vector<std::pair<ros::WallTime, diagnostic_msgs::DiagnosticStatus>> statuses_;
};

std::string valueOf(const diagnostic_msgs::DiagnosticStatus& s, const std::string& key)
{
  for (const auto& kv : s.values)
    if (kv.key == key)
      return kv.value;
  ADD_FAILURE() << "no value '" << key << "' in the status";
  return {};
}

// dynparam set of the bob's mass while paused at a known state: the motion from that boundary on is, to the last
// bit, a Simulation started there with the new mass (the same integrator and tolerances). A refused change in the
// middle (a negative mass, through the same protocol) changes nothing: the samples go on matching.
TEST(LiveNode, DynparamSetOfAMassActsFromTheNextBoundaryAsARestartedSimulation)
{
  JointStateRecorder recorder(kNs);
  ASSERT_TRUE(freshJointState(kNs));
  setPaused(kNs, true);
  SetState set;
  set.request.position = {0.05, 2.9};
  set.request.velocity = {-0.2, 0.7};
  set = call(kNs + "/set_state", set);
  ASSERT_TRUE(set.response.success) << set.response.message;
  const auto clock = waitFor<rosgraph_msgs::Clock>("/clock");
  ASSERT_TRUE(clock);

  const auto [out, status] = run("rosrun dynamic_reconfigure dynparam set " + kNode + " bob_mass 0.2");
  ASSERT_EQ(status, 0) << out;
  double mass = 0.0;
  EXPECT_TRUE(ros::param::get(kNode + "/bob_mass", mass));
  EXPECT_EQ(mass, 0.2) << "the new value is on the parameter server, as dynamic_reconfigure's Server puts it";

  // The offline reference, from the node's parameters as they now are.
  ParameterReader params{ros::NodeHandle(kNode)};
  const Formulations models = makeFormulations("cart_pendulum", params);
  const NodeSettings settings = readNodeSettings(params, *models.minimal);
  const double dt = 1.0 / settings.publish_rate;
  const long k = std::lround(clock->clock.toSec() / dt);
  const State at{vec(set.request.position), vec(set.request.velocity)};
  Simulation reference(models, settings.formulation, settings.integrator, at, static_cast<double>(k) * dt);

  const size_t mark = recorder.size();
  setPaused(kNs, false);
  for (long j = 1; j <= 150; ++j)
  {
    if (j == 50)
    {
      auto refused = setDouble("bob_mass", -1.0);
      EXPECT_FALSE(ros::service::call(kNode + "/set_parameters", refused)) << "a negative mass was accepted";
      const auto [why, code] = run("rosrun dynamic_reconfigure dynparam set " + kNode + " length 0");
      EXPECT_NE(code, 0) << why;
      double still = 0.0;
      EXPECT_TRUE(ros::param::get(kNode + "/bob_mass", still));
      EXPECT_EQ(still, 0.2) << "a refused value is not left on the parameter server";
    }
    reference.advanceTo(static_cast<double>(k + j) * dt);
    const ros::Time t(reference.time());
    const auto sample = recorder.nextSince(mark, [&](const sensor_msgs::JointState& m) { return m.header.stamp == t; });
    ASSERT_TRUE(sample) << "no sample at t = " << reference.time();
    const State s = reference.state();
    for (int i = 0; i < 2; ++i)
    {
      ASSERT_EQ(sample->position[static_cast<size_t>(i)], s.position[i]) << "t = " << reference.time();
      ASSERT_EQ(sample->velocity[static_cast<size_t>(i)], s.velocity[i]) << "t = " << reference.time();
    }
  }

  // What the change did to E is on the energy topic: the jump at the boundary, T and U with the new mass minus the
  // old, at the state set.
  const auto energy = waitFor<Energy>(kNs + "/energy");
  ASSERT_TRUE(energy);
  TextParameters old_mass(std::map<std::string, std::string>{{"bob_mass", "0.1"}});
  const auto before = makeModel("cart_pendulum", old_mass)->dynamics(at, 0.0, models.minimal->zeroInput());
  const auto after = models.minimal->dynamics(at, 0.0, models.minimal->zeroInput());
  EXPECT_NEAR(energy->reconfiguration_work,
              (after.kinetic_energy + after.potential_energy) - (before.kinetic_energy + before.potential_energy),
              1e-12);

  // The published configuration says the same.
  dynamic_reconfigure::Reconfigure none;
  ASSERT_TRUE(ros::service::call(kNode + "/set_parameters", none));
  EXPECT_EQ(doubleIn(none.response.config, "bob_mass"), 0.2);
  EXPECT_EQ(doubleIn(none.response.config, "length"), 0.5);
}

// The description a client reads: every physical parameter with its unit, and the run-time settings.
TEST(LiveNode, DescriptionsNameEveryParameterWithItsUnit)
{
  const auto d = waitFor<dynamic_reconfigure::ConfigDescription>(kNode + "/parameter_descriptions");
  ASSERT_TRUE(d);
  ASSERT_EQ(d->groups.size(), 1u);
  std::map<std::string, std::string> description;
  for (const auto& p : d->groups[0].parameters)
    description[p.name] = p.type + ": " + p.description;
  for (const char* name : {"cart_mass", "bob_mass", "length", "gravity", "real_time_factor", "rel_tol", "abs_tol",
                           "integrator", "input_timeout", "lockstep_timeout", "marker_rate", "trail_length"})
    EXPECT_TRUE(description.count(name)) << name;
  EXPECT_EQ(description["bob_mass"], "double: mass of the bob (m_p, kg, > 0)");
  EXPECT_EQ(description.count("publish_rate"), 0u) << "the output rate is fixed at start";
  const auto [out, status] = run("rosrun dynamic_reconfigure dynparam get " + kNode);
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("'bob_mass': 0.2"), std::string::npos) << out;
}

// A failed integration (a force of 1e30 N) shows as ERROR on /diagnostics within 1 s, with the reason; a reset
// brings back OK. The OK status carries the values a user checks.
TEST(LiveNode, AFailureShowsAsErrorOnDiagnosticsWithinOneSecond)
{
  DiagnosticsRecorder diagnostics;
  const auto [t_ok, ok] = diagnostics.first(diagnostic_msgs::DiagnosticStatus::OK, ros::WallTime::now(), 5.0);
  EXPECT_EQ(ok.message, "running");
  EXPECT_EQ(valueOf(ok, "integrator"), "cvode_adams");
  EXPECT_EQ(valueOf(ok, "system"), "cart_pendulum");
  EXPECT_NEAR(std::stod(valueOf(ok, "real-time factor achieved")), 1.0, 0.1);

  ros::NodeHandle nh;
  ros::Publisher force = nh.advertise<std_msgs::Float64>(kNs + "/force", 1, true);
  const ros::WallTime sent = ros::WallTime::now();
  std_msgs::Float64 f;
  f.data = 1e30;
  force.publish(f);
  const auto [t_error, error] = diagnostics.first(diagnostic_msgs::DiagnosticStatus::ERROR, sent, 2.0);
  EXPECT_LT((t_error - sent).toSec(), 1.0);
  EXPECT_NE(error.message.find("failed"), std::string::npos) << error.message;
  f.data = 0.0;
  force.publish(f);
  ros::WallDuration(0.2).sleep();
  call<std_srvs::Empty>(kNs + "/reset");
  const auto [t_back, back] = diagnostics.first(diagnostic_msgs::DiagnosticStatus::OK, ros::WallTime::now(), 3.0);
  EXPECT_EQ(back.message, "running");
}

// The file route: the double pendulum's m2 changed live (the file's parameters are recompiled, in milliseconds);
// the published configuration and the energy ledger follow.
TEST(LiveNode, ASystemFileParameterIsReconfiguredThroughTheFile)
{
  const std::string node = "/double_pendulum/simulator";
  auto srv = setDouble("m2", 2.5);
  ASSERT_TRUE(ros::service::waitForService(node + "/set_parameters", ros::Duration(10.0)));
  ASSERT_TRUE(ros::service::call(node + "/set_parameters", srv));
  EXPECT_EQ(doubleIn(srv.response.config, "m2"), 2.5);
  const auto energy = waitFor<Energy>("/double_pendulum/energy");
  ASSERT_TRUE(energy);
  EXPECT_NE(energy->reconfiguration_work, 0.0);
  auto bad = setDouble("m2", -2.0);
  EXPECT_FALSE(ros::service::call(node + "/set_parameters", bad)) << "a negative mass was accepted";
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "live_node_test", 2);
}
