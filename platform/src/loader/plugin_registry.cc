#include "loader/plugin_registry.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <type_traits>

#include "loader/content_hash.h"
#include "loader/nearest_name.h"

namespace bis::host {
namespace {

std::string describe(const std::filesystem::path& file) {
  return file.string();
}

// The same file with the same bytes, as far as its metadata tells: any
// write changes the modification time, a replacement the inode.
bool unchanged(const struct stat& a, const struct stat& b) {
  return a.st_dev == b.st_dev && a.st_ino == b.st_ino &&
         a.st_size == b.st_size && a.st_mtim.tv_sec == b.st_mtim.tv_sec &&
         a.st_mtim.tv_nsec == b.st_mtim.tv_nsec &&
         a.st_ctim.tv_sec == b.st_ctim.tv_sec &&
         a.st_ctim.tv_nsec == b.st_ctim.tv_nsec;
}

// Smallest table of each kind this host understands (ABI 1.0): a table
// shorter than that is missing functions the host calls.
uint32_t minimum_size(bis_kind kind) {
  switch (kind) {
    case BIS_KIND_ROBOT:
      return offsetof(bis_robot_plugin, reference_control) +
             sizeof(bis_robot_plugin::reference_control);
    case BIS_KIND_CONTROLLER:
      return offsetof(bis_controller_plugin, compute_control) +
             sizeof(bis_controller_plugin::compute_control);
    case BIS_KIND_AGENT:
      return offsetof(bis_agent_plugin, act) + sizeof(bis_agent_plugin::act);
    default:
      return 0;
  }
}

// Whether a table of struct_size bytes holds the field that ends at `end`.
bool covers(uint32_t struct_size, size_t end) { return struct_size >= end; }

// The context-taking create of a 1.2 table, when it has one (a plugin of an
// older table, or one that leaves it NULL, is made by the head's create).
void context_create(const bis_plugin_info& info, const void** context,
                    bis_create_in_context_fn* create) {
  *context = nullptr;
  *create = nullptr;
  auto take = [&](const auto& table) {
    using Table = std::decay_t<decltype(table)>;
    if (covers(info.struct_size, offsetof(Table, create_in_context) +
                                     sizeof(table.create_in_context))) {
      *context = table.context;
      *create = table.create_in_context;
    }
  };
  switch (info.kind) {
    case BIS_KIND_ROBOT:
      take(*reinterpret_cast<const bis_robot_plugin*>(&info));
      break;
    case BIS_KIND_CONTROLLER:
      take(*reinterpret_cast<const bis_controller_plugin*>(&info));
      break;
    case BIS_KIND_AGENT:
      take(*reinterpret_cast<const bis_agent_plugin*>(&info));
      break;
    default:
      break;
  }
  if (*create == nullptr) *context = nullptr;
}

// The library's declared data files (ABI 1.2), each with its hash: the one
// the library gives, else the file's own.
std::vector<std::pair<std::string, DataFile>> declared_files(
    const std::filesystem::path& file, const bis_library& lib) {
  std::vector<std::pair<std::string, DataFile>> out;
  if (!covers(lib.struct_size,
              offsetof(bis_library, data_files) + sizeof(lib.data_files)) ||
      lib.data_file_count == 0)
    return out;
  if (lib.data_files == nullptr)
    throw LoadError(describe(file) + ": declares " +
                    std::to_string(lib.data_file_count) +
                    " data files but gives no table");
  for (uint32_t i = 0; i < lib.data_file_count; ++i) {
    const bis_data_file& f = lib.data_files[i];
    const std::string where =
        describe(file) + ": data file " + std::to_string(i);
    if (f.path == nullptr || *f.path == '\0')
      throw LoadError(where + " has no path");
    DataFile d{f.path, f.content_hash ? f.content_hash : ""};
    if (d.content_hash.empty()) {
      std::error_code ec;
      if (!std::filesystem::is_regular_file(d.path, ec))
        throw LoadError(where + " (" + d.path +
                        "): not a regular file to hash");
      d.content_hash = content_hash(d.path);
    } else if (d.content_hash.size() != 45 ||
               d.content_hash.compare(0, 5, "sha1:") != 0 ||
               d.content_hash.find_first_not_of("0123456789abcdef", 5) !=
                   std::string::npos) {
      throw LoadError(where + " (" + d.path +
                      "): content_hash is not sha1:<40 lowercase hex digits>");
    }
    out.emplace_back(f.plugin ? f.plugin : "", std::move(d));
  }
  return out;
}

bool valid_name(const char* name) {
  if (name == nullptr || *name == '\0') return false;
  for (const char* c = name; *c; ++c) {
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_'))
      return false;
  }
  return true;
}

// Checks that every function pointer of a table is set.
bool functions_present(const bis_plugin_info& info) {
  if (!info.create || !info.destroy) return false;
  const auto* raw = reinterpret_cast<const unsigned char*>(&info);
  const size_t begin = sizeof(bis_plugin_info);
  const size_t end = minimum_size(info.kind);
  for (size_t off = begin; off + sizeof(void*) <= end; off += sizeof(void*)) {
    void* fn = nullptr;
    std::memcpy(&fn, raw + off, sizeof(void*));
    if (fn == nullptr) return false;
  }
  return true;
}

void check_params(const std::filesystem::path& file,
                  const bis_plugin_info& info) {
  if (info.param_count > BIS_MAX_PARAMS)
    throw LoadError(describe(file) + ": plugin '" + info.name + "' declares " +
                    std::to_string(info.param_count) +
                    " parameters, more than BIS_MAX_PARAMS (" +
                    std::to_string(BIS_MAX_PARAMS) + ")");
  if (info.param_count > 0 && info.params == nullptr)
    throw LoadError(describe(file) + ": plugin '" + info.name +
                    "' declares parameters but gives no table");
  for (uint32_t i = 0; i < info.param_count; ++i) {
    const bis_param_decl& p = info.params[i];
    const std::string where =
        describe(file) + ": plugin '" + info.name + "' parameter ";
    if (!valid_name(p.name))
      throw LoadError(where + std::to_string(i) + " has an invalid name");
    if (!(p.min_value <= p.default_value && p.default_value <= p.max_value))
      throw LoadError(where + "'" + p.name +
                      "' has a default outside [min, max]");
    if (p.type == BIS_PARAM_CHOICE && p.choices == nullptr)
      throw LoadError(where + "'" + p.name + "' is a choice without choices");
    for (uint32_t j = 0; j < i; ++j) {
      if (std::string_view(p.name) == info.params[j].name)
        throw LoadError(where + "'" + p.name + "' is declared twice");
    }
  }
}

std::string octal_mode(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

}  // namespace

void check_trusted(const std::filesystem::path& path, bool folder) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) return;  // reported by the caller
  const char* what = folder ? "plugin folder" : "plugin file";
  const bool other_group = st.st_gid != ::getegid() && st.st_gid != 0;
  if ((st.st_mode & S_IWOTH) || ((st.st_mode & S_IWGRP) && other_group))
    throw LoadError(describe(path) + ": refused: " + what +
                    " writable by other users (mode " + octal_mode(st.st_mode) +
                    "; chmod go-w to trust it)");
  if (st.st_uid != 0 && st.st_uid != ::geteuid())
    throw LoadError(describe(path) + ": refused: " + what +
                    " owned by another user (uid " + std::to_string(st.st_uid) +
                    ")");
}

