// The random stream of one episode.
#ifndef BIS_HOST_SIM_RANDOM_STREAM_H_
#define BIS_HOST_SIM_RANDOM_STREAM_H_

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <cstdint>
#include <string_view>

namespace bis::host {

/// SplitMix64 finaliser: spreads nearby seeds over the whole 64-bit range.
inline uint64_t mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// FNV-1a hash of a string (stable across platforms and runs).
inline uint64_t hash64(std::string_view text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// The seed of one episode: a function of the scenario's seed and the
/// configuration only, so no result depends on threads, ranks or order.
inline uint64_t episode_seed(uint64_t scenario_seed,
                             std::string_view configuration_id) {
  return mix64(scenario_seed ^ mix64(hash64(configuration_id)));
}

/// Normal and uniform draws from one Mersenne Twister. Boost.Random's
/// distributions are specified algorithms, unlike std::normal_distribution,
/// so the same seed gives the same numbers with every standard library.
class RandomStream {
 public:
  explicit RandomStream(uint64_t seed) : engine_(seed) {}
  double normal(double sigma) {
    return sigma == 0.0 ? 0.0 : sigma * normal_(engine_);
  }
  double uniform(double lo, double hi) {
    return boost::random::uniform_real_distribution<double>(lo, hi)(engine_);
  }

 private:
  boost::random::mt19937_64 engine_;
  boost::random::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace bis::host

#endif  // BIS_HOST_SIM_RANDOM_STREAM_H_
