import json

import numpy as np
import pytest

import gleanmer_vp
from conftest import cli


def ref_map(ref, *options):
    p = cli([ref, "--scenario", "room", "--frames", "2", "--json", "--no-accuracy",
             "--queries", "0", *options])
    return json.loads(p.stdout)["map"]


@pytest.fixture(scope="module")
def room2():
    return gleanmer_vp.golden("room", frames=2)


def test_golden_arrays_have_one_row_per_gaussian(room2):
    n = len(room2)
    assert n > 0
    assert room2.means.shape == (n, 3) and room2.means.dtype == np.float32
    assert room2.covariances.shape == (n, 3, 3)
    assert room2.boxes.shape == (n, 2, 3)
    assert room2.weights.shape == room2.counts.shape == room2.free.shape == (n,)
    assert np.all(room2.boxes[:, 0, :] <= room2.means) and np.all(room2.means <= room2.boxes[:, 1, :])
    # Covariances are symmetric positive definite.
    assert np.allclose(room2.covariances, np.transpose(room2.covariances, (0, 2, 1)))
    assert np.all(np.linalg.eigvalsh(room2.covariances) > 0)
    assert np.all(room2.counts[room2.free] == 0) and np.all(room2.counts[room2.occupied] > 0)
    assert room2.frames == 2 and room2.fps > 0


def test_golden_has_gleanmer_refs_gaussians(room2, ref):
    m = ref_map(ref)
    assert room2.occupied_count == m["occupied_gaussians"] == int(room2.occupied.sum())
    assert room2.free_count == m["free_gaussians"] == int(room2.free.sum())
    assert room2.size["rtree_entries"] == m["rtree_entries"]


def test_golden_chip_options_match_gleanmer_ref(ref):
    g = gleanmer_vp.golden("room", frames=2, chip=True)
    m = ref_map(ref, "--free-bases", "occupied-gaussians", "--free-bases-rays", "7",
                "--slope", "approximate", "--number-format", "float19")
    assert g.params["number_format"] == "float19"
    assert (g.occupied_count, g.free_count) == (m["occupied_gaussians"], m["free_gaussians"])


def test_query_gives_probabilities(room2):
    occupied_means = room2.means[room2.occupied]
    p = room2.query(occupied_means)
    assert p.shape == (len(occupied_means),) and p.dtype == np.float32
    assert np.all((p >= 0) & (p <= 1))
    assert np.median(p) > 0.5  # at an obstacle's Gaussian, occupancy is likely
    # Far from every Gaussian only the unexplored prior answers: 0.5.
    assert room2.query([1e5, 1e5, 1e5]) == pytest.approx(0.5)
    occ, var = room2.query(occupied_means[:3], variance=True)
    assert occ.shape == var.shape == (3,)


def test_query_refuses_bad_points(room2):
    with pytest.raises(gleanmer_vp.InputError, match="not finite"):
        room2.query([[0.0, np.nan, 0.0]])
    with pytest.raises(gleanmer_vp.InputError, match=r"shape \(M, 3\)"):
        room2.query([[0.0, 1.0]])


def test_cross_section_is_the_query_on_a_grid(room2):
    occupied = room2.means[room2.occupied]
    z = float(occupied[0, 2])
    grid, (x0, x1, y0, y1) = room2.cross_section(z, resolution=0.1)
    ny, nx = grid.shape
    assert nx == round((x1 - x0) / 0.1) and ny == round((y1 - y0) / 0.1)
    # Cell (i, j) is the query at its centre; row 0 is y0.
    i, j = ny // 3, nx // 2
    at = room2.query([[x0 + (j + 0.5) * 0.1, y0 + (i + 0.5) * 0.1, z]])
    assert grid[i, j] == pytest.approx(float(at[0]))
    assert grid.min() >= 0.0 and grid.max() <= 1.0
    # The plane through an occupied Gaussian's mean sees occupied space somewhere.
    assert grid.max() > 0.5


def test_cross_section_refuses_bad_input(room2):
    with pytest.raises(gleanmer_vp.InputError, match="resolution"):
        room2.cross_section(1.0, resolution=0)
    with pytest.raises(gleanmer_vp.InputError, match="max_cells"):
        room2.cross_section(1.0, resolution=1e-4)
    with pytest.raises(gleanmer_vp.InputError, match="bounds"):
        room2.cross_section(1.0, bounds=(1, 0, 0, 1))
