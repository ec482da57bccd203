// Each node, started with one bad parameter, exits with status 1 after one ROS_FATAL that names the parameter, its
// value and what is allowed; no exception escapes main and nothing dumps core. The parameters are set on the
// rostest master under a private namespace per case, then the real node executable is run in that name.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <string>

#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>

namespace
{
struct Outcome
{
  int status = -1;
  bool exited = false;
  std::string output;
};

Outcome runNode(const std::string& executable, const std::string& name)
{
  // rosrun resolves the executable in this package's devel or install space, as a user would.
  const std::string command = "timeout -s INT 20 rosrun lagrangian_sim " + executable + " __name:=" + name + " 2>&1";
  Outcome out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
    return out;
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe))
    out.output += buffer;
  const int raw = pclose(pipe);
  out.exited = WIFEXITED(raw);
  out.status = out.exited ? WEXITSTATUS(raw) : -1;
  return out;
}

template <class T>
void expectFatal(const std::string& executable, const std::string& name, const std::string& param, const T& value,
                 std::initializer_list<const char*> says)
{
  ros::param::set("/" + name + "/" + param, value);
  const Outcome o = runNode(executable, name);
  EXPECT_TRUE(o.exited) << o.output;
  EXPECT_EQ(o.status, 1) << o.output;
  EXPECT_NE(o.output.find("[FATAL]"), std::string::npos) << o.output;
  for (const char* s : says)
    EXPECT_NE(o.output.find(s), std::string::npos) << "'" << o.output << "' should mention '" << s << "'";
  EXPECT_EQ(o.output.find("terminate called"), std::string::npos) << o.output;
}

XmlRpc::XmlRpcValue list(std::initializer_list<double> values)
{
  XmlRpc::XmlRpcValue v;
  v.setSize(static_cast<int>(values.size()));
  int i = 0;
  for (double x : values)
    v[i++] = x;
  return v;
}

TEST(BadParameters, NonPositiveMass)
{
  expectFatal("cart_pendulum_node", "bad_mass", "bob_mass", -1.0, {"bob_mass", "m_p", "positive", "-1"});
}
TEST(BadParameters, NonNumericLength)
{
  expectFatal("cart_pendulum_node", "bad_length", "length", std::string("long"), {"length", "number", "'long'"});
}
TEST(BadParameters, NegativeRestLength)
{
  expectFatal("spring_pendulum_node", "bad_rest", "rest_length", -0.2, {"rest_length", "r_0", "non-negative"});
}
TEST(BadParameters, UnknownSpringModel)
{
  expectFatal("spring_pendulum_node", "bad_model", "spring_model", std::string("hooke"),
              {"spring_model", "'potential' or 'applied_force'", "hooke"});
}
TEST(BadParameters, InitialStateOfTheWrongSize)
{
  expectFatal("cart_pendulum_node", "bad_size", "initial_position", list({0.0}),
              {"initial_position", "list of 2 numbers"});
}
TEST(BadParameters, InitialStateOutsideTheDomain)
{
  expectFatal("spring_pendulum_node", "bad_r", "initial_position", list({-1.0, 0.0}),
              {"initial_position", "r = -1", "r > 0"});
  expectFatal("atwood_machine_node", "bad_z", "initial_position", list({5.0}), {"initial_position", "z = 5"});
}
TEST(BadParameters, UnknownIntegrator)
{
  expectFatal("atwood_machine_node", "bad_integrator", "integrator", std::string("euler"),
              {"integrator", "euler", "cvode_adams"});
}
TEST(BadParameters, NonPositiveRate)
{
  expectFatal("atwood_machine_node", "bad_rate", "publish_rate", 0.0, {"publish_rate", "positive", "Hz"});
}
TEST(BadParameters, PublishTfThatIsNotABoolean)
{
  expectFatal("spring_pendulum_node", "bad_publish_tf", "publish_tf", std::string("sometimes"),
              {"publish_tf", "true or false", "sometimes"});
}
TEST(BadParameters, NegativeTolerance)
{
  expectFatal("cart_pendulum_node", "bad_tol", "rel_tol", -1e-6, {"rel_tol", "positive"});
}

