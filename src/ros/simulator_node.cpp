#include "lagrangian_sim/ros/simulator_node.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <boost/make_shared.hpp>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>

#include "lagrangian_sim/ConstraintEvent.h"
#include "lagrangian_sim/ConstraintForces.h"
#include "lagrangian_sim/Energy.h"
#include "lagrangian_sim/presentation/kinematics.h"
#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/ros/sample_messages.h"

namespace lagrangian_sim
{
SimulatorNode::SimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const Formulations& models,
                             const NodeSettings& settings, ModelFactory make_models)
    : nh_(nh),
      private_nh_(private_nh),
      models_(models),
      make_models_(std::move(make_models)),
      model_(models.minimal),
      settings_(settings),
      sim_(models, settings.formulation, settings.integrator, settings.initial),
      inputs_(nh_, sim_, settings.input_timeout, models.presentation.inputs_are_planar_force),
      frames_(*model_, settings_),
      diagnostics_(nh_, private_nh_, private_nh_.getNamespace())
{
  dt_ = 1.0 / settings_.publish_rate;
  joint_states_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
  energy_pub_ = nh_.advertise<Energy>("energy", 10);
  constraint_forces_pub_ = nh_.advertise<ConstraintForces>("constraint_forces", 10);
  if (model_->unilateralConstraintCount() > 0)
    constraint_events_pub_ = nh_.advertise<ConstraintEvent>("constraint_events", 100);
  if (settings_.publish_clock)
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);

  if (settings_.publish_tf)
    frames_.publishStatic(sim_.state().position, stamp());
  if (settings_.marker_rate > 0.0)
    markers_ = std::make_unique<MarkerPublisher>(nh_, *model_, models.presentation, frames_, settings_);

  // A simulator has no hardware; the status is the node's.
  diagnostics_.setHardwareID("none");
  diagnostics_.add("simulator", this, &SimulatorNode::diagnose);
  seen_.wall = std::chrono::steady_clock::now();
  diagnostics_timer_ = nh_.createSteadyTimer(ros::WallDuration(settings_.diagnostic_period),
                                             [this](const ros::SteadyTimerEvent&) { diagnostics_.force_update(); });

  // Last: a service may be called as soon as it is advertised, and the spinner thread serves it from run() on.
  services_ = std::make_unique<SimulatorServices>(
      nh_, sim_, guard_, run_, settings_, [this] { return stamp(); },
      [this]
      {
        step_ = 0;
        inputs_.clear();
        if (markers_)
          markers_->clearTrails();
        if (pull_)
          pull_->release();
      });
  if (settings_.interactive_markers)
    pull_ = std::make_unique<PullMarkers>(
        nh_, sim_, settings_,
        PullMarkers::Actions{[this] { services_->reset(); },
                             [this](const State& state) { return services_->setState(state); },
                             [this](bool paused) { return services_->setPaused(paused); }});
  reconfigure_ = std::make_unique<ReconfigureServer>(private_nh_, reconfigurableParameters(),
                                                     [this](const std::vector<ReconfigurableParameter>& changed)
                                                     { reconfigure(changed); });

  if (ros::Time::isSimTime() && !settings_.publish_clock)
    ROS_WARN(
        "%s: /use_sim_time is true but '%s' is false: the samples are stamped with /clock from another node "
        "(time 0, and one sample, until it publishes) while the steps are paced on the wall clock "
        "(real_time_factor %g); set '%s' true to make this node the clock, or /use_sim_time false",
        model_->description().name.c_str(), private_nh_.resolveName("publish_clock").c_str(),
        settings_.real_time_factor, private_nh_.resolveName("publish_clock").c_str());
  ROS_INFO("%s: %s formulation, %s at %.1f Hz, real-time factor %g%s%s, topics in '%s'",
           model_->description().name.c_str(), toString(settings_.formulation), toString(settings_.integrator.type),
           settings_.publish_rate, settings_.real_time_factor, settings_.publish_clock ? ", publishing /clock" : "",
           settings_.lockstep_timeout > 0.0 ? ", in lockstep with its inputs" : "", nh_.getNamespace().c_str());
}

SimulatorNode::~SimulatorNode()
{
  stop();
  diagnostics_timer_.stop();
}

void SimulatorNode::stop()
{
  stop_ = true;
  inputs_.interrupt();
}

ros::Time SimulatorNode::stamp() const
{
  return settings_.publish_clock ? ros::Time(sim_.time()) : ros::Time::now();
}

