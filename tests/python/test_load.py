"""bis.load: a result file read from Python gives exactly what `bis export`
gives from the command line, and the rest of the file as dicts."""
import json
import math
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

import bis


@pytest.fixture(scope="module")
def golden(source_dir):
    return source_dir / "results" / "golden" / "smoke.binpb"


def same(a, b) -> bool:
    """A loaded cell against the CLI's JSON cell (null: NaN or "")."""
    if b is None:
        return (isinstance(a, float) and math.isnan(a)) or a == ""
    if isinstance(b, str):
        return str(a) == b
    return float(a) == float(b) and (not isinstance(b, int) or int(a) == b)


@pytest.mark.parametrize("table", ["episodes", "aggregates", "intervals",
                                   "methods"])
def test_every_cell_equals_bis_export(golden, bis_command, table):
    code, out, err = bis_command("export", golden, "--format=json",
                                 f"--table={table}")
    assert code == 0, err
    rows = json.loads(out)
    loaded = bis.load(str(golden)).table(table)
    assert len(loaded) == len(rows) > 0
    assert list(loaded.dtype.names) == list(rows[0].keys())
    for i, row in enumerate(rows):
        for name, value in row.items():
            assert same(loaded[name][i].item(), value), (table, i, name)


@pytest.mark.parametrize("table", ["episodes", "aggregates", "intervals",
                                   "methods"])
def test_to_pandas_equals_bis_export_cell_by_cell(golden, bis_command, table):
    pandas = pytest.importorskip("pandas")
    code, out, err = bis_command("export", golden, "--format=json",
                                 f"--table={table}")
    assert code == 0, err
    rows = json.loads(out)
    frame = bis.load(str(golden)).to_pandas(table)
    assert isinstance(frame, pandas.DataFrame)
    assert list(frame.columns) == list(rows[0].keys())
    assert len(frame) == len(rows) > 0
    for i, row in enumerate(rows):
        for name, value in row.items():
            cell = frame[name].iloc[i]
            assert same(cell.item() if hasattr(cell, "item") else cell,
                        value), (table, i, name)
    # The dtypes are the NumPy columns'.
    if table == "episodes":
        assert frame["seed"].dtype == np.uint64


def test_columns_are_typed_for_numpy_and_pandas(golden):
    r = bis.load(str(golden))
    cols = r.columns("episodes")
    assert cols["seed"].dtype == np.uint64
    assert cols["collisions"].dtype == np.float64
    assert cols["status"].dtype.kind == "U"
    # A parameter a configuration does not have is NaN, not 0.
    none_rows = cols["controller"] == "none"
    assert none_rows.any() and np.isnan(cols["param:d_min"][none_rows]).all()
    assert len({len(c) for c in cols.values()}) == 1


def test_the_rest_of_the_file_comes_along(golden, source_dir):
    r = bis.load(str(golden))
    assert r.schema_version == bis.result_format
    assert r.experiment == "smoke"
    assert r.scenarios == [f"scenario_{i:03d}" for i in range(4)]
    assert r.replications == 1
    assert len(r) == len(r.configurations) * len(r.scenarios)
    ids = [c["id"] for c in r.configurations]
    assert ids == list(dict.fromkeys(r.episodes["configuration"]))
    assert {p["kind"] for p in r.provenance["plugins"]} == {"robot",
                                                            "controller"}
    assert r.options["estimation"] == "KALMAN"
    e = r.episode(7)
    assert e["scenario"] == r.episodes["scenario"][7]
    assert e["seed"] == r.episodes["seed"][7]
    assert e["metrics"]["collisions"] == r.episodes["collisions"][7]
    with pytest.raises(IndexError):
        r.episode(len(r))


def test_text_and_binary_files_load_the_same(golden, tmp_path, source_dir):
    protoc = shutil.which("protoc")
    if protoc is None:
        pytest.skip("protoc (protobuf-compiler) is not installed")
    text = subprocess.run(
        [protoc, "--decode=bis.v1.ResultFile", "-I", source_dir / "proto",
         source_dir / "proto/bis/result.proto"],
        stdin=open(golden, "rb"), capture_output=True, check=True).stdout
    (tmp_path / "smoke.txtpb").write_bytes(text)
    a, b = bis.load(str(golden)), bis.load(str(tmp_path / "smoke.txtpb"))
    for t in ("episodes", "aggregates", "intervals"):
        x, y = a.table(t), b.table(t)
        assert x.dtype == y.dtype
        for name in x.dtype.names:
            assert np.array_equal(x[name], y[name],
                                  equal_nan=x[name].dtype.kind == "f"), name
    assert a.provenance == b.provenance


def test_a_format_one_file_is_upgraded(source_dir):
    r = bis.load(str(source_dir / "tests/fixtures/results/format1_smoke.binpb"))
    assert r.schema_version == bis.result_format
    assert r.replications == 1
    assert r.options["noise_streams"] == "PER_CONFIGURATION"
    assert (r.episodes["replication"] == 0).all()