// The timing parameters have ranges: outside them the loop would overflow its durations, spin, or starve its
// callbacks, so the node refuses to start, naming the parameter by its full name.
TEST(BadParameters, TimingParametersOutsideTheirRanges)
{
  expectFatal("cart_pendulum_node", "fast_rate", "publish_rate", 1.0e9, {"/fast_rate/publish_rate", "10000", "Hz"});
  expectFatal("cart_pendulum_node", "slow_rate", "publish_rate", 1.0e-300, {"/slow_rate/publish_rate", "0.1"});
  expectFatal("spring_pendulum_node", "slow_factor", "real_time_factor", 1.0e-300,
              {"/slow_factor/real_time_factor", "as fast as possible", "0.001"});
  expectFatal("spring_pendulum_node", "fast_factor", "real_time_factor", 1.0e300,
              {"/fast_factor/real_time_factor", "1000"});
  expectFatal("atwood_machine_node", "long_log", "log_period", 1.0e300, {"/long_log/log_period", "1e+06"});
  expectFatal("atwood_machine_node", "fast_markers", "marker_rate", 1.0e9, {"/fast_markers/marker_rate", "1000"});
  expectFatal("cart_pendulum_node", "tiny_step", "rk4_step", 1.0e-300, {"/tiny_step/rk4_step", "1e-06"});
  expectFatal("cart_pendulum_node", "long_lockstep", "lockstep_timeout", 1.0e3,
              {"/long_lockstep/lockstep_timeout", "no lockstep", "60"});
  expectFatal("cart_pendulum_node", "negative_lockstep", "lockstep_timeout", -0.1,
              {"/negative_lockstep/lockstep_timeout"});
  // Each in range, but 10^4 Hz at 1000 x real time is 10^7 output steps per wall second.
  ros::param::set("/too_fast/publish_rate", 1.0e4);
  expectFatal("cart_pendulum_node", "too_fast", "real_time_factor", 1.0e3,
              {"/too_fast/publish_rate", "/too_fast/real_time_factor", "1e+07 output steps per wall second"});
}

// Every parameter's error names it in full (these three once used the short name).
TEST(BadParameters, IntegratorOptionsUseTheFullName)
{
  expectFatal("atwood_machine_node", "full_integrator", "integrator", std::string("euler"),
              {"'/full_integrator/integrator'", "cvode_adams"});
  expectFatal("atwood_machine_node", "full_rel_tol", "rel_tol", 0.0, {"'/full_rel_tol/rel_tol'"});
  expectFatal("atwood_machine_node", "full_rk4_step", "rk4_step", -1.0, {"'/full_rk4_step/rk4_step'"});
  expectFatal("atwood_machine_node", "odd_order", "variational_order", 3,
              {"'/odd_order/variational_order'", "2, 4, 6 or 8"});
}

// lagrangian_node: no file, a file that is not there or does not parse, and a file's parameter below its min, each
// refused by the parameter's full name (the file's own messages keep their file:line:column).
TEST(BadParameters, SystemFileNode)
{
  expectFatal("lagrangian_node", "no_file", "system_file", std::string(""), {"'/no_file/system_file'", "required"});
  expectFatal("lagrangian_node", "missing_file", "system_file", std::string("/nonexistent/system.yaml"),
              {"'/missing_file/system_file'", "/nonexistent/system.yaml", "cannot be read"});
  expectFatal("lagrangian_node", "no_package", "system_file", std::string("package://no_such_package/s.yaml"),
              {"'/no_package/system_file'", "no_such_package", "not found"});
  ros::param::set("/light_bob/system_file", std::string("package://lagrangian_sim/system_files/double_pendulum.yaml"));
  expectFatal("lagrangian_node", "light_bob", "m2", -1.0, {"parameter 'm2'", "at least 0", "-1"});
  ros::param::set("/typo_file/system_file", std::string("package://lagrangian_sim/system_files/double_pendulum.yaml"));
  expectFatal("lagrangian_node", "typo_file", "integrator", std::string("euler"), {"'/typo_file/integrator'"});
}

