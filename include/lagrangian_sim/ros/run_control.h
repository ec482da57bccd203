// Whether the node integrates: running, paused by a client, or stopped by a failure until a reset or set_state
// recovers it. Shared by the loop and the services under the StateGuard; plain C++, no ROS.
#pragma once

#include <string>

namespace lagrangian_sim
{
class RunControl
{
public:
  bool integrating() const { return !paused_ && !failed_; }
  bool paused() const { return paused_; }
  bool failed() const { return failed_; }
  /// Why the run failed (empty while it has not).
  const std::string& failure() const { return failure_; }

  /// Records a failure; true for the first one (the caller logs it once), false while one is already recorded.
  bool fail(const std::string& why)
  {
    if (failed_)
      return false;
    failed_ = true;
    failure_ = why;
    return true;
  }
  /// A reset or set_state gave the simulation a good state again; true if that ended a failure.
  bool recover()
  {
    const bool was_failed = failed_;
    failed_ = false;
    failure_.clear();
    return was_failed;
  }
  /// Pauses or resumes. A failed run cannot resume: returns why not, or an empty string when done.
  std::string setPaused(bool paused)
  {
    if (!paused && failed_)
      return "cannot resume: the integration failed (" + failure_ + "); call 'reset' or 'set_state'";
    paused_ = paused;
    return {};
  }

private:
  bool paused_ = false;
  bool failed_ = false;
  std::string failure_;
};

}  // namespace lagrangian_sim
