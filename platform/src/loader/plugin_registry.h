// Loading plugin libraries and finding plugins by name.
#ifndef BIS_HOST_LOADER_PLUGIN_REGISTRY_H_
#define BIS_HOST_LOADER_PLUGIN_REGISTRY_H_

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bis/plugin_abi.h"

namespace boost::dll {
class shared_library;
}

namespace bis::host {

/// A library or plugin that cannot be used; what() is one line naming the
/// file and the reason.
class LoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A data file a library declared it read (ABI 1.2).
struct DataFile {
  std::string path;
  std::string content_hash;  // "sha1:<hex>"
};

/// One plugin of a loaded library. Copies share the library, which stays
/// loaded while any copy (or any instance made from it) lives.
struct Plugin {
  const bis_plugin_info* info = nullptr;
  std::shared_ptr<boost::dll::shared_library> library;
  std::filesystem::path path;
  std::string content_hash;  // "sha1:<hex>" of the library file
  /// The data files its library read for it (or for all its plugins).
  std::vector<DataFile> data_files;
  /// ABI 1.2: the table's create_in_context and its context, or nullptr:
  /// the head's create makes instances.
  const void* context = nullptr;
  bis_create_in_context_fn create_in_context = nullptr;

  std::string_view name() const { return info->name; }
  bis_kind kind() const { return info->kind; }
  template <class Table>
  const Table& table() const {
    return *reinterpret_cast<const Table*>(info);
  }
};

/// The configuration the host gives every library (ABI 1.2's
/// bis_library_config): key and value pairs, keys unique (BIS_CONFIG_*).
using LibraryConfig = std::vector<std::pair<std::string, std::string>>;

/// Sets the configuration load_plugins gives libraries from now on in this
/// process (the bis command sets it from --urdf, --python and
/// --package_path; its worker processes from their arguments). Empty values
/// are dropped.
void set_library_config(LibraryConfig config);
/// The configuration load_plugins gives libraries.
const LibraryConfig& library_config();

/// Human-readable name of a plugin kind ("robot", "controller", "agent").
std::string_view kind_name(bis_kind kind);

/// The plugins the host can use, from the bundled folder and the files named
/// by the user. Loading validates every table before anything is used.
class PluginRegistry {
 public:
  /// Loads every library (*.so) in `dir`, in name order, with config.
  void load_directory(const std::filesystem::path& dir,
                      const LibraryConfig& config = library_config());
  /// Loads one library and validates it; throws LoadError naming the file.
  /// A library with the configured entry (ABI 1.2) gets `config`.
  void load_library(const std::filesystem::path& file,
                    const LibraryConfig& config = library_config());
  /// The plugin called `name`, or nullptr.
  const Plugin* find(std::string_view name) const;
  /// The plugin called `name` of `kind`; throws LoadError suggesting the
  /// nearest known name of that kind when there is none.
  const Plugin& get(std::string_view name, bis_kind kind) const;
  const std::vector<Plugin>& plugins() const { return plugins_; }

 private:
  std::vector<Plugin> plugins_;
};

/// Refuses (LoadError naming the path) a plugin file or folder that users
/// other than its owner can write (world-writable, or group-writable for a
/// group other than ours) or that belongs to a user other than us or root.
void check_trusted(const std::filesystem::path& path, bool folder);

/// The folder of bundled plugins: <dir of the running
/// binary>/../lib/bis/plugins.
std::filesystem::path bundled_plugin_dir();

/// Loads the bundled plugins and then each of `extra` (comma-separated
/// paths), as the `bis` command does.
PluginRegistry load_plugins(const std::string& extra);

}  // namespace bis::host

#endif  // BIS_HOST_LOADER_PLUGIN_REGISTRY_H_