// lagrangian_node on a URDF (~robot_description naming the parameter that holds it, or ~urdf_file): a bad URDF is
// refused with the element named and the node not started; so are two sources at once, and an initial state by
// name that names no joint.
TEST(BadParameters, UrdfNode)
{
  const std::string inertial =
      "<inertial><mass value=\"1\"/><inertia ixx=\"0.1\" iyy=\"0.1\" izz=\"0.1\" ixy=\"0\" "
      "ixz=\"0\" iyz=\"0\"/></inertial>";
  const auto joint = [](const std::string& name, const std::string& type, const std::string& parent,
                        const std::string& child, const std::string& axis)
  {
    return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
           child + "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>";
  };
  const auto robot = [](const std::string& body)
  { return "<robot name=\"r\"><link name=\"base\"/>" + body + "</robot>"; };
  const std::string arm = joint("j1", "revolute", "base", "l1", "0 0 1");
  const std::string link = "<link name=\"l1\">" + inertial + "</link>";
  const auto refused = [&](const std::string& name, const std::string& xml, std::initializer_list<const char*> says)
  {
    ros::param::set("/" + name + "_urdf", xml);
    expectFatal("lagrangian_node", name, "robot_description", name + "_urdf", says);
  };
  refused("no_inertial", robot(arm + "<link name=\"l1\"/>"),
          {"'/no_inertial/robot_description'", "link 'l1'", "no <inertial>"});
  refused("zero_axis", robot(joint("j1", "revolute", "base", "l1", "0 0 0") + link), {"joint 'j1'", "axis"});
  refused("link_twice", robot(arm + link + link), {"link 'l1'", "not unique"});
  refused("cycle", robot(arm + link + joint("j2", "revolute", "l1", "base", "0 0 1")), {"'j1'", "'j2'", "cycle"});
  refused("floating", robot(joint("j1", "floating", "base", "l1", "0 0 1") + link), {"joint 'j1' (floating)"});
  refused("garbage", "this is not xml <", {"'/garbage/robot_description'", "not a URDF"});
  expectFatal("lagrangian_node", "no_description", "robot_description", std::string("nowhere"),
              {"'/nowhere'", "not set"});
  expectFatal("lagrangian_node", "xacro", "urdf_file", std::string("/robot.urdf.xacro"),
              {"'/xacro/urdf_file'", "xacro"});
  ros::param::set("/two_sources/urdf_file", std::string("package://lagrangian_sim/urdf/seven_joint_arm.urdf"));
  expectFatal("lagrangian_node", "two_sources", "system_file",
              std::string("package://lagrangian_sim/system_files/double_pendulum.yaml"), {"give one of them"});
  XmlRpc::XmlRpcValue by_name;
  by_name["joint_1"] = 0.5;
  by_name["elbow"] = 1.0;
  ros::param::set("/unknown_joint/urdf_file", std::string("package://lagrangian_sim/urdf/seven_joint_arm.urdf"));
  expectFatal("lagrangian_node", "unknown_joint", "initial_position", by_name,
              {"'/unknown_joint/initial_position'", "'elbow'", "joint_7"});
}

// A start state where the equations are undefined (r^2 underflows) or the energy is infinite is refused by name.
TEST(BadParameters, InitialStateWhereTheEquationsAreUndefined)
{
  expectFatal("spring_pendulum_node", "singular_start", "initial_position", list({1.0e-170, 0.5}),
              {"/singular_start/initial_position", "mass matrix"});
  expectFatal("spring_pendulum_node", "fast_start", "initial_velocity", list({1.0e200, 0.0}),
              {"/fast_start/initial_velocity", "kinetic energy"});
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "bad_parameters_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
