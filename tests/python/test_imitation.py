"""The imitation-learning example end to end: traces of the NumPy SSA from
bis.Episode, a least-squares fit, the fitted policy swept by bis next to
the C++ methods on held-out scenarios."""
import os
import subprocess
import sys

import bis


def test_a_policy_fitted_to_ssa_traces_is_benchmarked(source_dir, tmp_path):
    script = source_dir / "examples" / "python_controller" / "imitation.py"
    run = subprocess.run(
        [sys.executable, script, f"--bis={os.environ['BIS_BINARY']}",
         f"--out={tmp_path}", "--train=4"],
        capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    assert "fitted on 2400 frames of 4 scenarios" in run.stdout
    r = bis.load(str(tmp_path / "result.binpb"))
    by = {row["controller"]: row for row in r.intervals}
    assert set(by) == {"none", "ssa", "py_learned"}
    assert (r.episodes["status"] == "OK").all()
    # It learned something safe: it collides less than the pass-through,
    # and its interventions are a minority of frames like its teacher's.
    assert by["py_learned"]["collisions"] < by["none"]["collisions"]
    learned = r.episodes[r.episodes["controller"] == "py_learned"]
    assert 0.0 < learned["intervention_fraction"].mean() < 0.5
