"""gleanmer-vp runs and sweeps as child processes.

SystemC elaborates a design once per process, so the VP cannot run twice in this one: every
run is its own gleanmer-vp process writing into an --out folder, whose summary.json and
report.json are read back (docs/python.md, and the decision record on the Python package).
"""

import json
import math
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field

import numpy as np

from .errors import ConfigError, InputError, RunError
from .golden import check_frames, check_scenario

_EXIT_BAD_INPUT = 120  # gleanmer-vp: bad input, one line on stderr


def vp_path():
    """The gleanmer-vp program: $GLEANMER_VP, else the one this package was built or installed with."""
    env = os.environ.get("GLEANMER_VP")
    if env:
        return env
    from . import locations
    if locations.VP_RELATIVE:
        return os.path.normpath(os.path.join(os.path.dirname(__file__), locations.VP_RELATIVE))
    return locations.VP_PATH


def _value_text(key, value):
    """A --set value as gleanmer-vp reads it."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            raise InputError(f"set: {key} = {value}: not a finite number")
        return repr(float(value))
    if isinstance(value, str):
        return value
    raise InputError(f"set: {key} = {value!r}: expected a number, bool or string, "
                     f"not {type(value).__name__}")


def _set_args(settings):
    """--set key=value for each item of the dict `settings` (None: none)."""
    if settings is None:
        return []
    if not isinstance(settings, dict):
        raise InputError(f"set must be a dict of configuration keys to values, "
                         f"not {type(settings).__name__}")
    args = []
    for k, v in settings.items():
        if not isinstance(k, str) or not k:
            raise InputError(f"set: keys are configuration keys (strings), not {k!r}")
        args += ["--set", f"{k}={_value_text(k, v)}"]
    return args


def _config_args(config):
    if config is None:
        return []
    files = [config] if isinstance(config, (str, os.PathLike)) else list(config)
    args = []
    for f in files:
        if not os.path.isfile(f):
            raise InputError(f"config: {os.fspath(f)}: no such file")
        args += ["--config", os.path.abspath(f)]
    return args


def _last_line(text):
    """The last error line of gleanmer-vp's stderr: its own lines start at column 0, the run's
    summary lines after them are indented."""
    lines = [line for line in text.splitlines() if line.strip()]
    own = [line for line in lines if not line[0].isspace()]
    return (own or lines or [""])[-1]


def _environment():
    env = dict(os.environ)
    env.setdefault("SC_COPYRIGHT_MESSAGE", "DISABLE")
    return env


def _call(argv, timeout):
    vp = argv[0]
    if not (os.path.isfile(vp) and os.access(vp, os.X_OK)):
        raise RunError(f"gleanmer-vp not found at {vp} (set GLEANMER_VP to its path)", 127, argv)
    return subprocess.run(argv, capture_output=True, text=True, env=_environment(),
                          timeout=timeout, check=False)


def _effective_config(config_args, set_args):
    argv = [vp_path(), *config_args, *set_args, "--print-config-json"]
    p = _call(argv, timeout=60)
    if p.returncode == _EXIT_BAD_INPUT:
        raise ConfigError(_last_line(p.stderr), p.returncode, argv)
    if p.returncode != 0:
        raise RunError(_last_line(p.stderr), p.returncode, argv, p.stderr)
    return json.loads(p.stdout)


def check_config(set=None, config=None):  # noqa: A002 - the CLI's option name
    """The effective configuration gleanmer-vp would run with these settings, as a dict.

    Raises ConfigError with gleanmer-vp's own line for an unknown key (with its "did you
    mean"), a wrong type or an out-of-range value. (Cross-field checks, such as a cache size
    that is no whole number of lines x ways, are made by run() and sweep().)
    """
    return _effective_config(_config_args(config), _set_args(set))


@dataclass
class RunResult:
    """One gleanmer-vp run: summary.json and report.json as dicts, per-frame figures as arrays.

    frame_cycles: accelerator cycles of each frame (report.json frames.cycles), frame_seconds the
    same in simulated seconds at the construction clock; frames: summary.json's per-frame
    fields (cycles, start_cycle, end_cycle, stall_in_cycles, ...) as one array each.
    """

    summary: dict
    report: dict
    frame_cycles: np.ndarray
    frame_seconds: np.ndarray
    frames: dict = field(default_factory=dict)
    out: str = None  # the --out folder (None when the run wrote into a temporary one)
    command: list = field(default_factory=list)
    stderr: str = ""

    @property
    def fps(self):
        return self.report["throughput"]["fps"]

    @property
    def cps(self):
        return self.report["throughput"]["cps"]


def _read_result(out, argv, stderr, keep):
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    with open(os.path.join(out, "report.json"), encoding="utf-8") as f:
        report = json.load(f)
    frame_cycles = np.asarray(report.get("frames", {}).get("cycles", []), dtype=np.int64)
    clock = report.get("frames", {}).get("clock_hz") or math.nan
    per_frame = summary.get("frames", {}).get("per_frame", [])
    frames = {}
    if per_frame:
        for k in per_frame[0]:
            frames[k] = np.asarray([f[k] for f in per_frame])
    return RunResult(summary=summary, report=report, frame_cycles=frame_cycles,
                     frame_seconds=frame_cycles / clock, frames=frames,
                     out=out if keep else None, command=argv, stderr=stderr)


def run(scenario="room", frames=60, set=None, out=None, config=None, dmi=True,  # noqa: A002
        args=(), timeout=None):
    """Runs `frames` frames of `scenario` on the VP (`gleanmer-vp run`) and returns a RunResult.

    set: {key: value} configuration overrides (--set); config: a JSON configuration file or a
    list of them (--config); out: keep the run's folder there (default: a temporary folder,
    removed); dmi=False: --no-dmi; args: more gleanmer-vp run arguments; frames=None: all.
    A refused configuration raises ConfigError, a failed run RunError.
    """
    scenario = check_scenario(scenario)
    frames = check_frames(frames)
    sets = _set_args(set)
    configs = _config_args(config)
    if isinstance(args, str):
        raise InputError("args must be a list of arguments, not a string")
    with tempfile.TemporaryDirectory(prefix="gleanmer_vp-run-") as tmp:
        folder = os.path.abspath(os.fspath(out)) if out is not None else os.path.join(tmp, "run")
        argv = [vp_path(), "run", "--scenario", scenario, "--out", folder]
        if frames is not None:
            argv += ["--frames", str(frames)]
        argv += [*configs, *sets, *([] if dmi else ["--no-dmi"]), *[str(a) for a in args]]
        p = _call(argv, timeout)
        if p.returncode == _EXIT_BAD_INPUT:
            raise ConfigError(_last_line(p.stderr), p.returncode, argv)
        if p.returncode != 0:
            raise RunError(_last_line(p.stderr), p.returncode, argv, p.stderr)
        return _read_result(folder, argv, p.stderr, keep=out is not None)


def _point_value(text, grid_values):
    """A point's setting (gleanmer-vp's text) as the grid's value, else as a number if it is one."""
    for v in grid_values or ():
        if _value_text("", v) == text:
            return v
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def _axis(option, key, values):
    """--set/--zip key=v1,v2,... of one axis, and its values as a list."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        values = [values]
    values = list(values)
    if not values:
        raise InputError(f"grid: {key}: no values")
    texts = [_value_text(key, v) for v in values]
    if any("," in t for t in texts):
        raise InputError(f"grid: {key}: a value may not contain a comma")
    return [option, f"{key}={','.join(texts)}"], values


def sweep(grid=None, scenario=None, frames=None, jobs=2, file=None, config=None, metrics=None,
          out=None, baseline=None, check=True, timeout=None, zip=None):  # noqa: A002
    """`gleanmer-vp sweep` over `grid` ({key: [values]}; the first key varies slowest), `jobs`
    points at a time, on `scenario` (default: the sweep file's, else room). Returns one row
    (dict) per point in grid order: its settings (under "settings" and as top-level keys),
    "point", "ok", "exit_code", "error", "baseline" (the comparison's baseline point), the
    comparison's metric values (the CLI's numbers: fps, cps, energy_per_query_nj, ...),
    "report" and "summary" (dicts). file: a sweep file (power/sweeps/*.json) whose axes the grid
    extends or replaces. zip: {key: [values]} whose keys move together, value k with value
    k, as one axis (--zip: e.g. a cache size with its ways). check=True raises RunError (with
    .rows) when a point failed.
    """
    if grid is None:
        grid = {}
    if not isinstance(grid, dict):
        raise InputError(f"grid must be a dict of configuration keys to lists of values, "
                         f"not {type(grid).__name__}")
    if zip is not None and not isinstance(zip, dict):
        raise InputError(f"zip must be a dict of configuration keys to lists of values, "
                         f"not {type(zip).__name__}")
    zip = zip or {}
    if not grid and not zip and file is None:
        raise InputError("sweep: give a grid ({key: [values]}) or a sweep file")
    if scenario is not None or file is None:
        scenario = check_scenario("room" if scenario is None else scenario)
    frames = check_frames(frames)
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise InputError(f"jobs must be a whole number >= 1, not {jobs!r}")
    axes = []
    every_value = {}
    for option, axes_dict in (("--set", grid), ("--zip", zip)):
        for k, values in axes_dict.items():
            args, every_value[k] = _axis(option, k, values)
            axes += args
    if len({len(every_value[k]) for k in zip}) > 1:
        raise InputError("zip: every key needs the same number of values")
    configs = _config_args(config)
    # Every key and value first, in one gleanmer-vp call (each --set is checked as it is read):
    # the first refused one raises with the line `gleanmer-vp run` prints; the sweep's own check
    # then adds the cross-field checks of every point.
    _effective_config(configs, [a for k, vs in every_value.items() for v in vs
                                for a in ("--set", f"{k}={_value_text(k, v)}")])
    if file is not None and not os.path.isfile(file):
        raise InputError(f"file: {os.fspath(file)}: no such file")
    with tempfile.TemporaryDirectory(prefix="gleanmer_vp-sweep-") as tmp:
        folder = os.path.abspath(os.fspath(out)) if out is not None else os.path.join(tmp, "sweep")
        argv = [vp_path(), "sweep", "--out", folder, "--jobs", str(jobs), "--quiet"]
        if scenario is not None:
            argv += ["--scenario", scenario]
        if file is not None:
            argv += ["--file", os.path.abspath(file)]
        if frames is not None:
            argv += ["--frames", str(frames)]
        for m in metrics or ():
            argv += ["--metric", m]
        if baseline is not None:
            argv += ["--baseline", str(baseline)]
        argv += [*configs, *axes]
        p = _call(argv, timeout)
        if p.returncode == _EXIT_BAD_INPUT:
            raise ConfigError(p.stderr.strip() or _last_line(p.stdout), p.returncode, argv)
        if p.returncode not in (0, 1):
            raise RunError(_last_line(p.stderr), p.returncode, argv, p.stderr)
        rows = _sweep_rows(folder, every_value, keep=out is not None)
    failed = [r for r in rows if not r["ok"]]
    if check and failed:
        first = failed[0]
        raise RunError(f"{len(failed)} of {len(rows)} sweep points failed; {first['point']}: "
                       f"{first['error']}", first["exit_code"], argv, p.stderr, rows)
    return rows


def _load(path):
    if not os.path.isfile(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _sweep_rows(folder, grid, keep):
    result = _load(os.path.join(folder, "sweep.json"))
    comparison = _load(os.path.join(folder, "comparison.json"))
    values = {m["key"]: m["values"] for m in comparison["metrics"]}
    rows = []
    for i, point in enumerate(result["points"]):
        settings = {k: _point_value(t, grid.get(k)) for k, t in point["settings"].items()}
        row = {"point": point["name"], "settings": settings, **settings,
               "ok": point["ok"], "exit_code": point["exit_code"], "error": point["error"],
               "baseline": i == comparison["baseline"]}
        for key, vs in values.items():
            row[key] = vs[i]
        row["report"] = _load(os.path.join(point["dir"], "report.json"))
        row["summary"] = _load(os.path.join(point["dir"], "summary.json"))
        row["dir"] = point["dir"] if keep else None
        rows.append(row)
    return rows
