// The flags that set a system's parameters and options: one parser for every tool that takes a SYSTEM (equations,
// linearize, stationary_path, robot_description), so that the same flags mean the same everywhere.
//
//   --param NAME=VALUE     a physical parameter, by its ROS name (bob_mass) or the notes' symbol (m_p), in SI units
//   --option NAME=VALUE    a non-numeric option, by name (spring_model=applied_force)
//   --spring-model MODEL   the spring pendulum's spring_model: potential or applied_force
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/symbolic/model_compiler.h"
#include "tool_main.h"

namespace lagrangian_sim
{
struct SystemArguments
{
  std::map<std::string, std::string> params;   ///< as given: name or symbol -> text
  std::map<std::string, std::string> options;  ///< name -> value

  /// Takes argv[i] and its value (advancing i) when it is one of the flags above; false for any other argument.
  bool take(int argc, char** argv, int& i)
  {
    const std::string flag = argv[i];
    if (flag == "--param")
      addAssignment(flag, flagValue(argc, argv, i), params);
    else if (flag == "--option")
      addAssignment(flag, flagValue(argc, argv, i), options);
    else if (flag == "--spring-model")
      options["spring_model"] = flagValue(argc, argv, i);
    else
      return false;
    return true;
  }

  /// Every value by the name the system's tables use (a symbol translated to its parameter's name), options included;
  /// throws std::invalid_argument for a system file given an option, or a parameter given twice (name and symbol).
  std::map<std::string, std::string> byName(const std::string& system) const
  {
    std::map<std::string, std::string> out;
    std::map<std::string, std::string> symbols;  // symbol -> name
    if (isSystemFilePath(system))
    {
      if (!options.empty())
        throw std::invalid_argument("a system file has no options (--option, --spring-model): " + system);
      const SystemFile file = readSystemFile(system);
      for (const ParameterDescription& p : file.parameters)
        symbols[p.symbol] = p.name;
    }
    else
    {
      DefaultParameters defaults;
      const std::shared_ptr<const Model> model = makeModel(system, defaults);
      for (const ParameterDescription& p : model->description().parameters)
        symbols[p.symbol] = p.name;
    }
    for (const auto& [given, text] : params)
    {
      const auto it = symbols.find(given);
      const std::string name = it == symbols.end() ? given : it->second;
      if (!out.emplace(name, text).second)
        throw std::invalid_argument("--param: '" + name + "' is given twice (by its name and its symbol)");
    }
    for (const auto& [name, text] : options)
      out[name] = text;
    return out;
  }

  /// The model of `system` (a built-in name or FILE.yaml) with these values; throws std::invalid_argument naming a
  /// value the system does not have, or one it refuses.
  std::shared_ptr<const Model> model(const std::string& system) const { return modelWith(system, byName(system)); }

  /// The same with `values` by name (byName's, perhaps with more added).
  static std::shared_ptr<const Model> modelWith(const std::string& system,
                                                const std::map<std::string, std::string>& values)
  {
    return checked(system, values, [&](ParameterSource& source) { return makeToolModel(system, source); });
  }
  /// Both formulations and the presentation, likewise.
  static Formulations formulationsWith(const std::string& system, const std::map<std::string, std::string>& values)
  {
    return checked(system, values, [&](ParameterSource& source) { return makeToolFormulations(system, source); });
  }

private:
  // make(source) from `values`, refusing any value it did not read (unknown system, bad file or value: its own).
  template <class Make>
  static auto checked(const std::string& system, const std::map<std::string, std::string>& values, Make&& make)
      -> decltype(make(std::declval<ParameterSource&>()))
  {
    TextParameters source(values);
    auto made = make(source);
    if (!source.left().empty())
      throw std::invalid_argument(system + " has no parameter or option '" + source.left().begin()->first + "'");
    return made;
  }
};

}  // namespace lagrangian_sim
