/// \file
/// Parameter declarations and values: what a plugin declares (bis::ParamList,
/// built with bis::params() from real_param(), integer_param(), bool_param()
/// and choice_param(), concatenated with +), what its constructor reads
/// (bis::Params) and the rule for length-dimensioned defaults in scaled
/// worlds (bis::LengthParam).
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
/// object. given() tells a value the user chose (on the command line, in an
/// experiment's grid) from a default: create() receives only the former.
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
    for (uint32_t i = 0; i < count_; ++i) {
      values_[i] = decls[i].default_value;
      given_[i] = false;
    }
    if (value_count > 0 && values == nullptr)
      throw Error(BIS_STATUS_INVALID_ARGUMENT, "parameter values missing");
    for (uint32_t j = 0; j < value_count; ++j) {
      if (values[j].name == nullptr)
        throw Error(BIS_STATUS_INVALID_ARGUMENT, "parameter without a name");
      const uint32_t i = index(values[j].name);
      values_[i] = values[j].value;
      given_[i] = true;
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
  /// Whether the value was given to create() (else it is the declared
  /// default).
  bool given(std::string_view name) const { return given_[index(name)]; }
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
  bool given_[kMaxParams];
};

/// A parameter with a length dimension L^power (d_min: 1; a rate of
/// phi = d_min^2 - d^2 - k d_dot: 2; a time or a pure number: 0). A value
/// given to create() is used as given; the declared default, which is
/// written for the paper's world, follows the scenario's length_scale s as
/// default * s^power, so a quick run on a scaled world (scenarios/arms:
/// s = 0.1) gets defaults of that world's size. At s = 1 (or 0, unset) the
/// value is the default itself, bit for bit.
/// \code
/// explicit MyMethod(const bis::Params& p) : d_min_(p, "d_min", 1) {}
/// ... d_min_.at(in.length_scale()) ...
/// \endcode
class LengthParam {
 public:
  /// A parameter that no scale applies to (value 0).
  LengthParam() = default;
  /// Parameter `name` of params, of dimension L^power (-4 <= power <= 4).
  LengthParam(const Params& params, std::string_view name, int power)
      : LengthParam(params.real(name), power) {
    if (params.given(name)) power_ = 0;
  }
  /// A constant of a method that no one can give (a fixed margin of
  /// dimension L^power), which follows the scale as a default does.
  LengthParam(double value, int power) : value_(value), power_(power) {
    if (power < -4 || power > 4)
      throw Error(BIS_STATUS_INTERNAL, "LengthParam: power beyond 4");
  }
  /// The value in a world of this length_scale.
  double at(double length_scale) const {
    if (power_ == 0 || length_scale == 1.0 || length_scale == 0.0)
      return value_;
    double factor = 1.0;
    for (int i = 0; i < (power_ < 0 ? -power_ : power_); ++i)
      factor *= length_scale;
    return power_ > 0 ? value_ * factor : value_ / factor;
  }
  /// Whether the value follows the scale (a default of nonzero power).
  bool follows_scale() const { return power_ != 0; }

 private:
  double value_ = 0.0;
  int power_ = 0;
};

}  // namespace bis

#endif  // BIS_PARAMS_HPP_
