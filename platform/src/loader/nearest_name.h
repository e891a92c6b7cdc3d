// Suggesting the nearest known name for a misspelt one.
#ifndef BIS_HOST_LOADER_NEAREST_NAME_H_
#define BIS_HOST_LOADER_NEAREST_NAME_H_

#include <string>
#include <string_view>
#include <vector>

namespace bis::host {

/// Edit (Levenshtein) distance between two strings.
size_t edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `name` when it is close enough to be a likely
/// misspelling (at most a third of its letters off), else "".
std::string nearest_name(std::string_view name,
                         const std::vector<std::string>& candidates);

/// `text` with control characters written as \xNN, so a name quoted in an
/// error message cannot break its one line.
inline std::string printable(std::string_view text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace bis::host

#endif  // BIS_HOST_LOADER_NEAREST_NAME_H_
