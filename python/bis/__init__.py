"""bis from Python: result files as NumPy arrays.

    import bis
    r = bis.load("results/golden/smoke.binpb")
    r.episodes["collisions"].mean()            # NumPy structured array
    r.to_pandas("intervals")                   # a DataFrame, with pandas

A result file of any format bis reads (binary ``.binpb`` or text) is read by
the host's own reader, so the tables are exactly those of ``bis export``.
"""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional

import sys

import numpy as np

from . import _built_for

# The extension is built for one interpreter; any other fails to find or
# load it with a message that does not say why.
if sys.version_info[:2] != _built_for.version:
    raise ImportError(
        "bis: this module is built for Python %d.%d (%s); this is Python "
        "%d.%d (%s): run %s, or a venv made from it with "
        "--system-site-packages" %
        (*_built_for.version, _built_for.executable, *sys.version_info[:2],
         sys.executable, _built_for.executable))

from . import _bis  # noqa: E402

__all__ = ["Episode", "Error", "Result", "load", "version", "abi_version",
           "result_format"]

#: A file that cannot be read, or is not a result of a format bis reads;
#: the message is the one line the ``bis`` command prints.
Error = _bis.Error
#: The package version, e.g. "1.0.0".
version: str = _bis.version
#: The plugin ABI this module's host speaks, e.g. "1.1".
abi_version: str = _bis.abi_version
#: The result format this module reads up to (and writes).
result_format: int = _bis.result_format

_TABLES = ("episodes", "aggregates", "intervals", "methods")


class Result:
    """One result file. Tables are NumPy structured arrays (one row per
    episode, configuration or method, the columns of ``bis export``); the
    rest of the file comes as plain dicts and lists with the .proto field
    names."""

    def __init__(self, path: str) -> None:
        self.path = str(path)
        self._file = _bis.Result(self.path)
        self._head: Dict[str, Any] = json.loads(self._file.json())
        self._tables: Dict[str, np.ndarray] = {}

    def columns(self, table: str = "episodes") -> Dict[str, np.ndarray]:
        """The table as a dict of columns, in column order:
        ``pandas.DataFrame(result.columns("episodes"))``. Numbers are
        float64 (absent: NaN), counts and seeds uint64, text str."""
        names, arrays = self._file.table(table)
        return dict(zip(names, arrays))

    def to_pandas(self, table: str = "episodes"):
        """The table as a pandas DataFrame, columns and dtypes as
        ``columns`` gives them (Debian's python3-pandas; pandas is imported
        only here, so the module works without it)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError(
                "Result.to_pandas needs pandas (Debian: python3-pandas); "
                "Result.columns gives the same table as NumPy arrays") from e
        return pandas.DataFrame(self.columns(table))

    def table(self, table: str) -> np.ndarray:
        """The table as a structured array (``episodes``, ``aggregates``,
        ``intervals`` with bootstrap intervals, ``methods`` with hybrid
        scores, P(best) and probabilities of improvement)."""
        if table not in self._tables:
            cols = self.columns(table)
            self._tables[table] = np.rec.fromarrays(
                list(cols.values()), names=list(cols.keys())).view(np.ndarray)
        return self._tables[table]

    @property
    def episodes(self) -> np.ndarray:
        """One row per episode: configuration id, robot, controller, label,
        parameters, scenario, replication, seed, status, reason, metrics."""
        return self.table("episodes")

    @property
    def aggregates(self) -> np.ndarray:
        """One row per configuration: means over its OK episodes."""
        return self.table("aggregates")

    @property
    def intervals(self) -> np.ndarray:
        """One row per configuration: efficiency, collisions and safety
        means over scenarios with their 95% bootstrap intervals."""
        return self.table("intervals")

    @property
    def methods(self) -> np.ndarray:
        """One row per (robot model, method): the hybrid score with its
        interval, P(null), P(best), held-out score, P(improvement)."""
        return self.table("methods")

    @property
    def schema_version(self) -> int:
        """The result format, after the upgrade on reading (the current)."""
        return int(self._head.get("schema_version", 0))

    @property
    def experiment(self) -> str:
        return self._head.get("experiment", "")

    @property
    def scenarios(self) -> List[str]:
        return list(self._head.get("scenarios", []))

    @property
    def replications(self) -> int:
        return int(self._head.get("replications", 1))

    @property
    def options(self) -> Dict[str, Any]:
        """The experiment's options (estimation, safety_score, ...)."""
        return self._head.get("options", {})

    @property
    def provenance(self) -> Dict[str, Any]:
        """Platform version, commit, build, compiler, plugins (name,
        version, kind, library, content hash), host, time, command, input
        fingerprint."""
        return self._head.get("provenance", {})

    @property
    def configurations(self) -> List[Dict[str, Any]]:
        """Every configuration: id, robot, controller, label, parameters."""
        return self._head.get("configurations", [])

    def __len__(self) -> int:
        return self._file.episode_count

    def episode(self, i: int) -> Dict[str, Any]:
        """Episode i as a dict (every field but the trace): status, reason,
        metrics, timing, seed, replication, per-entity results."""
        e = json.loads(self._file.json(i))
        # The protobuf JSON mapping writes 64-bit integers as strings.
        e["seed"] = int(e.get("seed", 0))
        return e

    def trace(self, i: int) -> Dict[str, Any]:
        """Episode i's trace: each per-frame field as an array with one row
        per frame (``robot_state``: frames x state_dim, ``phi``: frames), and
        frame_count, state_dim, control_dim, entity_count."""
        return self._file.trace(i)

    def __repr__(self) -> str:
        return (f"<bis.Result {self.path!r}: {len(self.configurations)} "
                f"configurations, {len(self.scenarios)} scenarios x "
                f"{self.replications}, {len(self)} episodes>")


