// A kinematic tree of rigid bodies in space: each link placed relative to its parent (or the fixed world) by a joint
// that one coordinate moves, a turn about an axis or a slide along it, and the links' poses in world axes. Its
// equations come from link-by-link recursions (tree_dynamics.h), templated on the scalar like the poses: with
// double they are the numbers; traced with TapeValue (tape.h) they are the compiled programs of the one evaluator
// (tree_programs.h). Plain C++, in the core; the conventions are URDF's (a joint frame given by its origin in the
// parent's frame, the axis in the joint frame; the inertia about the centre of mass in the link's axes).
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

namespace lagrangian_sim
{
template <class S>
using Vector3 = std::array<S, 3>;
template <class S>
using Matrix3 = std::array<S, 9>;  ///< row-major

/// A link and the joint that moves it; P is the type of its numbers (double, or a symbolic expression in a system
/// file's parameters); the axis is a number always.
template <class P>
struct BasicTreeLink
{
  enum class Joint
  {
    kRevolute,   ///< a turn by q about the axis (rad)
    kPrismatic,  ///< a slide by q along the axis (m)
  };
  std::string name;   ///< the link
  std::string joint;  ///< its joint, the coordinate's name
  int parent = -1;    ///< the parent link's index, -1 for the fixed world
  Joint type = Joint::kRevolute;
  std::array<P, 3> origin_translation{{P(0), P(0), P(0)}};  ///< the joint frame's origin in the parent's frame, m
  std::array<P, 9> origin_rotation{{P(1), P(0), P(0), P(0), P(1), P(0), P(0), P(0), P(1)}};  ///< its axes, ditto
  std::array<double, 3> axis{{0.0, 0.0, 1.0}};                     ///< unit, in the joint frame
  P mass = P(0);                                                   ///< kg
  std::array<P, 3> center{{P(0), P(0), P(0)}};                     ///< the centre of mass in the link's frame, m
  std::array<P, 6> inertia{{P(0), P(0), P(0), P(0), P(0), P(0)}};  ///< ixx, iyy, izz, ixy, ixz, iyz about it, kg m^2
  /// The joint's viscous damping b (N m s/rad, N s/m; URDF's <dynamics damping>): the generalised force -b q'.
  P damping = P(0);
  /// A <mimic> joint's leader (the index of the link whose coordinate this joint follows, itself no mimic): this
  /// joint's value is then multiplier * q_leader + offset, a holonomic constraint eliminated, and no coordinate of
  /// its own; -1 for a joint with its own coordinate.
  int mimic = -1;
  double multiplier = 1.0;
  double offset = 0.0;  ///< rad or m
};

template <class P>
struct BasicKinematicTree
{
  std::string name;
  /// Each after its parent; the links that mimic none are moved by the coordinates, in their order (coordinate j
  /// the j-th such link's joint), the others by their leaders' (coordinateOf).
  std::vector<BasicTreeLink<P>> links;
  std::array<P, 3> gravity{{P(0), P(0), P(-9.81)}};  ///< m/s^2, in world axes

  /// Throws std::invalid_argument naming the first link that is not a link of a tree: a parent not before it, an
  /// axis not of unit length, an origin rotation that is not one, a negative mass, an inertia that is not positive
  /// semidefinite (inertiaIndefiniteness: the front ends check the triangle inequality too, or warn), a negative
  /// damping, a name given twice, a mimic of
  /// no link or of a mimic, a multiplier or offset not finite. (Numeric trees only.)
  void validate() const;

