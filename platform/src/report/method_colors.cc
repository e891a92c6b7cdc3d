#include "report/method_colors.h"

#include <map>

#include "sim/random_stream.h"

namespace bis::host {

std::string method_color(const std::string& label) {
  static const std::map<std::string, std::string> fixed = {
      {"sss", "#27ae60"}, {"sma", "#2e6fd8"}, {"ssa", "#8e44ad"},
      {"bfm", "#c0392b"}, {"pfm", "#d4a017"}, {"unified", "#16a5a5"},
      {"none", "#7f8c8d"}};
  static const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                  "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  const auto it = fixed.find(label);
  if (it != fixed.end()) return it->second;
  return palette[hash64(label) % (sizeof(palette) / sizeof(palette[0]))];
}

}  // namespace bis::host
