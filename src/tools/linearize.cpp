// linearize: the linearised equations of motion x' = A x + B u of a system about a state (linearization.h): exact
// (the derivatives of q'', differentiated symbolically and compiled), at any state, with the eigenvalues of A; or, with
// --symbolic, A and B in the notes' symbols from the symbolic derivation: general in q and q' without --position and
// --velocity, else with the values given substituted (--position alone: at rest), which at an equilibrium is the
// textbook's form.
//
//   rosrun lagrangian_sim linearize SYSTEM [--position Q] [--velocity V] [--input U] [--format text|yaml]
//                                   [--symbolic] [--param NAME=VALUE ...] [--option NAME=VALUE ...]
//                                   [--spring-model MODEL]
//
// Q, V: minimal coordinates and rates, comma-separated (default: the system's default position, at rest); U: the
// force topic's components, then one generalised force per coordinate (default: zero). x = (q, q'). Exit status 0,
// or 2 with a message on any bad input. No ROS master is needed.
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "lagrangian_sim/analyses/linearization.h"
#include "lagrangian_sim/model/parameter_source.h"
#include "lagrangian_sim/symbolic/equation_text.h"
#include "lagrangian_sim/symbolic/system_file.h"
#include "lagrangian_sim/built_in_systems/registry.h"
#include "system_arguments.h"
#include "tool_main.h"

using namespace lagrangian_sim;

