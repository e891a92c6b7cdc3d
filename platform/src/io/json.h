// Writing JSON: every JSON text bis writes (bis export, bis plugins, bis
// frontier, the replay page's data) is built as a nlohmann::ordered_json
// value and printed by the library, so escaping and syntax are the
// library's, never hand-written. Objects keep their keys in the order they
// are set. The helpers below fix how numbers appear, the one thing the
// library's defaults would change from what bis wrote before.
#ifndef BIS_HOST_IO_JSON_H_
#define BIS_HOST_IO_JSON_H_

#include <nlohmann/json.hpp>
#include <string>

namespace bis::host {

/// A JSON value; objects keep insertion order.
using Json = nlohmann::ordered_json;

/// `value` as a JSON number: an integral value of magnitude below 2^53 as
/// an integer, so it prints without a fraction ("3", not the library's
/// "3.0"); any other finite value as a double, printed as the shortest text
/// that reads back as the same double. A non-finite value, which JSON cannot
/// hold, becomes the string "nan", "inf" or "-inf".
Json json_number(double value);

/// The decimal `text` (as printf or std::to_chars write numbers) as a JSON
/// number through json_number: a writer that rounds its numbers for
/// readers (three decimals, six significant digits) keeps that rounding.
/// "nan" (or "-nan"), "inf" and "-inf" give the strings "nan", "inf" and
/// "-inf". Throws std::invalid_argument
/// for text that is not a number.
Json json_decimal(const std::string& text);

/// `value` as JSON text: compact, or with `indent` spaces per level (and a
/// newline after every element). A string that is not valid UTF-8 (a
/// plugin's or a file's bytes) has its invalid bytes written as U+FFFD
/// rather than failing the whole output.
std::string json_text(const Json& value, int indent = -1);

/// `value` as compact JSON text (json_text) to be placed inside an HTML
/// <script> element: every "</" is written "<\/" (the same string to a JSON
/// reader), so no string in the data can end the element.
std::string json_for_script(const Json& value);

}  // namespace bis::host

#endif  // BIS_HOST_IO_JSON_H_
