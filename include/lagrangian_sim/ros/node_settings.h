// The settings every simulator node shares, read from its private parameters through one table: each number has its
// unit, its default and its allowed range there, and is validated once, as it is read, with its full name in any
// error (REP-135). The ranges keep every duration the loop computes representable (no overflow of the wall clock's
// nanoseconds) and every rate within what one node can do.
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "lagrangian_sim/model/formulation.h"
#include "lagrangian_sim/integrators/integrator.h"
#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/ros/parameter_reader.h"
#include "lagrangian_sim/symbolic/equation_text.h"

namespace lagrangian_sim
{
/// The settings every simulator node shares (private parameters; units and ranges in numberSettings() and the
/// README).
struct NodeSettings
{
  State initial;                  ///< ~initial_position (m, rad), ~initial_velocity (m/s, rad/s)
  double publish_rate = 100.0;    ///< ~publish_rate, Hz: output steps per simulated second
  double real_time_factor = 1.0;  ///< ~real_time_factor: simulated s per wall s; 0 = as fast as possible
  bool publish_clock = false;     ///< ~publish_clock: publish /clock; stamps are then simulation time (from 0)
  Formulation formulation = Formulation::kMinimal;  ///< ~formulation: minimal or constrained
  IntegratorOptions integrator;  ///< ~integrator (default ida when constrained), ~rel_tol, ~abs_tol, ~rk4_step
  std::string frame_id = "world";
  std::string tf_prefix;
  bool publish_tf = true;            ///< ~publish_tf: false when robot_state_publisher broadcasts the frames instead
  double input_timeout = 0.0;        ///< ~input_timeout, simulated s; 0 = hold the last input forever
  double lockstep_timeout = 0.0;     ///< ~lockstep_timeout, wall s to wait after a sample for its input; 0 = none
  double log_period = 1.0;           ///< ~log_period, wall s between INFO status lines; 0 = none
  double diagnostic_period = 1.0;    ///< ~diagnostic_period, wall s between /diagnostics statuses
  LazyEquationText equations;        ///< the symbolic derivation, for get_equations (derived when first asked)
  double marker_rate = 30.0;         ///< ~marker_rate, wall Hz of the markers topic; 0 = no markers
  double trail_length = 0.0;         ///< ~trail_length, simulated s of path drawn behind the moving bodies; 0 = none
  double visual_density = 1000.0;    ///< ~visual_density, kg/m^3: bodies are spheres or cubes of their mass
  bool show_text = true;             ///< ~show_text: a text marker with t and E
  bool interactive_markers = false;  ///< ~interactive_markers: a marker per particle and body, to pull it in rviz
  double pull_stiffness = 50.0;      ///< ~pull_stiffness, N/m: the pull's spring, from the point to the marker
  double pull_damping = 2.0;         ///< ~pull_damping, N s/m: its damper, on the point's velocity
  double pull_max_force = 100.0;     ///< ~pull_max_force, N: the largest pull
};

/// One numeric setting: accepted if it is finite and in [min, max], or exactly 0 when zero_means says what 0 does.
struct NumberSetting
{
  const char* name;
  const char* unit;
  double min, max;
  const char* zero_means;  ///< nullptr: 0 is not special
  const char* description;
  double NodeSettings::*member = nullptr;
  double IntegratorOptions::*option = nullptr;
  long IntegratorOptions::*count = nullptr;  ///< a whole number

  /// Empty if v is allowed, otherwise what is allowed ("positive, from 0.1 to 10000 Hz", ...).
  std::string violation(double v) const;
};

/// The node's default ~max_steps (the core's IntegratorOptions default is for offline runs of any length).
constexpr long kNodeMaxSteps = 10000;

/// The most output steps per wall second (publish_rate x real_time_factor) a node is asked to keep.
constexpr double kMaxStepsPerWallSecond = 1e5;

/// Every numeric setting, in the README's order.
const std::vector<NumberSetting>& numberSettings();

/// A duration in seconds as the steady clock's, saturated: 1 / rate or a log period far beyond the clock's range
/// (about 292 years in nanoseconds) must not wrap around into the past.
std::chrono::steady_clock::duration clockDuration(double seconds);

/// Reads and validates the common settings; throws std::invalid_argument naming the bad parameter by its full name.
NodeSettings readNodeSettings(ParameterReader& params, const Model& model);

}  // namespace lagrangian_sim
