#include "robots/urdf/urdf_chain.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <boost/uuid/detail/sha1.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <unordered_set>

#include "robots/urdf/urdf_structure.hpp"

namespace bis::robots {

struct UrdfFile::Model {
  urdf::ModelInterfaceSharedPtr urdf;
  KDL::Tree tree;
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFallbackAcceleration = std::numbers::pi;
// The cap on effort-derived bounds (see the header).
constexpr double kAccelerationCap = 10.0 * std::numbers::pi;

// Keeps urdfdom's errors (console_bridge is process-global, so reads are
// serialised). urdfdom logs some and still returns a model (a collision
// element whose radius is "nan" is logged and left out), so any error is
// the file's refusal; warnings are not.
class Errors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*,
           int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    std::string line;
    for (const char c : text)
      line += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    if (!all.empty()) all += "; ";
    all += line;
    if (first.empty()) first = line;
  }
  std::string first, all;
};

std::mutex& parse_mutex() {
  static std::mutex m;
  return m;
}

std::string read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw UrdfError(file + ": cannot be read");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string sha1_of(const std::string& bytes) {
  boost::uuids::detail::sha1 sha;
  sha.process_bytes(bytes.data(), bytes.size());
  boost::uuids::detail::sha1::digest_type digest;
  sha.get_digest(digest);
  std::string hex = "sha1:";
  char part[9];
  for (unsigned word : digest) {
    std::snprintf(part, sizeof(part), "%08x", word);
    hex += part;
  }
  return hex;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x,
                                  pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() =
      Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

UrdfJoint joint_of(const std::string& file, const urdf::Joint& j) {
  UrdfJoint out;
  out.name = j.name;
  out.param = parameter_name(j.name);
  out.origin = to_isometry(j.parent_to_joint_origin_transform);
  const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
  const std::string where = file + ": joint '" + j.name + "'";
  switch (j.type) {
    case urdf::Joint::FIXED:
      out.type = UrdfJoint::Type::kFixed;
      return out;
    case urdf::Joint::REVOLUTE:
      out.type = UrdfJoint::Type::kRevolute;
      break;
    case urdf::Joint::CONTINUOUS:
      out.type = UrdfJoint::Type::kContinuous;
      break;
    case urdf::Joint::PRISMATIC:
      out.type = UrdfJoint::Type::kPrismatic;
      break;
    default:
      throw UrdfError(where +
                      ": floating and planar joints are not serial-arm "
                      "joints (use revolute, continuous, prismatic or fixed)");
  }
  if (!(axis.norm() > 0.0)) throw UrdfError(where + ": <axis> is zero");
  out.axis = axis.normalized();
  if (!j.limits)
    throw UrdfError(where + ": no <limit> (bis needs its velocity limit)");
  out.velocity = j.limits->velocity;
  out.effort = j.limits->effort;
  if (!(out.velocity > 0.0) || !std::isfinite(out.velocity))
    throw UrdfError(where + ": <limit velocity> must be positive, is " +
                    std::to_string(out.velocity));
  if (out.type == UrdfJoint::Type::kContinuous) {
    out.lower = -kInf;
    out.upper = kInf;
  } else {
    out.lower = j.limits->lower;
    out.upper = j.limits->upper;
    if (!(out.lower < out.upper))
      throw UrdfError(where + ": <limit lower> must be below upper");
  }
  return out;
}

// The capsule or sphere bounding one collision element, in the link frame;
// false for a mesh.
bool body_of(const std::string& file, const std::string& link,
             const urdf::Collision& c, UrdfBody* out) {
  if (!c.geometry)
    throw UrdfError(file + ": link '" + link +
                    "': <collision> without geometry");
  const Eigen::Isometry3d frame = to_isometry(c.origin);
  out->link = link;
  switch (c.geometry->type) {
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(*c.geometry);
      out->sphere = true;
      out->a = out->b = frame.translation();
      out->radius = s.radius;
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& y = static_cast<const urdf::Cylinder&>(*c.geometry);
      const Eigen::Vector3d half = 0.5 * y.length * Eigen::Vector3d::UnitZ();
      out->a = frame * (-half);
      out->b = frame * half;
      out->radius = y.radius;
      return true;
    }
    case urdf::Geometry::BOX: {
      const auto& x = static_cast<const urdf::Box&>(*c.geometry);
      Eigen::Vector3d dim(x.dim.x, x.dim.y, x.dim.z);
      int longest = 0;
      dim.maxCoeff(&longest);
      Eigen::Vector3d half = Eigen::Vector3d::Zero();
      half[longest] = 0.5 * dim[longest];
      dim[longest] = 0.0;
      out->a = frame * (-half);
      out->b = frame * half;
      out->radius = 0.5 * dim.norm();
      return true;
    }
    default:
      return false;
  }
}

}  // namespace

