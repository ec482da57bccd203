// A system file's rigid bodies: in the notes' plane a centre of mass, an angle and a moment of inertia; in space a
// centre of mass, an orientation (a sequence of rotations about the body's axes, or a rotation matrix) and an inertia
// tensor about the centre in body axes; either with its inertia following from a shape. And the loads on them.
#include <array>
#include <cmath>
#include <sstream>

#include <Eigen/Dense>

#include "lagrangian_sim/model/inertia.h"
#include "system_file_reader.h"

namespace lagrangian_sim
{
using GiNaC::ex;

namespace
{
// The inertia tensor (ixx, iyy, izz, ixy, ixz, iyz) as a row-major symmetric matrix.
std::array<ex, 9> inertiaMatrix(const std::array<ex, 6>& i)
{
  return {i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]};
}

}  // namespace

void SystemFileReader::readBodies()
{
  // The centre of mass moves as a particle of the body's mass (listed after the particles); the body's turning adds
  // I phi'^2 / 2 to T in the plane, Omega^T I Omega / 2 in space.
  bodies_ = root_["bodies"] ? root_["bodies"] : YAML::Node(YAML::NodeType::Sequence);
  if (!bodies_.IsSequence())
    r_.fail(bodies_, dim_ == 2 ? "bodies must be a list of {name, mass, position, angle, inertia or shape}"
                               : "bodies must be a list of {name, mass, position, orientation or rotation, inertia "
                                 "or shape}");
  for (std::size_t b = 0; b < bodies_.size(); ++b)
  {
    const YAML::Node body = bodies_[b];
    const std::string what = YamlReader::entry(body, "body", b);
    if (dim_ == 2)
      r_.keys(body, what, {"name", "mass", "position", "angle", "inertia", "shape", "description"});
    else
      r_.keys(body, what, {"name", "mass", "position", "orientation", "rotation", "inertia", "shape", "description"});
    for (const char* key : {"name", "mass", "position"})
      if (!body[key])
        r_.fail(body, what + " has no " + key);
    if (dim_ == 2 && !body["angle"])
      r_.fail(body, what + " has no angle");
    if (dim_ == 3 && !body["orientation"] == !body["rotation"])
      r_.fail(body, what + (body["orientation"] ? " has both orientation and rotation: give one"
                                                : " has no orientation (a list of rotations about its own axes, "
                                                  "[{z: psi}, {x: theta}, {z: phi}]) nor rotation (a 3x3 matrix)"));
    if (!body["inertia"] && !body["shape"])
      r_.fail(body, what + " has neither inertia (about its centre of mass, kg m^2) nor a shape it follows from");
    const std::string name = r_.name(body["name"], what + ": name");
    claim(name, body["name"]);
    body_index_[name] = b;
    d_.body_names.push_back(name);
    masses_.push_back(r_.expression(body["mass"], "body '" + name + "': mass", of_parameters_));
    if (dim_ == 2)
      readPlanarBody(body, name);
    else
      readSpatialBody(body, name);
  }
}

void SystemFileReader::readPlanarBody(const YAML::Node& body, const std::string& name)
{
  const std::string of = "body '" + name + "': ";
  const YAML::Node position = body["position"];
  if (!position.IsSequence() || position.size() != 2)
    r_.fail(position, of + "position must be [x, y] (its centre of mass in the notes' plane, e_y up)");
  d_.positions.push_back({r_.expression(position[0], of + "position x", of_positions_),
                          r_.expression(position[1], of + "position y", of_positions_), ex(0)});
  d_.body_angles.push_back(r_.expression(body["angle"], of + "angle", of_positions_));
  BodyInfo info{name, body["description"] ? r_.text(body["description"], of + "description") : "", BodyInfo::kNone};
  std::array<ex, 3> size{ex(0), ex(0), ex(0)};
  ex inertia = 0;
  if (const YAML::Node shape = body["shape"])
  {
    if (!shape.IsMap() || shape.size() != 1)
      r_.fail(shape, of + "shape must be one of {rod: length}, {disk: radius}, {box: [width, height]}");
    const std::string kind = r_.text(shape.begin()->first, of + "shape");
    const YAML::Node value = shape.begin()->second;
    const ex& m = masses_.back();
    if (kind == "rod" || kind == "disk")
    {
      size[0] = r_.expression(value, of + "shape " + kind, of_parameters_);
      info.shape = kind == "rod" ? BodyInfo::kRod : BodyInfo::kDisk;
      inertia = kind == "rod" ? m * size[0] * size[0] / 12 : m * size[0] * size[0] / 2;
    }
    else if (kind == "box")
    {
      if (!value.IsSequence() || value.size() != 2)
        r_.fail(value, of + "shape box must be [width, height] (along the body's x and y axes)");
      for (std::size_t c = 0; c < 2; ++c)
        size[c] = r_.expression(value[c], of + "shape box", of_parameters_);
      info.shape = BodyInfo::kBox;
      inertia = m * (size[0] * size[0] + size[1] * size[1]) / 12;
    }
    else
      r_.fail(shape, of + "unknown shape '" + kind + "': rod (length), disk (radius) or box ([width, height])");
  }
  // A given inertia wins over the shape's (which is then drawing only): a rod with a bob on its end, say.
  if (body["inertia"])
    inertia = r_.expression(body["inertia"], of + "inertia", of_parameters_);
  d_.body_inertias.push_back(inertia);
  f_.bodies.push_back(info);
  f_.body_sizes.push_back(size);
}

