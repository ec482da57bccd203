// The built-in systems: one entry each in BuiltInSystems, the one list the tools, the nodes and the conformance
// tests read. A system is looked up by name (withSystem), built with its parameters from any source (makeModel), or
// iterated over at compile time (the typed tests).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "lagrangian_sim/model/model.h"
#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/built_in_systems/atwood_machine_geometry.h"
#include "lagrangian_sim/built_in_systems/cart_pendulum_geometry.h"
#include "lagrangian_sim/built_in_systems/spring_pendulum_geometry.h"

namespace lagrangian_sim
{
/// Names a system's definition template: SystemTag<CartPendulum>::Type<double> is CartPendulum<double>.
template <template <class> class SystemT>
struct SystemTag
{
  template <class P>
  using Type = SystemT<P>;
  /// Its constrained formulation (SystemT<P>::ConstrainedFormulation).
  template <class P>
  using Constrained = typename SystemT<P>::ConstrainedFormulation;
  static constexpr const char* kName = SystemT<double>::kName;
};

/// A compile-time list of systems (SystemTags).
template <class... Tags>
struct SystemList
{
  static constexpr int kSize = sizeof...(Tags);

  /// "cart_pendulum, spring_pendulum or atwood_machine", for messages.
  static std::string names()
  {
    const char* const all[] = {Tags::kName...};
    std::string out;
    for (int i = 0; i < kSize; ++i)
      out += std::string(i == 0 ? "" : i + 1 == kSize ? " or " : ", ") + all[i];
    return out;
  }

  /// Their names, in the list's order.
  static std::vector<std::string> nameList() { return {Tags::kName...}; }

  /// f(tag) for the system called `name`; throws std::invalid_argument for an unknown one.
  template <class F>
  static auto with(const std::string& name, F&& f)
  {
    return find<F, Tags...>(name, f);
  }

private:
  template <class F, class Tag, class... Rest>
  static auto find(const std::string& name, F& f) -> decltype(f(Tag{}))
  {
    if (name == Tag::kName)
      return f(Tag{});
    if constexpr (sizeof...(Rest) > 0)
      return find<F, Rest...>(name, f);
    else
      throw std::invalid_argument("unknown system '" + name + "': choose " + names());
  }
};

/// The registry: a new built-in system is one entry here (with its physics and geometry headers included above).
using BuiltInSystems = SystemList<SystemTag<CartPendulum>, SystemTag<SpringPendulum>, SystemTag<AtwoodMachine>>;

/// f(SystemTag<...>{}) for the built-in system called `name`; throws std::invalid_argument for an unknown one.
template <class F>
auto withSystem(const std::string& name, F&& f)
{
  return BuiltInSystems::with(name, std::forward<F>(f));
}

/// System with every parameter and option read from `source` (applyParameters; defaults from its tables).
template <class System>
System readSystem(ParameterSource& source)
{
  System system;
  applyParameters(
      system, [&](const auto& spec) { return source.number(spec.name, spec.default_value, spec.unit); },
      [&](const auto& spec) { return source.text(spec.name, spec.default_value); });
  return system;
}

}  // namespace lagrangian_sim