namespace
{
const char* const kUsage =
    "usage: linearize SYSTEM [--position Q] [--velocity V] [--input U] [--format text|yaml] [--symbolic]\n"
    "                 [--param NAME=VALUE ...] [--option NAME=VALUE ...] [--spring-model MODEL]\n"
    "  SYSTEM: cart_pendulum, spring_pendulum, atwood_machine or a system file FILE.yaml; Q, V: minimal coordinates "
    "and rates, comma-separated\n"
    "  (default: the default position, at rest); U: the force topic's components, then one generalised force per\n"
    "  coordinate (default: zero)\n";

std::string names(const std::vector<std::string>& v)
{
  std::string out;
  for (const auto& s : v)
    out += (out.empty() ? "" : ", ") + s;
  return out;
}

template <class Row>
void printMatrix(std::ostream& out, const char* name, const std::vector<Row>& rows, const std::string& indent)
{
  out << indent << name << ":\n";
  for (const Row& r : rows)
  {
    out << indent << "  - [";
    for (std::size_t j = 0; j < r.size(); ++j)
      out << (j ? ", " : "") << r[j];
    out << "]\n";
  }
}

std::vector<std::vector<double>> rows(const Eigen::MatrixXd& m)
{
  std::vector<std::vector<double>> out(m.rows(), std::vector<double>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      out[i][j] = m(i, j);
  return out;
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
  std::string position, velocity, input, format = "text";
  bool symbolic = false;
  for (int i = 2; i < argc; ++i)
  {
    const std::string arg = argv[i];
    const auto value = [&] { return flagValue(argc, argv, i); };
    if (system_arguments.take(argc, argv, i))
      continue;
    if (arg == "--position")
      position = value();
    else if (arg == "--velocity")
      velocity = value();
    else if (arg == "--input")
      input = value();
    else if (arg == "--symbolic")
      symbolic = true;
    else if (arg == "--format")
    {
      format = value();
      if (format != "text" && format != "yaml")
        throw std::invalid_argument("--format must be 'text' or 'yaml', got '" + format + "'");
    }
    else
      throw std::invalid_argument("unknown argument '" + arg + "'\n" + kUsage);
  }

  const std::shared_ptr<const Model> model = system_arguments.model(system);
  const SystemDescription& d = model->description();
  const int n = model->coordinateCount(), m = model->inputCount();
  std::vector<std::string> coordinates;
  for (const auto& c : d.coordinates)
    coordinates.push_back(c.name);
  const auto read =
      [&](const std::string& text, const char* flag, int expected, const std::string& layout, Eigen::VectorXd& to)
  {
    if (text.empty())
      return false;
    const std::vector<double> v = parseNumberList(flag, text);
    if (static_cast<int>(v.size()) != expected)
      throw std::invalid_argument(std::string(flag) + " has " + std::to_string(v.size()) + " entries; " + system +
                                  " needs " + std::to_string(expected) + " (" + layout + ")");
    to = Eigen::Map<const Eigen::VectorXd>(v.data(), expected);
    return true;
  };
  State state{Eigen::Map<const Eigen::VectorXd>(d.default_position.data(), n), Eigen::VectorXd::Zero(n)};
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m + n);
  const bool have_position = read(position, "--position", n, names(coordinates), state.position);
  const bool have_velocity = read(velocity, "--velocity", n, names(coordinates), state.velocity);
  std::vector<std::string> inputs;
  for (const auto& c : d.inputs)
    inputs.push_back(c.name);
  for (const auto& c : coordinates)
    inputs.push_back("Q_" + c);
  read(input, "--input", m + n, names(inputs), u);

  if (symbolic && isSystemFilePath(system))
    throw std::invalid_argument("--symbolic takes a built-in system; for a system file, `equations " + system +
                                "` prints its equations");
  if (symbolic)
  {
    std::map<std::string, std::string> options;
    for (const auto& o : d.options)
      options[o.name] = o.value;
    std::map<std::string, double> at;
    for (int j = 0; j < n; ++j)
    {
      if (have_position)
        at[coordinates[j]] = state.position[j];
      if (have_velocity || have_position)  // a position alone: at rest, as without --symbolic
        at[coordinates[j] + "_dot"] = state.velocity[j];
    }
    const LinearizationText t = deriveLinearizationText(system, options, at);
    if (format == "yaml")
    {
      std::cout << "state_names: [" << names(t.state_names) << "]\ninput_names: [" << names(t.input_names) << "]\n";
      std::vector<std::vector<std::string>> a = t.a, b = t.b;
      for (auto* matrix : {&a, &b})
        for (auto& row : *matrix)
          for (auto& e : row)
            e = "\"" + e + "\"";
      printMatrix(std::cout, "a", a, "");
      printMatrix(std::cout, "b", b, "");
    }
    else
    {
      std::cout << "Linearisation of " << system << " in symbols, x = (" << names(t.state_names) << "), u = ("
                << names(t.input_names) << ")" << (at.empty() ? std::string() : ", at the state given") << "\n"
                << "  A[i][j] = d(x_i)'/d(x_j), B[i][k] = d(x_i)'/d(u_k); the zero entries left out\n";
      for (const auto& [name, matrix] : {std::make_pair("A", &t.a), std::make_pair("B", &t.b)})
        for (std::size_t i = 0; i < matrix->size(); ++i)
          for (std::size_t j = 0; j < (*matrix)[i].size(); ++j)
            if ((*matrix)[i][j] != "0")
              std::cout << "  " << name << "[" << t.state_names[i] << "]["
                        << (name == std::string("A") ? t.state_names[j] : t.input_names[j]) << "] = " << (*matrix)[i][j]
                        << "\n";
    }
    return 0;
  }

  const Linearization lin = linearize(*model, 0.0, state, Input{u.head(m), u.tail(n)});
  std::cout << std::setprecision(12);
  if (format == "yaml")
  {
    std::cout << "state_names: [" << names(lin.state_names) << "]\ninput_names: [" << names(lin.input_names) << "]\n";
    printMatrix(std::cout, "a", rows(lin.a), "");
    printMatrix(std::cout, "b", rows(lin.b), "");
    std::cout << "eigenvalues_real: [";
    for (Eigen::Index i = 0; i < lin.eigenvalues.size(); ++i)
      std::cout << (i ? ", " : "") << lin.eigenvalues[i].real();
    std::cout << "]\neigenvalues_imag: [";
    for (Eigen::Index i = 0; i < lin.eigenvalues.size(); ++i)
      std::cout << (i ? ", " : "") << lin.eigenvalues[i].imag();
    std::cout << "]\n";
    return 0;
  }
  const Eigen::IOFormat fmt(8, 0, "  ", "\n", "    ", "");
  const auto list = [](const Eigen::VectorXd& v)
  {
    std::ostringstream out;
    out << std::setprecision(12);
    for (Eigen::Index i = 0; i < v.size(); ++i)
      out << (i ? ", " : "") << v[i];
    return out.str();
  };
  std::cout << "Linearisation of " << system << " about q = (" << list(state.position) << "), q' = ("
            << list(state.velocity) << ")\n  x = (" << names(lin.state_names) << "), u = (" << names(lin.input_names)
            << ")\n  A =\n"
            << lin.a.format(fmt) << "\n  B =\n"
            << lin.b.format(fmt) << "\n  eigenvalues of A:\n";
  for (Eigen::Index i = 0; i < lin.eigenvalues.size(); ++i)
    std::cout << "    " << lin.eigenvalues[i].real() << (lin.eigenvalues[i].imag() < 0 ? " - " : " + ")
              << std::abs(lin.eigenvalues[i].imag()) << " i\n";
  return 0;
}
}  // namespace

int main(int argc, char** argv)
{
  urdfAsSystem(argc, argv);
  return toolMain("linearize", [&] { return run(argc, argv); });
}
