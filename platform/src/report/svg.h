// SVG and HTML text primitives for the report pages: escaping, compact
// numbers and the few elements the plots are drawn with.
#ifndef BIS_HOST_REPORT_SVG_H_
#define BIS_HOST_REPORT_SVG_H_

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace bis::host::svg {

/// `text` with &, <, >, " and ' escaped, safe inside elements and quoted
/// attributes of HTML and SVG.
std::string escape(std::string_view text);

/// A coordinate or value with at most `decimals` decimals and no trailing
/// zeros ("1.5", "-2", "0.25"): keeps the inline SVG small. Non-finite
/// values print as 0 so a stray NaN cannot break the document.
std::string num(double value, int decimals = 2);

/// `value` with exactly `decimals` decimals ("0.50", "7.10"): for printed
/// statistics, whose precision should not vary from one entry to the next.
/// Non-finite values print as "nan" or "inf" (they are data, not
/// coordinates).
std::string fixed(double value, int decimals = 2);

/// Screen points of a polyline.
using Points = std::vector<std::pair<double, double>>;

/// `<line>` from (x1, y1) to (x2, y2); `attrs` are extra attributes
/// (e.g. `stroke="#000" stroke-width="1"`).
std::string line(double x1, double y1, double x2, double y2,
                 std::string_view attrs);

/// `<polyline>` through `points`.
std::string polyline(const Points& points, std::string_view attrs);

/// `<circle>` at (cx, cy) with radius r.
std::string circle(double cx, double cy, double r, std::string_view attrs);

/// `<rect>` with its top-left corner at (x, y).
std::string rect(double x, double y, double w, double h,
                 std::string_view attrs);

/// `<text>` at (x, y); `content` is escaped here.
std::string text(double x, double y, std::string_view content,
                 std::string_view attrs);

/// A diamond-shaped `<polygon>` centred at (cx, cy), half-diagonal r: the
/// marker of a hybrid-score configuration.
std::string diamond(double cx, double cy, double r, std::string_view attrs);

}  // namespace bis::host::svg

#endif  // BIS_HOST_REPORT_SVG_H_
