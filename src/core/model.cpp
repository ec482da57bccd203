#include "lagrangian_sim/model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace lagrangian_sim
{
namespace
{
template <class NameOf>
void checkVector(const SystemDescription& d, const char* what, const Eigen::VectorXd& v, int expected,
                 bool empty_allowed, const NameOf& name_of)
{
  if (!(v.size() == expected || (empty_allowed && v.size() == 0)))
  {
    std::ostringstream msg;
    msg << d.name << ": " << what << " has " << v.size() << " entries, expected " << expected;
    throw std::invalid_argument(msg.str());
  }
  for (int i = 0; i < v.size(); ++i)
  {
    if (std::isfinite(v[i]))
      continue;
    std::ostringstream msg;
    msg << d.name << ": " << what << " '" << name_of(i) << "' is " << v[i] << ", expected a finite number";
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

void Model::checkInput(const Input& input) const
{
  const SystemDescription& d = description();
  checkVector(d, "applied force input", input.applied, inputCount(), false, [&](int i) { return d.inputs[i].name; });
  checkVector(d, "generalized force", input.generalized, dof(), true,
              [&](int i) { return std::string("Q_") + d.coordinates[i].name; });
}

Input Model::zeroInput() const
{
  return Input{Eigen::VectorXd::Zero(inputCount()), Eigen::VectorXd::Zero(dof())};
}

}  // namespace lagrangian_sim
