import gleanmer_vp
from conftest import cli, load


def test_sweep_rows_equal_the_cli_sweep(vp, tmp_path):
    grid = {"accel.regression.batch": [16, 1]}
    rows = gleanmer_vp.sweep(grid, scenario="room", frames=2, jobs=2)
    cli([vp, "sweep", "--scenario", "room", "--frames", "2", "--jobs", "2", "--quiet",
         "--out", str(tmp_path / "cli"), "--set", "accel.regression.batch=16,1"])
    comparison = load(tmp_path / "cli" / "comparison.json")
    assert [r["accel.regression.batch"] for r in rows] == [16, 1]  # grid order
    assert all(r["ok"] for r in rows)
    for m in comparison["metrics"]:
        assert [r[m["key"]] for r in rows] == m["values"], m["key"]
    assert rows[1]["report"]["config"]["accel"]["regression"]["batch"] == 1
    assert rows[0]["cps"] > rows[1]["cps"]  # batches of 16 share their R-tree searches


def test_sweep_over_two_axes_varies_the_first_slowest():
    rows = gleanmer_vp.sweep({"accel.regression.batch": [1, 16], "cpu.dmi": [True, False]},
                             frames=1, jobs=2, metrics=["cps"])
    assert [(r["accel.regression.batch"], r["cpu.dmi"]) for r in rows] == [
        (1, True), (1, False), (16, True), (16, False)]
    assert rows[0]["cps"] == rows[1]["cps"]  # DMI changes host speed, not the model


def test_sweep_bad_value_raises_the_clis_line():
    try:
        gleanmer_vp.sweep({"accel.regression.batch": [1, "many"]}, frames=1)
    except gleanmer_vp.ConfigError as e:
        assert str(e).startswith("gleanmer-vp: --set: key 'accel.regression.batch' = many")
    else:
        raise AssertionError("a bad value was swept")


def test_zip_moves_its_keys_together():
    rows = gleanmer_vp.sweep({"accel.regression.batch": [16]}, frames=1, metrics=["cps"],
                             zip={"accel.cache.size_kb": [0, 8], "accel.cache.ways": [11, 2]})
    assert [(r["accel.cache.size_kb"], r["accel.cache.ways"]) for r in rows] == [(0, 11), (8, 2)]
    assert rows[1]["report"]["config"]["accel"]["cache"]["ways"] == 2
