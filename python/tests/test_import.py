import os

import gleanmer_vp


def test_package_exports_its_interface():
    for name in ("run", "sweep", "golden", "check_config", "ConfigError", "RunError",
                 "InputError", "RunResult", "GoldenMap"):
        assert hasattr(gleanmer_vp, name), name


def test_vp_path_is_the_built_program():
    p = gleanmer_vp.vp_path()
    assert os.path.basename(p) == "gleanmer-vp"
    assert os.access(p, os.X_OK)


def test_gleanmer_vp_environment_variable_overrides_the_path(monkeypatch):
    monkeypatch.setenv("GLEANMER_VP", "/nowhere/gleanmer-vp")
    assert gleanmer_vp.vp_path() == "/nowhere/gleanmer-vp"
    try:
        gleanmer_vp.run("room", frames=1)
    except gleanmer_vp.RunError as e:
        assert "/nowhere/gleanmer-vp" in e.message
    else:
        raise AssertionError("a missing program ran")


def test_builtin_scenarios():
    assert gleanmer_vp.builtin_scenarios() == ["room", "city", "forest"]
