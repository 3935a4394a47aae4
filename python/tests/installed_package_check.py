"""Run with the installed package on PYTHONPATH: python3 installed_package_check.py PREFIX."""

import os
import sys

import gleanmer_vp

prefix = os.path.realpath(sys.argv[1])
inside = lambda p: os.path.realpath(p).startswith(prefix + os.sep)  # noqa: E731
assert inside(gleanmer_vp.__file__), gleanmer_vp.__file__
assert inside(gleanmer_vp.vp_path()) and os.access(gleanmer_vp.vp_path(), os.X_OK), gleanmer_vp.vp_path()
g = gleanmer_vp.golden("room", frames=1)
assert len(g) > 0 and g.occupied_count > 0
r = gleanmer_vp.run("room", frames=1)
assert r.summary["frames"]["done"] == 1 and r.frame_cycles.shape == (1,)
assert inside(r.summary["firmware"]), r.summary["firmware"]
print(f"installed gleanmer_vp {gleanmer_vp.__version__}: {g}; VP {r.fps:.1f} fps")
