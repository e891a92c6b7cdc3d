/// \file
/// Libraries whose plugins come from data (ABI 1.2): bis::LibraryConfig, the
/// host's configuration for libraries; bis::PluginSpec, the text and
/// parameters of one plugin made at load time; bis::LibraryBuilder, which
/// makes the library's table from them; and BIS_PLUGIN_LIBRARY_CONFIGURED,
/// which exports it. A library of fixed plugins uses BIS_PLUGIN_LIBRARY
/// (bis/plugin.hpp) instead.
///
/// \code
/// std::unique_ptr<bis::LibraryBuilder> make(const bis::LibraryConfig& c) {
///   auto lib = std::make_unique<bis::LibraryBuilder>();
///   for (const std::string& path : c.list(BIS_CONFIG_URDF)) {
///     const Model& model = lib->keep(std::make_unique<Model>(path));
///     bis::PluginSpec spec(model.name(), "1.0.0", "A model from a file.");
///     spec.add_param(bis::real_param("gain", 1, 0, 10, "A gain."));
///     lib->add_robot<MyArm>(std::move(spec), model);  // MyArm(model, params)
///     lib->add_data_file(path);
///   }
///   return lib;
/// }
/// BIS_PLUGIN_LIBRARY_CONFIGURED(make)
/// \endcode
#ifndef BIS_LIBRARY_HPP_
#define BIS_LIBRARY_HPP_

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bis/detail/adapters.hpp"
#include "bis/plugin_abi.h"

namespace bis {

/// The host's configuration for libraries, seen from C++ (a copy: it
/// outlives the call).
class LibraryConfig {
 public:
  /// No configuration (what a host before ABI 1.2, or a plain entry call,
  /// gives).
  LibraryConfig() = default;
  /// A copy of c (NULL: no configuration).
  explicit LibraryConfig(const bis_library_config* c) {
    if (c == nullptr || c->entries == nullptr) return;
    for (uint32_t i = 0; i < c->entry_count; ++i) {
      const bis_config_entry& e = c->entries[i];
      if (e.key != nullptr) entries_[e.key] = e.value ? e.value : "";
    }
  }
  /// The value of key, "" when the host gave none.
  std::string value(std::string_view key) const {
    const auto it = entries_.find(std::string(key));
    return it == entries_.end() ? std::string() : it->second;
  }
  /// The value of key split at sep, each item trimmed of blanks, empty items
  /// dropped.
  std::vector<std::string> list(std::string_view key, char sep = ',') const {
    std::vector<std::string> out;
    const std::string v = value(key);
    size_t begin = 0;
    while (begin <= v.size()) {
      size_t end = v.find(sep, begin);
      if (end == std::string::npos) end = v.size();
      std::string item = v.substr(begin, end - begin);
      const size_t first = item.find_first_not_of(" \t");
      if (first != std::string::npos)
        out.push_back(
            item.substr(first, item.find_last_not_of(" \t") - first + 1));
      begin = end + 1;
    }
    return out;
  }
  /// Every key=value, one per line in key order: equal texts are equal
  /// configurations.
  std::string text() const {
    std::string out;
    for (const auto& [k, v] : entries_) out += k + "=" + v + "\n";
    return out;
  }

 private:
  std::map<std::string, std::string> entries_;
};

/// The name, version, summary and parameter declarations of one plugin made
/// at load time; it owns their strings.
class PluginSpec {
 public:
  /// A plugin called name ([a-z0-9_]+), of version and one-line summary.
  PluginSpec(std::string name, std::string version, std::string summary)
      : name_(keep(std::move(name))),
        version_(keep(std::move(version))),
        summary_(keep(std::move(summary))) {}
  /// A copy of s that lives as long as the spec (for declarations' names,
  /// docs and choices).
  const char* keep(std::string s) { return strings_.emplace_back(s).c_str(); }
  /// Appends a declaration, its strings copied.
  void add_param(const bis_param_decl& decl) {
    bis_param_decl d = decl;
    d.name = decl.name ? keep(decl.name) : nullptr;
    d.doc = decl.doc ? keep(decl.doc) : nullptr;
    d.choices = decl.choices ? keep(decl.choices) : nullptr;
    decls_.push_back(d);
  }
  /// Appends every declaration of a list (a ParamList, a C array, ...).
  template <class List>
  void add_params(const List& list) {
    for (const bis_param_decl& d : list) add_param(d);
  }
  /// The plugin's name.
  const char* name() const { return name_; }
  /// The declarations so far.
  const std::vector<bis_param_decl>& params() const { return decls_; }