std::string parameter_name(const std::string& urdf_name) {
  std::string out;
  for (const char c : urdf_name) {
    const unsigned char u = static_cast<unsigned char>(c);
    out += std::isalnum(u) ? static_cast<char>(std::tolower(u)) : '_';
  }
  return out.empty() ? "_" : out;
}

UrdfFile::UrdfFile(const std::string& file) {
  const std::string bytes = read_bytes(file);
  read(file, bytes);
}

UrdfFile::UrdfFile(const std::string& file, const std::string& bytes) {
  read(file, bytes);
}

void UrdfFile::read(const std::string& file, const std::string& bytes) {
  std::unique_ptr<Model> guard(new Model);
  model_ = guard.get();
  // Before urdfdom and kdl_parser, which recurse without bounds.
  check_structure(file, bytes);
  {
    std::lock_guard lock(parse_mutex());
    Errors errors;
    console_bridge::useOutputHandler(&errors);
    struct Restore {  // also when parseURDF throws
      ~Restore() { console_bridge::restorePreviousOutputHandler(); }
    } restore;
    model_->urdf = urdf::parseURDF(bytes);
    if (!model_->urdf) {
      std::string why =
          errors.first.empty() ? "not a valid URDF" : errors.first;
      // tinyxml's own messages ("Error document empty.", "Error reading
      // Attributes.") mean the bytes are not XML at all.
      if (why.rfind("Error ", 0) == 0)
        why = "not an XML document (" + why + ")";
      throw UrdfError(file + ": " + why);
    }
    if (!errors.all.empty()) throw UrdfError(file + ": " + errors.all);
  }
  const urdf::ModelInterface& m = *model_->urdf;
  info_.file = file;
  info_.robot_name = m.getName();
  info_.content_hash = sha1_of(bytes);
  if (!m.getRoot()) throw UrdfError(file + ": no root link");
  info_.root_link = m.getRoot()->name;
  // Links in file order: urdfdom keeps maps, so the order comes from the
  // <link name=...> elements in the bytes (declaration order).
  std::vector<std::pair<size_t, std::string>> links;
  std::unordered_set<std::string> found;
  for (auto& [pos, name] : declared_links(bytes)) {
    if (m.links_.count(name) == 0) continue;
    found.insert(name);
    links.emplace_back(pos, std::move(name));
  }
  for (const auto& [name, link] : m.links_)  // any the scan missed
    if (found.count(name) == 0) links.emplace_back(bytes.size(), name);
  std::stable_sort(links.begin(), links.end());
  for (const auto& [pos, name] : links) info_.links.push_back(name);
  check_values(file, m, info_.links);
  // The default tip: the deepest leaf, the first in file order among ties.
  int best_depth = -1;
  for (const std::string& name : info_.links) {
    const auto link = m.getLink(name);
    if (!link->child_links.empty()) continue;
    int depth = 0;
    for (auto l = link; l->getParent(); l = l->getParent()) ++depth;
    if (depth > best_depth) {
      best_depth = depth;
      info_.default_tip = name;
    }
  }
  if (!kdl_parser::treeFromUrdfModel(m, model_->tree))
    throw UrdfError(file + ": KDL cannot build a tree of it");
  // The default chain must be usable (mesh-only links, joints without
  // limits are refused here, when the file is read, not at the first
  // episode); its movable joints are those with parameters, and their
  // acceleration bounds the parameters' defaults. Joints off that chain (a
  // gripper's fingers) are not read.
  const UrdfChain defaults = chain(info_.root_link, info_.default_tip);
  for (const UrdfJoint& j : defaults.joints)
    if (j.movable()) info_.movable_joints.push_back(j);
  guard.release();
}

