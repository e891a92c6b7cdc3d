// The URDF robot library: one robot model per URDF file, named after the
// file (robots/ur5e.urdf is the robot "ur5e"). The files are the bundled
// ones (share/bis/robots beside an installed library, else the source
// tree's robots/) and those the host's configuration names (ABI 1.2's
// BIS_CONFIG_URDF, a comma-separated list of files and folders; `bis
// --urdf=...` sets it). Each file is read once per configuration, when the
// host loads the library: a file bis cannot use makes the library refuse to
// load with one line naming the file and the element, which the host
// reports. Every file read is declared as the data of its robot, so its
// bytes are in the identity of every result the robot shapes.
#include "bis/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bis/library.hpp"
#include "robots/urdf/urdf_arm.hpp"
#include "robots/urdf/urdf_chain.hpp"

namespace bis::robots {
namespace {

namespace fs = std::filesystem;

// Robots one library may hold: bounded so that a folder of thousands of
// files is refused with a line, not read for minutes.
constexpr size_t kMaxRobots = 256;

// The folder of bundled robot descriptions.
fs::path bundled_folder() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&bundled_folder), &info) != 0 &&
      info.dli_fname != nullptr) {
    // lib/bis/plugins/x.so -> share/bis/robots
    const fs::path installed = fs::path(info.dli_fname).parent_path() / ".." /
                               ".." / ".." / "share" / "bis" / "robots";
    std::error_code ec;
    if (fs::is_directory(installed, ec)) return installed.lexically_normal();
  }
  return fs::path(BIS_ROBOTS_SOURCE_DIR);
}

// The .urdf files of a folder, sorted, or the file itself.
void add_files(const fs::path& path, std::vector<fs::path>* out) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(path, ec))
      if (e.path().extension() == ".urdf") found.push_back(e.path());
    std::sort(found.begin(), found.end());
    out->insert(out->end(), found.begin(), found.end());
  } else if (fs::exists(path, ec)) {
    out->push_back(path);
  } else {
    throw UrdfError(path.string() + ": no such URDF file or folder");
  }
}

void add_robot(LibraryBuilder* lib, const fs::path& file) {
  const UrdfFile& urdf = lib->keep(std::make_unique<UrdfFile>(file.string()));
  const UrdfFileInfo& info = urdf.info();
  // The version carries the file's hash, so results name the exact
  // description they ran.
  PluginSpec spec(parameter_name(file.stem().string()),
                  "1.0.0+" + info.content_hash.substr(5, 12),
                  "URDF arm '" + info.robot_name + "' from " +
                      file.filename().string() + ": " +
                      std::to_string(info.movable_joints.size()) + " joints, " +
                      info.root_link + " to " + info.default_tip +
                      ", joint-space double integrator.");
  std::vector<bis_param_decl> decls;
  std::vector<std::unique_ptr<std::string>> strings;
  UrdfArm::declare_params(urdf, &decls, &strings);
  for (const bis_param_decl& d : decls) spec.add_param(d);
  const std::string name = spec.name();
  lib->add_robot<UrdfArm>(std::move(spec), urdf);
  lib->add_data_file(fs::absolute(file).lexically_normal().string(),
                     info.content_hash, name);
}

std::unique_ptr<LibraryBuilder> make_library(const LibraryConfig& config) {
  std::vector<fs::path> files;
  add_files(bundled_folder(), &files);
  for (const std::string& item : config.list(BIS_CONFIG_URDF))
    add_files(item, &files);
  // A file named twice (a folder and a file in it) is read once; two files
  // that would be robots of one name are refused, naming both.
  std::vector<fs::path> unique;
  std::vector<std::string> names;
  for (const fs::path& f : files) {
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(f, ec);
    bool seen = false;
    for (const fs::path& u : unique)
      seen = seen || fs::weakly_canonical(u, ec) == real;
    if (seen) continue;
    const std::string name = parameter_name(f.stem().string());
    for (size_t k = 0; k < names.size(); ++k)
      if (names[k] == name)
        throw UrdfError(f.string() + ": its robot name '" + name +
                        "' is also that of " + unique[k].string());
    unique.push_back(f);
    names.push_back(name);
  }
  if (unique.size() > kMaxRobots)
    throw UrdfError("more than " + std::to_string(kMaxRobots) +
                    " URDF files (--urdf)");
  auto lib = std::make_unique<LibraryBuilder>();
  for (const fs::path& f : unique) add_robot(lib.get(), f);
  return lib;
}

}  // namespace
}  // namespace bis::robots

BIS_PLUGIN_LIBRARY_CONFIGURED(bis::robots::make_library)