void SimulatorNode::run(bool own_spinner)
{
  using Clock = std::chrono::steady_clock;
  std::unique_ptr<ros::AsyncSpinner> spinner;
  if (own_spinner)
  {
    spinner = std::make_unique<ros::AsyncSpinner>(1);  // every subscription and service of this node (the global queue)
    spinner->start();
  }
  Clock::time_point start = Clock::now();
  next_log_ = start;
  // Sleep in slices, so that a long period (a slow rate or real-time factor) still notices shutdown.
  const auto sleepUntil = [this](Clock::time_point t)
  {
    for (Clock::time_point now = Clock::now(); now < t && running(); now = Clock::now())
      std::this_thread::sleep_until(std::min(t, now + std::chrono::milliseconds(100)));
  };
  double real_time_factor = settings_.real_time_factor;
  long k = 0;
  while (running())
  {
    const bool real_time = real_time_factor > 0.0;
    const double period_s = real_time ? dt_ / real_time_factor : 0.0;
    const auto period = std::chrono::duration<double>(period_s);
    if (real_time)
    {
      // Absolute deadlines (start + k T): sleeping errors never accumulate into drift.
      const Clock::time_point deadline = start + std::chrono::duration_cast<Clock::duration>(period * k);
      const Clock::time_point now = Clock::now();
      if (now - deadline > period * 20)
      {
        ROS_WARN_THROTTLE(5.0, "%s: %.3g s behind the real-time schedule (%.3g s per output step); skipping ahead",
                          model_->description().name.c_str(), std::chrono::duration<double>(now - deadline).count(),
                          period_s);
        start = now - std::chrono::duration_cast<Clock::duration>(period * k);
        ++schedule_skips_;
      }
      sleepUntil(deadline);
      if (!running())
        break;
    }
    bool idle;
    {
      auto lock = guard_.forLoop();
      boundary(lock);
      idle = !run_.integrating();
      if (schedule_changed_)
      {
        // A new real-time factor: the schedule starts again from this boundary.
        schedule_changed_ = false;
        real_time_factor = settings_.real_time_factor;
        start = Clock::now();
        k = -1;
      }
    }
    ++k;
    if (!real_time && idle)
      sleepUntil(Clock::now() + clockDuration(dt_));  // paused at real_time_factor 0: the nominal rate
  }
  if (spinner)
    spinner->stop();
}

void SimulatorNode::fail(const char* where, const std::string& why)
{
  if (!run_.fail(why))
    return;
  ROS_ERROR(
      "%s: %s failed at t = %.6f s: %s. Paused, still publishing the last good state; call 'reset' or "
      "'set_state' to recover.",
      model_->description().name.c_str(), where, sim_.time(), why.c_str());
  // At once on /diagnostics, not at the next periodic update (which then says the same).
  diagnostics_.broadcast(diagnostic_msgs::DiagnosticStatus::ERROR, std::string(where) + " failed: " + why);
}

void SimulatorNode::boundary(std::unique_lock<std::mutex>& lock)
{
  // Nothing that fails here may end the node: whatever throws is handled as an integration failure is (paused, the
  // last good state kept and published, reset or set_state recover).
  const long received = inputs_.received();
  try
  {
    if (pull_)
      inputs_.setPull(pull_->boundary());
    inputs_.apply();
    publishSample();
    if (pull_)
      pull_->publishIfDue(stamp());
    if (markers_ && markers_->wantsState())
    {
      const State state = sim_.state();
      markers_->record(sim_.time(), state.position);
      markers_->publishIfDue(stamp(), sim_.time(), state);
    }
  }
  catch (const std::exception& e)
  {
    fail("publishing", e.what());
  }
  if (settings_.lockstep_timeout > 0.0 && run_.integrating() && !awaitInput(lock, received))
    return;  // a reset came in while waiting: publish its state first
  integrateStep();
  try
  {
    logStatus();
  }
  catch (const std::exception& e)
  {
    fail("logging", e.what());
  }
}

