import json
import os
import subprocess
import sys

from conftest import cli, load


def test_cache_and_batch_example_prints_the_cli_sweeps_numbers(source_dir, vp, tmp_path):
    example = os.path.join(source_dir, "python", "examples", "cache_and_batch.py")
    p = subprocess.run([sys.executable, example, "--frames", "1", "--json", str(tmp_path / "rows.json"),
                        "--plot", str(tmp_path / "plot.png")],
                       capture_output=True, text=True, check=False)
    assert p.returncode == 0, p.stderr
    assert "## batch" in p.stdout and "## cache" in p.stdout
    rows = json.loads((tmp_path / "rows.json").read_text())
    for name in ("batch", "cache"):
        cli([vp, "sweep", "--file", os.path.join(source_dir, "power", "sweeps", f"{name}.json"),
             "--frames", "1", "--quiet", "--out", str(tmp_path / name)])
        comparison = load(tmp_path / name / "comparison.json")
        for m in comparison["metrics"]:
            assert [r[m["key"]] for r in rows[name]] == m["values"], (name, m["key"])
