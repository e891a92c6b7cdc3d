// One-screen summaries of results, shared by run and sweep.
#ifndef BIS_TOOLS_SUMMARY_H_
#define BIS_TOOLS_SUMMARY_H_

#include <cstdio>
#include <string>

#include "bis/result.pb.h"

namespace bis::tools {

/// Prints one line per configuration: episodes, failures and mean metrics.
void print_summary(const bis::v1::ResultFile& result, std::FILE* out);

/// A progress line with ETA on stderr, redrawn in place.
class Progress {
 public:
  explicit Progress(std::string what);
  void update(size_t done, size_t total);
  void finish();

 private:
  std::string what_;
  double start_;
  double last_draw_ = -1;
  bool drawn_ = false;
};

}  // namespace bis::tools

#endif  // BIS_TOOLS_SUMMARY_H_
