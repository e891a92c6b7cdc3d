// A fingerprint of everything a sweep's result depends on.
#ifndef BIS_HOST_RESULTS_FINGERPRINT_H_
#define BIS_HOST_RESULTS_FINGERPRINT_H_

#include <filesystem>
#include <string>

#include "run/run_plan.h"

namespace bis::host {

/// "sha1:<hex>" over the experiment file's bytes, every scenario file's
/// bytes, the content hash of the running binary and of every plugin the
/// plan uses, and the platform's version and commit. Two runs with equal
/// fingerprints compute the same result content, so a stored result can stand
/// in for a new run.
std::string input_fingerprint(const std::filesystem::path& experiment,
                              const RunPlan& plan);

}  // namespace bis::host

#endif  // BIS_HOST_RESULTS_FINGERPRINT_H_
