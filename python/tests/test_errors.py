import pytest

import gleanmer_vp
from conftest import cli


def test_bad_key_raises_the_clis_message(vp, tmp_path):
    p = cli([vp, "run", "--scenario", "room", "--frames", "1", "--out", str(tmp_path / "cli"),
             "--set", "accel.cache.size_kbb=44"], check=False)
    assert p.returncode == 120
    line = p.stderr.strip().splitlines()[-1]
    assert "did you mean 'accel.cache.size_kb'" in line
    with pytest.raises(gleanmer_vp.ConfigError) as e:
        gleanmer_vp.run("room", frames=1, set={"accel.cache.size_kbb": 44})
    assert str(e.value) == line and e.value.exit_code == 120
    with pytest.raises(gleanmer_vp.ConfigError) as e:
        gleanmer_vp.check_config({"accel.cache.size_kbb": 44})
    assert str(e.value) == line


def test_cross_field_problem_is_a_config_error():
    with pytest.raises(gleanmer_vp.ConfigError, match="not a multiple of line size x ways"):
        gleanmer_vp.run("room", frames=1, set={"accel.cache.size_kb": 16})


def test_failed_run_raises_run_error_with_exit_code():
    with pytest.raises(gleanmer_vp.RunError) as e:
        gleanmer_vp.run("room", frames=1, args=["--max-cycles", "1000"])
    assert e.value.exit_code == 121
    assert e.value.message == "gleanmer-vp: max-cycles, the firmware did not exit (process exit 121)"
    assert "diagnosis:" in e.value.stderr


@pytest.mark.parametrize("call", [
    lambda: gleanmer_vp.run("nowhere", frames=1),
    lambda: gleanmer_vp.run("room", frames=0),
    lambda: gleanmer_vp.run("room", frames=-3),
    lambda: gleanmer_vp.run("room", frames=1.5),
    lambda: gleanmer_vp.run("room", frames=10**12),
    lambda: gleanmer_vp.run(42, frames=1),
    lambda: gleanmer_vp.run("room", frames=1, set=["accel.cache.size_kb", 44]),
    lambda: gleanmer_vp.run("room", frames=1, set={"accel.cache.size_kb": [44]}),
    lambda: gleanmer_vp.sweep({"accel.regression.batch": []}, frames=1),
    lambda: gleanmer_vp.sweep([1, 2], frames=1),
    lambda: gleanmer_vp.sweep(zip={"accel.cache.size_kb": [0, 8], "accel.cache.ways": [11]}),
    lambda: gleanmer_vp.golden("nowhere", frames=1),
    lambda: gleanmer_vp.golden("room", frames=0),
    lambda: gleanmer_vp.golden("room", frames=1, slope="sideways"),
    lambda: gleanmer_vp.golden("room", frames=1, colour="blue"),
    lambda: gleanmer_vp.golden("room", frames=1, free_bases_rays=5),
    lambda: gleanmer_vp.golden(frames=1, tum="/nowhere/tum"),
])
def test_bad_input_raises_input_error(call):
    with pytest.raises(gleanmer_vp.InputError):
        call()


def test_unknown_scenario_message_names_the_built_ins():
    with pytest.raises(gleanmer_vp.InputError, match=r"neither a built-in \(room, city, forest\)"):
        gleanmer_vp.golden("nowhere")


def test_map_that_outgrows_its_capacity():
    with pytest.raises(gleanmer_vp.MapFullError):
        gleanmer_vp.golden("room", frames=2, capacity_kb=1)
