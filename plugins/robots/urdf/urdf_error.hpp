// The error of a URDF file bis cannot use.
#ifndef BIS_ROBOTS_URDF_URDF_ERROR_HPP_
#define BIS_ROBOTS_URDF_URDF_ERROR_HPP_

#include <stdexcept>
#include <string>

namespace bis::robots {

/// A URDF file that bis cannot use; what() is one line naming the file and
/// the element. Control characters in it (a name of the file may hold a
/// line break) become spaces, so the line stays one.
class UrdfError : public std::runtime_error {
 public:
  explicit UrdfError(const std::string& what)
      : std::runtime_error(one_line(what)) {}

 private:
  static std::string one_line(std::string text) {
    for (char& c : text)
      if (static_cast<unsigned char>(c) < 0x20 || c == '\x7f') c = ' ';
    return text;
  }
};

}  // namespace bis::robots

#endif  // BIS_ROBOTS_URDF_URDF_ERROR_HPP_