void SystemFileReader::readSpatialBody(const YAML::Node& body, const std::string& name)
{
  const std::string of = "body '" + name + "': ";
  const YAML::Node position = body["position"];
  if (!position.IsSequence() || position.size() != 3)
    r_.fail(position, of + "position must be [x, y, z] (its centre of mass in world axes, e_z up)");
  std::array<ex, 3> centre;
  for (std::size_t c = 0; c < 3; ++c)
    centre[c] = r_.expression(position[c], of + "position " + std::string(1, char('x' + c)), of_positions_);
  d_.positions.push_back(centre);
  readOrientation(body, of);
  BodyInfo info{name, body["description"] ? r_.text(body["description"], of + "description") : "", BodyInfo::kNone};
  info.spatial = true;
  std::array<ex, 3> size{ex(0), ex(0), ex(0)};
  std::array<ex, 6> inertia{ex(0), ex(0), ex(0), ex(0), ex(0), ex(0)};
  if (const YAML::Node shape = body["shape"])
    inertia = readSpatialShape(shape, of, masses_.back(), info, size);
  // A given inertia wins over the shape's (which is then drawing only).
  if (const YAML::Node given = body["inertia"])
  {
    r_.keys(given, of + "inertia", {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"});
    const char* keys[6] = {"ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
    for (int k = 0; k < 6; ++k)
    {
      if (k < 3 && !given[keys[k]])
        r_.fail(given, of + "inertia has no " + keys[k] +
                           " (the tensor about the centre of mass in body axes: ixx, iyy, izz, and ixy, ixz, iyz "
                           "where they are not zero, as URDF's <inertia>)");
      inertia[k] = given[keys[k]] ? r_.expression(given[keys[k]], of + "inertia " + keys[k], of_parameters_) : ex(0);
    }
  }
  d_.body_inertia_tensors.push_back(inertiaMatrix(inertia));
  f_.bodies.push_back(info);
  f_.body_sizes.push_back(size);
}

void SystemFileReader::readOrientation(const YAML::Node& body, const std::string& of)
{
  std::array<ex, 9> rotation;
  if (const YAML::Node sequence = body["orientation"])
  {
    // Rotations about the body's own axes in turn (intrinsic): [{z: psi}, {x: theta}, {z: phi}], Z-X-Z Euler angles.
    if (!sequence.IsSequence() || sequence.size() == 0)
      r_.fail(sequence, of + "orientation must be a list of rotations about the body's own axes, each {x: angle}, "
                             "{y: angle} or {z: angle}: [{z: psi}, {x: theta}, {z: phi}] for Z-X-Z Euler angles");
    std::vector<std::pair<int, ex>> turns;
    rotation = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (std::size_t i = 0; i < sequence.size(); ++i)
    {
      const YAML::Node turn = sequence[i];
      const std::string which = of + "orientation[" + std::to_string(i) + "]";
      if (!turn.IsMap() || turn.size() != 1)
        r_.fail(turn, which + " must be one rotation, {x: angle}, {y: angle} or {z: angle}");
      const std::string axis = r_.text(turn.begin()->first, which);
      if (axis != "x" && axis != "y" && axis != "z")
        r_.fail(turn.begin()->first, which + ": unknown axis '" + axis + "' (x, y or z: the body's own axes)");
      turns.emplace_back(axis[0] - 'x', r_.expression(turn.begin()->second, which + " " + axis, of_positions_));
      rotation = rotationProduct(rotation, elementaryRotation(turns.back().first, turns.back().second));
    }
    d_.body_rotations.push_back(rotation);
    d_.body_angular_velocities.push_back(sequenceAngularVelocity(turns, d_));
    d_.body_rotation_matrices.push_back(false);
    return;
  }
  const YAML::Node matrix = body["rotation"];
  const std::string bad = of +
                          "rotation must be a 3x3 matrix of expressions, [[r11, r12, r13], [r21, r22, r23], "
                          "[r31, r32, r33]], whose columns are the body's axes in world axes";
  if (!matrix.IsSequence() || matrix.size() != 3)
    r_.fail(matrix, bad);
  for (std::size_t r = 0; r < 3; ++r)
  {
    if (!matrix[r].IsSequence() || matrix[r].size() != 3)
      r_.fail(matrix[r], bad);
    for (std::size_t c = 0; c < 3; ++c)
      rotation[3 * r + c] = r_.expression(
          matrix[r][c], of + "rotation[" + std::to_string(r) + "][" + std::to_string(c) + "]", of_positions_);
  }
  d_.body_rotations.push_back(rotation);
  d_.body_angular_velocities.push_back(matrixAngularVelocity(rotation, d_));
  d_.body_rotation_matrices.push_back(true);
}

std::array<ex, 6> SystemFileReader::readSpatialShape(const YAML::Node& shape, const std::string& of, const ex& m,
                                                     BodyInfo& info, std::array<ex, 3>& size)
{
  const std::string shapes =
      "rod: length (along its z axis), disk: radius (its axle along z), cylinder: {radius, length} (along z), "
      "sphere: radius, box: [a, b, c] (along x, y, z)";
  if (!shape.IsMap() || shape.size() != 1)
    r_.fail(shape, of + "shape must be one of " + shapes);
  const std::string kind = r_.text(shape.begin()->first, of + "shape");
  const YAML::Node value = shape.begin()->second;
  const auto scalar = [&] { return r_.expression(value, of + "shape " + kind, of_parameters_); };
  if (kind == "rod")
  {
    info.shape = BodyInfo::kRod;
    size[0] = scalar();
    const ex i = m * size[0] * size[0] / 12;
    return {i, i, ex(0), ex(0), ex(0), ex(0)};
  }
  if (kind == "disk")
  {
    info.shape = BodyInfo::kDisk;
    size[0] = scalar();
    return {m * size[0] * size[0] / 4, m * size[0] * size[0] / 4, m * size[0] * size[0] / 2, ex(0), ex(0), ex(0)};
  }
  if (kind == "sphere")
  {
    info.shape = BodyInfo::kSphere;
    size[0] = scalar();
    const ex i = 2 * m * size[0] * size[0] / 5;
    return {i, i, i, ex(0), ex(0), ex(0)};
  }
  if (kind == "cylinder")
  {
    r_.keys(value, of + "shape cylinder", {"radius", "length"});
    for (const char* key : {"radius", "length"})
      if (!value[key])
        r_.fail(value, of + "shape cylinder has no " + key + " ({radius, length}, its axis along the body's z)");
    info.shape = BodyInfo::kCylinder;
    size[0] = r_.expression(value["radius"], of + "shape cylinder radius", of_parameters_);
    size[1] = r_.expression(value["length"], of + "shape cylinder length", of_parameters_);
    const ex across = m * (3 * size[0] * size[0] + size[1] * size[1]) / 12;
    return {across, across, m * size[0] * size[0] / 2, ex(0), ex(0), ex(0)};
  }
  if (kind == "box")
  {
    if (!value.IsSequence() || value.size() != 3)
      r_.fail(value, of + "shape box must be [a, b, c] (its edges along the body's x, y and z axes)");
    for (std::size_t c = 0; c < 3; ++c)
      size[c] = r_.expression(value[c], of + "shape box", of_parameters_);
    info.shape = BodyInfo::kBox;
    const ex a2 = size[0] * size[0], b2 = size[1] * size[1], c2 = size[2] * size[2];
    return {m * (b2 + c2) / 12, m * (a2 + c2) / 12, m * (a2 + b2) / 12, ex(0), ex(0), ex(0)};
  }
  r_.fail(shape, of + "unknown shape '" + kind + "': " + shapes);
}

void SystemFileReader::readBodyLoad(const YAML::Node& in, const std::string& what)
{
  const std::string body = r_.text(in["body"], what + ": body");
  const auto it = body_index_.find(body);
  if (it == body_index_.end())
    r_.fail(in["body"], what + ": no body is named '" + body + "'");
  if (in["point"] && !in["force"])
    r_.fail(in["point"], what + ": point goes with force (a torque acts about the centre of mass)");
  // A list of dim_ expressions (2 in the plane, 3 in space) of the given symbols, or zeros where the key is absent.
  const auto vector = [&](const char* key, const std::string& form, const GiNaC::symtab& known)
  {
    std::array<ex, 3> out{ex(0), ex(0), ex(0)};
    const YAML::Node given = in[key];
    if (!given)
      return out;
    if (!given.IsSequence() || given.size() != dim_)
      r_.fail(given, what + ": " + key + " must be " + form);
    for (std::size_t c = 0; c < dim_; ++c)
      out[c] = r_.expression(given[c], what + ": " + key, known);
    return out;
  };
  if (dim_ == 2)
  {
    if (in["body_torque"])
      r_.fail(in["body_torque"], what + ": body_torque is for bodies in space; in the plane, torque is about e_z");
    // A force at a point of the body (its own axes; default the centre of mass) and a torque about its centre.
    const auto force = vector("force", "[F_x, F_y] (world components in the notes' plane)", of_forces_);
    const auto point = vector("point", "[x, y] in the body's own axes, from its centre of mass", of_parameters_);
    const ex torque = in["torque"] ? r_.expression(in["torque"], what + ": torque", of_forces_) : ex(0);
    addBodyLoad(d_, it->second, {force[0], force[1]}, {point[0], point[1]}, torque, direct_);
    return;
  }
  const auto force = vector("force", "[F_x, F_y, F_z] (world components)", of_forces_);
  const auto point = vector("point", "[x, y, z] in the body's own axes, from its centre of mass", of_parameters_);
  const auto torque = vector("torque", "[tau_x, tau_y, tau_z] (world components)", of_forces_);
  const auto body_torque = vector("body_torque", "[tau_x, tau_y, tau_z] (in the body's own axes)", of_forces_);
  addSpatialBodyLoad(d_, it->second, force, point, torque, body_torque, direct_);
}

void SystemFileReader::checkBodyInertias(const GiNaC::exmap& at) const
{
  for (std::size_t b = 0; b < d_.body_rotations.size(); ++b)
  {
    const YAML::Node body = bodies_[b];
    const std::string of = "body '" + d_.body_names[b] + "': ";
    Eigen::Matrix3d rotation;
    std::array<double, 6> inertia;
    const int entry[6] = {0, 4, 8, 1, 2, 5};  // ixx, iyy, izz, ixy, ixz, iyz of the row-major tensor
    for (int k = 0; k < 6; ++k)
      inertia[k] = realValueAt(d_.body_inertia_tensors[b][entry[k]], at);
    for (int k = 0; k < 9; ++k)
      rotation(k / 3, k % 3) = realValueAt(d_.body_rotations[b][k], at);
    const std::string violation = inertiaViolation(inertia);
    if (!violation.empty())
      r_.fail(body["inertia"] ? body["inertia"] : body["shape"], of + violation);
    // R(q0) a rotation: orthonormal, determinant +1 (a quaternion's R only on its unit sphere: the initial state).
    const double off = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (!rotation.allFinite() || !(off <= kInitialStateTolerance) || !(rotation.determinant() > 0.0))
    {
      std::ostringstream msg;
      msg << of << (body["rotation"] ? "rotation" : "orientation")
          << " is no rotation at the initial state: |R^T R - 1| = " << off << ", det R = " << rotation.determinant()
          << " (a rotation matrix is orthonormal with determinant +1)";
      r_.fail(body["rotation"] ? body["rotation"] : body["orientation"], msg.str());
    }
  }
}

}  // namespace lagrangian_sim