 private:
  friend class LibraryBuilder;
  std::deque<std::string> strings_;  // a deque keeps c_str() stable
  const char* name_;
  const char* version_;
  const char* summary_;
  std::vector<bis_param_decl> decls_;
};

/// Makes the table of a library whose plugins come from data: each plugin
/// class T is made as T(const Context&, const Params&) from the context it
/// was added with. Add everything, then return the builder from the
/// BIS_PLUGIN_LIBRARY_CONFIGURED function, which keeps it (and so every
/// table and context it holds) while the library is loaded.
class LibraryBuilder {
 public:
  LibraryBuilder() = default;
  LibraryBuilder(const LibraryBuilder&) = delete;
  LibraryBuilder& operator=(const LibraryBuilder&) = delete;

  /// Keeps an object (a model's description, say) as long as the library.
  template <class U>
  U& keep(std::unique_ptr<U> object) {
    U& ref = *object;
    kept_.push_back(std::shared_ptr<void>(std::move(object)));
    return ref;
  }
  /// Adds a robot model class T (the members robot_plugin() lists) made
  /// from context, which must outlive the library (keep() it).
  template <class T, class Context>
  void add_robot(PluginSpec spec, const Context& context) {
    Entry<Context>& e = add_entry(std::move(spec), context);
    e.table.robot = detail::robot_table<T>(
        head<T>(e, BIS_KIND_ROBOT, sizeof(bis_robot_plugin)));
    e.table.robot.context = &e.bound;
    e.table.robot.create_in_context = &detail::create_in_context<T, Context>;
  }
  /// Adds a controller class T (see controller_plugin()) made from context.
  template <class T, class Context>
  void add_controller(PluginSpec spec, const Context& context) {
    Entry<Context>& e = add_entry(std::move(spec), context);
    e.table.controller = {
        head<T>(e, BIS_KIND_CONTROLLER, sizeof(bis_controller_plugin)),
        &detail::ControllerAdapter<T>::compute_control, &e.bound,
        &detail::create_in_context<T, Context>};
  }
  /// Adds an agent policy class T (see agent_plugin()) made from context.
  template <class T, class Context>
  void add_agent(PluginSpec spec, const Context& context) {
    Entry<Context>& e = add_entry(std::move(spec), context);
    e.table.agent = {head<T>(e, BIS_KIND_AGENT, sizeof(bis_agent_plugin)),
                     &detail::AgentAdapter<T>::act, &e.bound,
                     &detail::create_in_context<T, Context>};
  }
  /// Declares a file the library read (absolute path), so the host folds it
  /// into the identity of the plugin named `plugin` (empty: of every plugin
  /// of the library). content_hash: "sha1:<hex>" of the bytes read, or empty
  /// for the host to hash the file.
  void add_data_file(std::string path, std::string content_hash = "",
                     std::string plugin = "") {
    files_.push_back(
        {std::move(path), std::move(content_hash), std::move(plugin)});
  }
  /// The plugins added so far.
  size_t size() const { return entries_.size(); }

  /// The library's table; valid while the builder lives.
  const bis_library* table() {
    infos_.clear();
    for (const auto& e : entries_) infos_.push_back(e->info());
    data_.clear();
    for (const File& f : files_)
      data_.push_back(
          {f.path.c_str(),
           f.content_hash.empty() ? nullptr : f.content_hash.c_str(),
           f.plugin.empty() ? nullptr : f.plugin.c_str()});
    library_ = {BIS_ABI_MAJOR,
                BIS_ABI_MINOR,
                sizeof(bis_library),
                static_cast<uint32_t>(infos_.size()),
                infos_.data(),
                static_cast<uint32_t>(data_.size()),
                data_.empty() ? nullptr : data_.data()};
    return &library_;
  }

