// Plugin loading is explicit trust: only the bundled folder and the files
// named with --plugins load, never a file or folder other users can write,
// and the result's provenance names every library used with its hash.
#include <gtest/gtest.h>

#include <filesystem>

#include "bis/result.pb.h"
#include "io/proto_io.h"
#include "loader/content_hash.h"
#include "support/command.hpp"

namespace bis::host {
namespace {

using bis::testing::run_bis;
using bis::testing::run_command;
using bis::testing::scratch_dir;

const std::string kValid = std::string(BIS_FIXTURE_DIR) + "/fixture_valid.so";

TEST(Trust, RefusesAPluginFileWritableByOthers) {
  const std::string dir = scratch_dir("trust_file");
  const std::string lib = dir + "/valid.so";
  std::filesystem::copy_file(kValid, lib);
  std::filesystem::permissions(lib, std::filesystem::perms(0666));
  const auto r = run_bis("plugins --plugins=" + lib);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis plugins: " + lib +
                ": refused: plugin file writable by other users (mode 0666; "
                "chmod go-w to trust it)\n");
  std::filesystem::permissions(lib, std::filesystem::perms(0644));
  EXPECT_EQ(run_bis("plugins --plugins=" + lib).exit_code, 0);
}

TEST(Trust, RefusesAPluginInAFolderWritableByOthers) {
  const std::string dir = scratch_dir("trust_folder");
  const std::string lib = dir + "/valid.so";
  std::filesystem::copy_file(kValid, lib);
  std::filesystem::permissions(dir, std::filesystem::perms(0777));
  const auto r = run_bis("plugins --plugins=" + lib);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output,
            "bis plugins: " + dir +
                ": refused: plugin folder writable by other users (mode 0777; "
                "chmod go-w to trust it)\n");
  std::filesystem::permissions(dir, std::filesystem::perms(0755));
}

TEST(Trust, ProvenanceNamesEveryLibraryWithItsHash) {
  const std::string dir = scratch_dir("trust_provenance");
  const auto r =
      run_bis("run --robot=ball2d --controller=fixture_valid --scenario=" +
              std::string(BIS_SOURCE_DIR) +
              "/tests/fixtures/inputs/valid_tiny.txtpb --plugins=" + kValid +
              " --out=" + dir + "/r.binpb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  bis::v1::ResultFile result;
  read_proto(dir + "/r.binpb", &result);
  bool found = false;
  for (const auto& p : result.provenance().plugins()) {
    EXPECT_TRUE(std::filesystem::exists(p.library())) << p.library();
    EXPECT_EQ(p.content_hash(), content_hash(p.library())) << p.library();
    if (p.name() == "fixture_valid") {
      found = true;
      EXPECT_EQ(std::filesystem::path(p.library()),
                std::filesystem::absolute(kValid));
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(result.provenance().plugins_size(), 2);
}

}  // namespace
}  // namespace bis::host
