// A system described in a YAML file, in the notes' terms (docs/system_files.md lists every key): its
// parameters, coordinates, particles with their masses and positions r_i(q, t) (in the notes' plane, e_y up, or in
// space, z up), rigid bodies (an angle in the plane, an orientation in space), the potential U(q, t), any further L(q,
// q', t), inputs (each a force on a particle in world components, or generalised forces) and holonomic constraints f(q)
// = 0 kept with multipliers. The expressions are read by GiNaC's parser, and the derivation is the one the built-in
// systems' equations come from (completeDerivation). Everything is validated before anything is derived, with the file,
// line and column in every message.
#pragma once

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "lagrangian_sim/model/compiled_model.h"
#include "lagrangian_sim/model/formulation.h"
#include "lagrangian_sim/model/kinematic_tree.h"
#include "lagrangian_sim/presentation/presentation.h"
#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/symbolic/symbolic_derivation.h"

namespace lagrangian_sim
{
/// One expression of a file as read, and where it stands: "<file>:<line>:<column>: <key>".
struct SystemFileExpression
{
  std::string place;
  GiNaC::ex expression;
};

struct SystemFile
{
  std::string source;                    ///< the file, as messages name it
  SymbolicDerivation derivation;         ///< with the parameters as symbols (options.values substituted, if any)
  std::vector<double> parameter_values;  ///< the file's value of each of derivation.parameters
  std::vector<double> initial_position;  ///< minimal coordinates (zeros when the file gives none)
  std::vector<double> initial_velocity;
  std::vector<std::array<double, 2>> domains;  ///< each coordinate's [lo, hi] (+-inf when the file gives none)
  std::string description;
  /// What the reader let pass but the user should hear (a URDF's UrdfRobot::warnings): the node logs each as a
  /// warning, the tools print each on stderr.
  std::vector<std::string> warnings;
  /// As data, for the model's description: name, symbol, unit, the file's value as default and value, domain
  /// (positive, non-negative or finite, from min), description; and each one's min (-inf when the file gives none).
  std::vector<ParameterDescription> parameters;
  std::vector<double> parameter_mins;
  std::vector<CoordinateInfo> coordinates;
  std::vector<ParticleInfo> particles;
  std::vector<InputInfo> inputs;
  std::vector<GiNaC::ex> masses;  ///< m_i of the particles, then of the bodies, in the parameters' symbols
  /// The rigid bodies (derivation.body_names; body_angles and body_inertias in the plane, body_rotations and
  /// body_inertia_tensors in space), and each one's shape's size in the parameters' symbols (BodyInfo::size).
  std::vector<BodyInfo> bodies;
  std::vector<std::array<GiNaC::ex, 3>> body_sizes;
  /// Rods drawn between two particles (by name; empty for the origin O): the markers, not the physics.
  std::vector<std::array<std::string, 2>> links;
  /// What each of derivation.constraints is (the file's `description`, or empty).
  std::vector<std::string> constraint_descriptions;
  /// What each constraint's reported force is (the file's `force`, or empty: the default, along the unit normal).
  std::vector<std::string> constraint_force_descriptions;
  /// What each of derivation.unilateral_names is (the file's `description`, or empty).
  std::vector<std::string> unilateral_descriptions;
  /// What each one's reported force is (the file's `force`, or empty).
  std::vector<std::string> unilateral_force_descriptions;
  /// The same for each of derivation.velocity_constraint_names.
  std::vector<std::string> velocity_constraint_descriptions, velocity_constraint_force_descriptions;
  /// A kinematic tree (the file's `tree:`; no links otherwise), in the parameters' symbols: its joints are the
  /// coordinates, its links the bodies (in space), U their weight in `gravity`. Its model comes from the tree's
  /// recursions (tree_programs.h).
  BasicKinematicTree<GiNaC::ex> tree;
  /// The tf frames where the front end gives them (a URDF's links, as robot_state_publisher's); empty: a frame at
  /// each particle and at each body's centre of mass.
  std::vector<FrameInfo> frames;
  /// Joints that follow a coordinate (a URDF's <mimic> joints), for joint_states.
  std::vector<SystemDescription::FollowingJoint> following_joints;
  /// Whether `derivation` holds the equations derived from L: every file's but a tree's, which deriveTreeFile derives
  /// when asked (its model needs only the recursions).
  bool derived = true;
  /// Every expression the file gives, in its order: a failure found later (while deriving, or compiling at other
  /// parameter values) is named by the first of them that fails the same way on its own.
  std::vector<SystemFileExpression> expressions;
};

/// The largest tree whose printed equations (systemFileEquationText, the equations tool) are derived from L; a
/// larger tree's are printed as its recursions (treeEquationText).
constexpr std::size_t kDerivedTreeJoints = 6;

/// The largest system file read, in bytes (1 MiB); each expression in it has the limits of expression_parser.h.
constexpr std::size_t kMaxSystemFileSize = 1 << 20;

/// The file a `package://<package>/<path>` URL names, found as rospack finds packages (along ROS_PACKAGE_PATH, then
/// <prefix>/share/<package> of CMAKE_PREFIX_PATH) without ROS; any other text as it is. Throws std::invalid_argument
/// when the package is not found.
std::string resolvePackageUrl(const std::string& url);

/// The text of the file `path` (a path or package:// URL); throws std::invalid_argument when it cannot be read or is
/// larger than `limit` bytes (the limit on `what`, which the message names).
std::string readFileText(const std::string& path, std::size_t limit, const std::string& what);

/// Reads, validates and derives the system in `path` (a path or package:// URL; a URDF where it ends in .urdf:
/// readUrdfSystemFile, its errors naming the URDF's element). Throws std::invalid_argument
/// "<path>:<line>:<column>: ..." on a YAML syntax error, a missing or unknown key, an expression that does not parse
/// (naming its key), an unknown symbol (naming it and the known ones), a duplicate name, a wrong number of components,
/// a parameter below its min, a mass matrix that is singular at the initial state, or a constrained initial state off
/// its constraints (f(q0) = 0 and G q0' = 0 to 1e-9 relative).
SystemFile readSystemFile(const std::string& path, const SymbolicOptions& options = {});
/// The same from the file's text; `source` names it in messages.
SystemFile parseSystemFile(const std::string& text, const std::string& source, const SymbolicOptions& options = {});

/// The system as a Model that the core's integrators run: T, U, L, M(q), h, Q and the partials the integrators
/// need, differentiated symbolically and compiled once (compileExpressions) at the parameters' values in
/// f.parameter_values (a caller may set them, each checked against its min here). Throws std::invalid_argument naming
/// a parameter below its min or an expression that does not compile.
std::shared_ptr<const CompiledModel> compileSystemModel(const SystemFile& f);

/// Derives a tree file's equations from L (f.derived afterwards): its links as bodies in space, their rotations and
/// centres by the tree's kinematics in symbols. For the printed equations, and the symbolic route that tests the
/// recursions; the time it takes grows quickly with the tree (a few hundred ms at six joints in space). Nothing for
/// a file already derived. `options` as readSystemFile's.
void deriveTreeFile(SystemFile& f, const SymbolicOptions& options = {});

/// The same by the symbolic route (L differentiated and compiled, compilePrograms) for a file whose derivation holds
/// its equations (f.derived): for a tree, the test oracle of its recursions.
std::shared_ptr<const CompiledModel> compileDerivedModel(const SystemFile& f);

/// The equations of a tree too large to derive from L (f.derived false), as get_equations and the equations tool
/// print them: T, U and L as sums over the links of named quantities (each link's velocities, by the recursions
/// that compute them), the equations of motion as the recursive Newton-Euler algorithm's residuals, and the size
/// of the programs that evaluate them. Bounded by the tree's size (a few lines per link).
EquationText treeEquationText(const SystemFile& f);

/// The file's equations as text: its derivation's (SymbolicDerivation::text); for a tree of at most
/// kDerivedTreeJoints joints the same after deriveTreeFile, for a larger one treeEquationText.
EquationText systemFileEquationText(const SystemFile& f);

/// How the file's system is shown: a sphere per particle (of its mass at the parameters' values) and its links.
Presentation compileSystemPresentation(const SystemFile& f);

/// The file's system as a node runs it: its model (compileSystemModel), the same as the constrained formulation when
/// the file keeps constraints (null otherwise), and its presentation.
Formulations compileSystemFormulations(const SystemFile& f);

/// f.parameter_values from `source` (a node's private parameters, a tool's --param), the file's values as defaults;
/// compileSystemModel checks them.
void readParameterValues(SystemFile& f, ParameterSource& source);

/// Each of the file's warnings on `out`, a line "warning: ..." each: how the command-line tools say them.
void printWarnings(const SystemFile& file, std::ostream& out = std::cerr);

/// The model a command-line tool names: a system file (isSystemFilePath; its parameters from `source`, the file's
/// values as defaults, its warnings printed) or a built-in system (makeModel). Throws std::invalid_argument like
/// those.
std::shared_ptr<const Model> makeToolModel(const std::string& system, ParameterSource& source);

/// The same with both formulations and the presentation (makeFormulations, or compileSystemFormulations).
Formulations makeToolFormulations(const std::string& system, ParameterSource& source);

/// Whether a command-line argument names a system file rather than a built-in system (it ends in .yaml or .yml, or
/// in .urdf: a robot's URDF, read as a tree file by urdfSystemFile).
bool isSystemFilePath(const std::string& argument);

}  // namespace lagrangian_sim
