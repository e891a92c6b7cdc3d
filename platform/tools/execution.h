// How run and sweep execute episodes: threads or isolated worker processes,
// and the per-episode time limit (--isolate, --episode_timeout).
#ifndef BIS_TOOLS_EXECUTION_H_
#define BIS_TOOLS_EXECUTION_H_

#include <gflags/gflags.h>

#include <boost/dll/runtime_symbol_info.hpp>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "run/run_plan.h"

DECLARE_bool(isolate);
DECLARE_string(episode_timeout);

namespace bis::tools {

/// Seconds of a duration text: "60s", "500ms", "2m" or a bare number of
/// seconds, from 1 ms to 1e6 s (beyond, the deadline arithmetic would
/// overflow); throws std::invalid_argument naming `flag` otherwise.
inline double parse_duration(const std::string& text, const std::string& flag) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  const std::string unit = end != nullptr ? std::string(end) : "";
  double scale = 0;
  if (unit.empty() || unit == "s") scale = 1;
  if (unit == "ms") scale = 1e-3;
  if (unit == "m" || unit == "min") scale = 60;
  const double seconds = value * scale;
  if (end == begin || scale == 0 || !std::isfinite(seconds) ||
      !(seconds >= 1e-3) || seconds > 1e6)
    throw std::invalid_argument(flag +
                                ": expected a duration from 1ms to 1000000s "
                                "such as 60s, 500ms or 2m, got '" +
                                text + "'");
  return seconds;
}

/// The execution options from the flags: isolation is on when asked for,
/// or by default when `plugins` names libraries of the user's.
inline host::ExecuteOptions execution_options(const std::string& plugins,
                                              int jobs) {
  host::ExecuteOptions o;
  o.jobs = jobs;
  gflags::CommandLineFlagInfo info;
  const bool given =
      gflags::GetCommandLineFlagInfo("isolate", &info) && !info.is_default;
  o.isolate = given ? FLAGS_isolate : !plugins.empty();
  o.episode_timeout =
      parse_duration(FLAGS_episode_timeout, "--episode_timeout");
  o.plugins = plugins;
  o.worker_binary = boost::dll::program_location().string();
  return o;
}

}  // namespace bis::tools

#endif  // BIS_TOOLS_EXECUTION_H_
