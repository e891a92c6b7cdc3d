// The MPI entry points of a build without BIS_WITH_MPI: `bis sweep` checks
// mpi_supported() and refuses to run under mpirun, so that N ranks do not
// each run the whole sweep and race to write one file.
#include <stdexcept>

#include "run/mpi_sweep.h"

namespace bis::host {

bool mpi_supported() { return false; }

MpiSession::MpiSession() {
  throw std::runtime_error(
      "this bis was built without MPI (configure with -DBIS_WITH_MPI=ON)");
}
MpiSession::~MpiSession() = default;
bool MpiSession::all(bool ok) const { return ok; }
int MpiSession::sum(int value) const { return value; }
std::string MpiSession::broadcast(const std::string& text) const {
  return text;
}
std::vector<std::string> MpiSession::gather(const std::string& text) const {
  return {text};
}
void MpiSession::abort(int code) const { std::exit(code); }

bis::v1::ResultFile execute_distributed(const MpiSession&, const RunPlan&,
                                        const ExecuteOptions&,
                                        const ProgressFn&) {
  throw std::runtime_error("this bis was built without MPI");
}

}  // namespace bis::host
