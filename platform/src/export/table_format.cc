#include "export/table_format.h"

#include <charconv>
#include <cmath>

#include "io/json.h"

namespace bis::host {
namespace {

std::string uint_text(uint64_t value) {
  char buf[24];
  auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::string csv_field(const std::string& s) {
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_cell(const Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) return csv_field(*s);
  if (const auto* d = std::get_if<double>(&cell)) return number_text(*d);
  if (const auto* u = std::get_if<uint64_t>(&cell)) return uint_text(*u);
  return "";
}

Json json_cell(const Cell& cell) {
  if (const auto* s = std::get_if<std::string>(&cell)) return *s;
  if (const auto* d = std::get_if<double>(&cell)) return json_number(*d);
  if (const auto* u = std::get_if<uint64_t>(&cell)) return *u;
  return nullptr;
}

}  // namespace

std::string number_text(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof(buf), value);
  return std::string(buf, res.ptr);
}

std::string to_csv(const Table& table) {
  std::string out;
  for (size_t c = 0; c < table.columns.size(); ++c)
    out += (c ? "," : "") + csv_field(table.columns[c]);
  out += "\n";
  for (const auto& row : table.rows) {
    for (size_t c = 0; c < row.size(); ++c)
      out += (c ? "," : "") + csv_cell(row[c]);
    out += "\n";
  }
  return out;
}

std::string to_json(const Table& table) {
  if (table.rows.empty()) return "[]\n";
  std::string out = "[\n";
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const auto& cells = table.rows[r];
    Json row = Json::object();
    for (size_t c = 0; c < cells.size(); ++c)
      row[table.columns[c]] = json_cell(cells[c]);
    out += json_text(row) + (r + 1 < table.rows.size() ? ",\n" : "\n");
  }
  return out + "]\n";
}

}  // namespace bis::host
