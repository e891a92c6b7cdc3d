/// \file
/// Parameter declarations and values: what a plugin declares (bis::ParamList,
/// built with bis::params() from real_param(), integer_param(), bool_param()
/// and choice_param(), concatenated with +) and what its constructor reads
/// (bis::Params).
#ifndef BIS_PARAMS_HPP_
#define BIS_PARAMS_HPP_

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>

#include "bis/plugin_abi.h"

namespace bis {

/// An error with a chosen status; the adapters report it across the ABI.
class Error : public std::runtime_error {
 public:
  /// An error reported as `status` (a BIS_STATUS_* code) with message what.
  Error(bis_status status, const std::string& what)
      : std::runtime_error(what), status_(status) {}
  /// The status the adapters return for this error.
  bis_status status() const { return status_; }

 private:
  bis_status status_;
};

/// Declares a real parameter (inclusive range).
constexpr bis_param_decl real_param(const char* name, double default_value,
                                    double min_value, double max_value,
                                    const char* doc) {
  return {name, BIS_PARAM_REAL, default_value, min_value, max_value, nullptr,
          doc};
}
/// Declares an integer parameter (inclusive range).
constexpr bis_param_decl integer_param(const char* name, int default_value,
                                       int min_value, int max_value,
                                       const char* doc) {
  return {name,
          BIS_PARAM_INTEGER,
          static_cast<double>(default_value),
          static_cast<double>(min_value),
          static_cast<double>(max_value),
          nullptr,
          doc};
}
/// Declares a boolean parameter (0 or 1).
constexpr bis_param_decl bool_param(const char* name, bool default_value,
                                    const char* doc) {
  return {name, BIS_PARAM_BOOL, default_value ? 1.0 : 0.0, 0.0, 1.0, nullptr,
          doc};
}
/// Declares a choice among '|'-separated names; the value is the index.
/// choice_count is the number of names: the range is 0 to choice_count - 1.
constexpr bis_param_decl choice_param(const char* name, int default_index,
                                      int choice_count, const char* choices,
                                      const char* doc) {
  return {name,
          BIS_PARAM_CHOICE,
          static_cast<double>(default_index),
          0.0,
          static_cast<double>(choice_count - 1),
          choices,
          doc};
}

/// A compile-time list of N parameter declarations; N may be 0. Lists
/// concatenate with +, so models that share parameters share one list:
/// \code
/// static constexpr auto kCommon = bis::params(bis::real_param(...));
/// static constexpr auto kParams = kCommon + bis::params(...);
/// \endcode
template <std::size_t N>
struct ParamList {
  std::array<bis_param_decl, N> decls{};  ///< the declarations, in order

  /// The declarations (nullptr when there are none).
  constexpr const bis_param_decl* data() const {
    if constexpr (N == 0) {
      return nullptr;
    } else {
      return decls.data();
    }
  }
  /// The number of declarations.
  static constexpr std::size_t size() { return N; }
  /// Iteration over the declarations.
  constexpr const bis_param_decl* begin() const { return decls.data(); }
  /// Iteration over the declarations.
  constexpr const bis_param_decl* end() const { return decls.data() + N; }
  /// Declaration i.
  constexpr const bis_param_decl& operator[](std::size_t i) const {
    return decls[i];
  }
};

/// The list of the given declarations (none: an empty list).
template <class... D>
constexpr ParamList<sizeof...(D)> params(const D&... decls) {
  return ParamList<sizeof...(D)>{{bis_param_decl(decls)...}};
}

/// The declarations of a, then those of b.
template <std::size_t A, std::size_t B>
constexpr ParamList<A + B> operator+(const ParamList<A>& a,
                                     const ParamList<B>& b) {
  ParamList<A + B> out;
  for (std::size_t i = 0; i < A; ++i) out.decls[i] = a.decls[i];
  for (std::size_t i = 0; i < B; ++i) out.decls[A + i] = b.decls[i];
  return out;
}

/// The parameters of one instance: declared defaults overridden by the
/// values given to create(). Looking up an undeclared name throws. The
/// wrapper hands it to T's constructor only: keep the values, not the
/// object.
class Params {
 public:
  /// Built from the declarations and the values given to create(). Throws
  /// Error: BIS_STATUS_INVALID_ARGUMENT for a value without a name or with an
  /// undeclared one, BIS_STATUS_INTERNAL beyond BIS_MAX_PARAMS declarations.
  Params(const bis_param_decl* decls, uint32_t decl_count,
         const bis_param_value* values, uint32_t value_count)
      : decls_(decls), count_(decl_count) {
    if (count_ > kMaxParams)
      throw Error(BIS_STATUS_INTERNAL, "too many params");
    for (uint32_t i = 0; i < count_; ++i) values_[i] = decls[i].default_value;
    if (value_count > 0 && values == nullptr)
      throw Error(BIS_STATUS_INVALID_ARGUMENT, "parameter values missing");
    for (uint32_t j = 0; j < value_count; ++j) {
      if (values[j].name == nullptr)
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "parameter without a name");
      values_[index(values[j].name)] = values[j].value;
    }
  }
  /// Built from a list's declarations (a ParamList, a C array) and the
  /// given values (none: every default), as the wrapper does for a class's
  /// kParams; for tests and hosts that make a plugin class directly.
  template <class List>
  explicit Params(const List& decls, const bis_param_value* values = nullptr,
                  uint32_t value_count = 0)
      : Params(std::data(decls), static_cast<uint32_t>(std::size(decls)),
               values, value_count) {}
  /// The value of a real (or any) parameter.
  double real(std::string_view name) const { return values_[index(name)]; }
  /// The value of an integer parameter.
  int integer(std::string_view name) const {
    return static_cast<int>(std::lround(real(name)));
  }
  /// The value of a boolean parameter.
  bool flag(std::string_view name) const { return real(name) != 0.0; }
  /// The index of a choice parameter's value.
  int choice(std::string_view name) const { return integer(name); }
  /// The number of declared parameters.
  uint32_t size() const { return count_; }
  /// Declaration i, 0 <= i < size().
  const bis_param_decl& declaration(uint32_t i) const { return decls_[i]; }

 private:
  static constexpr uint32_t kMaxParams = BIS_MAX_PARAMS;
  uint32_t index(std::string_view name) const {
    for (uint32_t i = 0; i < count_; ++i) {
      if (name == decls_[i].name) return i;
    }
    throw Error(BIS_STATUS_INVALID_ARGUMENT,
                "unknown parameter '" + std::string(name) + "'");
  }
  const bis_param_decl* decls_;
  uint32_t count_;
  double values_[kMaxParams];
};

}  // namespace bis

#endif  // BIS_PARAMS_HPP_