bool SimulatorNode::awaitInput(std::unique_lock<std::mutex>& lock, long received)
{
  // Only while something publishes inputs: alone, or before its controller connects, the node runs freely.
  if (!inputs_.hasPublishers())
    return true;
  const long step = step_;
  const double t = sim_.time();
  if (!inputs_.waitForInput(lock, received, clockDuration(settings_.lockstep_timeout)) && running())
  {
    ++lockstep_misses_;
    ROS_WARN_THROTTLE(5.0,
                      "%s: lockstep: no input within %g s (lockstep_timeout) of the sample at t = %.6f s; stepping "
                      "on with the input held (%ld samples unanswered so far)",
                      model_->description().name.c_str(), settings_.lockstep_timeout, t, lockstep_misses_);
  }
  if (step_ != step || sim_.time() != t || !run_.integrating())
    return false;
  try
  {
    inputs_.apply();
  }
  catch (const std::exception& e)
  {
    fail("applying the inputs", e.what());
    return false;
  }
  return true;
}

void SimulatorNode::publishClock(const ros::Time& now)
{
  if (!settings_.publish_clock)
    return;
  // At most one a millisecond of wall time, and always when time goes back (a reset). As fast as possible a step
  // takes microseconds, and every /clock message wakes a thread in every process on /use_sim_time (roscpp's own
  // /clock subscription), the nodelet manager this node runs in too; the samples carry each step's time in their
  // stamps regardless.
  const auto wall = std::chrono::steady_clock::now();
  if (clock_published_ && now >= last_clock_ && wall - last_clock_wall_ < kClockPeriod)
    return;
  rosgraph_msgs::Clock c;
  c.clock = now;
  clock_pub_.publish(c);
  clock_published_ = true;
  last_clock_ = now;
  last_clock_wall_ = wall;
}

void SimulatorNode::publishSample()
{
  const ros::Time now = stamp();
  publishClock(now);
  // Under simulated time (publish_clock) a paused or failed node's time stands still. A sample stamped like the last
  // one would be a second state at the same instant, which every tf2 listener drops with a TF_REPEATED_DATA warning
  // per frame (some 200 a second at 100 Hz): publish nothing until time moves. /clock goes on, the markers too (rviz
  // keeps showing the system), and the services answer with the current state. Wall-clock stamps always move, so a
  // paused node without publish_clock goes on publishing.
  if (published_ && now == last_stamp_)
    return;
  last_stamp_ = now;
  published_ = true;
  // Only what somebody listens to is computed (at real_time_factor 0 the samples are most of the node's work).
  const bool joints = joint_states_pub_.getNumSubscribers() > 0, energy = energy_pub_.getNumSubscribers() > 0;
  const State s = sim_.state();
  if (joints || energy)
  {
    const Dynamics d = sim_.dynamics();
    // As shared pointers: a subscriber in the same nodelet manager gets the message itself, without serialisation.
    if (joints)
      joint_states_pub_.publish(
          boost::make_shared<sensor_msgs::JointState>(jointStateMessage(model_->description(), s, d, now)));
    if (energy)
      energy_pub_.publish(boost::make_shared<Energy>(energyMessage(sim_, d, settings_.frame_id, now)));
  }
  if (constraint_forces_pub_.getNumSubscribers() > 0)  // a KKT solve per sample, for listeners only
    constraint_forces_pub_.publish(constraintForcesMessage(sim_, settings_.frame_id, now));

  // With use_robot_state_publisher the launch files turn this off and robot_state_publisher computes the same frames
  // from the URDF.
  if (settings_.publish_tf)
    frames_.publish(s.position, sim_.time(), now);
}

void SimulatorNode::integrateStep()
{
  if (!run_.integrating())
    return;
  try
  {
    sim_.advanceTo(static_cast<double>(step_ + 1) * dt_);
    ++step_;
    ++steps_;
    // The one-sided constraints' impacts and releases within the step, each as it happened.
    std::vector<MarkerPublisher::Flash> flashes;
    for (const ContactEvent& c : sim_.takeContactEvents())
    {
      ConstraintEvent m;
      m.header.stamp = settings_.publish_clock ? ros::Time(c.time) : ros::Time::now();
      m.header.frame_id = settings_.frame_id;
      m.constraint = c.constraint;
      m.kind = c.kind;
      m.impulse = c.impulse;
      m.energy_lost = c.energy_lost;
      constraint_events_pub_.publish(m);
      ++contact_events_;
      if (markers_ && c.point >= 0)
        flashes.push_back(
            {m.header.stamp, sim_.integratedModel().pointsInWorld(c.state.position, c.time)[c.point], c.kind});
    }
    if (markers_)
      markers_->flash(flashes);
  }
  catch (const std::exception& e)
  {
    fail("integration", e.what());
  }
}

