#include "robots/urdf/urdf_structure.hpp"

#include <tinyxml2.h>
#include <urdf_model/model.h>

#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>

#include "robots/urdf/urdf_error.hpp"

namespace bis::robots {
namespace {

// tinyxml2's message, on one line and short (it may quote a name of any
// length).
std::string one_line(const char* text) {
  std::string out;
  for (const char* c = text; c != nullptr && *c != '\0'; ++c) {
    out += static_cast<unsigned char>(*c) < 0x20 ? ' ' : *c;
    if (out.size() >= 200) return out + "...";
  }
  return out;
}

std::string at_line(const tinyxml2::XMLElement& e) {
  return "line " + std::to_string(e.GetLineNum());
}

// The name of an element (its own, or one it refers to by a `link`
// attribute) is bounded before it is quoted or read further.
void check_names(const std::string& file, const tinyxml2::XMLElement& e) {
  for (const char* attr : {"name", "link"}) {
    const char* value = e.Attribute(attr);
    if (value == nullptr) continue;
    const size_t length = std::char_traits<char>::length(value);
    if (length > kMaxUrdfNameLength)
      throw UrdfError(
          file + ": " + at_line(e) + ": <" + e.Name() + " " + attr + "> has " +
          std::to_string(length) + " characters, more than " +
          std::to_string(kMaxUrdfNameLength) + " (the limit for names)");
  }
}

// urdfdom passes some of its messages, which quote the value at fault,
// to console_bridge as the printf format: a '%' in a value makes it read
// arguments that are not there ("%s%n" crashes). No URDF number or name
// has one; file names (URL-encoded ones) may, and urdfdom quotes none.
void check_no_format(const std::string& file, const tinyxml2::XMLElement& e) {
  for (const tinyxml2::XMLAttribute* a = e.FirstAttribute(); a != nullptr;
       a = a->Next()) {
    if (std::string_view(a->Name()) == "filename") continue;
    if (std::string_view(a->Value()).find('%') != std::string_view::npos)
      throw UrdfError(file + ": " + at_line(e) + ": <" + e.Name() + " " +
                      one_line(a->Name()) +
                      "> contains '%', which no URDF number or name has");
  }
}

struct JointDecl {
  std::string name, parent, child;
  int line = 0;
};

std::string joint_at(const std::string& file, const JointDecl& j) {
  return file + ": joint '" + j.name + "' (line " + std::to_string(j.line) +
         ")";
}

const char* child_link(const tinyxml2::XMLElement& joint, const char* role) {
  const tinyxml2::XMLElement* e = joint.FirstChildElement(role);
  const char* link = e != nullptr ? e->Attribute("link") : nullptr;
  return link != nullptr ? link : "";
}

// A tree: no joint from a link to itself, no link with two parent joints,
// no cycle of joints (which, without a link of two parents, is apart from
// the root's tree). Joints without both links are left to urdfdom's error.
void check_tree(const std::string& file, const std::vector<JointDecl>& joints) {
  std::unordered_map<std::string, size_t> parent_joint;  // child -> joint
  for (size_t k = 0; k < joints.size(); ++k) {
    const JointDecl& j = joints[k];
    if (j.parent.empty() || j.child.empty()) continue;
    if (j.parent == j.child)
      throw UrdfError(joint_at(file, j) + ": link '" + j.child +
                      "' is both its parent and its child (URDF describes a "
                      "tree of links)");
    const auto [it, added] = parent_joint.emplace(j.child, k);
    if (!added)
      throw UrdfError(joint_at(file, j) + ": link '" + j.child +
                      "' is already the child of joint '" +
                      joints[it->second].name +
                      "' (a kinematic loop; URDF describes a tree of links)");
  }
  // Each link has at most one parent now: walk up from each, marking the
  // links of the current walk; meeting one again is a cycle.
  enum : char { kNew = 0, kOnWalk, kDone };
  std::unordered_map<std::string, char> state;
  std::vector<const std::string*> walk;
  for (const JointDecl& start : joints) {
    walk.clear();
    const std::string* link = &start.child;
    for (;;) {
      const auto up = parent_joint.find(*link);
      if (up == parent_joint.end()) break;
      char& s = state[*link];
      if (s == kDone) break;
      if (s == kOnWalk)
        throw UrdfError(joint_at(file, joints[up->second]) +
                        ": closes a cycle of joints through link '" + *link +
                        "' (URDF describes a tree of links)");
      s = kOnWalk;
      walk.push_back(link);
      link = &joints[up->second].parent;
    }
    for (const std::string* l : walk) state[*l] = kDone;
  }
}

bool finite(double v) { return std::isfinite(v); }

void expect(bool ok, const std::string& where, const std::string& field,
            const std::string& expected, double value) {
  if (ok) return;
  std::ostringstream is;  // "-0.05", "nan": as the file would write it
  is << value;
  throw UrdfError(where + ": " + field + " must be " + expected + ", is " +
                  is.str());
}

void check_pose(const urdf::Pose& p, const std::string& where,
                const std::string& field) {
  for (double v : {p.position.x, p.position.y, p.position.z})
    expect(finite(v), where, field + " xyz", "finite", v);
  for (double v : {p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w})
    expect(finite(v), where, field + " rpy", "finite", v);
}

void check_length(double v, const std::string& where,
                  const std::string& field) {
  expect(finite(v) && v >= 0.0, where, field, "finite and not negative", v);
}

void check_link(const std::string& file, const urdf::Link& l) {
  const std::string where = file + ": link '" + l.name + "'";
  if (l.inertial) {
    const urdf::Inertial& i = *l.inertial;
    check_pose(i.origin, where, "<inertial><origin>");
    check_length(i.mass, where, "<mass value>");
    check_length(i.ixx, where, "<inertia ixx>");
    check_length(i.iyy, where, "<inertia iyy>");
    check_length(i.izz, where, "<inertia izz>");
    expect(finite(i.ixy), where, "<inertia ixy>", "finite", i.ixy);
    expect(finite(i.ixz), where, "<inertia ixz>", "finite", i.ixz);
    expect(finite(i.iyz), where, "<inertia iyz>", "finite", i.iyz);
  }
  // Visual elements are not read (they shape nothing bis computes).
  for (const auto& c : l.collision_array) {
    if (!c) continue;
    check_pose(c->origin, where, "<collision><origin>");
    if (!c->geometry) continue;
    switch (c->geometry->type) {
      case urdf::Geometry::SPHERE:
        check_length(static_cast<const urdf::Sphere&>(*c->geometry).radius,
                     where, "<sphere radius>");
        break;
      case urdf::Geometry::CYLINDER: {
        const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
        check_length(y.radius, where, "<cylinder radius>");
        check_length(y.length, where, "<cylinder length>");
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry).dim;
        for (double v : {b.x, b.y, b.z}) check_length(v, where, "<box size>");
        break;
      }
      default:
        break;
    }
  }
}

void check_joint(const std::string& file, const urdf::Joint& j) {
  const std::string where = file + ": joint '" + j.name + "'";
  check_pose(j.parent_to_joint_origin_transform, where, "<origin>");
  for (double v : {j.axis.x, j.axis.y, j.axis.z})
    expect(finite(v), where, "<axis xyz>", "finite", v);
  if (j.limits) {
    const urdf::JointLimits& l = *j.limits;
    expect(finite(l.lower), where, "<limit lower>", "finite", l.lower);
    expect(finite(l.upper), where, "<limit upper>", "finite", l.upper);
    check_length(l.effort, where, "<limit effort>");
    check_length(l.velocity, where, "<limit velocity>");
  }
}

}  // namespace

