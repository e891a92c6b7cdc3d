// libFuzzer target over URDF text: each input is read as a URDF file (the
// structure checks, urdfdom, kdl_parser) and, when it is one, the chain from
// its root link to each of its links is taken (KDL's chain and inertia).
// Bad input must end in one clean, one-line UrdfError naming the file;
// anything else (a crash, a stack overflow, a sanitizer report, another
// exception, a multi-line message, a hang past -timeout) is a finding.
// Build and run: fuzz/run_fuzz.sh with the target "urdf" (README, "Fuzzing
// and sanitizers").
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "robots/urdf/urdf_chain.hpp"

namespace {

constexpr const char* kFile = "fuzz.urdf";

void check_error(const bis::robots::UrdfError& e) {
  const std::string what = e.what();
  if (what.find('\n') != std::string::npos ||
      what.rfind(std::string(kFile) + ": ", 0) != 0) {
    std::fprintf(stderr,
                 "error message is not one line naming the file: [%s]\n",
                 e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const bis::robots::UrdfFile file(kFile, text);
    const bis::robots::UrdfFileInfo& info = file.info();
    for (const std::string& link : info.links) {
      try {
        file.chain(info.root_link, link);
      } catch (const bis::robots::UrdfError& e) {
        check_error(e);
      }
    }
  } catch (const bis::robots::UrdfError& e) {
    check_error(e);
  }
  // Any other exception escapes and libFuzzer reports it.
  return 0;
}