def test_traces_are_frames_by_fields(tmp_path, bis_command):
    out = tmp_path / "traced.binpb"
    code, _, err = bis_command("run", "--robot=arm4dof", "--controller=ssa",
                               "--trace", f"--out={out}")
    assert code == 0, err
    r = bis.load(str(out))
    t = r.trace(0)
    frames = t["frame_count"]
    assert frames > 0
    assert t["robot_state"].shape == (frames, t["state_dim"])
    assert t["u"].shape == (frames, t["control_dim"])
    assert t["phi"].shape == (frames,)
    assert t["intervened"].dtype == np.bool_
    # The trace agrees with the episode's own metrics: the fraction of
    # frames the controller intervened in.
    fraction = r.episodes["intervention_fraction"][0]
    assert t["intervened"].mean() == pytest.approx(fraction, abs=1.0 / frames)
    plain = tmp_path / "plain.binpb"
    code, _, err = bis_command("run", "--robot=arm4dof", "--controller=ssa",
                               f"--out={plain}")
    assert code == 0, err
    with pytest.raises(ValueError, match="has no trace"):
        bis.load(str(plain)).trace(0)


def test_bad_files_raise_the_line_the_cli_prints(tmp_path, bis_command):
    missing = tmp_path / "missing.binpb"
    code, _, err = bis_command("export", missing)
    assert code == 2
    with pytest.raises(bis.Error) as e:
        bis.load(str(missing))
    assert err.strip() == f"bis export: {e.value}"
    garbage = tmp_path / "garbage.binpb"
    garbage.write_bytes(b"\xff\xff\xff not a result")
    code, _, err = bis_command("export", garbage)
    with pytest.raises(bis.Error) as e:
        bis.load(str(garbage))
    assert err.strip() == f"bis export: {e.value}"


def test_crowd_traces_carry_their_entity_columns(tmp_path, bis_command,
                                                 source_dir):
    out = tmp_path / "crowd.binpb"
    code, _, err = bis_command(
        "run", "--robot=ball3d", "--controller=ssa", "--trace",
        f"--scenario={source_dir}/scenarios/crowd/scenario_000.binpb",
        f"--out={out}")
    assert code == 0, err
    t = bis.load(str(out)).trace(0)
    frames, entities = t["frame_count"], t["entity_count"]
    assert entities == 5  # three humans, a pillar and a box
    assert t["nearest_entity"].dtype == np.uint32
    assert t["nearest_entity"].shape == (frames,)
    assert (t["nearest_entity"] < entities).all()
    assert t["entity_distance"].shape == (frames, entities)
    # The nearest entity is the one at the smallest true distance.
    rows = np.arange(frames)
    np.testing.assert_array_equal(
        t["entity_distance"][rows, t["nearest_entity"]],
        t["entity_distance"].min(axis=1))


def test_an_inconsistent_file_raises_bis_error_naming_it(tmp_path,
                                                         bis_command):
    bad = tmp_path / "bad.txtpb"
    bad.write_text('schema_version: 2\nscenarios: "s"\n'
                   'episodes { configuration: 5 scenario: "s" }\n')
    code, _, err = bis_command("export", bad)
    assert code == 2
    with pytest.raises(bis.Error) as e:
        bis.load(str(bad)).episodes
    assert err.strip() == f"bis export: {e.value}"


def test_the_interpreter_it_is_built_for_is_stated_and_checked(
        tmp_path, bis_command):
    """bis --version names the interpreter the module and the bridge are
    built for; importing the module in another one fails with a line that
    says which to use, not with a missing extension."""
    import sys
    code, out, _ = bis_command("--version")
    assert code == 0
    want = (f"python module and --python built for /usr/bin/python3 "
            f"(Python {sys.version_info[0]}.{sys.version_info[1]})")
    assert want in out.splitlines(), out
    # The same package, told it was built for another interpreter.
    copy = tmp_path / "bis"
    shutil.copytree(pathlib.Path(bis.__file__).parent, copy)
    (copy / "_built_for.py").write_text(
        'version = (3, 0)\nexecutable = "/opt/python3.0/bin/python3"\n')
    p = subprocess.run([sys.executable, "-c", "import bis"],
                       capture_output=True, text=True, check=False,
                       env={"PYTHONPATH": str(tmp_path),
                            "PYTHONDONTWRITEBYTECODE": "1"})
    assert p.returncode != 0
    assert ("ImportError: bis: this module is built for Python 3.0 "
            "(/opt/python3.0/bin/python3); this is Python "
            f"{sys.version_info[0]}.{sys.version_info[1]} ({sys.executable})"
            ": run /opt/python3.0/bin/python3, or a venv made from it with "
            "--system-site-packages") in p.stderr, p.stderr
