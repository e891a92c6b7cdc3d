// The MPI side of distributed sweeps. Protocol, all messages between rank 0
// and one worker rank:
//   worker -> 0, kTagRequest: 4-byte little-endian thread count, then a
//     serialised ResultFile holding the episodes of the previous chunk
//     (shard.episode_index gives their global indices; empty at first);
//   0 -> worker, kTagWork: the next chunk's global episode indices as
//     uint64; an empty chunk tells the worker to stop.
// Only the thread that initialised MPI calls it (MPI_THREAD_FUNNELED); rank
// 0's own share runs on a separate thread while its main thread serves
// requests, polling with a short sleep so it does not take a core from the
// episodes.
#include "run/mpi_sweep.h"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "io/little_endian.h"
#include "io/proto_io.h"
#include "run/execute.h"

namespace bis::host {
namespace {

constexpr int kTagRequest = 1;
constexpr int kTagWork = 2;
// How long rank 0's main thread sleeps between polls for requests.
constexpr auto kPollInterval = std::chrono::microseconds(200);

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// Receives a message of `tag` from `source` (or any) as bytes.
std::string receive(int source, int tag, int* from) {
  MPI_Status status;
  check(MPI_Probe(source, tag, MPI_COMM_WORLD, &status), "MPI_Probe");
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count");
  std::string bytes(static_cast<size_t>(count), '\0');
  check(MPI_Recv(bytes.data(), count, MPI_BYTE, status.MPI_SOURCE, tag,
                 MPI_COMM_WORLD, MPI_STATUS_IGNORE),
        "MPI_Recv");
  if (from != nullptr) *from = status.MPI_SOURCE;
  return bytes;
}

void send(const std::string& bytes, int dest, int tag) {
  check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest,
                 tag, MPI_COMM_WORLD),
        "MPI_Send");
}

std::string encode_chunk(const std::vector<size_t>& chunk) {
  std::string out;
  out.reserve(chunk.size() * 8);
  for (const size_t k : chunk) put_u64(&out, k);
  return out;
}

std::vector<size_t> decode_chunk(const std::string& bytes) {
  std::vector<size_t> chunk(bytes.size() / 8);
  for (size_t i = 0; i < chunk.size(); ++i)
    chunk[i] = static_cast<size_t>(get_u64(bytes.data() + 8 * i));
  return chunk;
}

// The work left on rank 0, handed out in chunks under a lock.
class WorkQueue {
 public:
  WorkQueue(std::vector<size_t> todo, int ranks, bool isolated)
      : todo_(std::move(todo)), ranks_(ranks), isolated_(isolated) {}

  // The next chunk for a rank with `jobs` threads: a share of what is left
  // (guided scheduling: big chunks early, down to one per thread at the
  // end, so no rank idles long at the finish), empty when all is handed out.
  std::vector<size_t> take(int jobs) {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t left = todo_.size() - next_;
    const size_t per_thread = isolated_ ? 256 : 32;
    const size_t lo = static_cast<size_t>(std::max(1, jobs));
    const size_t n =
        std::min(left, std::clamp(left / (4 * static_cast<size_t>(ranks_)), lo,
                                  per_thread * lo));
    std::vector<size_t> chunk(todo_.begin() + next_, todo_.begin() + next_ + n);
    next_ += n;
    return chunk;
  }

 private:
  std::mutex mutex_;
  std::vector<size_t> todo_;
  size_t next_ = 0;
  int ranks_;
  bool isolated_;
};

