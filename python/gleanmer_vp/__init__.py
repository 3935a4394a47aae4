"""gleanmer_vp: the Gleanmer virtual prototype from Python (docs/python.md).

- ``run(scenario, frames, set=...)``: one gleanmer-vp run as a child process; its summary.json and
  report.json as dicts, per-frame figures as numpy arrays.
- ``sweep(grid, scenario, frames, jobs)``: ``gleanmer-vp sweep`` over the grid; one row per point.
- ``golden(scenario, frames, **options)``: the golden GMMap model in this process; the map as
  numpy arrays and ``query(points)``.
- ``check_config(set)``: the configuration gleanmer-vp would run, or ConfigError.
"""

from .errors import ConfigError, GleanmerError, InputError, MapFullError, RunError
from .golden import GoldenMap, builtin_scenarios, golden
from .runs import RunResult, check_config, run, sweep, vp_path

__version__ = "0.1.0"

__all__ = [
    "ConfigError",
    "GleanmerError",
    "GoldenMap",
    "InputError",
    "MapFullError",
    "RunError",
    "RunResult",
    "builtin_scenarios",
    "check_config",
    "golden",
    "run",
    "sweep",
    "vp_path",
]