std::string_view kind_name(bis_kind kind) {
  switch (kind) {
    case BIS_KIND_ROBOT:
      return "robot";
    case BIS_KIND_CONTROLLER:
      return "controller";
    case BIS_KIND_AGENT:
      return "agent";
    default:
      return "unknown";
  }
}

namespace {
LibraryConfig& config_storage() {
  static LibraryConfig config;
  return config;
}
}  // namespace

void set_library_config(LibraryConfig config) {
  LibraryConfig kept;
  for (auto& [key, value] : config)
    if (!value.empty()) kept.emplace_back(std::move(key), std::move(value));
  config_storage() = std::move(kept);
}

const LibraryConfig& library_config() { return config_storage(); }

void PluginRegistry::load_directory(const std::filesystem::path& dir,
                                    const LibraryConfig& config) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec))
    throw LoadError(describe(dir) + ": plugin folder not found");
  check_trusted(dir, true);
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".so")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) load_library(f, config);
}

void PluginRegistry::load_library(const std::filesystem::path& file,
                                  const LibraryConfig& config) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw LoadError(describe(file) + ": no such plugin file");
  // Only files that no other user can change are loaded: the file itself
  // and the folder it is in (after following links).
  const auto real = std::filesystem::weakly_canonical(file, ec);
  check_trusted(real.parent_path(), true);
  check_trusted(real, false);
  // What is recorded is what runs: the library is hashed from a descriptor
  // held open across the load, and the load is accepted only when that file
  // is unchanged (size, times) and still the one at the path the loader
  // opened (device, inode), so a file swapped or rewritten between the hash
  // and the load is refused. (Loading through /proc/self/fd/N would be
  // tighter still, but a library then cannot find its own folder with
  // dladdr, as the URDF library does for its bundled robots.)
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0)
    throw LoadError(describe(file) + ": cannot open: " + std::strerror(errno));
  struct stat before {};
  const bool stat_ok = ::fstat(fd, &before) == 0;
  const std::string hash = stat_ok ? content_hash_of_descriptor(fd) : "";
  if (hash.empty()) {
    ::close(fd);
    throw LoadError(describe(file) + ": cannot read the library");
  }
  auto library = std::make_shared<boost::dll::shared_library>();
  boost::system::error_code dll_ec;
  library->load(
      boost::dll::fs::path(file.string()),
      boost::dll::load_mode::rtld_local | boost::dll::load_mode::rtld_now,
      dll_ec);
  struct stat after {
  }, at_path{};
  const bool same =
      ::fstat(fd, &after) == 0 && ::stat(file.c_str(), &at_path) == 0 &&
      unchanged(before, after) && at_path.st_dev == before.st_dev &&
      at_path.st_ino == before.st_ino;
  ::close(fd);
  if (dll_ec)
    throw LoadError(describe(file) +
                    ": cannot load library: " + dll_ec.message());
  if (!same)
    throw LoadError(describe(file) +
                    ": the file changed while it was loaded (what was hashed "
                    "is not what was loaded); load it again");
  if (!library->has(BIS_ENTRY_SYMBOL))
    throw LoadError(describe(file) + ": missing entry symbol '" +
                    BIS_ENTRY_SYMBOL + "' (not a bis plugin library?)");
  const bis_library* lib = nullptr;
  if (library->has(BIS_CONFIGURED_ENTRY_SYMBOL)) {
    // ABI 1.2: the library lists its plugins from the host's configuration.
    std::vector<bis_config_entry> entries;
    for (const auto& [key, value] : config)
      entries.push_back({key.c_str(), value.c_str()});
    const bis_library_config c{sizeof(bis_library_config), BIS_ABI_MAJOR,
                               BIS_ABI_MINOR,
                               static_cast<uint32_t>(entries.size()),
                               entries.empty() ? nullptr : entries.data()};
    lib = library->get<const bis_library*(const bis_library_config*)>(
        BIS_CONFIGURED_ENTRY_SYMBOL)(&c);
  } else {
    lib = library->get<const bis_library*()>(BIS_ENTRY_SYMBOL)();
  }
  if (lib == nullptr) {
    // A library that reads description files says which one failed.
    if (library->has(BIS_ENTRY_ERROR_SYMBOL)) {
      const char* why = library->get<const char*()>(BIS_ENTRY_ERROR_SYMBOL)();
      if (why != nullptr && *why != '\0') {
        std::string line(why);
        line = line.substr(0, line.find('\n'));  // one line, whatever it says
        throw LoadError(describe(file) + ": " + line);
      }
    }
    throw LoadError(describe(file) + ": entry function returned no table");
  }
  if (lib->abi_major != BIS_ABI_MAJOR) {
    std::ostringstream msg;
    msg << describe(file) << ": built for plugin ABI " << lib->abi_major << "."
        << lib->abi_minor << ", this host speaks ABI " << BIS_ABI_MAJOR << "."
        << BIS_ABI_MINOR;
    throw LoadError(msg.str());
  }
  // 1.0's size is the least: fields appended since are read only when the
  // library's struct_size covers them.
  constexpr uint32_t kLibrary10 =
      offsetof(bis_library, plugins) + sizeof(bis_library::plugins);
  if (lib->struct_size < kLibrary10)
    throw LoadError(describe(file) + ": library table too small (" +
                    std::to_string(lib->struct_size) +
                    " bytes, expected >= " + std::to_string(kLibrary10) + ")");
  // A library made from its configuration may hold no plugin (none
  // configured); one that lists plugins gives their table.
  if (lib->plugin_count > 0 && lib->plugins == nullptr)
    throw LoadError(describe(file) + ": library lists " +
                    std::to_string(lib->plugin_count) +
                    " plugins but gives no table");
  const auto files = declared_files(file, *lib);
  std::vector<Plugin> loaded;
  for (uint32_t i = 0; i < lib->plugin_count; ++i) {
    const bis_plugin_info* info = lib->plugins[i];
    if (info == nullptr)
      throw LoadError(describe(file) + ": plugin " + std::to_string(i) +
                      " has no table");
    if (!valid_name(info->name))
      throw LoadError(describe(file) + ": plugin " + std::to_string(i) +
                      " has an invalid name (expected [a-z0-9_]+)");
    const std::string who = describe(file) + ": plugin '" + info->name + "'";
    if (info->abi_major != BIS_ABI_MAJOR) {
      std::ostringstream msg;
      msg << who << " built for plugin ABI " << info->abi_major << "."
          << info->abi_minor << ", this host speaks ABI " << BIS_ABI_MAJOR
          << "." << BIS_ABI_MINOR;
      throw LoadError(msg.str());
    }
    const uint32_t need = minimum_size(info->kind);
    if (need == 0)
      throw LoadError(who + " has unknown kind " + std::to_string(info->kind));
    if (info->struct_size < need)
      throw LoadError(who + " table too small (" +
                      std::to_string(info->struct_size) +
                      " bytes, expected >= " + std::to_string(need) +
                      " for a " + std::string(kind_name(info->kind)) + ")");
    if (!functions_present(*info))
      throw LoadError(who + " table has a null function pointer");
    check_params(file, *info);
    auto clash = [&](const Plugin& p) { return p.name() == info->name; };
    if (std::any_of(plugins_.begin(), plugins_.end(), clash) ||
        std::any_of(loaded.begin(), loaded.end(), clash)) {
      const Plugin* first = find(info->name);
      throw LoadError(who + " duplicates the name of a plugin already loaded" +
                      (first ? " from " + describe(first->path) : ""));
    }
    Plugin plugin{info, library, std::filesystem::absolute(file), hash, {}};
    for (const auto& [owner, data] : files)
      if (owner.empty() || owner == info->name)
        plugin.data_files.push_back(data);
    context_create(*info, &plugin.context, &plugin.create_in_context);
    loaded.push_back(std::move(plugin));
  }
  for (const auto& file_of : files) {
    const std::string& owner = file_of.first;
    const bool known =
        owner.empty() ||
        std::any_of(loaded.begin(), loaded.end(),
                    [&](const Plugin& p) { return p.name() == owner; });
    if (!known)
      throw LoadError(describe(file) + ": data file " + file_of.second.path +
                      " names plugin '" + printable(owner) +
                      "', which the library does not hold");
  }
  plugins_.insert(plugins_.end(), loaded.begin(), loaded.end());
}

