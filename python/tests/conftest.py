"""Shared fixtures: the source tree, the build's programs, and the CLI run the package's results
are compared with."""

import json
import os
import subprocess

import pytest

import gleanmer_vp


def _dir(var, fallback):
    return os.environ.get(var) or fallback


SOURCE_DIR = _dir("GLEANMER_VP_SOURCE_DIR",
                  os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def vp():
    return gleanmer_vp.vp_path()


@pytest.fixture(scope="session")
def ref(vp):
    return os.path.join(os.path.dirname(vp), "gleanmer-ref")


def cli(argv, check=True):
    """Runs a program as the user would; returns the completed process."""
    env = dict(os.environ, SC_COPYRIGHT_MESSAGE="DISABLE")
    p = subprocess.run(argv, capture_output=True, text=True, env=env, check=False)
    if check and p.returncode != 0:
        raise AssertionError(f"{argv} exited {p.returncode}: {p.stderr}")
    return p


def load(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def without_host_timing(x):
    """A summary or report without the fields that measure this host (they differ run to run)."""
    if isinstance(x, dict):
        return {k: without_host_timing(v) for k, v in x.items()
                if k not in ("host", "host_s", "host_ms_per_frame", "wall_seconds",
                             "simulated_cycles_per_second")}
    if isinstance(x, list):
        return [without_host_timing(v) for v in x]
    return x
