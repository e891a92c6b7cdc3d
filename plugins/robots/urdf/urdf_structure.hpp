// The checks a URDF file passes before urdfdom, kdl_parser or any other
// recursive code sees it, and those of the values urdfdom read.
//
// urdfdom's XML reader (tinyxml 2.6) recurses once per nested element, and
// kdl_parser once per link of the tree, without bounds: 50,000 nested
// elements, a link that is its own parent, a kinematic loop or a cycle of
// joints overflow the stack. check_structure() reads the bytes with
// tinyxml2 (whose parser stops at a bounded depth) and walks the elements
// without recursion, so none of those reaches them; each is refused with
// one line naming the file and the element or the limit. So is a '%' in a
// value, which urdfdom's error messages would pass to printf as a format.
//
// urdfdom, on its side, reads "nan" or "-1" where a length or a mass
// belongs either as an error it only logs (returning the model without the
// element) or as a value; check_values() refuses what it kept that no
// robot has.
#ifndef BIS_ROBOTS_URDF_URDF_STRUCTURE_HPP_
#define BIS_ROBOTS_URDF_URDF_STRUCTURE_HPP_

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace urdf {
class ModelInterface;
}

namespace bis::robots {

/// Elements nested deeper than this are refused. It is tinyxml2's own
/// bound (TINYXML2_MAX_ELEMENT_DEPTH, whose parser recurses per level);
/// URDF files nest fewer than ten levels (robot, link, collision,
/// geometry, cylinder).
constexpr int kMaxUrdfDepth = 100;
/// Names (of links, joints, the robot; a joint's parent and child link)
/// longer than this are refused: real ones are a few dozen characters.
constexpr size_t kMaxUrdfNameLength = 256;
/// Links (and joints) one file may have: humanoids and multi-arm cells
/// have a few hundred. It bounds kdl_parser's recursion (one frame per link
/// of a branch) and the quadratic scans of a tree.
constexpr size_t kMaxUrdfLinks = 2000;

/// Checks the bytes of `file` as XML and as a tree of links and joints, as
/// urdfdom will read them (the direct <link> and <joint> children of the
/// first <robot> element): XML at all, nesting depth, name lengths, no '%'
/// in a value (urdfdom would print it as a format), number of links, a joint
/// whose parent is its child, a link with two parent joints, a cycle of joints.
/// Throws UrdfError.
void check_structure(const std::string& file, const std::string& bytes);

/// The offsets and names of the `<link name="...">` elements in the bytes,
/// in order: the file order of links (urdfdom keeps maps). A plain scan,
/// the one a regular expression <link\s+name\s*=\s*["']([^"']+)["'] would
/// make (std::regex recurses per character and overflows on long names).
std::vector<std::pair<size_t, std::string>> declared_links(
    const std::string& bytes);

/// Checks what urdfdom read of every link and joint: collision geometry
/// (radius, length, box size) finite and not negative, mass and principal
/// inertias finite and not negative, the other inertias, every origin, axis
/// and joint limit finite, effort and velocity limits not negative.
/// `links` is the file's links in file order (the order of the checks).
/// Throws UrdfError naming the file, the link or joint and the field.
void check_values(const std::string& file, const urdf::ModelInterface& m,
                  const std::vector<std::string>& links);

}  // namespace bis::robots

#endif  // BIS_ROBOTS_URDF_URDF_STRUCTURE_HPP_
