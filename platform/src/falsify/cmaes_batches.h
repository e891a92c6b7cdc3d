// CMA-ES in batches: pagmo's CMA-ES (Debian's pagmo 2.18) asks for its
// generation's points one fitness call at a time, so that a generation's
// episodes could not run in parallel. This wrapper gives it an ask/tell
// interface: ask() runs one generation on a copy of the algorithm against a
// problem that only records the points asked for (CMA-ES draws a whole
// generation before it uses any fitness), tell() hands their fitness back and
// runs the same generation on the algorithm itself, now answered from that
// cache. The copy carries the same random engine and adapted state, so both
// passes draw the same points; the result is pagmo's CMA-ES exactly.
#ifndef BIS_HOST_FALSIFY_CMAES_BATCHES_H_
#define BIS_HOST_FALSIFY_CMAES_BATCHES_H_

#include <cstdint>
#include <memory>
#include <vector>

namespace bis::host {

class CmaesBatches {
 public:
  /// Minimises over [-1, 1]^dim. `initial` (at least 5 points, with their
  /// fitness `initial_f`) is the first population: its best point is the
  /// first mean and its size the generation's (lambda). `sigma0`: the
  /// initial step as a fraction of the box's width.
  CmaesBatches(unsigned dim, const std::vector<std::vector<double>>& initial,
               const std::vector<double>& initial_f, double sigma0,
               uint64_t seed);
  ~CmaesBatches();
  CmaesBatches(const CmaesBatches&) = delete;
  CmaesBatches& operator=(const CmaesBatches&) = delete;

  /// The next generation's points (lambda of them).
  std::vector<std::vector<double>> ask();
  /// Their fitness, in ask()'s order.
  void tell(const std::vector<double>& fitness);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace bis::host

#endif  // BIS_HOST_FALSIFY_CMAES_BATCHES_H_
