// What a sweep's result depends on, item by item, and its fingerprint.
#ifndef BIS_HOST_RESULTS_FINGERPRINT_H_
#define BIS_HOST_RESULTS_FINGERPRINT_H_

#include <filesystem>
#include <string>
#include <vector>

#include "io/input_manifest.h"
#include "run/run_plan.h"

namespace bis::host {

/// Every input of `plan`: the platform's version and commit, the running
/// binary, the experiment file (when `experiment` is not empty), every
/// scenario file, and every plugin the plan uses: its library, its version
/// and the data files its library read for it (ABI 1.2: a URDF robot's
/// description, a Python class's modules). In a fixed order.
InputManifest input_manifest(const std::filesystem::path& experiment,
                             const RunPlan& plan);

/// "sha1:<hex>" over the manifest: two runs with equal fingerprints compute
/// the same result content, so a stored result can stand in for a new run.
std::string fingerprint_of(const InputManifest& manifest);

/// fingerprint_of(input_manifest(experiment, plan)).
std::string input_fingerprint(const std::filesystem::path& experiment,
                              const RunPlan& plan);

}  // namespace bis::host

#endif  // BIS_HOST_RESULTS_FINGERPRINT_H_