UrdfFile::~UrdfFile() { delete model_; }

UrdfChain UrdfFile::chain(const std::string& base_link,
                          const std::string& tip_link,
                          const std::vector<double>& initial) const {
  const urdf::ModelInterface& m = *model_->urdf;
  const std::string& file = info_.file;
  auto link_named = [&](const std::string& name, const char* role) {
    auto link = m.getLink(name);
    if (!link)
      throw UrdfError(file + ": no link '" + name + "' (the " + role +
                      " link)");
    return link;
  };
  const auto base = link_named(base_link, "base");
  std::vector<urdf::LinkConstSharedPtr> links;  // tip up to base
  for (auto l = link_named(tip_link, "tip"); l; l = l->getParent()) {
    links.push_back(l);
    if (l->name == base_link) break;
  }
  if (links.back()->name != base_link)
    throw UrdfError(file + ": link '" + base_link +
                    "' is not an ancestor of the tip link '" + tip_link + "'");
  std::reverse(links.begin(), links.end());

  UrdfChain out;
  out.file = file;
  out.base_link = base_link;
  out.tip_link = tip_link;
  for (size_t k = 0; k < links.size(); ++k) {
    if (k > 0) out.joints.push_back(joint_of(file, *links[k]->parent_joint));
    int usable = 0, meshes = 0;
    for (const auto& c : links[k]->collision_array) {
      UrdfBody body;
      if (!c) continue;
      if (body_of(file, links[k]->name, *c, &body)) {
        body.link_index = static_cast<int>(k);
        out.bodies.push_back(body);
        ++usable;
      } else {
        ++meshes;
      }
    }
    if (meshes > 0 && usable == 0)
      throw UrdfError(file + ": link '" + links[k]->name +
                      "': only <mesh> collision geometry, which bis does not "
                      "read (give a cylinder, sphere or box)");
  }
  if (out.bodies.empty())
    throw UrdfError(file + ": no collision geometry between '" + base_link +
                    "' and '" + tip_link + "'");

  // Default acceleration bounds from the efforts (see the header).
  KDL::Chain kdl;
  if (!model_->tree.getChain(base_link, tip_link, kdl))
    throw UrdfError(file + ": KDL has no chain '" + base_link + "' to '" +
                    tip_link + "'");
  const unsigned n = kdl.getNrOfJoints();
  KDL::JntArray q(n);
  unsigned i = 0;
  for (const UrdfJoint& j : out.joints) {
    if (!j.movable()) continue;
    const double q0 =
        i < initial.size() ? initial[i] : std::clamp(0.0, j.lower, j.upper);
    if (i < n) q(i) = q0;
    ++i;
  }
  KDL::JntSpaceInertiaMatrix mass(n);
  KDL::ChainDynParam dyn(kdl, KDL::Vector::Zero());
  const bool have_mass = dyn.JntToMass(q, mass) >= 0;
  i = 0;
  for (UrdfJoint& j : out.joints) {
    if (!j.movable()) continue;
    const double m_ii = have_mass && i < n ? mass(i, i) : 0.0;
    j.default_acceleration = j.effort > 0.0 && m_ii > 1e-12
                                 ? std::min(j.effort / m_ii, kAccelerationCap)
                                 : kFallbackAcceleration;
    ++i;
  }
  return out;
}

}  // namespace bis::robots