void SimulatorNode::logStatus()
{
  if (settings_.log_period <= 0.0)
    return;
  const auto now = std::chrono::steady_clock::now();
  if (now < next_log_)
    return;
  next_log_ = now + clockDuration(settings_.log_period);
  const State s = sim_.state();
  std::ostringstream line;
  line.precision(4);
  line << std::fixed << "t = " << sim_.time() << " s";
  const auto& coords = model_->description().coordinates;
  for (size_t j = 0; j < coords.size(); ++j)
    line << "  " << coords[j].name << " = " << s.position[static_cast<Eigen::Index>(j)] << " " << coords[j].unit;
  const Dynamics d = sim_.dynamics();
  line << "  E = " << d.kinetic_energy + d.potential_energy << " J";
  if (run_.failed())
    line << "  [integration failed]";
  else if (run_.paused())
    line << "  [paused]";
  ROS_INFO("%s: %s", model_->description().name.c_str(), line.str().c_str());
}

std::vector<ReconfigurableParameter> SimulatorNode::reconfigurableParameters() const
{
  using Type = ReconfigurableParameter::Type;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<ReconfigurableParameter> table;
  if (make_models_)
    for (const ParameterDescription& p : model_->description().parameters)
    {
      ReconfigurableParameter r;
      r.name = p.name;
      const char* domain = p.domain == ParameterDomain::kPositive      ? ", > 0"
                           : p.domain == ParameterDomain::kNonNegative ? ", >= 0"
                                                                       : "";
      r.description = p.description + " (" + p.symbol + ", " + p.unit + domain + ")";
      r.min = p.domain == ParameterDomain::kFinite ? -kInf : 0.0;
      r.max = kInf;
      r.number = p.value;
      r.default_number = p.default_value;
      table.push_back(r);
    }
  // The settings a running node can change: everything but the rate, the clock, the formulation, the frames and the
  // initial state, which shape what clients have already seen.
  static const std::set<std::string> runtime{"real_time_factor", "rel_tol",           "abs_tol",      "rk4_step",
                                             "variational_step", "variational_order", "max_steps",    "input_timeout",
                                             "lockstep_timeout", "log_period",        "marker_rate",  "trail_length",
                                             "visual_density",   "pull_stiffness",    "pull_damping", "pull_max_force"};
  const NodeSettings defaults;
  for (const NumberSetting& spec : numberSettings())
  {
    if (!runtime.count(spec.name))
      continue;
    ReconfigurableParameter r;
    r.name = spec.name;
    r.type = spec.count ? Type::kInt : Type::kDouble;
    r.description = std::string(spec.description) + ", " + spec.unit +
                    (spec.zero_means ? std::string("; 0 = ") + spec.zero_means : std::string());
    r.min = spec.zero_means ? 0.0 : spec.min;
    r.max = spec.max;
    const auto value = [&](const NodeSettings& s)
    {
      return spec.member   ? s.*(spec.member)
             : spec.option ? s.integrator.*(spec.option)
                           : static_cast<double>(s.integrator.*(spec.count));
    };
    r.number = value(settings_);
    r.default_number = spec.count == &IntegratorOptions::max_steps ? kNodeMaxSteps : value(defaults);
    table.push_back(r);
  }
  ReconfigurableParameter integrator;
  integrator.name = "integrator";
  integrator.type = Type::kString;
  integrator.description = std::string("the integrator: ") + integratorTypeNames();
  for (IntegratorType t : {IntegratorType::kCvodeAdams, IntegratorType::kCvodeBdf, IntegratorType::kRk4,
                           IntegratorType::kIda, IntegratorType::kVariational})
    integrator.choices.emplace_back(toString(t));
  integrator.text = toString(settings_.integrator.type);
  integrator.default_text = toString(sim_.formulation() == Formulation::kConstrained || model_->keepsConstraints()
                                         ? IntegratorType::kIda
                                         : defaults.integrator.type);
  table.push_back(integrator);
  ReconfigurableParameter show_text;
  show_text.name = "show_text";
  show_text.type = Type::kBool;
  show_text.description = "a text marker with t and E";
  show_text.flag = settings_.show_text;
  show_text.default_flag = defaults.show_text;
  table.push_back(show_text);
  return table;
}

