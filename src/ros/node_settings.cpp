#include "lagrangian_sim/ros/node_settings.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
std::string trimSlashes(std::string s)
{
  while (!s.empty() && s.front() == '/')
    s.erase(s.begin());
  while (!s.empty() && s.back() == '/')
    s.pop_back();
  return s;
}

Eigen::VectorXd toEigen(const std::vector<double>& v)
{
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
}  // namespace

std::chrono::steady_clock::duration clockDuration(double seconds)
{
  using D = std::chrono::steady_clock::duration;
  const double limit = std::chrono::duration<double>(D::max()).count() / 2.0;
  return std::chrono::duration_cast<D>(std::chrono::duration<double>(std::min(std::max(seconds, 0.0), limit)));
}

std::string NumberSetting::violation(double v) const
{
  if (std::isfinite(v) && ((v >= min && v <= max) || (zero_means && v == 0.0)))
    return {};
  std::ostringstream allowed;
  if (zero_means && min > 0.0)
    allowed << "0 (" << zero_means << ") or from " << min << " to " << max;
  else if (min > 0.0)
    allowed << "positive, from " << min << " to " << max;
  else
    allowed << "non-negative and at most " << max;
  allowed << " " << unit;
  if (zero_means && min == 0.0)
    allowed << " (0 = " << zero_means << ")";
  return allowed.str();
}

const std::vector<NumberSetting>& numberSettings()
{
  // Upper rates: one output step costs the node some 10 us (integration, joint_states, energy, tf), so 10 kHz is
  // what one core sustains with room to serve callbacks; faster is a setting to report, not to spin on. Lower
  // bounds keep 1 / rate and rate ratios far from overflow. Durations are capped below the ~292 years that the
  // wall clock's signed 64-bit nanoseconds hold.
  static const std::vector<NumberSetting> table{
      {"publish_rate", "Hz", 0.1, 1e4, nullptr, "output steps per simulated second", &NodeSettings::publish_rate},
      {"real_time_factor", "(simulated s per wall s)", 1e-3, 1e3, "as fast as possible", "simulated s per wall s",
       &NodeSettings::real_time_factor},
      {"rel_tol", "(dimensionless)", 1e-15, 0.1, nullptr, "CVODE relative tolerance", nullptr,
       &IntegratorOptions::rel_tol},
      {"abs_tol", "(SI units of the state)", 1e-20, 1.0, nullptr, "CVODE absolute tolerance", nullptr,
       &IntegratorOptions::abs_tol},
      {"rk4_step", "s", 1e-6, 1.0, nullptr, "largest RK4 step", nullptr, &IntegratorOptions::rk4_step},
      {"variational_step", "s", 1e-6, 1.0, nullptr, "largest variational step", nullptr,
       &IntegratorOptions::variational_step},
      {"variational_order", "(2, 4, 6 or 8)", 2, 8, nullptr, "order of the variational integrator", nullptr, nullptr,
       &IntegratorOptions::variational_order},
      // CVODE's internal steps allowed in one output step. Bounded, so that a state or input that would need
      // millions of steps (a velocity of 1e50 rad/s is finite, and its energy too) fails that output step in tens of
      // milliseconds, as an integration failure, instead of holding the loop for seconds. A smooth system at the
      // default tolerances takes tens of steps per 10 ms output step.
      {"max_steps", "(CVODE steps per output step)", 100, 1e7, nullptr, "CVODE steps allowed per output step", nullptr,
       nullptr, &IntegratorOptions::max_steps},
      {"input_timeout", "s (simulated)", 0.0, 1e6, "hold the last input forever",
       "an input older than this falls back to zero", &NodeSettings::input_timeout},
      // Lockstep: a controller that answers every sample closes the loop at any real_time_factor, 0 included.
      {"lockstep_timeout", "s (wall)", 1e-3, 60.0, "no lockstep",
       "after each sample, wait up to this long for the input that answers it", &NodeSettings::lockstep_timeout},
      {"log_period", "s (wall)", 0.0, 1e6, "silent", "period of the INFO status line", &NodeSettings::log_period},
      {"diagnostic_period", "s (wall)", 0.01, 60.0, nullptr, "period of the status on /diagnostics",
       &NodeSettings::diagnostic_period},
      {"marker_rate", "Hz (wall)", 0.0, 1e3, "no markers", "rate of the markers topic", &NodeSettings::marker_rate},
      {"trail_length", "s (simulated)", 0.0, 600.0, "no trails", "path drawn behind the bodies",
       &NodeSettings::trail_length},
      {"visual_density", "kg/m^3", 1e-3, 1e6, nullptr, "density at which the bodies are drawn",
       &NodeSettings::visual_density},
      {"pull_stiffness", "N/m", 1e-3, 1e6, nullptr, "spring of an interactive marker's pull",
       &NodeSettings::pull_stiffness},
      {"pull_damping", "N s/m", 0.0, 1e6, nullptr, "damper of an interactive marker's pull",
       &NodeSettings::pull_damping},
      {"pull_max_force", "N", 1e-3, 1e6, nullptr, "largest force of an interactive marker's pull",
       &NodeSettings::pull_max_force},
  };
  return table;
}