  /// Whether some joint mimics another.
  bool hasMimics() const
  {
    for (const auto& l : links)
      if (l.mimic >= 0)
        return true;
    return false;
  }
  /// Each link's coordinate: its own, or its leader's for a mimic joint.
  std::vector<int> coordinateOf() const
  {
    std::vector<int> own(links.size(), -1), out(links.size(), -1);
    int n = 0;
    for (std::size_t i = 0; i < links.size(); ++i)
      if (links[i].mimic < 0)
        own[i] = n++;
    for (std::size_t i = 0; i < links.size(); ++i)
      out[i] = links[i].mimic < 0 ? own[i] : own[static_cast<std::size_t>(links[i].mimic)];
    return out;
  }
  /// The number of coordinates: the links that mimic none.
  int coordinateCount() const
  {
    int n = 0;
    for (const auto& l : links)
      n += l.mimic < 0 ? 1 : 0;
    return n;
  }
};

using TreeLink = BasicTreeLink<double>;
using KinematicTree = BasicKinematicTree<double>;
template <>
void KinematicTree::validate() const;

/// Link i's frame in world axes at q.
template <class S>
struct LinkPose
{
  Matrix3<S> rotation;  ///< the link's axes in world
  Vector3<S> origin;    ///< its frame's origin (on the joint axis), world
  Vector3<S> axis;      ///< its joint axis, world
  Vector3<S> center;    ///< its centre of mass, world
};

/// A number as the scalar S: S(v), except where a scalar's own exact form differs (a symbolic expression's exact
/// rational, specialised where that scalar is used), so that an axis of 0s and 1s stays exact.
template <class S>
S number(double v)
{
  return S(v);
}

namespace tree_detail
{
template <class S, class P>
S scalar(const P& p)
{
  if constexpr (std::is_same_v<P, double>)
    return number<S>(p);
  else
    return S(p);
}

template <class S>
Vector3<S> cross(const Vector3<S>& a, const Vector3<S>& b)
{
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class S>
S dot(const Vector3<S>& a, const Vector3<S>& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
template <class S>
Vector3<S> plus(const Vector3<S>& a, const Vector3<S>& b)
{
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class S>
Vector3<S> minus(const Vector3<S>& a, const Vector3<S>& b)
{
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class S>
Vector3<S> times(const S& s, const Vector3<S>& a)
{
  return {s * a[0], s * a[1], s * a[2]};
}
template <class S, class T>
Vector3<S> rotate(const std::array<T, 9>& r, const Vector3<S>& v)
{
  Vector3<S> out;
  for (int i = 0; i < 3; ++i)
    out[i] = scalar<S>(r[3 * i]) * v[0] + scalar<S>(r[3 * i + 1]) * v[1] + scalar<S>(r[3 * i + 2]) * v[2];
  return out;
}
template <class S, class T>
Matrix3<S> product(const Matrix3<S>& a, const std::array<T, 9>& b)
{
  Matrix3<S> out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      out[3 * i + j] =
          a[3 * i] * scalar<S>(b[j]) + a[3 * i + 1] * scalar<S>(b[3 + j]) + a[3 * i + 2] * scalar<S>(b[6 + j]);
  return out;
}
template <class S, class P>
Vector3<S> constant(const std::array<P, 3>& v)
{
  return {scalar<S>(v[0]), scalar<S>(v[1]), scalar<S>(v[2])};
}

/// k where the unit vector a is e_k or -e_k (a coordinate axis), else -1.
inline int unitAxis(const std::array<double, 3>& a)
{
  for (int k = 0; k < 3; ++k)
    if (std::abs(a[k]) == 1.0 && a[(k + 1) % 3] == 0.0 && a[(k + 2) % 3] == 0.0)
      return k;
  return -1;
}

/// The turn by q about the unit axis a: an elementary rotation where a is a coordinate axis (URDF's usual case; its
/// zeros and ones exact, so that a trace folds them), Rodrigues' formula otherwise.
template <class S>
Matrix3<S> turn(const std::array<double, 3>& a, const S& q)
{
  using std::cos;
  using std::sin;
  const S c = cos(q), s = sin(q), zero = number<S>(0.0), one = number<S>(1.0);
  if (const int k = unitAxis(a); k >= 0)
  {
    const S sk = a[k] > 0.0 ? s : -s;
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    Matrix3<S> r{zero, zero, zero, zero, zero, zero, zero, zero, zero};
    r[3 * k + k] = one;
    r[3 * i + i] = c;
    r[3 * j + j] = c;
    r[3 * i + j] = -sk;
    r[3 * j + i] = sk;
    return r;
  }
  const S v = one - c;
  const auto n = [](double x) { return number<S>(x); };
  return {c + v * n(a[0] * a[0]),           v * n(a[0] * a[1]) - s * n(a[2]), v * n(a[0] * a[2]) + s * n(a[1]),
          v * n(a[0] * a[1]) + s * n(a[2]), c + v * n(a[1] * a[1]),           v * n(a[1] * a[2]) - s * n(a[0]),
          v * n(a[0] * a[2]) - s * n(a[1]), v * n(a[1] * a[2]) + s * n(a[0]), c + v * n(a[2] * a[2])};
}

}  // namespace tree_detail

/// Each link's joint value from the coordinates q (coordinateCount() of them): its coordinate's, or multiplier times
/// its leader's plus offset; with `rates`, the rates from q' (the offset left out).
template <class S, class P>
std::vector<S> jointValues(const BasicKinematicTree<P>& tree, const S* q, bool rates = false)
{
  const std::vector<int> coordinate = tree.coordinateOf();
  std::vector<S> out;
  out.reserve(tree.links.size());
  for (std::size_t i = 0; i < tree.links.size(); ++i)
  {
    const BasicTreeLink<P>& l = tree.links[i];
    const S& v = q[coordinate[i]];
    if (l.mimic < 0)
      out.push_back(v);
    else if (rates || l.offset == 0.0)
      out.push_back(number<S>(l.multiplier) * v);
    else
      out.push_back(number<S>(l.multiplier) * v + number<S>(l.offset));
  }
  return out;
}

/// Every link's pose at the joint values q (links.size() entries: jointValues of the coordinates), parents first.
template <class S, class P>
std::vector<LinkPose<S>> linkPoses(const BasicKinematicTree<P>& tree, const S* q)
{
  using namespace tree_detail;
  std::vector<LinkPose<S>> poses(tree.links.size());
  for (std::size_t i = 0; i < tree.links.size(); ++i)
  {
    const BasicTreeLink<P>& link = tree.links[i];
    LinkPose<S>& p = poses[i];
    Matrix3<S> joint_frame;  // the joint frame's axes in world
    Vector3<S> origin;
    if (link.parent < 0)
    {
      for (int k = 0; k < 9; ++k)
        joint_frame[k] = scalar<S>(link.origin_rotation[k]);
      origin = constant<S>(link.origin_translation);
    }
    else
    {
      const LinkPose<S>& parent = poses[link.parent];
      joint_frame = product(parent.rotation, link.origin_rotation);
      origin = plus(parent.origin, rotate(parent.rotation, constant<S>(link.origin_translation)));
    }
    p.axis = rotate(joint_frame, constant<S>(link.axis));
    if (link.type == BasicTreeLink<P>::Joint::kRevolute)
    {
      p.rotation = product(joint_frame, turn(link.axis, q[i]));
      p.origin = origin;
    }
    else
    {
      p.rotation = joint_frame;
      p.origin = plus(origin, times(q[i], p.axis));
    }
    p.center = plus(p.origin, rotate(p.rotation, constant<S>(link.center)));
  }
  return poses;
}

/// U = -sum over links of m g . r_c.
template <class S, class P>
S potentialEnergy(const BasicKinematicTree<P>& tree, const std::vector<LinkPose<S>>& poses)
{
  S energy = number<S>(0.0);
  for (std::size_t i = 0; i < tree.links.size(); ++i)
    energy = energy - tree_detail::scalar<S>(tree.links[i].mass) *
                          tree_detail::dot(tree_detail::constant<S>(tree.gravity), poses[i].center);
  return energy;
}

}  // namespace lagrangian_sim