bis::v1::ResultFile coordinate(const MpiSession& session, const RunPlan& plan,
                               const ExecuteOptions& options,
                               const ProgressFn& progress) {
  bis::v1::ResultFile result = result_skeleton(plan);
  const size_t total = total_episodes(plan);
  EpisodeCollector episodes(all_episode_indices(plan), options, progress);
  auto store = [&](size_t k, bis::v1::Episode e) {
    episodes.store(k, std::move(e));
  };
  WorkQueue queue(episodes.todo(), session.size(), options.isolate);

  std::exception_ptr local_error;
  // std::jthread: joined however this function is left, so an error while
  // serving requests is reported instead of ending in std::terminate.
  std::jthread local([&] {
    try {
      for (;;) {
        const std::vector<size_t> chunk = queue.take(options.jobs);
        if (chunk.empty()) return;
        run_episodes(plan, options, chunk, store);
      }
    } catch (...) {
      local_error = std::current_exception();
    }
  });

  for (int active = session.size() - 1; active > 0;) {
    int flag = 0;
    MPI_Status status;
    check(
        MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &status),
        "MPI_Iprobe");
    if (flag == 0) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    int from = 0;
    const std::string request = receive(status.MPI_SOURCE, kTagRequest, &from);
    if (request.size() < 4)
      throw std::runtime_error("MPI: short request from rank " +
                               std::to_string(from));
    const int jobs = static_cast<int>(get_u32(request.data()));
    bis::v1::ResultFile batch;
    if (!batch.ParseFromArray(request.data() + 4,
                              static_cast<int>(request.size() - 4)) ||
        batch.shard().episode_index_size() != batch.episodes_size())
      throw std::runtime_error("MPI: malformed episodes from rank " +
                               std::to_string(from));
    for (int i = 0; i < batch.episodes_size(); ++i) {
      const uint64_t k = batch.shard().episode_index(i);
      if (k >= total)
        throw std::runtime_error("MPI: rank " + std::to_string(from) +
                                 " sent episode index " + std::to_string(k) +
                                 " of " + std::to_string(total));
      store(k, std::move(*batch.mutable_episodes(i)));
    }
    const std::vector<size_t> chunk = queue.take(jobs);
    send(encode_chunk(chunk), from, kTagWork);
    if (chunk.empty()) --active;
  }
  local.join();
  if (local_error) std::rethrow_exception(local_error);

  episodes.move_into(&result);
  compute_aggregates(&result);
  return result;
}

void work(const RunPlan& plan, const ExecuteOptions& options) {
  bis::v1::ResultFile batch;
  for (;;) {
    std::string request;
    put_u32(&request, static_cast<uint32_t>(options.jobs));
    request += serialize_deterministic(batch);
    send(request, 0, kTagRequest);
    const std::vector<size_t> chunk =
        decode_chunk(receive(0, kTagWork, nullptr));
    if (chunk.empty()) return;
    batch.Clear();
    run_episodes(plan, options, chunk, [&](size_t k, bis::v1::Episode episode) {
      batch.mutable_shard()->add_episode_index(k);
      *batch.add_episodes() = std::move(episode);
    });
  }
}

}  // namespace

bool mpi_supported() { return true; }

MpiSession::MpiSession() {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided),
        "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED)
    throw std::runtime_error(
        "MPI: the library does not support MPI_THREAD_FUNNELED");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

bool MpiSession::all(bool ok) const {
  int mine = ok ? 1 : 0, every = 0;
  check(MPI_Allreduce(&mine, &every, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD),
        "MPI_Allreduce");
  return every == 1;
}

int MpiSession::sum(int value) const {
  int total = 0;
  check(MPI_Allreduce(&value, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD),
        "MPI_Allreduce");
  return total;
}

std::string MpiSession::broadcast(const std::string& text) const {
  int size = static_cast<int>(text.size());
  check(MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = rank_ == 0 ? text : std::string(size, '\0');
  check(MPI_Bcast(out.data(), size, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
}

std::vector<std::string> MpiSession::gather(const std::string& text) const {
  const int size = static_cast<int>(text.size());
  std::vector<int> sizes(rank_ == 0 ? size_ : 0);
  check(MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0,
                   MPI_COMM_WORLD),
        "MPI_Gather");
  std::vector<int> offsets(sizes.size());
  std::string all;
  if (rank_ == 0) {
    long long total = 0;
    for (size_t r = 0; r < sizes.size(); ++r) {
      offsets[r] = static_cast<int>(total);
      total += sizes[r];
    }
    if (total > 0x7fffffff)
      throw std::runtime_error("MPI_Gatherv: more than 2 GiB in all");
    all.resize(static_cast<size_t>(total));
  }
  check(MPI_Gatherv(text.data(), size, MPI_BYTE, all.data(), sizes.data(),
                    offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::vector<std::string> out;
  for (size_t r = 0; r < sizes.size(); ++r)
    out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
}

void MpiSession::abort(int code) const {
  MPI_Abort(MPI_COMM_WORLD, code);
  std::exit(code);
}

bis::v1::ResultFile execute_distributed(const MpiSession& session,
                                        const RunPlan& plan,
                                        const ExecuteOptions& options,
                                        const ProgressFn& progress) {
  if (session.rank() == 0) return coordinate(session, plan, options, progress);
  work(plan, options);
  return bis::v1::ResultFile();
}

}  // namespace bis::host
