"""Controllers written in Python run in bis run and bis sweep like any
plugin: the NumPy SSA reproduces the C++ ssa, an exception fails its own
episodes only, a crash or a hang is isolated, parameters are checked by the
host, and results are deterministic."""
import importlib.util
import textwrap

import numpy as np
import pytest

import bis


@pytest.fixture(scope="module")
def example(source_dir):
    return source_dir / "examples" / "python_controller"


@pytest.fixture(scope="module")
def compare(example):
    spec = importlib.util.spec_from_file_location("compare",
                                                  example / "compare.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def sweep(bis_command, python, experiment, out, *flags):
    code, stdout, stderr = bis_command(
        "sweep", f"--python={python}", f"--experiment={experiment}",
        f"--out={out}", "--force", *flags)
    assert code == 0, stderr
    return bis.load(str(out))


def test_numpy_ssa_reproduces_the_cpp_ssa(example, compare, tmp_path,
                                           bis_command):
    r = sweep(bis_command, example / "ssa.py:Ssa",
              example / "smoke.experiment", tmp_path / "py.binpb")
    pairs = compare.pairs_of(r)
    assert len(pairs) == 40  # 5 models x 2 configurations x 4 scenarios
    e = r.episodes
    assert (e["status"] == "OK").all()
    for name in compare.METRICS:
        a = np.array([e[name][c] for c, _ in pairs])
        b = np.array([e[name][p] for _, p in pairs])
        np.testing.assert_allclose(b, a, rtol=1e-9, atol=1e-9, err_msg=name)
    # Not trivially equal: SSA intervened in these episodes.
    assert e["intervention_fraction"][[p for _, p in pairs]].max() > 0.1


def test_results_are_deterministic_whatever_the_jobs(example, tmp_path,
                                                     bis_command):
    sweep(bis_command, example / "ssa.py:Ssa", example / "smoke.experiment",
          tmp_path / "a.binpb", "--jobs=1")
    sweep(bis_command, example / "ssa.py:Ssa", example / "smoke.experiment",
          tmp_path / "b.binpb", "--jobs=2", "--noisolate")
    code, out, err = bis_command("diff", "--rtol=0", "--atol=0",
                                 tmp_path / "a.binpb", tmp_path / "b.binpb")
    assert code == 0, out + err


def small_experiment(tmp_path, source_dir, controller):
    path = tmp_path / f"{controller}.experiment"
    path.write_text(textwrap.dedent(f"""\
        name: "small"
        scenarios: "{source_dir}/scenarios/smoke"
        robots {{ plugin: "ball3d" }}
        controllers {{ plugin: "{controller}" }}
        controllers {{ plugin: "ssa" }}
        """))
    return path


def test_an_exception_fails_its_episodes_only(example, source_dir, tmp_path,
                                              bis_command):
    r = sweep(bis_command, example / "ssa.py:Broken",
              small_experiment(tmp_path, source_dir, "py_broken"),
              tmp_path / "broken.binpb")
    e = r.episodes
    broken = e["controller"] == "py_broken"
    assert (e["status"][broken] == "FAILED").all()
    assert (e["status"][~broken] == "OK").all()
    for reason in e["reason"][broken]:
        # The traceback's last line is the reason.
        assert reason.endswith("RuntimeError: broken on purpose at frame 6")


FAULTS = '''
import os, signal, time
class Crash:
    name = "py_crash"
    params = {"after": (3, 0, 100, "Frames before the crash.")}
    def __init__(self, p): self.n, self.after = 0, p["after"]
    def compute_control(self, inp):
        self.n += 1
        if self.n > self.after:
            os.kill(os.getpid(), signal.SIGSEGV)
        return inp.u0
class Hang(Crash):
    name = "py_hang"
    def compute_control(self, inp):
        self.n += 1
        if self.n > self.after:
            time.sleep(600)
        return inp.u0
'''


@pytest.mark.parametrize("name,status,flags", [
    ("Crash", "CRASHED", ()), ("Hang", "TIMEOUT", ("--episode_timeout=1s",))])
def test_a_crash_or_a_hang_is_isolated(name, status, flags, source_dir,
                                       tmp_path, bis_command):
    (tmp_path / "faults.py").write_text(FAULTS)
    controller = "py_" + name.lower()
    r = sweep(bis_command, tmp_path / f"faults.py:{name}",
              small_experiment(tmp_path, source_dir, controller),
              tmp_path / f"{name}.binpb", *flags)
    e = r.episodes
    mine = e["controller"] == controller
    assert (e["status"][mine] == status).all()
    assert (e["status"][~mine] == "OK").all()


def test_a_wrong_parameter_gets_the_line_a_cpp_plugin_gets(example,
                                                           bis_command,
                                                           tmp_path):
    code, _, py_err = bis_command(
        "run", f"--python={example}/ssa.py:Ssa", "--controller=py_ssa",
        "--param", "etaa=1", "--robot=ball3d", f"--out={tmp_path}/x.binpb")
    assert code == 2
    code, _, cpp_err = bis_command(
        "run", "--controller=ssa", "--param", "etaa=1", "--robot=ball3d",
        f"--out={tmp_path}/x.binpb")
    assert code == 2
    assert py_err.strip() == cpp_err.strip().replace("'ssa'", "'py_ssa'")
    code, _, err = bis_command(
        "run", f"--python={example}/ssa.py:Ssa", "--controller=py_ssa",
        "--param", "eta=5000", "--robot=ball3d", f"--out={tmp_path}/x.binpb")
    assert code == 2 and "eta" in err and "1000" in err


def test_a_missing_module_is_named(bis_command, tmp_path):
    code, _, err = bis_command("run", "--python=no_such_module:Ssa",
                               "--controller=py_ssa",
                               f"--out={tmp_path}/x.binpb")
    assert code == 2
    assert "ModuleNotFoundError: No module named 'no_such_module'" in err


PASS_THROUGH = """\
import numpy as np

from helper_gain import GAIN


class Scaled:
    name = "scaled"
    params = {{"unused": (0.0, 0.0, 1.0, "No effect.")}}

    def __init__(self, params):
        pass

    def compute_control(self, input):
        return {factor} * GAIN * np.asarray(input.u0)
"""


def test_the_class_and_its_imports_are_in_the_results_identity(
        source_dir, tmp_path, bis_command):
    """The bridge declares every source file the class loaded from outside
    the Python installation (ABI 1.2's data files): the result's provenance
    names them with their hashes, so an edited class or helper is a
    different input (and a cached result is not reused for it)."""
    (tmp_path / "helper_gain.py").write_text("GAIN = 1.0\n")
    controller = tmp_path / "scaled.py"

    def run(factor, out):
        controller.write_text(PASS_THROUGH.format(factor=factor))
        code, _, err = bis_command(
            "run", f"--python={controller}:Scaled", "--controller=scaled",
            "--robot=ball3d",
            f"--scenario={source_dir}/scenarios/smoke/scenario_000.txtpb",
            f"--out={out}", "--force")
        assert code == 0, err
        plugins = bis.load(str(out)).provenance["plugins"]
        (p,) = [p for p in plugins if p["name"] == "scaled"]
        return {f["path"]: f["content_hash"] for f in p["data_files"]}

    first = run(1.0, tmp_path / "a.binpb")
    assert str(controller) in first and str(tmp_path / "helper_gain.py") in first
    assert all(h.startswith("sha1:") and len(h) == 45 for h in first.values())
    assert not any("/usr/lib/python3" in f for f in first), first
    second = run(0.5, tmp_path / "b.binpb")
    assert second[str(controller)] != first[str(controller)]
    assert (second[str(tmp_path / "helper_gain.py")] ==
            first[str(tmp_path / "helper_gain.py")])


SLOW = """\
import time

import numpy as np


class Slow:
    name = "py_slow"
    params = {{"unused": (0.0, 0.0, 1.0, "No effect.")}}

    def __init__(self, params):
        pass

    def compute_control(self, input):
        time.sleep(0.002)
        return {factor} * np.asarray(input.u0)
"""


def test_an_edited_class_is_refused_when_a_killed_sweep_resumes(
        source_dir, tmp_path):
    """The journal keeps the sweep's inputs item by item: a class edited
    between the kill and --resume is named, and no episode of the old code
    is mixed with the new."""
    import os
    import signal
    import subprocess
    import time
    controller = tmp_path / "slow.py"
    controller.write_text(SLOW.format(factor=1.0))
    experiment = small_experiment(tmp_path, source_dir, "py_slow")
    out = tmp_path / "slow.binpb"
    args = [os.environ["BIS_BINARY"], "sweep", "--quiet", "--jobs=1",
            f"--python={controller}:Slow", f"--experiment={experiment}",
            f"--out={out}"]
    sweep = subprocess.Popen(args, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL)
    journal = tmp_path / "slow.binpb.journal"
    for _ in range(400):
        if journal.exists() and journal.stat().st_size > 0:
            break
        time.sleep(0.025)
    sweep.send_signal(signal.SIGKILL)
    sweep.wait()
    assert journal.exists() and not out.exists()
    controller.write_text(SLOW.format(factor=0.5))
    done = subprocess.run(args + ["--resume"], capture_output=True, text=True,
                          check=False)
    assert done.returncode == 2, done.stderr
    assert done.stderr.count("\n") == 1, done.stderr
    assert (f"journal of other inputs (controller 'py_slow' data {controller}:"
            f" sha1:") in done.stderr, done.stderr
    assert not out.exists()


def test_an_edited_class_reruns_a_cached_leaderboard_track(
        source_dir, tmp_path, bis_command):
    """A track's cached result is reused only for the same inputs: after an
    edit of the class the track is swept again, the line says which file
    changed, and the numbers are the new code's."""
    (tmp_path / "helper_gain.py").write_text("GAIN = 1.0\n")
    controller = tmp_path / "scaled.py"
    experiment = small_experiment(tmp_path, source_dir, "scaled")
    results = tmp_path / "results"

    def board(factor):
        controller.write_text(PASS_THROUGH.format(factor=factor))
        code, _, err = bis_command(
            "leaderboard", f"--python={controller}:Scaled",
            f"--experiment={experiment}", f"--results={results}",
            "--report=none", "--resamples=50", "--splits=10")
        assert code == 0, err
        r = bis.load(str(results / "small.binpb"))
        e = r.episodes
        return err, e[e["controller"] == "scaled"]["efficiency"]

    _, first = board(1.0)
    err, again = board(1.0)
    assert "reusing" in err, err
    err, second = board(0.2)
    assert f"rerunning {results / 'small.binpb'}: controller 'scaled' data " \
           f"{controller}: sha1:" in err, err
    assert not np.array_equal(first, second)
    assert np.array_equal(first, again)