 private:
  struct EntryBase {
    virtual ~EntryBase() = default;
    virtual const bis_plugin_info* info() const = 0;
  };
  template <class Context>
  struct Entry : EntryBase {
    explicit Entry(PluginSpec s) : spec(std::move(s)) {}
    PluginSpec spec;
    detail::BoundContext<Context> bound;
    /// The plugin's table, of its kind.
    union Table {
      Table() : robot{} {}
      bis_robot_plugin robot;            ///< a robot model's
      bis_controller_plugin controller;  ///< a controller's
      bis_agent_plugin agent;            ///< an agent policy's
    } table;
    const bis_plugin_info* info() const override { return &table.robot.info; }
  };
  struct File {
    std::string path, content_hash, plugin;
  };

  template <class Context>
  Entry<Context>& add_entry(PluginSpec spec, const Context& context) {
    auto e = std::make_unique<Entry<Context>>(std::move(spec));
    e->bound = {&context, e->spec.decls_.data(),
                static_cast<uint32_t>(e->spec.decls_.size())};
    Entry<Context>& ref = *e;
    entries_.push_back(std::move(e));
    return ref;
  }
  template <class T, class Context>
  static bis_plugin_info head(const Entry<Context>& e, bis_kind kind,
                              uint32_t size) {
    const PluginSpec& s = e.spec;
    return {BIS_ABI_MAJOR,
            BIS_ABI_MINOR,
            size,
            kind,
            s.name_,
            s.version_,
            s.summary_,
            s.decls_.empty() ? nullptr : s.decls_.data(),
            static_cast<uint32_t>(s.decls_.size()),
            &detail::create_needs_context,
            &detail::destroy<T>};
  }
  std::vector<std::unique_ptr<EntryBase>> entries_;
  std::vector<std::shared_ptr<void>> kept_;
  std::vector<File> files_;
  std::vector<const bis_plugin_info*> infos_;
  std::vector<bis_data_file> data_;
  bis_library library_{};
};

namespace detail {

// The state behind BIS_PLUGIN_LIBRARY_CONFIGURED: one built library per
// distinct configuration (the host may load the library again with another),
// and the last error.
struct ConfiguredLibraries {
  std::mutex mutex;
  std::map<std::string, std::unique_ptr<LibraryBuilder>> built;
  std::string error;
};

// Destroyed when the library is unloaded (or at exit), which frees every
// table with it: the host unloads a library only once no plugin of it is
// held.
inline ConfiguredLibraries& configured_libraries() {
  static ConfiguredLibraries state;
  return state;
}

template <class Make>
const bis_library* configured_library(const bis_library_config* c,
                                      Make&& make) noexcept {
  ConfiguredLibraries& s = configured_libraries();
  std::lock_guard<std::mutex> lock(s.mutex);
  try {
    const LibraryConfig config(c);
    const std::string key = config.text();
    auto it = s.built.find(key);
    if (it == s.built.end()) it = s.built.emplace(key, make(config)).first;
    if (!it->second) throw std::runtime_error("the library made no table");
    s.error.clear();
    return it->second->table();
  } catch (const std::exception& e) {
    s.error = e.what();
  } catch (...) {
    s.error = "unknown exception";
  }
  return nullptr;
}

inline const char* configured_library_error() noexcept {
  return configured_libraries().error.c_str();
}

}  // namespace detail
}  // namespace bis

/// Exports a library whose plugins come from the host's configuration:
/// `make` is a function `std::unique_ptr<bis::LibraryBuilder>(const
/// bis::LibraryConfig&)`, called once per distinct configuration; an
/// exception it throws makes the library refuse to load, with its what() as
/// the line the host prints. A host before ABI 1.2 calls the plain entry,
/// which gives `make` an empty configuration.
#define BIS_PLUGIN_LIBRARY_CONFIGURED(make)                                  \
  extern "C" BIS_PLUGIN_EXPORT const bis_library*                            \
  bis_plugin_library_configured(const bis_library_config* config) {          \
    return ::bis::detail::configured_library(config, make);                  \
  }                                                                          \
  extern "C" BIS_PLUGIN_EXPORT const bis_library* bis_plugin_library(void) { \
    return ::bis::detail::configured_library(nullptr, make);                 \
  }                                                                          \
  extern "C" BIS_PLUGIN_EXPORT const char* bis_plugin_library_error(void) {  \
    return ::bis::detail::configured_library_error();                        \
  }

#endif  // BIS_LIBRARY_HPP_
