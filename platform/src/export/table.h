// A rectangular table of typed cells: what `bis export` writes as CSV or
// JSON.
#ifndef BIS_HOST_EXPORT_TABLE_H_
#define BIS_HOST_EXPORT_TABLE_H_

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace bis::host {

/// One value: absent (std::monostate: CSV empty field, JSON null), text, a
/// real number or an unsigned integer (seeds and counts, kept exact).
using Cell = std::variant<std::monostate, std::string, double, uint64_t>;

/// Named columns and rows of exactly columns.size() cells each.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;
};

}  // namespace bis::host

#endif  // BIS_HOST_EXPORT_TABLE_H_
