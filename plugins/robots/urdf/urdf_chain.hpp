// A serial chain read from a URDF file: what the URDF robot model needs,
// checked once when the file is read.
//
// Reading: the file's structure is checked first (urdf_structure.hpp: XML
// depth, name lengths, loops and cycles, before any recursive code sees
// them); urdfdom then parses it (its errors, caught from console_bridge,
// become one line naming the file and the element, even where it would
// return a model without the element), and the values it read are checked
// (urdf_structure.hpp: finite, lengths and masses not negative); the chain runs
// from a base link to a tip link through the file's joints. Revolute and
// prismatic joints need <limit> (position and velocity; the effort is optional,
// see below); continuous joints need a velocity limit and have no position
// limit; fixed joints are folded
// into the transforms; floating and planar joints are refused.
//
// Collision geometry, per link of the chain (the base link's is static):
//  - <sphere>: a sphere body, exactly;
//  - <cylinder>: the capsule of the same radius around the cylinder's axis
//    (from -length/2 to +length/2 along its local z): URDF has no capsule
//    element, and a cylinder read this way is the usual way to write one
//    (the caps reach `radius` beyond the cylinder's flat ends);
//  - <box>: the bounding capsule along the box's longest side: radius half
//    the diagonal of the other two sides, segment the longest side;
//  - <mesh>: not read (mesh files are outside the dependencies bis builds
//    on); a link of the chain whose only collision geometry is a mesh is
//    refused, naming it, and a mesh beside primitives is skipped.
//
// Acceleration limits: URDF gives joint efforts, not accelerations. The
// default bound of joint i is effort_i / M_ii(q0), the acceleration its
// effort gives the chain at the initial configuration q0 with the other
// joints at rest and gravity ignored (M from KDL's ChainDynParam on the
// file's inertials), at most 10 pi rad/s^2: a URDF's link inertias leave out
// the motors' inertia reflected through their gears, which dominates at the
// wrists (the UR5e's wrist 3 would otherwise get 7.6e4 rad/s^2). pi rad/s^2
// where the file gives no effort or inertia. Every limit is a parameter and
// can be overridden.
#ifndef BIS_ROBOTS_URDF_URDF_CHAIN_HPP_
#define BIS_ROBOTS_URDF_URDF_CHAIN_HPP_

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "robots/urdf/urdf_error.hpp"

namespace bis::robots {

/// One joint of the chain from the base link to the tip link.
struct UrdfJoint {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic };
  std::string name;   ///< the file's name
  std::string param;  ///< the name in parameters: [a-z0-9_]+
  Type type = Type::kFixed;
  /// Parent link frame to the joint frame at q = 0.
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, joint frame
  double lower = 0, upper = 0;      ///< position limits (+-inf: continuous)
  double velocity = 0;              ///< velocity limit (rad/s or m/s)
  double effort = 0;                ///< effort limit (N m or N; 0: none)
  double default_acceleration = 0;  ///< see the header comment
  bool movable() const { return type != Type::kFixed; }
};

/// One collision body: a sphere (a == b) or a capsule, in its link's frame.
struct UrdfBody {
  std::string link;
  int link_index = 0;  ///< 0: the base link; k: the child link of joint k-1
  bool sphere = false;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0;
};

/// The chain between two links of a URDF file.
struct UrdfChain {
  std::string file;
  std::string base_link, tip_link;
  std::vector<UrdfJoint> joints;  ///< base to tip, fixed ones included
  std::vector<UrdfBody> bodies;   ///< base to tip
};

/// What a URDF file offers: its links and movable joints, in file order,
/// and the default chain (the root link to the deepest leaf, the first in
/// file order among equally deep ones).
struct UrdfFileInfo {
  std::string file;
  std::string robot_name;
  std::vector<std::string> links;
  std::string root_link, default_tip;
  /// The movable joints of the default chain, base to tip, with their
  /// limits (the parameters' defaults); joints off it are not read.
  std::vector<UrdfJoint> movable_joints;
  std::string content_hash;  ///< "sha1:..." of the file's bytes
};

/// A URDF file, read and checked once (urdfdom's model and KDL's tree of
/// it); chains are then taken from it without reading the file again, from
/// any thread.
class UrdfFile {
 public:
  /// Reads and checks the file. Throws UrdfError.
  explicit UrdfFile(const std::string& file);
  /// Reads and checks `bytes`, the contents of `file` (which errors name
  /// and info() gives). Throws UrdfError.
  UrdfFile(const std::string& file, const std::string& bytes);
  ~UrdfFile();
  UrdfFile(const UrdfFile&) = delete;
  UrdfFile& operator=(const UrdfFile&) = delete;

  const UrdfFileInfo& info() const { return info_; }

  /// The chain from base_link to tip_link (links of the file, base an
  /// ancestor of tip), its bodies and default acceleration limits at the
  /// initial joint positions `initial` (by movable joint of the chain, base
  /// to tip; empty: each joint's 0 clamped into its limits). Throws
  /// UrdfError naming the link at fault.
  UrdfChain chain(const std::string& base_link, const std::string& tip_link,
                  const std::vector<double>& initial = {}) const;

 private:
  struct Model;
  void read(const std::string& file, const std::string& bytes);
  UrdfFileInfo info_;
  Model* model_ = nullptr;
};

/// [a-z0-9_]+ from a URDF name: lower case, other characters as '_'.
std::string parameter_name(const std::string& urdf_name);

}  // namespace bis::robots

#endif  // BIS_ROBOTS_URDF_URDF_CHAIN_HPP_
