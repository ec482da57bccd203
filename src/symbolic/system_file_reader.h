// The system file's reader: one function per top-level key over a shared context (the names claimed so far, the
// symbols each kind of expression may use, the masses and loads read), in the order a key's symbols need them, then
// the derivation and the physics checks of the initial state.
#pragma once

#include <array>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <ginac/ginac.h>
#include <yaml-cpp/yaml.h>

#include "lagrangian_sim/symbolic/system_file.h"
#include "yaml_reader.h"

namespace lagrangian_sim
{
/// A failure of a later stage (in GiNaC, while deriving or evaluating), named by the first of the file's expressions
/// that `probe` makes fail on its own, or else by `fallback` (a place in the file): never a library's message alone.
[[noreturn]] void failLater(const SystemFile& f, const std::string& stage, const std::exception& e,
                            const std::function<void(const GiNaC::ex&)>& probe, const std::string& fallback = {});

class SystemFileReader
{
public:
  SystemFileReader(const std::string& text, const std::string& source, const SymbolicOptions& options);
  /// Reads every key, derives the equations and checks the initial state.
  SystemFile read();

private:
  struct Parameter
  {
    std::string name, symbol, unit, description;
    double value = 0.0, min = -std::numeric_limits<double>::infinity();
  };

  void readHeader();
  /// Every name once, across parameters (by symbol), coordinates, their rates, inputs, particles and bodies.
  void claim(const std::string& name, const YAML::Node& at);
  void readParameters();
  Parameter readParameter(const YAML::Node& key, const YAML::Node& value) const;
  void readCoordinates();
  void makeSymbolTables();
  void readInputNames();
  void readParticles();
  // body_reader.cpp: planar bodies (an angle and a moment of inertia) and bodies in space (an orientation and an
  // inertia tensor), and the loads on them.
  void readBodies();
  void readPlanarBody(const YAML::Node& body, const std::string& name);
  void readSpatialBody(const YAML::Node& body, const std::string& name);
  void readOrientation(const YAML::Node& body, const std::string& of);
  std::array<GiNaC::ex, 6> readSpatialShape(const YAML::Node& shape, const std::string& of, const GiNaC::ex& mass,
                                            BodyInfo& info, std::array<GiNaC::ex, 3>& size);
  void readBodyLoad(const YAML::Node& in, const std::string& what);
  void checkBodyInertias(const GiNaC::exmap& at) const;

  // tree_reader.cpp: a kinematic tree (`tree:`), its joints the coordinates and its links bodies in space.
  SystemFile readTreeFile();
  void readTreeJoints();
  void readTreeLinks();
  std::array<GiNaC::ex, 3> readTreeVector(const YAML::Node& n, const std::string& what);
  void checkTreeInertias() const;

  void countCoordinates();
  void readPotential();
  void readInputLoads();
  void readConstraints();
  void readVelocityConstraints();
  void readUnilateralConstraints();
  /// The `force_direction` of constraint entry c (n expressions of q and the parameters), or none; `what` names it.
  std::vector<GiNaC::ex> forceDirection(const YAML::Node& c, const std::string& what,
                                        const GiNaC::symtab& of_coordinates);
  /// The finite ends of the domains of the coordinates with `stops:`, as one-sided constraints.
  void readStops();
  void readLinks();
  void readInitialState();
  void derive();
  /// The coordinates determine the points (M(q0) nonsingular), and a constrained initial state lies on its
  /// constraints, its velocity along them.
  void checkInitialState();
  GiNaC::exmap initialValues() const;
  GiNaC::ex atInitialState(const GiNaC::ex& e, const GiNaC::exmap& at) const;
  void checkMassMatrix(const GiNaC::exmap& at) const;
  void checkConstraintsAtStart(const GiNaC::exmap& at) const;

  SystemFile f_;
  const SymbolicOptions& options_;
  YamlReader r_;
  YAML::Node root_;
  SymbolicDerivation& d_;
  std::size_t dim_ = 2, n_ = 0;
  std::string components_;
  std::map<std::string, YAML::Node> names_;
  std::vector<Parameter> parameters_;
  /// The symbols each kind of expression may use: parameters alone (masses, sizes), with q and t (positions, U), and
  /// with q' and the inputs (forces).
  GiNaC::symtab of_parameters_, of_positions_, of_forces_;
  YAML::Node particles_, bodies_, tree_;
  std::vector<YAML::Node> stops_;  ///< each coordinate's `stops:` (its domain's ends one-sided), or none
  std::vector<GiNaC::ex> masses_;
  std::map<std::string, std::size_t> particle_index_, body_index_;
  std::vector<std::array<GiNaC::ex, 3>> forces_;  ///< on each particle, world components
  std::vector<GiNaC::ex> direct_;                 ///< generalised forces given as such, and the bodies' loads
};

}  // namespace lagrangian_sim
