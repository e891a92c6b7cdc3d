// Closest points between a robot's bodies and a (spherical) obstacle, by FCL.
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

/// Answers closest-point queries for one robot against one sphere. The FCL
/// shapes are built once (per episode) and only their poses change per frame.
class ClosestPointQuery {
 public:
  /// `poses` fixes each capsule's length (links are rigid).
  ClosestPointQuery(const std::vector<bis_body>& bodies,
                    const std::vector<bis_segment>& poses,
                    double obstacle_radius);
  ~ClosestPointQuery();
  ClosestPointQuery(ClosestPointQuery&&) noexcept;
  ClosestPointQuery& operator=(ClosestPointQuery&&) noexcept;

  /// The closest points between the bodies at `poses` and the obstacle
  /// centred at `center`.
  ClosestPoints query(const bis_segment* poses,
                      const Eigen::Vector3d& center) const;

 private:
  struct Shape;
  std::vector<Shape> shapes_;
  std::shared_ptr<fcl::CollisionGeometry<double>> obstacle_;
};

}  // namespace bis::host

#endif  // BIS_HOST_GEOMETRY_CLOSEST_POINTS_H_