const Plugin* PluginRegistry::find(std::string_view name) const {
  for (const auto& p : plugins_) {
    if (p.name() == name) return &p;
  }
  return nullptr;
}

const Plugin& PluginRegistry::get(std::string_view name, bis_kind kind) const {
  const Plugin* p = find(name);
  if (p != nullptr && p->kind() == kind) return *p;
  std::vector<std::string> names;
  for (const auto& q : plugins_) {
    if (q.kind() == kind) names.emplace_back(q.name());
  }
  std::string msg = "unknown " + std::string(kind_name(kind)) + " plugin '" +
                    printable(name) + "'";
  if (p != nullptr)
    msg += " ('" + printable(name) + "' is a " +
           std::string(kind_name(p->kind())) + ")";
  const std::string near = nearest_name(name, names);
  if (!near.empty()) msg += "; did you mean '" + near + "'?";
  throw LoadError(msg);
}

std::filesystem::path bundled_plugin_dir() {
  const auto exe = boost::dll::program_location();
  return std::filesystem::path(exe.parent_path().string()) / ".." / "lib" /
         "bis" / "plugins";
}

PluginRegistry load_plugins(const std::string& extra) {
  PluginRegistry registry;
  registry.load_directory(bundled_plugin_dir().lexically_normal());
  std::stringstream list(extra);
  std::string item;
  while (std::getline(list, item, ',')) {
    if (!item.empty()) registry.load_library(item);
  }
  return registry;
}

}  // namespace bis::host
