"""Imitation learning, from a training loop to the leaderboard.

1. Traces: bis.Episode runs ball3d on training scenarios with a teacher,
   the NumPy SSA of ssa.py, and records (observation, teacher's u).
2. Fit: the teacher's correction u - u0 is a push along b = g^T J^T [0; n],
   the direction in which the control accelerates the robot's closest point away
   from the obstacle (n: the unit vector from the obstacle to the robot).
   Whether the teacher intervenes is fitted by least squares on +-1 labels
   over a few features psi of d and d_dot (SSA's boundary
   d_min^2 - d^2 - k d_dot = 0 is linear in them), and the size of its push
   along b by least squares on the frames where it intervened; the policy
   is u0 + max(0, w_size . psi) b / |b|^2 where w_gate . psi > 0.
3. Benchmark: the fitted policy is a controller class (Learned) that bis
   sweep runs next to the C++ none and ssa on held-out scenarios; the
   script prints each one's collisions and goals with their intervals.

    PYTHONPATH=build/python python3 examples/python_controller/imitation.py \\
        --bis=build/bin/bis --out=/tmp/imitation
"""
import argparse
import os
import pathlib
import subprocess
import sys
import types

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WEIGHTS = "BIS_IMITATION_WEIGHTS"  # where Learned finds its fit


def push_and_features(pair, g):
    """b (n_u) and psi for one pair; b is None where it vanishes."""
    p = pair["robot_point"] - pair["obstacle_point"]
    d = float(np.linalg.norm(p))
    if d == 0.0:
        return None, None
    n = p / d
    b = g.T @ (pair["jacobian"].T @ np.concatenate([np.zeros(3), n]))
    r = pair["distance_rate"]
    psi = np.array([1.0, d, r, d * d, d * r, r * r])
    return b, psi


def teacher_traces(scenarios, teacher):
    import bis  # the training side only: bis runs Learned without it
    rows, targets = [], []
    for scenario in scenarios:
        env = bis.Episode("ball3d", str(scenario))
        obs, _ = env.reset()
        while obs is not None:
            view = types.SimpleNamespace(**dict(
                obs, pairs=[types.SimpleNamespace(**q) for q in obs["pairs"]]))
            u = teacher.compute_control(view)["u"]
            b, psi = push_and_features(obs["pairs"][0], obs["g"])
            if b is not None and b @ b > 0.0:
                rows.append(psi)
                targets.append((u - obs["u0"]) @ b)  # size along b, |b|^2
            obs, _, _, _, _ = env.step(u)
    return np.array(rows), np.array(targets)


class Learned:
    """The fitted policy as a bis controller (weights from $BIS_IMITATION_WEIGHTS)."""
    name = "py_learned"
    summary = "SSA imitated: a push along b sized by a fit on d and d_dot."
    params = {"gain": (1.0, 0.0, 10.0, "Scale of the learned push.")}

    def __init__(self, params):
        fit = np.load(os.environ[WEIGHTS])
        self.w_gate, self.w_size = fit["gate"], fit["size"]
        self.gain = params["gain"]

    def compute_control(self, inp):
        u0 = np.array(inp.u0)
        pair = vars(inp.pairs[0])
        b, psi = push_and_features(pair, inp.g)
        if b is None or b @ b == 0.0:
            return u0
        if float(self.w_gate @ psi) <= 0.0:
            return u0
        size = max(0.0, float(self.w_size @ psi)) * self.gain
        u = u0 + size * b / (b @ b)
        return {"u": u, "intervened": size > 0.0, "critical_pair": 0}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--bis", default=str(ROOT / "build/bin/bis"))
    ap.add_argument("--out", required=True)
    ap.add_argument("--train", type=int, default=6,
                    help="training scenarios (from scenarios/paper)")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    sys.path.insert(0, str(HERE))
    from ssa import Ssa  # the teacher
    train = sorted((ROOT / "scenarios" / "paper").glob("*.binpb"))[:args.train]
    x, y = teacher_traces(train, Ssa({"d_min": 2.0, "k": 2.0, "eta": 10.0}))
    acted = y > 1e-12
    gate, *_ = np.linalg.lstsq(x, np.where(acted, 1.0, -1.0), rcond=None)
    size, *_ = np.linalg.lstsq(x[acted], y[acted], rcond=None)
    agree = float(np.mean((x @ gate > 0.0) == acted))
    pred = np.maximum(0.0, x[acted] @ size)
    r2 = 1.0 - np.sum((y[acted] - pred) ** 2) / np.sum(
        (y[acted] - y[acted].mean()) ** 2)
    np.savez(out / "weights.npz", gate=gate, size=size)
    print(f"fitted on {len(y)} frames of {len(train)} scenarios "
          f"({int(acted.sum())} interventions): the gate agrees with the "
          f"teacher on {agree:.1%} of frames, the push's R^2 {r2:.3f}")
    # Held out: the smoke scenarios, next to the C++ methods.
    experiment = out / "imitation.experiment"
    experiment.write_text(
        'name: "imitation"\n'
        f'scenarios: "{ROOT}/scenarios/smoke"\n'
        'replications: 4\n'
        'robots { plugin: "ball3d" }\n'
        'controllers { plugin: "none" }\n'
        'controllers { plugin: "ssa" }\n'
        'controllers { plugin: "py_learned" }\n')
    env = dict(os.environ, **{WEIGHTS: str(out / "weights.npz")})
    run = subprocess.run(
        [args.bis, "sweep", f"--python={HERE}/imitation.py:Learned",
         f"--experiment={experiment}", f"--out={out}/result.binpb", "--force"],
        env=env, capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(run.stderr, file=sys.stderr)
        return 1
    import bis
    r = bis.load(str(out / "result.binpb"))
    print(f"{'controller':12} {'collisions [95%]':>24} {'goals [95%]':>24}")
    for row in r.intervals:
        print(f"{row['controller']:12} {row['collisions']:8.2f} "
              f"[{row['collisions_lo']:.2f}, {row['collisions_hi']:.2f}]"
              f"{row['efficiency']:12.2f} "
              f"[{row['efficiency_lo']:.2f}, {row['efficiency_hi']:.2f}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
