// Parsing the episode options shared by run and sweep.
#ifndef BIS_TOOLS_RUN_OPTIONS_H_
#define BIS_TOOLS_RUN_OPTIONS_H_

#include <stdexcept>
#include <string>

#include "bis/experiment.pb.h"

namespace bis::tools {

/// Options from flag texts; throws std::invalid_argument naming the flag and
/// the accepted values.
inline bis::v1::Options parse_run_options(const std::string& estimation,
                                          const std::string& safety_score,
                                          const std::string& human) {
  bis::v1::Options o;
  if (estimation == "kalman") {
    o.set_estimation(bis::v1::Options::KALMAN);
  } else if (estimation == "ground_truth") {
    o.set_estimation(bis::v1::Options::GROUND_TRUTH);
  } else {
    throw std::invalid_argument(
        "--estimation: expected kalman or "
        "ground_truth, got '" +
        estimation + "'");
  }
  if (safety_score == "bis") {
    o.set_safety_score(bis::v1::Options::BIS);
  } else if (safety_score == "paper") {
    o.set_safety_score(bis::v1::Options::PAPER);
  } else {
    throw std::invalid_argument("--safety_score: expected bis or paper, got '" +
                                safety_score + "'");
  }
  if (human == "passive") {
    o.set_human_mode(bis::v1::Options::PASSIVE);
  } else if (human == "interactive") {
    o.set_human_mode(bis::v1::Options::INTERACTIVE);
  } else {
    throw std::invalid_argument(
        "--human: expected passive or interactive, got '" + human + "'");
  }
  return o;
}

}  // namespace bis::tools

#endif  // BIS_TOOLS_RUN_OPTIONS_H_
