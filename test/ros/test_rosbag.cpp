// A lecture's record-and-replay: the cart pendulum runs on its own /clock (with /use_sim_time, so that the bag's
// times are simulated time), rosbag records joint_states, tf, energy and constraint_forces; the simulator is paused
// (it publishes no sample while its time stands still) and `rosbag play --clock` plays the bag back. Every played
// message is the recorded one, byte for byte and in order, and the recording holds consecutive samples.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/transform_listener.h>
#include <topic_tools/shape_shifter.h>

#include "ros/ros_test_support.h"

using namespace lagrangian_sim;
using namespace lagrangian_sim::rostesting;

namespace
{
const std::string kNs = "/cart_pendulum";
const std::vector<std::string> kTopics{kNs + "/joint_states", "/tf", kNs + "/energy", kNs + "/constraint_forces"};

std::vector<uint8_t> bytes(const topic_tools::ShapeShifter& m)
{
  std::vector<uint8_t> out(m.size());
  ros::serialization::OStream stream(out.data(), static_cast<uint32_t>(out.size()));
  m.write(stream);
  return out;
}

// Every message on the topics, as bytes, in order of arrival per topic.
class RawRecorder
{
public:
  RawRecorder()
  {
    for (const std::string& topic : kTopics)
      subs_.push_back(
          nh_.subscribe<topic_tools::ShapeShifter>(topic, 100000,
                                                   [this, topic](const topic_tools::ShapeShifter::ConstPtr& m)
                                                   {
                                                     std::lock_guard<std::mutex> lock(mutex_);
                                                     received_[topic].push_back(bytes(*m));
                                                   }));
  }
  bool connected() const
  {
    for (const auto& s : subs_)
      if (s.getNumPublishers() == 0)
        return false;
    return true;
  }
  std::map<std::string, std::vector<std::vector<uint8_t>>> received()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

private:
  ros::NodeHandle nh_;
  std::vector<ros::Subscriber> subs_;
  std::mutex mutex_;
  std::map<std::string, std::vector<std::vector<uint8_t>>> received_;
};

TEST(Rosbag, PlayedBackMessagesAreTheRecordedOnes)
{
  ASSERT_TRUE(freshJointState(kNs));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("lagrangian_sim_bag_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string bag_path = (dir / "run.bag").string();
  std::string topics;
  for (const std::string& t : kTopics)
    topics += " " + t;
  ASSERT_EQ(std::system(("rosbag record -q --duration=3 -O " + bag_path + topics + " > /dev/null 2>&1").c_str()), 0);
  setPaused(kNs, true);

  // What was recorded: consecutive samples in simulated time, on every topic.
  rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
  std::map<std::string, std::vector<std::vector<uint8_t>>> recorded;
  double previous = -1.0;
  long gaps = 0, samples = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag))
  {
    const auto shape = m.instantiate<topic_tools::ShapeShifter>();
    ASSERT_TRUE(shape);
    recorded[m.getTopic()].push_back(bytes(*shape));
    if (const auto js = m.instantiate<sensor_msgs::JointState>())
    {
      const double t = js->header.stamp.toSec();
      if (previous >= 0.0 && std::abs(t - previous - 0.01) > 1e-6)
        ++gaps;
      previous = t;
      ++samples;
    }
  }
  bag.close();
  for (const std::string& t : kTopics)
    EXPECT_GE(recorded[t].size(), 200u) << t << ": about 3 s at 100 Hz";
  EXPECT_EQ(gaps, 0) << "of " << samples << " joint states, consecutive output steps";

  // Played back with --clock while the simulator is paused.
  RawRecorder player_listener;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (!player_listener.connected() && ros::WallTime::now() < end)
    ros::WallDuration(0.05).sleep();  // the simulator's publishers, before the player's
  ros::WallDuration(0.5).sleep();
  ASSERT_TRUE(player_listener.received()[kNs + "/joint_states"].empty()) << "a paused simulator publishes no sample";
  ASSERT_EQ(std::system(("rosbag play -q --clock -d 1 " + bag_path + " > /dev/null 2>&1").c_str()), 0);
  ros::WallDuration(0.5).sleep();
  const auto played = player_listener.received();
  for (const std::string& t : kTopics)
  {
    const auto it = played.find(t);
    ASSERT_NE(it, played.end()) << "nothing played on " << t;
    EXPECT_EQ(it->second.size(), recorded[t].size()) << t;
    EXPECT_TRUE(it->second == recorded[t]) << t << ": the played messages differ from the recorded ones";
  }
  std::filesystem::remove_all(dir);
  setPaused(kNs, false);
}

// After a reset /clock goes back to 0. A tf2 listener on /use_sim_time sees the jump, clears its buffer (tf2_ros's
// TransformListener does so by itself) and follows the new time line: the cart's latest frame is from after the reset
// within half a second, and lookups succeed.
TEST(Rosbag, Tf2ListenersFollowTheClockBackAfterAReset)
{
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const auto latest = [&]
  {
    try
    {
      return buffer.lookupTransform("world", "cart", ros::Time(0)).header.stamp.toSec();
    }
    catch (const tf2::TransformException&)
    {
      return -1.0;
    }
  };
  ros::WallTime end = ros::WallTime::now() + ros::WallDuration(10.0);
  while (latest() < 1.0 && ros::WallTime::now() < end)
    ros::WallDuration(0.05).sleep();
  const double before = latest();
  ASSERT_GT(before, 1.0) << "the simulator has run for a while";
  call<std_srvs::Empty>(kNs + "/reset");
  double after = -1.0;
  end = ros::WallTime::now() + ros::WallDuration(0.5);
  while (ros::WallTime::now() < end)
  {
    after = latest();
    if (after >= 0.0 && after < before)
      break;
    ros::WallDuration(0.01).sleep();
  }
  EXPECT_GE(after, 0.0) << "a lookup fails after the reset";
  EXPECT_LT(after, 1.0) << "the listener still holds the old time line (" << before << " s)";
}

}  // namespace

int main(int argc, char** argv)
{
  return runRosTests(argc, argv, "rosbag_test", 2);
}