void check_structure(const std::string& file, const std::string& bytes) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(bytes.data(), bytes.size()) != tinyxml2::XML_SUCCESS) {
    if (doc.ErrorID() == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED)
      throw UrdfError(file + ": line " + std::to_string(doc.ErrorLineNum()) +
                      ": XML elements nested deeper than " +
                      std::to_string(kMaxUrdfDepth) + " (the limit)");
    throw UrdfError(file + ": not an XML document (" +
                    one_line(doc.ErrorStr()) + ")");
  }
  // Every element, without recursion: names bounded, depth too (tinyxml2
  // bounds it already; this keeps the limit ours).
  int depth = 1;
  for (const tinyxml2::XMLElement* e = doc.FirstChildElement(); e != nullptr;) {
    if (depth > kMaxUrdfDepth)
      throw UrdfError(file + ": " + at_line(*e) +
                      ": XML elements nested deeper than " +
                      std::to_string(kMaxUrdfDepth) + " (the limit)");
    check_names(file, *e);
    check_no_format(file, *e);
    if (const tinyxml2::XMLElement* c = e->FirstChildElement()) {
      e = c;
      ++depth;
      continue;
    }
    while (e != nullptr && e->NextSiblingElement() == nullptr) {
      const tinyxml2::XMLNode* up = e->Parent();
      e = up != nullptr ? up->ToElement() : nullptr;
      --depth;
    }
    if (e != nullptr) e = e->NextSiblingElement();
  }
  // The links and joints urdfdom reads.
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) return;  // urdfdom's error
  size_t links = 0;
  for (auto* l = robot->FirstChildElement("link"); l != nullptr;
       l = l->NextSiblingElement("link"))
    if (++links > kMaxUrdfLinks)
      throw UrdfError(file + ": " + at_line(*l) + ": more than " +
                      std::to_string(kMaxUrdfLinks) +
                      " <link> elements (the limit)");
  std::vector<JointDecl> joints;
  for (auto* j = robot->FirstChildElement("joint"); j != nullptr;
       j = j->NextSiblingElement("joint")) {
    if (joints.size() >= kMaxUrdfLinks)
      throw UrdfError(file + ": " + at_line(*j) + ": more than " +
                      std::to_string(kMaxUrdfLinks) +
                      " <joint> elements (the limit)");
    const char* name = j->Attribute("name");
    joints.push_back({name != nullptr ? name : "", child_link(*j, "parent"),
                      child_link(*j, "child"), j->GetLineNum()});
  }
  check_tree(file, joints);
}

