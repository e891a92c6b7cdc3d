#include "io/json.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace bis::host {

Json json_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // 2^53: below it every integer is a double exactly, and int64 holds it.
  constexpr double kExactIntegers = 9007199254740992.0;
  if (std::trunc(value) == value && std::abs(value) < kExactIntegers &&
      !(value == 0 && std::signbit(value)))
    return static_cast<int64_t>(value);
  return value;
}

Json json_decimal(const std::string& text) {
  // printf writes a NaN with its sign bit as "-nan"; JSON gets "nan".
  if (text == "nan" || text == "-nan") return "nan";
  if (text == "inf" || text == "-inf") return text;
  double value = 0;
  const char* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, value);
  if (res.ec != std::errc() || res.ptr != end)
    throw std::invalid_argument("json_decimal: not a number: '" + text + "'");
  return json_number(value);
}

std::string json_text(const Json& value, int indent) {
  return value.dump(indent, ' ', false, Json::error_handler_t::replace);
}

std::string json_for_script(const Json& value) {
  std::string text = json_text(value);
  // Outside strings JSON has no '<', so this changes strings only, and "\/"
  // is JSON's escape for '/'.
  for (size_t p = text.find("</"); p != std::string::npos;
       p = text.find("</", p + 3))
    text.replace(p, 2, "<\\/");
  return text;
}

}  // namespace bis::host
