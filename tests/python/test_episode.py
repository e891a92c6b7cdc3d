"""bis.Episode: an episode stepped from Python gives the metrics bis run
gives for the same controls, with Gymnasium's conventions."""
import importlib.util
import types

import numpy as np
import pytest

import bis


@pytest.fixture(scope="module")
def numpy_ssa(source_dir):
    path = source_dir / "examples" / "python_controller" / "ssa.py"
    spec = importlib.util.spec_from_file_location("ssa_example", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.Ssa


def as_input(obs):
    """The observation as the attribute view a bis controller reads."""
    pairs = [types.SimpleNamespace(**p) for p in obs["pairs"]]
    return types.SimpleNamespace(**dict(obs, pairs=pairs))


def bis_run_metrics(bis_command, tmp_path, scenario, *args):
    out = tmp_path / "run.binpb"
    code, _, err = bis_command("run", f"--scenario={scenario}",
                               f"--out={out}", "--force", *args)
    assert code == 0, err
    return bis.load(str(out)).episodes[0]


@pytest.mark.parametrize("robot", ["ball3d", "scara", "arm4dof"])
def test_a_scripted_ssa_gives_the_metrics_of_bis_run(robot, numpy_ssa,
                                                     source_dir, tmp_path,
                                                     bis_command):
    scenario = source_dir / "scenarios" / "smoke" / "scenario_001.txtpb"
    controller = numpy_ssa({"d_min": 2.0, "k": 2.0, "eta": 10.0})
    env = bis.Episode(robot, scenario)
    obs, info = env.reset()
    assert info["frame"] == 0 and obs["frame"] == 0
    frames, ret = 0, 0.0
    while True:
        u = controller.compute_control(as_input(obs))["u"]
        obs, reward, terminated, truncated, info = env.step(u)
        frames, ret = frames + 1, ret + reward
        assert not truncated
        if terminated:
            break
    assert obs is None and frames == env.frame_count
    expected = bis_run_metrics(bis_command, tmp_path, scenario,
                               f"--robot={robot}", "--controller=ssa")
    for name, value in info["metrics"].items():
        assert value == pytest.approx(float(expected[name]), rel=1e-9,
                                      abs=1e-9), name
    assert info["metrics"]["intervention_fraction"] > 0.05
    m = info["metrics"]
    assert ret == pytest.approx(m["robot_goals"] - m["collision_frames"])


def test_the_seed_and_the_observation(source_dir):
    scenario = source_dir / "scenarios" / "smoke"
    env = bis.Episode("arm4dof", scenario, scenario_index=2)
    obs, info = env.reset()
    assert obs["x"].shape == (8,) and obs["u0"].shape == (4,)
    assert obs["g"].shape == (8, 4) and obs["metric"].shape == (4, 4)
    pair = obs["pairs"][0]
    assert pair["jacobian"].shape == (6, 8)
    assert pair["distance"] == pytest.approx(
        np.linalg.norm(pair["robot_point"] - pair["obstacle_point"]))
    seed = info["seed"]
    again, info2 = env.reset()
    assert info2["seed"] == seed and (again["x"] == obs["x"]).all()
    _, info3 = env.reset(seed=seed + 1)
    assert info3["seed"] == seed + 1
    env.step(obs["u0"])
    assert env.reset(seed=seed)[0]["x"].tolist() == obs["x"].tolist()


def test_bad_arguments_raise_the_cli_line(source_dir, tmp_path, bis_command):
    scenario = source_dir / "scenarios" / "smoke" / "scenario_000.txtpb"
    code, _, err = bis_command("run", "--robot=ball3d", "--controller=none",
                               "--robot_param", "initial_pxx=2",
                               f"--scenario={scenario}",
                               f"--out={tmp_path}/x.binpb")
    assert code == 2
    with pytest.raises(bis.Error) as e:
        bis.Episode("ball3d", scenario,
                    robot_params={"initial_pxx": 2})
    assert err.strip().replace("--robot_param", "robot_params") == \
        f"bis run: {e.value}"
    with pytest.raises(bis.Error, match="unknown robot plugin 'ball'"):
        bis.Episode("ball", scenario)
    with pytest.raises(bis.Error, match="no_such.txtpb"):
        bis.Episode("ball3d", tmp_path / "no_such.txtpb")
    env = bis.Episode("ball3d", scenario)
    with pytest.raises(bis.Error, match="call reset"):
        env.step([0.0, 0.0, 0.0])
    env.reset()
    with pytest.raises(bis.Error, match="expected 3 values"):
        env.step([0.0, 0.0])
    with pytest.raises(bis.Error, match="not finite"):
        env.step([0.0, np.nan, 0.0])
