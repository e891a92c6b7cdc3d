#include "run/execute.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "run/worker_pool.h"

namespace bis::host {

void run_episodes(const RunPlan& plan, const ExecuteOptions& options,
                  const std::vector<size_t>& todo, const FinishFn& finish) {
  if (todo.empty()) return;
  auto store = [&](size_t k, bis::v1::Episode episode) {
    const EpisodeKey key = episode_key(plan, k);
    episode.set_configuration(static_cast<uint32_t>(key.configuration));
    episode.set_replication(static_cast<uint32_t>(key.replication));
    finish(k, std::move(episode));
  };
  if (options.isolate) {
    run_isolated(plan, todo, options, store);
    return;
  }
  std::mutex mutex;
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= todo.size()) return;
      const size_t k = todo[i];
      bis::v1::Episode episode = run_episode(episode_request(plan, k));
      std::lock_guard<std::mutex> lock(mutex);
      store(k, std::move(episode));
    }
  };
  const int threads =
      std::max(1, std::min<int>(options.jobs, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int i = 1; i < threads; ++i) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

EpisodeCollector::EpisodeCollector(std::vector<size_t> indices,
                                   const ExecuteOptions& options,
                                   ProgressFn progress)
    : indices_(std::move(indices)),
      episodes_(indices_.size()),
      options_(options),
      progress_(std::move(progress)) {
  for (size_t i = 0; i < indices_.size(); ++i) {
    auto it = options.finished.find(indices_[i]);
    if (it == options.finished.end()) {
      todo_.push_back(indices_[i]);
    } else {
      episodes_[i] = it->second;
    }
  }
  done_ = indices_.size() - todo_.size();
}

void EpisodeCollector::store(size_t index, bis::v1::Episode episode) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = std::lower_bound(indices_.begin(), indices_.end(), index);
  if (it == indices_.end() || *it != index)
    throw std::logic_error("episode " + std::to_string(index) +
                           " is not one of this process's");
  auto& slot = episodes_[it - indices_.begin()];
  slot = std::move(episode);
  if (options_.on_episode) options_.on_episode(index, slot);
  ++done_;
  if (progress_) progress_(done_, indices_.size());
}

void EpisodeCollector::move_into(bis::v1::ResultFile* result) {
  for (auto& e : episodes_) *result->add_episodes() = std::move(e);
  episodes_.clear();
}

bis::v1::ResultFile execute(const RunPlan& plan, const ExecuteOptions& options,
                            const ProgressFn& progress) {
  bis::v1::ResultFile result = result_skeleton(plan);
  EpisodeCollector episodes(all_episode_indices(plan), options, progress);
  run_episodes(
      plan, options, episodes.todo(),
      [&](size_t k, bis::v1::Episode e) { episodes.store(k, std::move(e)); });
  episodes.move_into(&result);
  compute_aggregates(&result);
  return result;
}

bis::v1::ResultFile execute(const RunPlan& plan, int jobs,
                            const ProgressFn& progress) {
  ExecuteOptions options;
  options.jobs = jobs;
  return execute(plan, options, progress);
}

}  // namespace bis::host
