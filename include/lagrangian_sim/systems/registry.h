// The systems by name, for the code that is handed a name (command-line tools, tests): one place to list them.
#pragma once

#include <stdexcept>
#include <string>

#include "lagrangian_sim/systems/atwood_machine.h"
#include "lagrangian_sim/systems/cart_pendulum.h"
#include "lagrangian_sim/systems/spring_pendulum.h"

namespace lagrangian_sim
{
/// Names a system's definition template: SystemTag<CartPendulum>::Type<double> is CartPendulum<double>.
template <template <class> class SystemT>
struct SystemTag
{
  template <class P>
  using Type = SystemT<P>;
};

constexpr const char* kSystemNames = "cart_pendulum, spring_pendulum or atwood_machine";

/// f(SystemTag<...>{}) for the system called `name`; throws std::invalid_argument for an unknown one.
template <class F>
auto withSystem(const std::string& name, F&& f)
{
  if (name == CartPendulum<>::kName)
    return f(SystemTag<CartPendulum>{});
  if (name == SpringPendulum<>::kName)
    return f(SystemTag<SpringPendulum>{});
  if (name == AtwoodMachine<>::kName)
    return f(SystemTag<AtwoodMachine>{});
  throw std::invalid_argument("unknown system '" + name + "': choose " + kSystemNames);
}

}  // namespace lagrangian_sim