std::vector<std::pair<size_t, std::string>> declared_links(
    const std::string& bytes) {
  // std::regex's \s: the C locale's white space.
  auto space = [](char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' ||
           c == '\r';
  };
  auto quote = [](char c) { return c == '"' || c == '\''; };
  std::vector<std::pair<size_t, std::string>> out;
  const size_t n = bytes.size();
  size_t from = 0;
  for (;;) {
    const size_t at = bytes.find("<link", from);
    if (at == std::string::npos) return out;
    size_t p = at + 5;
    from = at + 1;
    const size_t spaces = p;
    while (p < n && space(bytes[p])) ++p;
    if (p == spaces || bytes.compare(p, 4, "name") != 0) continue;
    p += 4;
    while (p < n && space(bytes[p])) ++p;
    if (p >= n || bytes[p] != '=') continue;
    ++p;
    while (p < n && space(bytes[p])) ++p;
    if (p >= n || !quote(bytes[p])) continue;
    const size_t begin = ++p;
    while (p < n && !quote(bytes[p])) ++p;
    if (p >= n || p == begin) continue;
    out.emplace_back(at, bytes.substr(begin, p - begin));
    from = p + 1;  // the next search starts after the match
  }
}

void check_values(const std::string& file, const urdf::ModelInterface& m,
                  const std::vector<std::string>& links) {
  for (const std::string& name : links) {
    const auto link = m.getLink(name);
    if (!link) continue;
    if (link->parent_joint) check_joint(file, *link->parent_joint);
    check_link(file, *link);
  }
}

}  // namespace bis::robots
