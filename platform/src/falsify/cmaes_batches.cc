#include "falsify/cmaes_batches.h"

#include <map>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <stdexcept>
#include <utility>

namespace bis::host {
namespace {

// What the problem's copies (pagmo copies a problem into every population)
// share: the recorded points and the fitness cache.
struct Exchange {
  bool recording = false;
  std::vector<pagmo::vector_double> asked;
  std::map<pagmo::vector_double, double> cache;
};

struct CachedProblem {
  std::shared_ptr<Exchange> exchange;
  unsigned dim = 1;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    const auto it = exchange->cache.find(x);
    if (it != exchange->cache.end()) return {it->second};
    if (!exchange->recording)
      throw std::logic_error("CMA-ES asked for a point it had not drawn");
    exchange->asked.push_back(x);
    return {0.0};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, -1.0), pagmo::vector_double(dim, 1.0)};
  }
};

}  // namespace

struct CmaesBatches::State {
  std::shared_ptr<Exchange> exchange = std::make_shared<Exchange>();
  pagmo::algorithm algorithm;
  pagmo::population population;
};

CmaesBatches::CmaesBatches(unsigned dim,
                           const std::vector<std::vector<double>>& initial,
                           const std::vector<double>& initial_f, double sigma0,
                           uint64_t seed)
    : state_(std::make_unique<State>()) {
  if (initial.size() < 5 || initial.size() != initial_f.size())
    throw std::invalid_argument(
        "CMA-ES needs at least 5 initial points with their fitness");
  // ftol = xtol = 0: never stop on a flat generation; the budget ends it.
  // memory: the adapted mean, step and covariance carry over between the
  // one-generation evolve calls.
  const auto s = static_cast<unsigned>(seed ^ (seed >> 32));
  state_->algorithm = pagmo::algorithm(
      pagmo::cmaes(1, -1, -1, -1, -1, sigma0, 0.0, 0.0, true, false, s));
  state_->population = pagmo::population(
      pagmo::problem(CachedProblem{state_->exchange, dim}), 0u, s);
  for (size_t i = 0; i < initial.size(); ++i)
    state_->population.push_back(initial[i], {initial_f[i]});
}

CmaesBatches::~CmaesBatches() = default;

std::vector<std::vector<double>> CmaesBatches::ask() {
  Exchange& ex = *state_->exchange;
  ex.recording = true;
  ex.asked.clear();
  pagmo::algorithm probe = state_->algorithm;
  (void)probe.evolve(state_->population);
  ex.recording = false;
  return ex.asked;
}

void CmaesBatches::tell(const std::vector<double>& fitness) {
  Exchange& ex = *state_->exchange;
  if (fitness.size() != ex.asked.size())
    throw std::invalid_argument("CMA-ES: fitness for " +
                                std::to_string(fitness.size()) + " of " +
                                std::to_string(ex.asked.size()) + " points");
  ex.cache.clear();
  for (size_t i = 0; i < fitness.size(); ++i)
    ex.cache[ex.asked[i]] = fitness[i];
  state_->population = state_->algorithm.evolve(state_->population);
  ex.cache.clear();
}

}  // namespace bis::host
