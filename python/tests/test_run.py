import os

import numpy as np

import gleanmer_vp
from conftest import cli, load, without_host_timing


def test_run_equals_the_cli_run(vp, tmp_path):
    settings = {"accel.regression.batch": 4}
    r = gleanmer_vp.run("room", frames=2, set=settings, out=tmp_path / "py")
    cli([vp, "run", "--scenario", "room", "--frames", "2", "--out", str(tmp_path / "cli"),
         "--set", "accel.regression.batch=4"])
    summary = load(tmp_path / "cli" / "summary.json")
    report = load(tmp_path / "cli" / "report.json")
    assert r.summary["frames"]["done"] == 2
    assert r.summary["time"]["soc_cycles"] == summary["time"]["soc_cycles"]
    assert without_host_timing(r.summary) == without_host_timing(summary)
    assert r.report["throughput"] == report["throughput"]
    assert r.report["config"]["accel"]["regression"]["batch"] == 4
    assert r.out == str(tmp_path / "py")


def test_run_gives_per_frame_arrays(tmp_path):
    r = gleanmer_vp.run("room", frames=2)
    assert r.out is None
    assert isinstance(r.frame_cycles, np.ndarray) and r.frame_cycles.shape == (2,)
    assert r.frame_cycles.tolist() == r.report["frames"]["cycles"]
    assert np.allclose(r.frame_seconds, r.frame_cycles / r.report["frames"]["clock_hz"])
    assert r.frames["cycles"].tolist() == [f["cycles"] for f in r.summary["frames"]["per_frame"]]
    assert r.fps == r.report["throughput"]["fps"] > 0


def test_no_dmi_gives_the_same_cycles():
    a = gleanmer_vp.run("room", frames=1)
    b = gleanmer_vp.run("room", frames=1, dmi=False)
    assert b.report["config"]["cpu"]["dmi"] is False
    assert a.summary["time"]["soc_cycles"] == b.summary["time"]["soc_cycles"]


def test_check_config_returns_the_effective_configuration():
    c = gleanmer_vp.check_config({"accel.regression.batch": 8, "cpu.dmi": False})
    assert c["accel"]["regression"]["batch"] == 8
    assert c["cpu"]["dmi"] is False
    assert os.path.basename(gleanmer_vp.vp_path()) == "gleanmer-vp"