NodeSettings readNodeSettings(ParameterReader& params, const Model& model)
{
  const SystemDescription& d = model.description();
  NodeSettings s;
  std::string units;
  std::vector<std::string> names;
  for (const auto& c : d.coordinates)
  {
    units += (units.empty() ? "" : ", ") + std::string(c.name) + " in " + c.unit;
    names.push_back(c.name);
  }
  // In the coordinates' order, or by name.
  s.initial.position = toEigen(params.numbers("initial_position", d.default_position, names, units));
  s.initial.velocity = toEigen(params.numbers("initial_velocity", d.default_velocity, names, units + " per s"));
  try
  {
    model.checkState(s.initial);
  }
  catch (const std::invalid_argument& e)
  {
    throw std::invalid_argument("parameters '" + params.fullName("initial_position") + "' / '" +
                                params.fullName("initial_velocity") + "': " + e.what());
  }

  s.integrator.max_steps = kNodeMaxSteps;
  for (const NumberSetting& spec : numberSettings())
  {
    const double current = spec.member   ? s.*(spec.member)
                           : spec.option ? s.integrator.*(spec.option)
                                         : static_cast<double>(s.integrator.*(spec.count));
    const double value = params.number(spec.name, current, spec.unit);
    std::string allowed = spec.violation(value);
    if (allowed.empty() && spec.count && std::floor(value) != value)
      allowed = "a whole number";
    if (allowed.empty() && spec.count == &IntegratorOptions::variational_order && std::fmod(value, 2.0) != 0.0)
      allowed = "2, 4, 6 or 8";
    if (!allowed.empty())
    {
      std::ostringstream msg;
      msg << "parameter '" << params.fullName(spec.name) << "' must be " << allowed << ", got " << value;
      throw std::invalid_argument(msg.str());
    }
    if (spec.member)
      s.*(spec.member) = value;
    else if (spec.option)
      s.integrator.*(spec.option) = value;
    else
      s.integrator.*(spec.count) = static_cast<long>(value);
  }
  // Each within its range, the two can still ask for more output steps per wall second than a node does: at
  // real_time_factor 0 (as fast as possible) one does about 70,000 (README, Performance).
  const double steps_per_wall_second = s.publish_rate * s.real_time_factor;
  if (steps_per_wall_second > kMaxStepsPerWallSecond)
  {
    std::ostringstream msg;
    msg << "parameters '" << params.fullName("publish_rate") << "' x '" << params.fullName("real_time_factor")
        << "' ask for " << steps_per_wall_second << " output steps per wall second; at most " << kMaxStepsPerWallSecond
        << " can be kept (real_time_factor 0 runs as fast as possible)";
    throw std::invalid_argument(msg.str());
  }
  s.publish_clock = params.boolean("publish_clock", s.publish_clock);

  const std::string formulation = params.text("formulation", toString(s.formulation));
  try
  {
    s.formulation = parseFormulation(formulation);
  }
  catch (const std::invalid_argument&)
  {
    throw std::invalid_argument("parameter '" + params.fullName("formulation") +
                                "' must be 'minimal' or 'constrained', got '" + formulation + "'");
  }
  // The constrained formulation is a DAE, which IDA integrates (its default) and the variational integrator's RATTLE
  // step (orders 2 and 4); so is a system file that keeps constraints in its own coordinates.
  const bool constrained = s.formulation == Formulation::kConstrained || model.keepsConstraints();
  const std::string integrator =
      params.text("integrator", constrained ? toString(IntegratorType::kIda) : toString(s.integrator.type));
  try
  {
    s.integrator.type = parseIntegratorType(integrator);
  }
  catch (const std::invalid_argument&)
  {
    throw std::invalid_argument("parameter '" + params.fullName("integrator") + "' must be " + integratorTypeNames() +
                                ", got '" + integrator + "'");
  }
  // Why the equations are a DAE, for the messages below.
  const std::string kept =
      s.formulation == Formulation::kConstrained ? "'" + params.fullName("formulation") + "' is 'constrained'"
      : model.constraintCount() > 0
          ? d.name + " keeps " + std::to_string(model.constraintCount()) + " holonomic constraint(s) in its coordinates"
          : d.name + " keeps " + std::to_string(model.velocityConstraintCount()) + " velocity constraint(s)";
  if (constrained && s.integrator.type != IntegratorType::kIda && s.integrator.type != IntegratorType::kVariational)
    throw std::invalid_argument("parameter '" + params.fullName("integrator") + "' is '" + integrator + "', but " +
                                kept + ": its differential-algebraic equations need 'ida' or 'variational'");
  if (model.velocityConstraintCount() > 0 && s.integrator.type != IntegratorType::kIda)
    throw std::invalid_argument("parameter '" + params.fullName("integrator") + "' is '" + integrator + "', but " +
                                kept +
                                ": only 'ida' holds them (the variational integrator rests on Hamilton's "
                                "principle, which a non-holonomic system does not obey)");
  if (constrained && s.integrator.type == IntegratorType::kVariational && s.integrator.variational_order > 4)
    throw std::invalid_argument("parameter '" + params.fullName("variational_order") + "' is " +
                                std::to_string(s.integrator.variational_order) + ", but " + kept +
                                ": its RATTLE step has orders 2 and 4");

  s.frame_id = params.text("frame_id", s.frame_id);
  if (s.frame_id.empty() || s.frame_id.front() == '/')
    throw std::invalid_argument("parameter '" + params.fullName("frame_id") +
                                "' must be a non-empty tf2 frame id without a leading '/', got '" + s.frame_id + "'");
  s.tf_prefix = trimSlashes(params.text("tf_prefix", s.tf_prefix));
  s.publish_tf = params.boolean("publish_tf", s.publish_tf);
  s.show_text = params.boolean("show_text", s.show_text);
  s.interactive_markers = params.boolean("interactive_markers", s.interactive_markers);
  return s;
}

}  // namespace lagrangian_sim