void SimulatorNode::reconfigure(const std::vector<ReconfigurableParameter>& changed)
{
  using Type = ReconfigurableParameter::Type;
  const auto start = std::chrono::steady_clock::now();
  // The new values go where every value is read from, the private parameters (as dynamic_reconfigure's Server puts
  // them), and are read back by the readers of the start, which judge them together with the rest; a refusal puts
  // the old values back.
  std::vector<std::pair<std::string, XmlRpc::XmlRpcValue>> previous;
  bool physics = false;
  for (const ReconfigurableParameter& c : changed)
  {
    XmlRpc::XmlRpcValue old;
    previous.emplace_back(c.name, private_nh_.getParam(c.name, old) ? old : XmlRpc::XmlRpcValue());
    for (const ParameterDescription& p : model_->description().parameters)
      physics = physics || p.name == c.name;
    switch (c.type)
    {
      case Type::kDouble:
        private_nh_.setParam(c.name, c.number);
        break;
      case Type::kInt:
        private_nh_.setParam(c.name, static_cast<int>(c.number));
        break;
      case Type::kBool:
        private_nh_.setParam(c.name, c.flag);
        break;
      case Type::kString:
        private_nh_.setParam(c.name, c.text);
        break;
    }
  }
  const auto restore = [&]
  {
    for (const auto& [name, value] : previous)
      if (value.valid())
        private_nh_.setParam(name, value);
      else
        private_nh_.deleteParam(name);
  };
  std::string what;
  for (const ReconfigurableParameter& c : changed)
    what += (what.empty() ? "" : ", ") + c.name;
  try
  {
    ParameterReader params(private_nh_);
    const Formulations models = physics ? make_models_(params) : models_;
    const NodeSettings next = readNodeSettings(params, *models.minimal);
    const auto compiled = std::chrono::steady_clock::now();
    auto lock = guard_.forCallback();  // between two output steps: the change takes effect at this boundary
    const bool integrator = next.integrator.type != settings_.integrator.type ||
                            next.integrator.rel_tol != settings_.integrator.rel_tol ||
                            next.integrator.abs_tol != settings_.integrator.abs_tol ||
                            next.integrator.rk4_step != settings_.integrator.rk4_step ||
                            next.integrator.variational_step != settings_.integrator.variational_step ||
                            next.integrator.variational_order != settings_.integrator.variational_order ||
                            next.integrator.max_steps != settings_.integrator.max_steps;
    if (physics || integrator)
      sim_.reconfigure(models, next.integrator);  // throws, changing nothing, if the state does not survive it
    const bool markers = physics || next.marker_rate != settings_.marker_rate ||
                         next.trail_length != settings_.trail_length ||
                         next.visual_density != settings_.visual_density || next.show_text != settings_.show_text;
    schedule_changed_ = next.real_time_factor != settings_.real_time_factor;
    settings_.integrator = next.integrator;
    settings_.real_time_factor = next.real_time_factor;
    settings_.input_timeout = next.input_timeout;
    settings_.lockstep_timeout = next.lockstep_timeout;
    settings_.log_period = next.log_period;
    settings_.marker_rate = next.marker_rate;
    settings_.trail_length = next.trail_length;
    settings_.visual_density = next.visual_density;
    settings_.show_text = next.show_text;
    settings_.pull_stiffness = next.pull_stiffness;
    settings_.pull_damping = next.pull_damping;
    settings_.pull_max_force = next.pull_max_force;
    settings_.initial = next.initial;
    inputs_.setTimeout(settings_.input_timeout);
    if (physics)
    {
      models_ = models;
      model_ = models.minimal;
      frames_.setModel(*model_);
      if (settings_.publish_tf)
        frames_.publishStatic(sim_.state().position, stamp());
    }
    if (markers)
      markers_ = settings_.marker_rate > 0.0
                     ? std::make_unique<MarkerPublisher>(nh_, *model_, models_.presentation, frames_, settings_)
                     : nullptr;
    const auto end = std::chrono::steady_clock::now();
    ROS_INFO("%s: reconfigured %s at t = %.6f s%s (%.1f ms: %.1f ms to read%s, %.1f ms to apply)",
             model_->description().name.c_str(), what.c_str(), sim_.time(),
             physics ? (", E changed by " + std::to_string(sim_.reconfigurationWork()) + " J in all").c_str() : "",
             std::chrono::duration<double, std::milli>(end - start).count(),
             std::chrono::duration<double, std::milli>(compiled - start).count(), physics ? " and compile" : "",
             std::chrono::duration<double, std::milli>(end - compiled).count());
  }
  catch (const std::exception& e)
  {
    restore();
    const std::string why = model_->description().name + ": reconfiguration of " + what + " refused: " + e.what();
    ROS_WARN("%s", why.c_str());
    throw std::invalid_argument(why);
  }
}

void SimulatorNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status)
{
  using diagnostic_msgs::DiagnosticStatus;
  auto lock = guard_.forCallback();
  const auto now = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(now - seen_.wall).count();
  const double simulated = sim_.time() - seen_.sim_time;  // negative across a reset: the rates say 0 then
  const double achieved = wall > 0.0 && simulated >= 0.0 ? simulated / wall : 0.0;
  const double steps_per_s = wall > 0.0 ? static_cast<double>(steps_ - seen_.steps) / wall : 0.0;
  const long rhs = sim_.rhsEvaluations();
  const double rhs_per_s = wall > 0.0 && rhs >= seen_.rhs ? static_cast<double>(rhs - seen_.rhs) / wall : 0.0;
  const long misses = lockstep_misses_ - seen_.lockstep_misses;
  const long skips = schedule_skips_ - seen_.schedule_skips;
  const bool real_time = settings_.real_time_factor > 0.0;
  // Rates over a period with a reset in it, or before the first full period, judge nothing.
  const bool judged = simulated >= 0.0 && seen_.steps > 0;
  if (run_.failed())
    status.summary(DiagnosticStatus::ERROR, "integration failed: " + run_.failure());
  else if (run_.paused())
    status.summary(DiagnosticStatus::OK, "paused");
  else if (misses > 0)
    status.summaryf(DiagnosticStatus::WARN, "lockstep: %ld samples unanswered within %g s (lockstep_timeout)", misses,
                    settings_.lockstep_timeout);
  else if (skips > 0 || (judged && real_time && achieved < 0.9 * settings_.real_time_factor))
    status.summaryf(DiagnosticStatus::WARN, "behind the real-time schedule: real-time factor %.3g of %.3g", achieved,
                    settings_.real_time_factor);
  else if (const std::string outside = limitViolations(model_->description(), sim_.state().position); !outside.empty())
    status.summary(DiagnosticStatus::WARN, "outside the joint limits (not enforced): " + outside);
  else
    status.summary(DiagnosticStatus::OK, "running");
  status.add("system", model_->description().name);
  status.add("simulated time (s)", sim_.time());
  status.add("real-time factor achieved", achieved);
  if (real_time)
    status.add("real-time factor requested", settings_.real_time_factor);
  else
    status.add("real-time factor requested", "0 (as fast as possible)");
  status.add("output steps per s", steps_per_s);
  status.add("right-hand-side evaluations per s", rhs_per_s);
  status.add("clock", settings_.publish_clock  ? "its own (/clock)"
                      : ros::Time::isSimTime() ? "another node's /clock (use_sim_time), paced on the wall clock"
                                               : "wall clock");
  status.add("integrator", toString(settings_.integrator.type));
  status.add("formulation", toString(settings_.formulation));
  status.add("rel_tol", settings_.integrator.rel_tol);
  status.add("abs_tol", settings_.integrator.abs_tol);
  status.add("inputs received", inputs_.received());
  const auto last = inputs_.lastInput();
  status.add("last input age (s)", last ? std::to_string(std::chrono::duration<double>(now - *last).count()) : "none");
  status.add("lockstep samples unanswered", lockstep_misses_);
  status.add("schedule skips", schedule_skips_);
  status.add("reconfigurations", reconfigure_ ? reconfigure_->accepted() : 0);
  status.add("reconfiguration work (J)", sim_.reconfigurationWork());
  if (model_->unilateralConstraintCount() > 0)
  {
    status.add("one-sided constraint events (impacts, contacts, releases)", contact_events_);
    status.add("impact losses (J)", sim_.impactLosses());
    std::string touching;
    const SystemDescription& d = model_->description();
    for (std::size_t k = 0; k < sim_.contacts().size(); ++k)
      if (sim_.contacts()[k])
        touching += (touching.empty() ? "" : ", ") + d.unilateral_constraints[k].name;
    status.add("in contact", touching.empty() ? "none" : touching);
  }
  seen_ = Seen{now, sim_.time(), steps_, rhs, lockstep_misses_, schedule_skips_};
}

int runSimulatorNode(const ros::NodeHandle& nh, const ros::NodeHandle& private_nh, const Formulations& models,
                     const NodeSettings& settings, ModelFactory make_models)
{
  try
  {
    SimulatorNode node(nh, private_nh, models, settings, std::move(make_models));
    node.run();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s", e.what());
    return 1;
  }
  return 0;
}

}  // namespace lagrangian_sim
