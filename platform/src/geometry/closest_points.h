// Closest points between a robot's bodies and one obstacle: a sphere, a
// capsule or a box.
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

/// The shape of the obstacle a query measures against, in metres and
/// radians. The shape is placed at the `center` passed to
/// ClosestPointQuery::query (a scripted obstacle translates; it does not
/// rotate), so everything here is relative to that centre.
struct ObstacleShape {
  enum class Kind {
    /// The points within `radius` of the centre (radius 0: the centre point,
    /// the legacy human).
    kSphere,
    /// The points within `radius` of the segment centre - half_axis to
    /// centre + half_axis.
    kCapsule,
    /// The solid box |x_i| <= half_extents[i] in its own frame, whose axes
    /// are the world axes turned by `yaw` about world z. `radius` is unused
    /// (the box has sharp edges).
    kBox,
  };
  Kind kind = Kind::kSphere;
  /// Sphere and capsule: the radius (m), >= 0.
  double radius = 0;
  /// Capsule: half the axis segment, in world coordinates (m); zero makes
  /// the capsule a sphere.
  Eigen::Vector3d half_axis = Eigen::Vector3d::Zero();
  /// Box: the half side lengths along the box's own x, y, z axes (m), >= 0.
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  /// Box: the rotation about world z (rad, counter-clockwise seen from +z)
  /// taking world axes onto the box's axes, i.e. the box frame is Rz(yaw).
  /// Only yaw: obstacles stand on the floor.
  double yaw = 0;

  static ObstacleShape sphere(double radius);
  static ObstacleShape capsule(double radius, const Eigen::Vector3d& half_axis);
  static ObstacleShape box(const Eigen::Vector3d& half_extents, double yaw = 0);
};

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
  /// ABI today), FCL otherwise; for every obstacle shape.
  kAuto,
  /// Always FCL (the reference implementation).
  kFcl,
  /// Always the closed forms: point-point and point-segment (sphere
  /// obstacle); point-segment and segment-segment (capsule obstacle);
  /// point-box and segment-box (box obstacle).
  kClosedForm,
};

/// Answers closest-point queries for one robot against one obstacle. Shapes
/// are built once (per episode) and only their poses change per frame.
///
/// FCL is the reference: it places a capsule of the length fixed at
/// construction (links are rigid) at the midpoint of the pose, rotated onto
/// its axis, and measures in the capsule's frame. The closed forms measure
/// against the pose's segment [a, b] directly in world coordinates (for a
/// sphere obstacle FCL's own sphere-capsule formula, without the frame
/// change); both agree to round-off for rigid links, except capsule bodies
/// against boxes: there FCL 0.7 iterates GJK (to a tolerance of 1e-12,
/// about 1e-10 in the distance and 1e-6 in the points, with rare stops
/// centimetres above the minimum) and the closed form is exact
/// (tests/host/closest_points_test).
///
/// The robot's point c_r is always on the critical body: on its surface, at
/// the body radius from the body's core (its centre or segment) towards c_o.
/// The plugins' point_jacobian relies on that.
///
/// Overlap: when the shapes touch or overlap, `distance` is 1e-12 (it
/// guards the division in d_dot; the benchmark's bodies are points and
/// lines). The points are still those of the formulas: c_o is the obstacle's
/// point nearest to the body's core and c_r the point at the body radius
/// from the core towards it; when the core reaches the obstacle's core (the
/// centre or axis of a sphere or capsule, any point inside a box), both are
/// that point of the body's core. FCL reports overlap its own way (for the
/// capsule and box obstacles its unsigned distance, whose points on
/// penetration are not meaningful).
class ClosestPointQuery {
 public:
  /// A sphere obstacle of `obstacle_radius` (the legacy case, with exactly
  /// the arithmetic it always had). `poses` fixes each capsule's length
  /// (links are rigid).
  ClosestPointQuery(const std::vector<bis_body>& bodies,
                    const std::vector<bis_segment>& poses,
                    double obstacle_radius,
                    ClosestPointMethod method = ClosestPointMethod::kAuto);
  /// An obstacle of any shape; ObstacleShape::sphere(r) is the same query as
  /// the constructor above. Throws std::invalid_argument for negative or
  /// non-finite sizes.
  ClosestPointQuery(const std::vector<bis_body>& bodies,
                    const std::vector<bis_segment>& poses,
                    const ObstacleShape& obstacle,
                    ClosestPointMethod method = ClosestPointMethod::kAuto);
  ~ClosestPointQuery();
  ClosestPointQuery(ClosestPointQuery&&) noexcept;
  ClosestPointQuery& operator=(ClosestPointQuery&&) noexcept;

  /// The closest points between the bodies at `poses` and the obstacle
  /// centred at `center` (world coordinates).
  ClosestPoints query(const bis_segment* poses,
                      const Eigen::Vector3d& center) const;

  /// Whether queries go through FCL.
  bool uses_fcl() const { return use_fcl_; }

 private:
  ClosestPoints query_fcl(const bis_segment* poses,
                          const Eigen::Vector3d& center) const;
  ClosestPoints query_closed_form(const bis_segment* poses,
                                  const Eigen::Vector3d& center) const;
  ClosestPoints query_capsule(const bis_segment* poses,
                              const Eigen::Vector3d& center) const;
  ClosestPoints query_box(const bis_segment* poses,
                          const Eigen::Vector3d& center) const;

  struct Shape;
  std::vector<Shape> shapes_;
  std::shared_ptr<fcl::CollisionGeometry<double>> obstacle_;
  ObstacleShape obstacle_shape_;
  double obstacle_radius_ = 0;        // sphere and capsule
  double cos_yaw_ = 1, sin_yaw_ = 0;  // box
  bool use_fcl_ = false;
};

}  // namespace bis::host

#endif  // BIS_HOST_GEOMETRY_CLOSEST_POINTS_H_
