// Hamilton-Jacobi ground truth: the discriminating kernel of the pursuit
// game between a double-integrator robot and a speed-bounded kinematic
// human, on a grid, by dynamic programming (docs/certificates.md,
// "Ground truth").
//
// Per workspace axis i < m (m = 1 or 2): the robot's acceleration
// |u_i| <= U, its velocity |v_i| <= V_r (clipped, as the host clips the
// state), the human's velocity |w_i| <= W, chosen freely at every step.
// The relative state is x = (r, v), r = p_robot - p_human, 2m-dimensional:
//   r' = r + (v - w) h,   v' = clip(v + u h).
// The failure set is |r| <= d_c (the collision distance). The value
//   V(x) = min( l(x), max_u min_w V(x') ),   l(x) = |r| - d_c,
// iterated from V = l to its fixed point, is > 0 exactly on the kernel: the
// states from which some control keeps the robot out of collision for
// every human motion (the human answering the robot's control each step,
// the conservative order). No Debian package solves HJ or DP problems on
// grids (the level-set toolboxes are MATLAB or Python, none packaged), and
// the problem's structure makes a small solver fast: the human moves only
// r and the robot only v, so each step is a min over w of 2-D shifts at
// grid velocities, then a max over u of one 2m-linear interpolation.
#ifndef BIS_HOST_CERTIFY_VIABILITY_KERNEL_H_
#define BIS_HOST_CERTIFY_VIABILITY_KERNEL_H_

#include <cstdint>
#include <vector>

namespace bis::host {

/// The game and its grid.
struct KernelProblem {
  int axes = 2;                     ///< m: 1 (a line) or 2 (the plane)
  double robot_acceleration = 4.0;  ///< U (m/s^2)
  double robot_speed = 2.0;         ///< V_r (m/s)
  double human_speed = 2.0;         ///< W (m/s)
  double collision_distance = 1.0;  ///< d_c (m)
  double step = 0.05;               ///< h (s)
  double extent = 8.0;              ///< r grid over [-extent, extent] (m)
  int points = 41;                  ///< grid points per axis (odd: 0 on it)
  int max_iterations = 2000;        ///< a safety net; converging ends it
  /// > 0: the finite-horizon kernel, the states from which the robot
  /// survives this long (s): exactly ceil(horizon / step) steps. 0: iterate
  /// until the kernel settles (which interpolation's dissipation can keep
  /// from happening when W = V_r; see solve_viability_kernel).
  double horizon = 0;
};

/// Throws std::invalid_argument naming the field for a problem that cannot
/// be solved (non-positive bounds, too few or too many points).
void check_problem(const KernelProblem& problem);

/// The value function on the grid, ordered r_1 [, r_2], v_1 [, v_2], the
/// last index fastest.
class ViabilityKernel {
 public:
  ViabilityKernel(const KernelProblem& problem, std::vector<double> values,
                  int iterations, bool converged);

  const KernelProblem& problem() const { return problem_; }
  const std::vector<double>& values() const { return values_; }
  int iterations() const { return iterations_; }
  bool converged() const { return converged_; }
  /// Grid coordinate k of axis `axis` (r axes first, then v axes).
  double coordinate(int axis, int k) const;
  /// The value at (r, v) by multilinear interpolation (clamped to the
  /// grid); r and v have `axes` entries.
  double value(const double* r, const double* v) const;
  /// value(r, v) > 0.
  bool contains(const double* r, const double* v) const {
    return value(r, v) > 0;
  }
  /// The share of grid points inside the kernel.
  double kernel_fraction() const;

 private:
  KernelProblem problem_;
  std::vector<double> values_;
  int iterations_;
  bool converged_;
};

/// Solves the problem on `threads` threads (the result does not depend on
/// their number: every point of a step is computed from the last step's).
ViabilityKernel solve_viability_kernel(const KernelProblem& problem,
                                       int threads);

}  // namespace bis::host

#endif  // BIS_HOST_CERTIFY_VIABILITY_KERNEL_H_
