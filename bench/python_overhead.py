"""The per-frame cost of a controller written in Python, against the same
method in C++: `bis run` on the smoke scenarios (4 x 200 frames) with
  none      C++ pass-through
  py_none   Python pass-through (returns u0): the bridge's own overhead
  ssa       C++ safe set algorithm
  py_ssa    the NumPy SSA of examples/python_controller/ssa.py
and the median over episodes of each episode's median controller time
(the host times every compute_control call).

    PYTHONPATH=build/python python3 bench/python_overhead.py build/bin/bis
"""
import pathlib
import subprocess
import sys
import tempfile

import numpy as np

import bis

ROOT = pathlib.Path(__file__).resolve().parent.parent
PASS_THROUGH = '''
class PassThrough:
    name = "py_none"
    summary = "Returns u0 (the bridge's overhead)."
    params = {"unused": (0.0, 0.0, 1.0, "No effect.")}
    def __init__(self, params):
        pass
    def compute_control(self, inp):
        return inp.u0
'''


def median_us(bis_cmd, out, robot, controller, python):
    args = [bis_cmd, "run", f"--robot={robot}", f"--controller={controller}",
            f"--out={out}", "--force", "--jobs=1", "--noisolate"]
    if python:
        args.append(f"--python={python}")
    subprocess.run(args, check=True, capture_output=True)
    r = bis.load(str(out))
    return float(np.median([r.episode(i)["timing"]["controller_median_us"]
                            for i in range(len(r))]))


def main() -> int:
    bis_cmd = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "build/bin/bis")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        (tmp / "passthrough.py").write_text(PASS_THROUGH)
        python = (f"{tmp}/passthrough.py:PassThrough,"
                  f"{ROOT}/examples/python_controller/ssa.py:Ssa")
        print(f"{'model':10} {'none':>8} {'py_none':>8} {'ssa':>8} "
              f"{'py_ssa':>8}   (us per frame, median)")
        for robot in ("ball3d", "scara", "arm4dof"):
            t = [median_us(bis_cmd, tmp / "r.binpb", robot, c, python)
                 for c in ("none", "py_none", "ssa", "py_ssa")]
            print(f"{robot:10} " + " ".join(f"{v:8.2f}" for v in t))
    return 0


if __name__ == "__main__":
    sys.exit(main())
