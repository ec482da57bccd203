// A system described in a YAML file, in the notes' terms (the README's "Your own system" lists every key): its
// parameters, coordinates, particles with their masses and positions r_i(q), the potential U(q), and inputs, each a
// force on a particle (world components in the notes' plane, e_y up) or generalised forces. The expressions are read
// by GiNaC's parser, and the derivation is the one the built-in systems' equations come from (completeDerivation).
// Everything is validated before anything is derived, with the file, line and column in every message.
#pragma once

#include <string>
#include <vector>

#include "lagrangian_sim/symbolic/symbolic_derivation.h"

namespace lagrangian_sim
{
struct SystemFile
{
  SymbolicDerivation derivation;         ///< with the parameters as symbols (options.values substituted, if any)
  std::vector<double> parameter_values;  ///< the file's value of each of derivation.parameters
  std::vector<double> initial_position;  ///< minimal coordinates (zeros when the file gives none)
  std::vector<double> initial_velocity;
  std::vector<std::array<double, 2>> domains;  ///< each coordinate's [lo, hi] (+-inf when the file gives none)
  std::string description;
};

/// Reads, validates and derives the system in `path`. Throws std::invalid_argument "<path>:<line>:<column>: ..." on
/// a YAML syntax error, a missing or unknown key, an expression that does not parse (naming its key), an unknown
/// symbol (naming it and the known ones), a duplicate name, a wrong number of components, a parameter below its
/// min, or a mass matrix that is singular at the initial state; and for what files do not describe yet (a direct
/// `lagrangian`, `constraints`, explicit time `t`, `dimension: 3`).
SystemFile readSystemFile(const std::string& path, const SymbolicOptions& options = {});
/// The same from the file's text; `source` names it in messages.
SystemFile parseSystemFile(const std::string& text, const std::string& source, const SymbolicOptions& options = {});

/// Whether a command-line argument names a system file rather than a built-in system (it ends in .yaml or .yml).
bool isSystemFilePath(const std::string& argument);

}  // namespace lagrangian_sim
