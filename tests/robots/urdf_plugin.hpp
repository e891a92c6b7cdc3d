// Test support: the robots of the built URDF library (bis_robot_urdf.so),
// loaded the way the host loads it, with the test's arm4dof description
// (tests/fixtures/urdf/arm4dof_urdf.urdf) and a chain of every joint type
// (mixed_joints.urdf) beside the bundled ones.
#ifndef BIS_TESTS_ROBOTS_URDF_PLUGIN_HPP_
#define BIS_TESTS_ROBOTS_URDF_PLUGIN_HPP_

#include <dlfcn.h>

#include <stdexcept>
#include <string>

#include "bis/plugin_abi.h"

namespace bis::test {

/// The fixture folder of URDF files.
inline std::string urdf_fixture(const std::string& file) {
  return std::string(BIS_SOURCE_DIR) + "/tests/fixtures/urdf/" + file;
}

/// The table of the URDF robot `name` (ur5e, panda, arm4dof_urdf,
/// mixed_joints).
inline const bis_plugin_info* urdf_plugin_named(const std::string& name) {
  static const bis_library* library = [] {
    const std::string files = urdf_fixture("arm4dof_urdf.urdf") + "," +
                              urdf_fixture("mixed_joints.urdf");
    void* handle = ::dlopen(BIS_URDF_PLUGIN, RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) throw std::runtime_error(::dlerror());
    // The files reach the library through its configuration (ABI 1.2).
    auto entry = reinterpret_cast<bis_library_configured_entry>(
        ::dlsym(handle, BIS_CONFIGURED_ENTRY_SYMBOL));
    const bis_config_entry item{BIS_CONFIG_URDF, files.c_str()};
    const bis_library_config config{sizeof(bis_library_config), BIS_ABI_MAJOR,
                                    BIS_ABI_MINOR, 1, &item};
    const bis_library* lib = entry == nullptr ? nullptr : entry(&config);
    if (lib == nullptr) throw std::runtime_error("the URDF library refused");
    return lib;
  }();
  for (uint32_t i = 0; i < library->plugin_count; ++i)
    if (name == library->plugins[i]->name) return library->plugins[i];
  throw std::runtime_error("no URDF robot " + name);
}

}  // namespace bis::test

#endif  // BIS_TESTS_ROBOTS_URDF_PLUGIN_HPP_
