// libFuzzer target over the hand-written inputs: each input is parsed as a
// text-format scenario and validated (with and without the recording
// requirement), and parsed as an experiment and planned against the bundled
// plugins (every plugin name, grid and parameter checked). Bad input must
// end in one clean, one-line error; anything else (a crash, a sanitizer
// report, an unexpected exception, a multi-line message) is a finding.
//
// Plugins load from $BIS_FUZZ_PLUGIN_DIR (default: the bundled folder next
// to the binary). Build and run: see README, "Fuzzing and sanitizers".
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bis/experiment.pb.h"
#include "bis/scenario.pb.h"
#include "experiment/experiment_plan.h"
#include "io/proto_io.h"
#include "loader/params.h"
#include "loader/plugin_registry.h"
#include "scenario/scenario_set.h"

namespace {

const bis::host::PluginRegistry& registry() {
  static const bis::host::PluginRegistry r = [] {
    bis::host::PluginRegistry out;
    const char* dir = std::getenv("BIS_FUZZ_PLUGIN_DIR");
    out.load_directory(
        dir != nullptr ? std::filesystem::path(dir)
                       : bis::host::bundled_plugin_dir().lexically_normal());
    return out;
  }();
  return r;
}

// A clean error: non-empty, one line.
void check_error(const std::exception& e) {
  const std::string what = e.what();
  if (what.empty() || what.find('\n') != std::string::npos) {
    std::fprintf(stderr, "error message is not one line: [%s]\n", e.what());
    std::abort();
  }
}

template <class Fn>
void expect_clean(Fn&& fn) {
  try {
    fn();
  } catch (const bis::host::FileError& e) {
    check_error(e);
  } catch (const bis::host::ParamError& e) {
    check_error(e);
  } catch (const bis::host::LoadError& e) {
    check_error(e);
  }
  // Any other exception escapes and libFuzzer reports it.
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  registry();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  expect_clean([&] {
    bis::v1::Scenario s;
    bis::host::parse_text_proto(text, "fuzz.txtpb", &s);
    for (bool interactive : {false, true}) {
      for (bool lookahead : {false, true}) {
        expect_clean([&] {
          bis::host::validate_scenario(
              s, "fuzz.txtpb",
              {.default_interactive = interactive, .lookahead = lookahead});
        });
      }
    }
  });
  expect_clean([&] {
    bis::v1::Experiment e;
    bis::host::parse_text_proto(text, "fuzz.experiment", &e);
    // Everything but the scenario folder is checked before it is read; a
    // folder that does not exist keeps the fuzzer off the file system.
    if (!e.scenarios().empty()) e.set_scenarios("/nonexistent/bis-fuzz");
    bis::host::plan_experiment(e, "fuzz.experiment", registry());
  });
  return 0;
}
