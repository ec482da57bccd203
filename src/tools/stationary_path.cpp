// stationary_path: Hamilton's principle as a boundary-value problem. The path of a system from q(0) = q0 to
// q(T) = q1 that makes the discrete action stationary (stationary_path.h), its initial and final velocities, the
// action, and whether it is a minimum (least action) or a saddle (past a conjugate point).
//
//   rosrun lagrangian_sim stationary_path SYSTEM --from Q0 --to Q1 --time T [--steps N] [--guess straight|FILE]
//                                         [--csv OUT.csv] [--format text|yaml] [--max-iterations K]
//                                         [--param NAME=VALUE ...] [--option NAME=VALUE ...] [--spring-model MODEL]
//
// Q0 and Q1 are minimal coordinates, comma-separated (x,theta for the cart pendulum). --guess FILE starts Newton from
// a path in the --csv format (a header line, then t and q at each of the N + 1 points). No applied force. Exit status
// 0 on a stationary path, 2 with a message on any bad input or when Newton does not converge. No ROS master is needed.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/analyses/stationary_path.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "system_arguments.h"
#include "tool_main.h"

using namespace lagrangian_sim;

namespace
{
const char* const kUsage =
    "usage: stationary_path SYSTEM --from Q0 --to Q1 --time T [--steps N] [--guess straight|FILE] [--csv OUT.csv]\n"
    "                       [--format text|yaml] [--max-iterations K]\n"
    "                       [--param NAME=VALUE ...] [--option NAME=VALUE ...] [--spring-model MODEL]\n"
    "  SYSTEM: cart_pendulum, spring_pendulum, atwood_machine or a system file FILE.yaml; Q0, Q1: minimal coordinates, "
    "comma-separated\n";

Eigen::VectorXd toVector(const std::vector<double>& v)
{
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    out[static_cast<Eigen::Index>(i)] = v[i];
  return out;
}

std::vector<Eigen::VectorXd> readGuess(const std::string& file, int n)
{
  std::ifstream in(file);
  if (!in)
    throw std::invalid_argument("--guess '" + file + "': cannot be read");
  std::vector<Eigen::VectorXd> path;
  std::string line;
  std::getline(in, line);  // the header
  for (int row = 2; std::getline(in, line); ++row)
  {
    if (line.empty())
      continue;
    const std::vector<double> values = parseNumberList("--guess '" + file + "' line " + std::to_string(row), line);
    if (static_cast<int>(values.size()) != n + 1)
      throw std::invalid_argument("--guess '" + file + "' line " + std::to_string(row) + " has " +
                                  std::to_string(values.size()) + " values, expected t and " + std::to_string(n) +
                                  " coordinates");
    path.push_back(toVector(std::vector<double>(values.begin() + 1, values.end())));
  }
  return path;
}

std::string list(const Eigen::VectorXd& v)
{
  std::ostringstream out;
  out << std::setprecision(12) << "[";
  for (Eigen::Index i = 0; i < v.size(); ++i)
    out << (i ? ", " : "") << v[i];
  return out.str() + "]";
}

int run(int argc, char** argv)
{
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")
  {
    std::cout << kUsage;
    return argc < 2 ? 2 : 0;
  }
  const std::string system = argv[1];
  SystemArguments system_arguments;
  std::string from, to, time, guess = "straight", csv, format = "text";
  StationaryPathOptions options;
  bool have_from = false, have_to = false, have_time = false;
  for (int i = 2; i < argc; ++i)
  {
    const std::string arg = argv[i];
    const auto value = [&] { return flagValue(argc, argv, i); };
    if (system_arguments.take(argc, argv, i))
      continue;
    if (arg == "--from")
      from = value(), have_from = true;
    else if (arg == "--to")
      to = value(), have_to = true;
    else if (arg == "--time")
      time = value(), have_time = true;
    else if (arg == "--steps")
    {
      const double steps = parseNumber("--steps", value());
      if (steps != std::floor(steps) || steps < 2 || steps > 1e6)
        throw std::invalid_argument("--steps must be a whole number from 2 to 1e6, got " + std::to_string(steps));
      options.steps = static_cast<int>(steps);
    }
    else if (arg == "--max-iterations")
    {
      const double k = parseNumber("--max-iterations", value());
      if (k != std::floor(k) || k < 1 || k > 1e4)
        throw std::invalid_argument("--max-iterations must be a whole number from 1 to 1e4, got " + std::to_string(k));
      options.max_iterations = static_cast<int>(k);
    }
    else if (arg == "--guess")
      guess = value();
    else if (arg == "--csv")
      csv = value();
    else if (arg == "--format")
    {
      format = value();
      if (format != "text" && format != "yaml")
        throw std::invalid_argument("--format must be 'text' or 'yaml', got '" + format + "'");
    }
    else
      throw std::invalid_argument("unknown argument '" + arg + "'\n" + kUsage);
  }
  if (!have_from || !have_to || !have_time)
    throw std::invalid_argument(std::string("--from, --to and --time are required\n") + kUsage);

  const std::shared_ptr<const Model> model = system_arguments.model(system);
  const int n = model->coordinateCount();
  const Eigen::VectorXd q0 = toVector(parseNumberList("--from", from)), q1 = toVector(parseNumberList("--to", to));
  const SystemDescription& d = model->description();
  std::string names;
  for (const auto& c : d.coordinates)
    names += (names.empty() ? "" : ",") + c.name;
  for (const auto& [flag, q] : {std::make_pair("--from", &q0), std::make_pair("--to", &q1)})
    if (q->size() != n)
      throw std::invalid_argument(std::string(flag) + " has " + std::to_string(q->size()) + " coordinates; " + system +
                                  " has " + std::to_string(n) + " (" + names + ")");
  const double T = parseNumber("--time (s)", time);
  std::vector<Eigen::VectorXd> start;
  if (guess != "straight")
    start = readGuess(guess, n);

  const StationaryPath p = findStationaryPath(*model, q0, q1, T, start, options);
  if (!csv.empty())
  {
    std::ofstream out(csv);
    if (!out)
      throw std::invalid_argument("--csv '" + csv + "': cannot be written");
    out << "t," << names << "\n" << std::setprecision(17);
    for (std::size_t k = 0; k < p.path.size(); ++k)
    {
      out << p.time_step * static_cast<double>(k);
      for (Eigen::Index j = 0; j < n; ++j)
        out << "," << p.path[k][j];
      out << "\n";
    }
  }
  if (format == "yaml")
  {
    std::cout << std::setprecision(12) << "initial_velocity: " << list(p.initial_velocity) << "\n"
              << "final_velocity: " << list(p.final_velocity) << "\n"
              << "action: " << p.action << "\n"
              << "residual: " << p.residual << "\n"
              << "negative_eigenvalues: " << p.negative_eigenvalues << "\n"
              << "steps: " << options.steps << "\n"
              << "converged: " << (p.converged ? "true" : "false") << "\n";
  }
  else
  {
    std::cout << std::setprecision(12) << "Stationary path of " << system << " (" << names << ") from " << list(q0)
              << " to " << list(q1) << " in T = " << T << " s, N = " << options.steps << " steps (h = " << p.time_step
              << " s)\n"
              << "  initial velocity: " << list(p.initial_velocity) << "\n"
              << "  final velocity: " << list(p.final_velocity) << "\n"
              << "  action S = " << p.action << " J s\n"
              << "  " << p.message << "\n";
  }
  if (!p.converged)
  {
    std::cerr << "stationary_path: " << p.message << "\n";
    return 2;
  }
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  urdfAsSystem(argc, argv);
  return toolMain("stationary_path", [&] { return run(argc, argv); });
}
