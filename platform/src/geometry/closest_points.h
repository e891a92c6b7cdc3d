// Closest points between a robot's bodies and a (spherical) obstacle.
#ifndef BIS_HOST_GEOMETRY_CLOSEST_POINTS_H_
#define BIS_HOST_GEOMETRY_CLOSEST_POINTS_H_

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "bis/plugin_abi.h"

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace bis::host {

/// The nearest pair of points between the robot and the obstacle.
struct ClosestPoints {
  double distance = 0;       // between the surfaces; >= 0
  uint32_t body = 0;         // the critical body
  Eigen::Vector3d robot;     // c_r, on the critical body's surface
  Eigen::Vector3d obstacle;  // c_o, on the obstacle's surface
};

/// How the distances are computed.
enum class ClosestPointMethod {
  /// Closed forms when every body is a sphere or a capsule (all shapes of the
  /// ABI today), FCL otherwise.
  kAuto,
  /// Always FCL (the reference implementation).
  kFcl,
  /// Always the closed forms (sphere-sphere, sphere-segment).
  kClosedForm,
};

/// Answers closest-point queries for one robot against one sphere. Shapes
/// are built once (per episode) and only their poses change per frame.
///
/// FCL is the reference: it places a capsule of the length fixed at
/// construction (links are rigid) at the midpoint of the pose, rotated onto
/// its axis, and measures in the capsule's frame. The closed forms measure
/// the point against the pose's segment [a, b] directly in world
/// coordinates (FCL's own sphere-capsule formula, without the frame change);
/// both agree to round-off for rigid links (tests/host/closest_points_test).
class ClosestPointQuery {
 public:
  /// `poses` fixes each capsule's length (links are rigid).
  ClosestPointQuery(const std::vector<bis_body>& bodies,
                    const std::vector<bis_segment>& poses,
                    double obstacle_radius,
                    ClosestPointMethod method = ClosestPointMethod::kAuto);
  ~ClosestPointQuery();
  ClosestPointQuery(ClosestPointQuery&&) noexcept;
  ClosestPointQuery& operator=(ClosestPointQuery&&) noexcept;

  /// The closest points between the bodies at `poses` and the obstacle
  /// centred at `center`.
  ClosestPoints query(const bis_segment* poses,
                      const Eigen::Vector3d& center) const;

  /// Whether queries go through FCL.
  bool uses_fcl() const { return use_fcl_; }

 private:
  ClosestPoints query_fcl(const bis_segment* poses,
                          const Eigen::Vector3d& center) const;
  ClosestPoints query_closed_form(const bis_segment* poses,
                                  const Eigen::Vector3d& center) const;

  struct Shape;
  std::vector<Shape> shapes_;
  std::shared_ptr<fcl::CollisionGeometry<double>> obstacle_;
  double obstacle_radius_ = 0;
  bool use_fcl_ = false;
};

}  // namespace bis::host

#endif  // BIS_HOST_GEOMETRY_CLOSEST_POINTS_H_
