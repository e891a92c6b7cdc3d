#include "report/svg.h"

#include <cmath>
#include <cstdio>

namespace bis::host::svg {

std::string escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string num(double value, int decimals) {
  if (!std::isfinite(value)) value = 0;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  std::string s(buf);
  if (s.find('.') != std::string::npos) {
    while (!s.empty() && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  std::string s(buf);
  // "-0.00" reads as a negative number that is not there.
  if (s.find_first_not_of("-0.") == std::string::npos && s[0] == '-')
    s.erase(0, 1);
  return s;
}

std::string line(double x1, double y1, double x2, double y2,
                 std::string_view attrs) {
  return "<line x1=\"" + num(x1) + "\" y1=\"" + num(y1) + "\" x2=\"" + num(x2) +
         "\" y2=\"" + num(y2) + "\" " + std::string(attrs) + "/>";
}

std::string polyline(const Points& points, std::string_view attrs) {
  std::string p;
  for (const auto& [x, y] : points) {
    if (!p.empty()) p += ' ';
    p += num(x) + "," + num(y);
  }
  return "<polyline points=\"" + p + "\" fill=\"none\" " + std::string(attrs) +
         "/>";
}

std::string circle(double cx, double cy, double r, std::string_view attrs) {
  return "<circle cx=\"" + num(cx) + "\" cy=\"" + num(cy) + "\" r=\"" + num(r) +
         "\" " + std::string(attrs) + "/>";
}

std::string rect(double x, double y, double w, double h,
                 std::string_view attrs) {
  return "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) +
         "\" height=\"" + num(h) + "\" " + std::string(attrs) + "/>";
}

std::string text(double x, double y, std::string_view content,
                 std::string_view attrs) {
  return "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" " +
         std::string(attrs) + ">" + escape(content) + "</text>";
}

std::string diamond(double cx, double cy, double r, std::string_view attrs) {
  return "<polygon points=\"" + num(cx) + "," + num(cy - r) + " " +
         num(cx + r) + "," + num(cy) + " " + num(cx) + "," + num(cy + r) + " " +
         num(cx - r) + "," + num(cy) + "\" " + std::string(attrs) + "/>";
}

}  // namespace bis::host::svg
