#include "analysis/paper_table.h"

#include <algorithm>
#include <limits>

namespace bis::host {

const PaperTable& paper_hybrid_scores() {
  const double null = std::numeric_limits<double>::quiet_NaN();
  static const PaperTable table{{"ball3d", "unicycle", "scara", "arm4dof"},
                                {"sss", "bfm", "ssa", "sma", "pfm"},
                                {{7.23, 3.13, 0.96, 5.23},
                                 {6.07, 2.73, 0.37, 2.53},
                                 {5.17, 2.37, null, 4.53},
                                 {5.37, 3.23, 0.39, 5.83},
                                 {2.50, null, 0.03, 4.10}}};
  return table;
}

std::vector<size_t> method_display_order(const ScoreTable& table) {
  std::vector<size_t> order;
  for (const auto& name : paper_hybrid_scores().methods) {
    for (size_t j = 0; j < table.methods.size(); ++j)
      if (table.methods[j] == name) order.push_back(j);
  }
  for (size_t j = 0; j < table.methods.size(); ++j) {
    if (std::find(order.begin(), order.end(), j) == order.end())
      order.push_back(j);
  }
  return order;
}

}  // namespace bis::host