class Episode:
    """One episode of a robot model on a scenario, stepped from Python with
    the Gymnasium conventions (Gymnasium itself is not needed):

        env = bis.Episode("ball3d", "scenarios/smoke/scenario_000.txtpb")
        obs, info = env.reset()
        while True:
            u = my_policy(obs)                  # obs["u0"] is the reference
            obs, reward, terminated, truncated, info = env.step(u)
            if terminated or truncated:
                break
        info["metrics"]                         # what bis run would report

    The observation is what a controller receives (a dict): ``x``, ``u0``,
    ``f``, ``g`` (n_x x n_u), ``u_min``, ``u_max``, ``dt``, ``metric`` (the
    model's control metric or None), ``frame`` and ``pairs``, one dict per
    human or obstacle, nearest first, with ``distance``, ``distance_rate``,
    the closest points with their velocities (and the obstacle point's
    acceleration), ``body`` and the 6 x n_x ``jacobian`` of [c_r; c_r_dot].
    ``info`` holds the frame, the seed and the metrics so far.

    The reward of a step is the goals reached minus ``collision_penalty``
    per frame in collision scored in it (a frame's contact is scored at the
    next frame, as the benchmark does), so an episode's return is
    ``efficiency - collision_penalty * collision_frames``. ``terminated`` is
    True after the scenario's last frame; ``truncated`` is always False.

    ``reset()`` without a seed uses the seed ``bis run`` gives this
    scenario (and ``replication``), so that the same controls give the same
    metrics as ``bis run``; ``reset(seed=k)`` draws the noise from seed k.
    Bad arguments raise bis.Error with the line ``bis run`` prints.
    """

    def __init__(self, robot: str, scenario: str, *,
                 robot_params: Optional[Dict[str, Any]] = None,
                 estimation: str = "kalman", safety_score: str = "bis",
                 human: str = "passive", scenario_index: int = 0,
                 replication: int = 0, collision_penalty: float = 1.0,
                 trace: bool = False) -> None:
        params = {k: str(v).lower() if isinstance(v, bool) else str(v)
                  for k, v in (robot_params or {}).items()}
        self._episode = _bis.Episode(
            robot, str(scenario), params, estimation, safety_score, human,
            scenario_index, replication, float(collision_penalty), trace)

    @property
    def frame_count(self) -> int:
        """Frames in the scenario (steps until terminated)."""
        return self._episode.frame_count

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None):
        """Starts the episode again: (observation, info)."""
        del options  # Gymnasium's signature; nothing to choose here
        return self._episode.reset(seed)

    def step(self, u):
        """Applies u (n_u values) for one frame: (observation, reward,
        terminated, truncated, info); the observation is None once
        terminated."""
        return self._episode.step(np.asarray(u, dtype=float))


def load(path: str) -> Result:
    """Reads a result file (binary or text, any format bis reads). Raises
    bis.Error with the one line ``bis`` would print for a bad file."""
    return Result(path)
