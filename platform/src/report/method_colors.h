// Every figure's colour of a method, shared by the report's figure families
// so that a method reads the same everywhere.
#ifndef BIS_HOST_REPORT_METHOD_COLORS_H_
#define BIS_HOST_REPORT_METHOD_COLORS_H_

#include <string>

namespace bis::host {

/// A method's colour in every figure (the paper's: SSS green, SMA blue),
/// stable across pages; methods without one of their own get one from a
/// palette by a hash of the label.
std::string method_color(const std::string& label);

}  // namespace bis::host

#endif  // BIS_HOST_REPORT_METHOD_COLORS_H_
