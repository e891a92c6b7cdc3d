#include "certify/viability_kernel.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>

namespace bis::host {
namespace {

constexpr int kMaxAxes = 2;
constexpr int kMaxDims = 2 * kMaxAxes;

// The grid's geometry, shared by the solver's passes and the lookups.
struct Grid {
  int axes = 0, dims = 0, n = 0;
  std::array<double, kMaxDims> lo{}, spacing{};
  std::array<size_t, kMaxDims> stride{};
  size_t size = 1;

  explicit Grid(const KernelProblem& p)
      : axes(p.axes), dims(2 * p.axes), n(p.points) {
    for (int d = 0; d < dims; ++d) {
      const double half = d < axes ? p.extent : p.robot_speed;
      lo[d] = -half;
      spacing[d] = 2 * half / (n - 1);
    }
    for (int d = dims - 1; d >= 0; --d) {
      stride[d] = size;
      size *= static_cast<size_t>(n);
    }
  }
  double coordinate(int d, int k) const { return lo[d] + k * spacing[d]; }
  // The cell and weight of coordinate x on axis d, clamped to the grid.
  void locate(int d, double x, int* cell, double* t) const {
    double g = (x - lo[d]) / spacing[d];
    g = std::clamp(g, 0.0, static_cast<double>(n - 1));
    int i = std::min(static_cast<int>(g), n - 2);
    *cell = i;
    *t = g - i;
  }
  // Multilinear interpolation of `f` over the axes in [first, first +
  // count), the others at the grid indices of `base` (whose entries on the
  // interpolated axes are ignored).
  double interpolate(const std::vector<double>& f, const double* x, int first,
                     int count, size_t base) const {
    std::array<int, kMaxDims> cell{};
    std::array<double, kMaxDims> t{};
    size_t origin = base;
    for (int k = 0; k < count; ++k) {
      locate(first + k, x[k], &cell[k], &t[k]);
      origin += static_cast<size_t>(cell[k]) * stride[first + k];
    }
    double sum = 0;
    for (int corner = 0; corner < (1 << count); ++corner) {
      double w = 1;
      size_t at = origin;
      for (int k = 0; k < count; ++k) {
        const bool up = (corner >> k) & 1;
        w *= up ? t[k] : 1 - t[k];
        if (up) at += stride[first + k];
      }
      if (w != 0) sum += w * f[at];
    }
    return sum;
  }
  void indices(size_t flat, int* k) const {
    for (int d = 0; d < dims; ++d) {
      k[d] = static_cast<int>(flat / stride[d]);
      flat %= stride[d];
    }
  }
};

// The candidate controls per axis are both ends of the box and rest: the
// game is linear in both controls, so the ends are where a step's optimum
// lies but for the interpolation, and rest covers the flat cases.

// Runs body(t, begin, end) over [0, size) on `threads` threads, thread t
// taking the t-th contiguous part.
template <class Body>
void parallel(size_t size, int threads, const Body& body) {
  if (threads == 1) {
    body(0, size_t{0}, size);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(
        [&, t] { body(t, size * t / threads, size * (t + 1) / threads); });
  for (auto& th : pool) th.join();
}

}  // namespace

void check_problem(const KernelProblem& p) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(p.axes == 1 || p.axes == 2,
          "axes: expected 1 or 2, got " + std::to_string(p.axes));
  require(p.robot_acceleration > 0 && std::isfinite(p.robot_acceleration),
          "robot acceleration: expected a finite number > 0");
  require(p.robot_speed > 0 && std::isfinite(p.robot_speed),
          "robot speed: expected a finite number > 0");
  require(p.human_speed >= 0 && std::isfinite(p.human_speed),
          "human speed: expected a finite number >= 0");
  require(p.collision_distance >= 0 && p.collision_distance < p.extent,
          "collision distance: expected >= 0 and below the extent");
  require(p.step > 0 && p.step <= 1, "step: expected a number in (0, 1] (s)");
  require(p.points >= 5 && p.points % 2 == 1 &&
              (p.axes == 1 ? p.points <= 2001 : p.points <= 81),
          "points: expected an odd number, 5 to " +
              std::string(p.axes == 1 ? "2001" : "81") + ", got " +
              std::to_string(p.points));
  require(p.max_iterations >= 1 && p.max_iterations <= 100000,
          "max iterations: expected 1 to 100000");
  require(p.horizon >= 0 && p.horizon <= 1000 &&
              (p.horizon == 0 || p.horizon / p.step <= 100000),
          "horizon: expected 0 (until settled) or up to 1000 s and 100000 "
          "steps");
}

ViabilityKernel::ViabilityKernel(const KernelProblem& problem,
                                 std::vector<double> values, int iterations,
                                 bool converged)
    : problem_(problem),
      values_(std::move(values)),
      iterations_(iterations),
      converged_(converged) {
  check_problem(problem_);
  if (values_.size() != Grid(problem_).size)
    throw std::invalid_argument("kernel: " + std::to_string(values_.size()) +
                                " values for a grid of " +
                                std::to_string(Grid(problem_).size));
}

double ViabilityKernel::coordinate(int axis, int k) const {
  return Grid(problem_).coordinate(axis, k);
}

double ViabilityKernel::value(const double* r, const double* v) const {
  const Grid grid(problem_);
  double x[kMaxDims];
  for (int i = 0; i < grid.axes; ++i) {
    x[i] = r[i];
    x[grid.axes + i] = v[i];
  }
  return grid.interpolate(values_, x, 0, grid.dims, 0);
}

double ViabilityKernel::kernel_fraction() const {
  size_t inside = 0;
  for (double v : values_) inside += v > 0;
  return static_cast<double>(inside) / values_.size();
}

namespace {

// Where a coordinate falls: its cell on one axis and the weight of the
// cell's upper end.
struct Cell {
  int cell = 0;
  double t = 0;
};

// The cell of every grid point of axis d moved by `shift` (or, with
// `absolute`, of the coordinate `shift(k)` itself): every step moves all
// points of an axis by the same few amounts, so the lookups are made once.
template <class Coordinate>
std::vector<Cell> cells(const Grid& grid, int d, const Coordinate& at) {
  std::vector<Cell> out(grid.n);
  for (int k = 0; k < grid.n; ++k)
    grid.locate(d, at(k), &out[k].cell, &out[k].t);
  return out;
}

// Multilinear interpolation of f at the cells of the first Count axes
// (axis j in cell[j]), the other axes at the grid indices in `base`. Count
// is a template argument so that the 2^Count corners unroll.
template <int Count>
inline double blend(const std::vector<double>& f, const Grid& grid,
                    const Cell* const* cell, size_t base) {
  size_t origin = base;
  for (int j = 0; j < Count; ++j)
    origin += static_cast<size_t>(cell[j]->cell) * grid.stride[j];
  double sum = 0;
  for (int corner = 0; corner < (1 << Count); ++corner) {
    double w = 1;
    size_t at = origin;
    for (int j = 0; j < Count; ++j) {
      const bool up = (corner >> j) & 1;
      w *= up ? cell[j]->t : 1 - cell[j]->t;
      at += up ? grid.stride[j] : 0;
    }
    sum += w * f[at];
  }
  return sum;
}

inline double blend(const std::vector<double>& f, const Grid& grid,
                    const Cell* const* cell, int count, size_t base) {
  switch (count) {
    case 1:
      return blend<1>(f, grid, cell, base);
    case 2:
      return blend<2>(f, grid, cell, base);
    case 4:
      return blend<4>(f, grid, cell, base);
    default:
      throw std::logic_error("kernel: no interpolation over that many axes");
  }
}

}  // namespace

ViabilityKernel solve_viability_kernel(const KernelProblem& p, int threads) {
  check_problem(p);
  threads = std::clamp(threads, 1, 256);
  const Grid grid(p);
  const int m = p.axes, n = grid.n;
  // Per axis the three choices of each player: -bound, 0, +bound (see
  // candidates()); a player's control is one choice per axis.
  const int choices = m == 1 ? 3 : 9;
  const double sign[3] = {-1.0, 0.0, 1.0};
  // human[c][k]: r grid point k moved by -w h (c: -W, 0, W); every r axis
  // has the same grid. robot_r[j][k]: r point k moved by v_j h (v_j the
  // velocity grid's j-th value); robot_v[c][j]: clip(v_j + u h).
  std::vector<std::vector<Cell>> human(3), robot_v(3), robot_r(n);
  for (int c = 0; c < 3; ++c) {
    human[c] = cells(grid, 0, [&](int k) {
      return grid.coordinate(0, k) - sign[c] * p.human_speed * p.step;
    });
    robot_v[c] = cells(grid, m, [&](int j) {
      return std::clamp(
          grid.coordinate(m, j) + sign[c] * p.robot_acceleration * p.step,
          -p.robot_speed, p.robot_speed);
    });
  }
  for (int j = 0; j < n; ++j)
    robot_r[j] = cells(grid, 0, [&](int k) {
      return grid.coordinate(0, k) + grid.coordinate(m, j) * p.step;
    });
  std::vector<double> l(grid.size), value(grid.size), shifted(grid.size),
      next(grid.size);
  parallel(grid.size, threads, [&](int, size_t begin, size_t end) {
    int k[kMaxDims];
    for (size_t i = begin; i < end; ++i) {
      grid.indices(i, k);
      double r2 = 0;
      for (int a = 0; a < m; ++a) r2 += std::pow(grid.coordinate(a, k[a]), 2);
      l[i] = std::sqrt(r2) - p.collision_distance;
    }
  });
  value = l;
  int iteration = 0, stable = 0;
  bool converged = false;
  constexpr int kSettled = 50;
  const int steps = p.horizon > 0
                        ? static_cast<int>(std::ceil(p.horizon / p.step - 1e-9))
                        : p.max_iterations;
  while (iteration < steps && !converged) {
    ++iteration;
    // The human's answer: A(s, v') = min_w V(s - w h, v'), v' on the grid.
    parallel(grid.size, threads, [&](int, size_t begin, size_t end) {
      int k[kMaxDims];
      const Cell* at[kMaxDims];
      for (size_t i = begin; i < end; ++i) {
        grid.indices(i, k);
        size_t base = i;
        for (int a = 0; a < m; ++a)
          base -= static_cast<size_t>(k[a]) * grid.stride[a];
        double worst = INFINITY;
        for (int c = 0; c < choices; ++c) {
          for (int a = 0; a < m; ++a)
            at[a] = &human[a == 0 ? c % 3 : c / 3][k[a]];
          worst = std::min(worst, blend(value, grid, at, m, base));
        }
        shifted[i] = worst;
      }
    });
    // The robot's choice: max_u A(r + v h, clip(v + u h)), never above l.
    double change = 0;
    std::vector<double> changes(threads, 0.0);
    std::vector<size_t> flips(threads, 0);
    parallel(grid.size, threads, [&](int t, size_t begin, size_t end) {
      int k[kMaxDims];
      const Cell* at[kMaxDims];
      double local = 0;
      for (size_t i = begin; i < end; ++i) {
        grid.indices(i, k);
        for (int a = 0; a < m; ++a) at[a] = &robot_r[k[m + a]][k[a]];
        double best = -INFINITY;
        for (int c = 0; c < choices; ++c) {
          for (int a = 0; a < m; ++a)
            at[m + a] = &robot_v[a == 0 ? c % 3 : c / 3][k[m + a]];
          best = std::max(best, blend(shifted, grid, at, 2 * m, 0));
        }
        next[i] = std::min(l[i], best);
        local = std::max(local, std::abs(next[i] - value[i]));
        flips[t] += (next[i] > 0) != (value[i] > 0);
      }
      changes[t] = local;
    });
    size_t flipped = 0;
    for (int t = 0; t < threads; ++t) {
      change = std::max(change, changes[t]);
      flipped += flips[t];
    }
    value.swap(next);
    // Interpolation dissipates: deep inside the failure region and at the
    // grid's clamped edge values keep creeping down by a geometric trickle
    // long after the kernel has settled. Settled means no point has
    // entered or left the kernel for kSettled steps and no value moves by
    // more than 1% of a cell.
    stable = flipped == 0 ? stable + 1 : 0;
    converged = change <= 1e-9 * (1 + p.extent) ||
                (p.horizon == 0 && stable >= kSettled &&
                 change <= 0.01 * grid.spacing[0]) ||
                (p.horizon > 0 && iteration == steps);
  }
  return ViabilityKernel(p, std::move(value), iteration, converged);
}

}  // namespace bis::host
