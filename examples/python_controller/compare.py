"""Compares the NumPy SSA with the C++ ssa in one result file of
smoke.experiment: every metric of every episode, and the controller's time
per frame.

    python3 examples/python_controller/compare.py py.binpb [--rtol=1e-9]

Exit 0 when every metric agrees within rtol (relative, with the same
absolute floor), 1 otherwise.
"""
import argparse
import sys

import numpy as np

import bis

METRICS = ("efficiency", "collisions", "safety", "nearest_distance",
           "intervention_fraction", "mean_correction", "infeasible_frames",
           "robot_goals", "collision_frames")


def pairs_of(result):
    """(C++ row, Python row) index pairs of the same model, parameters,
    scenario and replication."""
    e = result.episodes
    key = lambda i: (e["robot"][i], e["param:d_min"][i], e["param:eta"][i],
                     e["param:k"][i], e["scenario"][i], e["replication"][i])
    cpp = {key(i): i for i in range(len(e)) if e["controller"][i] == "ssa"}
    return [(cpp[key(i)], i) for i in range(len(e))
            if e["controller"][i] == "py_ssa"]


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("result")
    ap.add_argument("--rtol", type=float, default=1e-9)
    args = ap.parse_args()
    r = bis.load(args.result)
    e = r.episodes
    pairs = pairs_of(r)
    worst = 0.0
    for name in METRICS:
        a = np.array([e[name][c] for c, _ in pairs])
        b = np.array([e[name][p] for _, p in pairs])
        rel = np.abs(a - b) / np.maximum(1.0, np.abs(a))
        worst = max(worst, float(rel.max()))
    us = lambda i: r.episode(i)["timing"]["controller_median_us"]
    cpp_us = np.median([us(c) for c, _ in pairs])
    py_us = np.median([us(p) for _, p in pairs])
    print(f"{len(pairs)} episode pairs; largest relative difference "
          f"{worst:.3g} (tolerance {args.rtol:g})")
    print(f"controller time per frame (median): C++ ssa {cpp_us:.2f} us, "
          f"NumPy ssa {py_us:.2f} us")
    return 0 if worst <= args.rtol else 1


if __name__ == "__main__":
    sys.exit(main())
