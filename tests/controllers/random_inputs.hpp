// Random controller inputs for the controller tests: generic (x, f, g, J)
// data of random dimensions, and random parameters within useful ranges.
#ifndef BIS_TESTS_CONTROLLERS_RANDOM_INPUTS_HPP_
#define BIS_TESTS_CONTROLLERS_RANDOM_INPUTS_HPP_

#include <Eigen/Core>
#include <random>

#include "bis/plugin.hpp"
#include "support/control_input_storage.hpp"

namespace bis::testing {

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  int integer(int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(gen_);
  }
  double normal() { return std::normal_distribution<double>()(gen_); }
  Eigen::VectorXd normal_vector(int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = normal();
    return v;
  }
  Eigen::MatrixXd normal_matrix(int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j) m.col(j) = normal_vector(r);
    return m;
  }
  Vec3 normal3() { return Vec3(normal(), normal(), normal()); }
  Vec3 unit3() { return normal3().normalized(); }

 private:
  std::mt19937_64 gen_;
};

/// Appends a random pair whose distance lies in [d_lo, d_hi] (so both signs
/// of the energies occur for d_min in the same range).
inline void add_random_pair(Rng& rng, ControlInputStorage& s, double d_lo,
                            double d_hi) {
  const Vec3 c_o = 3.0 * rng.normal3();
  const Vec3 c_r = c_o + rng.uniform(d_lo, d_hi) * rng.unit3();
  s.add_pair(c_r, rng.normal3(), c_o, rng.normal3(), rng.normal3(),
             rng.normal_matrix(6, s.nx));
}

/// Fills x, u0, f, g with random data (the limits stay very wide).
inline void randomise_dynamics(Rng& rng, ControlInputStorage& s) {
  s.x = rng.normal_vector(s.nx);
  s.f = rng.normal_vector(s.nx);
  s.g = rng.normal_matrix(s.nx, s.nu);
  s.u0 = 3.0 * rng.normal_vector(s.nu);
}

}  // namespace bis::testing

#endif  // BIS_TESTS_CONTROLLERS_RANDOM_INPUTS_HPP_
