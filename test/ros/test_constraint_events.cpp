// The generic node on the bouncing ball (system_files/bouncing_ball.yaml: m = 0.5 kg dropped from h0 = 1 m onto the
// one-sided floor y >= 0 with e = 0.5, sliding at 0.2 m/s) under /clock, from its reset state: every impact on
// constraint_events at the closed-form times t_1 = sqrt(2 h0 / g), t_(k+1) = t_k + 2 e^k v_1 / g (1e-9 s), with the
// impulse (1 + e) m e^(k-1) v_1 (1e-8 N s) and the energy (1 - e^2) m (e^(k-1) v_1)^2 / 2 (1e-9 J), the sequence ending
// in a "contact" at t_inf = sqrt(2 h0 / g) (1 + e) / (1 - e) (1e-9 s, the Zeno rule); constraint_forces apart before
// the first impact (f = y, no force) and in contact after the rest (f = 0, the floor pushing m g, 1e-9 N); and on
// `energy`, T + U + impact_losses = E(0) throughout (1e-9 J); and on `markers` each event's flash, a sphere at the
// ball where it met the floor (x = 0.2 m/s t_k, y = 0; 1e-9 m; the contact's at the impact that began it).
#include <gtest/gtest.h>

#include <cmath>
#include <mutex>
#include <vector>

#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <visualization_msgs/MarkerArray.h>

#include "lagrangian_sim/ConstraintEvent.h"
#include "lagrangian_sim/ConstraintForces.h"
#include "lagrangian_sim/Energy.h"
#include "ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
constexpr double kMass = 0.5, kG = 9.81, kHeight = 1.0, kE = 0.5, kSlide = 0.2;

// Every message of one topic from construction on, in arrival order.
template <class M>
class Recorder
{
public:
  explicit Recorder(const std::string& topic)
      : sub_(ros::NodeHandle().subscribe<M>(topic, 1000,
                                            [this](const boost::shared_ptr<const M>& m)
                                            {
                                              std::lock_guard<std::mutex> lock(mutex_);
                                              messages_.push_back(*m);
                                            }))
  {
  }
  std::vector<M> messages()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }
  void clear()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    messages_.clear();
  }

private:
  std::mutex mutex_;
  std::vector<M> messages_;
  ros::Subscriber sub_;
};
}  // namespace

TEST(ConstraintEvents, TheBallsImpactsArriveAtTheClosedFormTimes)
{
  Recorder<ConstraintEvent> events("/ball/constraint_events");
  Recorder<Energy> energy("/ball/energy");
  Recorder<ConstraintForces> forces("/ball/constraint_forces");
  Recorder<visualization_msgs::MarkerArray> markers("/ball/markers");
  setPaused("/ball", true);
  call<std_srvs::Empty>("/ball/reset");
  ros::WallDuration(0.5).sleep();  // the subscriptions connected, what was in flight delivered
  events.clear();
  energy.clear();
  forces.clear();
  markers.clear();
  setPaused("/ball", false);
  const double t_inf = std::sqrt(2.0 * kHeight / kG) * (1.0 + kE) / (1.0 - kE);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::WallTime::now() < deadline &&
         (energy.messages().empty() || energy.messages().back().header.stamp.toSec() < t_inf + 0.2))
    ros::WallDuration(0.05).sleep();
  setPaused("/ball", true);

  const std::vector<ConstraintEvent> seen = events.messages();
  ASSERT_GE(seen.size(), 2u);
  const double v1 = std::sqrt(2.0 * kG * kHeight);
  double t = std::sqrt(2.0 * kHeight / kG), v = v1;
  for (std::size_t k = 0; k + 1 < seen.size(); ++k)
  {
    SCOPED_TRACE(k);
    EXPECT_EQ(seen[k].constraint, "floor");
    EXPECT_EQ(seen[k].kind, "impact");
    EXPECT_NEAR(seen[k].header.stamp.toSec(), t, 1e-9);
    EXPECT_NEAR(seen[k].impulse, (1.0 + kE) * kMass * v, 1e-8);
    EXPECT_NEAR(seen[k].energy_lost, (1.0 - kE * kE) * 0.5 * kMass * v * v, 1e-9);
    t += 2.0 * kE * v / kG;
    v *= kE;
  }
  EXPECT_EQ(seen.back().kind, "contact");
  EXPECT_NEAR(seen.back().header.stamp.toSec(), t_inf, 1e-9);

  const double e0 = kMass * kG * kHeight + 0.5 * kMass * kSlide * kSlide;
  const std::vector<Energy> ledger = energy.messages();
  ASSERT_FALSE(ledger.empty());
  double worst = 0.0;
  for (const Energy& e : ledger)
    worst = std::max(worst, std::abs(e.total + e.impact_losses - e.input_work - e.reconfiguration_work - e0));
  EXPECT_LE(worst, 1e-9);

  const std::vector<ConstraintForces> samples = forces.messages();
  ASSERT_FALSE(samples.empty());
  const ConstraintForces& first = samples.front();
  ASSERT_EQ(first.one_sided_names, std::vector<std::string>{"floor"});
  ASSERT_EQ(first.one_sided_active.size(), 1u);
  EXPECT_LT(first.header.stamp.toSec(), std::sqrt(2.0 * kHeight / kG));
  EXPECT_FALSE(first.one_sided_active[0]);
  EXPECT_EQ(first.one_sided_forces[0], 0.0);
  EXPECT_GT(first.one_sided_values[0], 0.0);
  const ConstraintForces& last = samples.back();
  EXPECT_GT(last.header.stamp.toSec(), t_inf);
  ASSERT_EQ(last.one_sided_active.size(), 1u);
  EXPECT_TRUE(last.one_sided_active[0]);
  EXPECT_NEAR(last.one_sided_forces[0], kMass * kG, 1e-9);
  EXPECT_NEAR(last.one_sided_values[0], 0.0, 1e-9);
  std::vector<visualization_msgs::Marker> flashes;
  for (const visualization_msgs::MarkerArray& array : markers.messages())
    for (const visualization_msgs::Marker& m : array.markers)
      if (m.ns == "constraint_events")
        flashes.push_back(m);
  ASSERT_EQ(flashes.size(), seen.size());
  for (std::size_t k = 0; k < seen.size(); ++k)
  {
    SCOPED_TRACE(k);
    EXPECT_EQ(flashes[k].type, visualization_msgs::Marker::SPHERE);
    EXPECT_EQ(flashes[k].header.stamp, seen[k].header.stamp);
    // The contact's flash is at the impact that starts it, up to 1 ms (Simulation::kRestTime) before its stamp.
    EXPECT_NEAR(flashes[k].pose.position.x, kSlide * seen[k].header.stamp.toSec(), k + 1 < seen.size() ? 1e-9 : 2e-4);
    EXPECT_NEAR(flashes[k].pose.position.y, 0.0, 1e-9);
    EXPECT_GT(flashes[k].lifetime.toSec(), 0.0);
  }
  std::printf("%zu events; the last at %.9f s (t_inf %.9f s); |E - E0 + losses| at most %.1e J\n", seen.size(),
              seen.back().header.stamp.toSec(), t_inf, worst);
}

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "test_constraint_events", 2);
}
