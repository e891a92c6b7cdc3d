// Checking user-given parameter values against a plugin's declarations.
#ifndef BIS_HOST_LOADER_PARAMS_H_
#define BIS_HOST_LOADER_PARAMS_H_

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bis/plugin_abi.h"
#include "loader/plugin_registry.h"

namespace bis::host {

/// A rejected parameter; what() is one line naming where it came from, the
/// parameter and what was expected.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parameter values of one plugin instance, checked and in declaration
/// order. Owns the names the ABI view points into.
class ParamSet {
 public:
  struct Entry {
    std::string name;
    double value;
    std::string choice;  // chosen name for CHOICE parameters
  };
  ParamSet() = default;
  ParamSet(const ParamSet& other) : entries_(other.entries_) { rebuild(); }
  ParamSet& operator=(const ParamSet& other) {
    entries_ = other.entries_;
    rebuild();
    return *this;
  }
  void add(Entry entry) {
    entries_.push_back(std::move(entry));
    rebuild();
  }
  const std::vector<Entry>& entries() const { return entries_; }
  /// The view handed to the plugin's create().
  const bis_param_value* data() const { return view_.data(); }
  uint32_t size() const { return static_cast<uint32_t>(view_.size()); }
  /// "a=1,b=zeroing_barrier" in declaration order (empty when none).
  std::string to_string() const;

 private:
  void rebuild();
  std::vector<Entry> entries_;
  std::vector<bis_param_value> view_;
};

/// Checks `given` (name, text value) pairs against the plugin's declared
/// parameters: unknown names get the nearest known name suggested; numbers
/// must parse, be finite, integral for INTEGER, 0/1/true/false for BOOL, a
/// listed name (or index) for CHOICE, and lie in the declared range.
/// `origin` names where the values came from (file and field, or flag).
ParamSet resolve_params(
    const Plugin& plugin,
    const std::vector<std::pair<std::string, std::string>>& given,
    const std::string& origin);

/// Splits "name=value" (as given to --param); throws ParamError otherwise.
std::pair<std::string, std::string> split_assignment(const std::string& text,
                                                     const std::string& origin);

/// The choices of a CHOICE declaration, in index order.
std::vector<std::string> choices_of(const bis_param_decl& decl);

/// Text of a declaration's type, e.g. "real", "choice".
std::string type_name(bis_param_type type);

/// A value formatted without trailing noise (shortest round-trip form).
std::string format_number(double value);

}  // namespace bis::host

#endif  // BIS_HOST_LOADER_PARAMS_H_
