// bis falsify over MPI ranks on localhost: the searches shared among the
// ranks give exactly the single process's result and counterexamples
// (provenance aside, which names the processes), and an input error stops
// every rank with exit 2.
#include <gtest/gtest.h>

#include <filesystem>

#include "bis/falsification.pb.h"
#include "io/proto_io.h"
#include "support/command.hpp"
#include "support/text.hpp"

namespace bis::host {
namespace {

#ifdef BIS_MPIEXEC
using bis::testing::run_bis;
using bis::testing::scratch_dir;
namespace fs = std::filesystem;

using bis::testing::mpirun;

// The unicycle under SSA collides against several of the smoke set's
// searched humans, so counterexamples travel between the ranks.
const std::string kSearch =
    "falsify --robot=unicycle --controller=ssa "
    "--scenario=" +
    std::string(BIS_SOURCE_DIR) +
    "/scenarios/smoke --budget=48 --jobs=1 --seeds=2 ";

TEST(MpiFalsify, RanksGiveTheSingleProcessResultAndCounterexamples) {
  const std::string dir = scratch_dir("mpi_falsify");
  const auto one = run_bis(kSearch + "--out=" + dir + "/one");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  bis::v1::FalsificationResult single;
  read_proto(dir + "/one/falsification.binpb", &single);
  int files = 0;
  for (const auto& s : single.searches()) files += s.counterexamples_size();
  ASSERT_GT(files, 0);
  single.clear_provenance();
  for (int ranks : {2, 3}) {
    const std::string out = dir + "/mpi" + std::to_string(ranks);
    const auto r = mpirun(ranks, kSearch + "--out=" + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    bis::v1::FalsificationResult f;
    read_proto(out + "/falsification.binpb", &f);
    EXPECT_EQ(f.provenance().jobs(), static_cast<uint32_t>(ranks));
    f.clear_provenance();
    EXPECT_EQ(serialize_deterministic(f), serialize_deterministic(single));
    for (const auto& s : single.searches())
      for (const auto& name : s.counterexamples())
        EXPECT_EQ(bis::testing::read_file(out + "/" + name),
                  bis::testing::read_file(dir + "/one/" + name))
            << name;
    int written = 0;
    for (const auto& e : fs::directory_iterator(out + "/counterexamples")) {
      (void)e;
      ++written;
    }
    EXPECT_EQ(written, files);
  }
}

TEST(MpiFalsify, AnInputErrorStopsEveryRankWithExitCode2) {
  const std::string dir = scratch_dir("mpi_falsify_error");
  const auto r = mpirun(2, kSearch + "--optimizer=annealing --out=" + dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  for (const char* rank : {"rank 0", "rank 1"})
    EXPECT_NE(r.output.find(std::string("bis falsify (") + rank +
                            "): --optimizer: expected cmaes or random"),
              std::string::npos)
        << r.output;
  EXPECT_FALSE(fs::exists(dir + "/falsification.binpb"));
  const auto s = mpirun(2, kSearch + "--shard=0/2 --out=" + dir);
  EXPECT_EQ(s.exit_code, 2) << s.output;
  EXPECT_NE(s.output.find("--shard: under mpirun the ranks share the "
                          "searches already"),
            std::string::npos)
      << s.output;
}
#endif

}  // namespace
}  // namespace bis::host
