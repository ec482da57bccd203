// The simulation and the node's state are shared by the loop and the callback thread. The loop holds them for one
// output step at a time and lets a waiting callback go first, so that a loop running as fast as possible (at
// real_time_factor 0) cannot starve the callbacks; a callback holds them only to copy a state or an input in or out.
#pragma once

#include <atomic>
#include <mutex>
#include <thread>

namespace lagrangian_sim
{
class StateGuard
{
public:
  std::unique_lock<std::mutex> forCallback()
  {
    ++waiting_;
    std::unique_lock<std::mutex> lock(mutex_);
    --waiting_;
    return lock;
  }
  std::unique_lock<std::mutex> forLoop()
  {
    while (waiting_.load() > 0)
      std::this_thread::yield();
    return std::unique_lock<std::mutex>(mutex_);
  }

private:
  std::mutex mutex_;
  std::atomic<int> waiting_{0};
};

}  // namespace lagrangian_sim
