"""The safe set algorithm (SSA) in NumPy, as a bis controller.

Run it like any plugin (bis loads the class through its Python bridge):

    bis run --python=examples/python_controller/ssa.py:Ssa --controller=py_ssa
    bis sweep --python=examples/python_controller/ssa.py:Ssa \\
        --experiment=examples/python_controller/smoke.experiment --out=py.binpb

It computes what the C++ `ssa` computes (plugins/controllers/ssa): for every
pair whose safety index phi = d_min^2 - d^2 - k d_dot is >= 0, the
half-space L_g phi u <= -eta - L_f phi, and the u closest to u0 in them.
"""
import itertools

import numpy as np


def safety_index(pair, d_min, k, f, g):
    """phi and its Lie derivatives for one pair (bis/energy.hpp)."""
    p = pair.robot_point - pair.obstacle_point
    v = pair.robot_point_velocity - pair.obstacle_point_velocity
    d = float(np.sqrt(p @ p))
    d_dot, dd, ddot = 0.0, np.zeros(3), np.zeros(3)
    if d > 0.0:
        d_dot = float(p @ v) / d
        dd = p / d
        ddot = v / d - float(p @ v) * p / (d * d * d)
    phi = d_min * d_min - d * d - k * d_dot
    de_dcr = -2.0 * d * dd - k * ddot
    de_dcrdot = -k * dd
    obstacle_term = (-de_dcr @ pair.obstacle_point_velocity
                     - de_dcrdot @ pair.obstacle_point_acceleration)
    grad_x = pair.jacobian.T @ np.concatenate([de_dcr, de_dcrdot])
    return phi, float(grad_x @ f + obstacle_term), g.T @ grad_x


def project(u0, rows, rhs):
    """argmin |u - u0| subject to rows u <= rhs: the one half-space in
    closed form, several by trying every active set (few pairs)."""
    if len(rows) == 1:
        a, b = rows[0], rhs[0]
        norm2 = float(a @ a)
        if norm2 == 0.0:
            return u0.copy() if b >= 0.0 else None
        violation = float(a @ u0) - b
        return u0 - (violation / norm2) * a if violation > 0.0 else u0.copy()
    a_all, b_all = np.array(rows), np.array(rhs)
    best = None
    for size in range(len(rows) + 1):
        for active in itertools.combinations(range(len(rows)), size):
            u = u0.copy()
            if active:
                a, b = a_all[list(active)], b_all[list(active)]
                try:
                    lam = np.linalg.solve(a @ a.T, a @ u0 - b)
                except np.linalg.LinAlgError:
                    continue
                if (lam < 0).any():
                    continue
                u = u0 - a.T @ lam
            if (a_all @ u <= b_all + 1e-12).all():
                if best is None or np.sum((u - u0) ** 2) < np.sum(
                        (best - u0) ** 2):
                    best = u
        if best is not None:
            return best
    return None


class Ssa:
    name = "py_ssa"
    version = "1.0.0"
    summary = "Safe set algorithm in NumPy (examples/python_controller)."
    params = {
        "d_min": (2.0, 0.0, 50.0, "Safe distance of phi (m)."),
        "k": (2.0, 0.0, 100.0, "Gain on d_dot in phi (s)."),
        "eta": (10.0, -100.0, 1000.0,
                "Required decrease rate: phi_dot <= -eta while phi >= 0."),
    }

    def __init__(self, params):
        self.d_min, self.k, self.eta = (params["d_min"], params["k"],
                                        params["eta"])

    def compute_control(self, inp):
        u0 = np.array(inp.u0)
        rows, rhs = [], []
        critical, phi_c, lf_c, lg_c = -1, 0.0, 0.0, np.zeros_like(u0)
        for i, pair in enumerate(inp.pairs):
            phi, lf, lg = safety_index(pair, self.d_min, self.k, inp.f, inp.g)
            if critical < 0 or phi > phi_c:
                critical, phi_c, lf_c, lg_c = i, phi, lf, lg
            if phi >= 0.0:
                rows.append(lg)
                rhs.append(-self.eta - lf)
        out = {"phi": phi_c, "lf_phi": lf_c, "lg_phi": lg_c,
               "slack": -self.eta, "critical_pair": critical,
               "active_constraints": len(rows), "u": u0}
        if not rows:
            return out
        u = project(u0, rows, rhs)
        if u is None:  # infeasible: the reference control, as fallback
            out["solver_status"] = 2
            return out
        out.update(u=u, solver_status=1, intervened=bool((u != u0).any()))
        return out


class Broken(Ssa):
    """SSA that raises after a few frames: its episodes fail, the sweep
    goes on."""
    name = "py_broken"
    params = dict(Ssa.params, fail_after=(5, 0, 1e6, "Frames before failing."))

    def __init__(self, params):
        super().__init__(params)
        self.frames, self.fail_after = 0, params["fail_after"]

    def compute_control(self, inp):
        self.frames += 1
        if self.frames > self.fail_after:
            raise RuntimeError(f"broken on purpose at frame {self.frames}")
        return super().compute_control(inp)
