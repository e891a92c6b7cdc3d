// Parsing the episode options shared by run and sweep.
#ifndef BIS_TOOLS_RUN_OPTIONS_H_
#define BIS_TOOLS_RUN_OPTIONS_H_

#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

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
  } else if (human == "adversarial") {
    o.set_human_mode(bis::v1::Options::ADVERSARIAL);
  } else {
    throw std::invalid_argument(
        "--human: expected passive, interactive or adversarial, got '" + human +
        "'");
  }
  return o;
}

/// Options.frame_timing from --frame_timing's text: causal (the paper) or
/// bis_lookahead (the original's loop order); throws std::invalid_argument
/// naming the flag.
inline void set_frame_timing(const std::string& timing,
                             bis::v1::Options* options) {
  if (timing == "causal") {
    // CAUSAL is what an unset field means: left unset, the options (and
    // every result written before the flag) stay the same bytes.
    options->clear_frame_timing();
  } else if (timing == "bis_lookahead") {
    options->set_frame_timing(bis::v1::Options::BIS_LOOKAHEAD);
  } else {
    throw std::invalid_argument(
        "--frame_timing: expected causal or bis_lookahead, got '" + timing +
        "'");
  }
}

/// Sets options->human_policy from --human_policy and its --human_param
/// "name=value" texts (each one value); nothing when the policy is empty
/// and no parameter is given. Throws std::invalid_argument naming the flag.
inline void set_human_policy(const std::string& policy,
                             const std::vector<std::string>& params,
                             bis::v1::Options* options) {
  if (policy.empty()) {
    if (!params.empty())
      throw std::invalid_argument(
          "--human_param: expected --human_policy (the agent plugin the "
          "parameter is for)");
    return;
  }
  bis::v1::PluginGrid* g = options->mutable_human_policy();
  g->set_plugin(policy);
  for (const std::string& text : params) {
    const size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument("--human_param: expected name=value, got '" +
                                  text + "'");
    bis::v1::ParamAxis* axis = g->add_grid();
    axis->set_name(text.substr(0, eq));
    // The text as a choice when it is not a number; the plugin's
    // declaration decides which it must be when the policy is resolved.
    const std::string value = text.substr(eq + 1);
    char* end = nullptr;
    const double number = std::strtod(value.c_str(), &end);
    if (!value.empty() && end == value.c_str() + value.size()) {
      axis->add_values(number);
    } else {
      axis->add_choices(value);
    }
  }
}

}  // namespace bis::tools

#endif  // BIS_TOOLS_RUN_OPTIONS_H_
