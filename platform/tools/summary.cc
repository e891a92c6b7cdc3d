#include "summary.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>

namespace bis::tools {
namespace {

double now_seconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

void print_summary(const bis::v1::ResultFile& r, std::FILE* out) {
  size_t width = 13;
  for (const auto& c : r.configurations())
    width = std::max(width, c.id().size());
  std::fprintf(out, "%-*s %4s %4s %10s %10s %10s %9s %9s\n",
               static_cast<int>(width), "configuration", "ok", "fail",
               "efficiency", "collisions", "safety", "nearest", "interv.");
  for (const auto& a : r.aggregates()) {
    const auto& c = r.configurations(a.configuration());
    double nearest = 0;
    bool first = true;
    for (const auto& e : r.episodes()) {
      if (e.configuration() != a.configuration() ||
          e.status() != bis::v1::Episode::OK)
        continue;
      nearest = first ? e.metrics().nearest_distance()
                      : std::min(nearest, e.metrics().nearest_distance());
      first = false;
    }
    std::fprintf(out, "%-*s %4u %4u %10.3f %10.3f %10.3f %9.3f %8.1f%%\n",
                 static_cast<int>(width), c.id().c_str(), a.episodes(),
                 a.failed(), a.mean().efficiency(), a.mean().collisions(),
                 a.mean().safety(), nearest,
                 100.0 * a.mean().intervention_fraction());
  }
  for (const auto& e : r.episodes()) {
    if (e.status() != bis::v1::Episode::OK) {
      std::fprintf(out, "FAILED %s on %s: %s\n",
                   r.configurations(e.configuration()).id().c_str(),
                   e.scenario().c_str(), e.reason().c_str());
    }
  }
  std::fprintf(out,
               "(means per episode; nearest = minimum distance over all "
               "episodes)\n");
}

Progress::Progress(std::string what)
    : what_(std::move(what)), start_(now_seconds()) {}

void Progress::update(size_t done, size_t total) {
  const double t = now_seconds();
  // Redraw in place on a terminal; in logs, a line every ~10%.
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty && done < total && t - last_draw_ < 0.2) return;
  if (!tty && total > 0 && done < total &&
      (10 * done / total) == (10 * (done - 1) / total))
    return;
  last_draw_ = t;
  const double elapsed = t - start_;
  const double eta = done > 0 ? elapsed * (total - done) / done : 0;
  const int bar = 30;
  const int filled = total ? static_cast<int>(bar * done / total) : bar;
  std::string b(filled, '#');
  b += std::string(bar - filled, '.');
  std::fprintf(stderr, "%s%s [%s] %zu/%zu  %.1fs elapsed, ETA %.1fs%s",
               tty ? "\r" : "", what_.c_str(), b.c_str(), done, total, elapsed,
               eta, tty ? " " : "\n");
  drawn_ = tty;
  std::fflush(stderr);
}

void Progress::finish() { std::fprintf(stderr, "\n"); }

}  // namespace bis::tools
