// The error of a URDF file bis cannot use.
#ifndef BIS_ROBOTS_URDF_URDF_ERROR_HPP_
#define BIS_ROBOTS_URDF_URDF_ERROR_HPP_

#include <stdexcept>

namespace bis::robots {

/// A URDF file that bis cannot use; what() is one line naming the file and
/// the element.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_URDF_URDF_ERROR_HPP_
