"""The Python API: arrays in and out, options, errors, docstrings, the GIL."""
import threading
import time

import numpy as np
import pytest

import mrfmesh


@pytest.fixture(scope="module")
def cube():
    V, F = mrfmesh.generate("cube", n=6)
    return V, F, mrfmesh.noise(V, F, 0.3, seed=1)


def test_arrays_in_and_out(cube):
    V, F, W = cube
    assert V.dtype == np.float64 and V.shape == (6 * 36 + 2, 3) and V.flags.c_contiguous
    assert F.dtype == np.int32 and F.shape == (12 * 36, 3)
    S = mrfmesh.smooth(W, F)
    assert S.dtype == np.float64 and S.shape == V.shape
    # Fortran order, int64 faces and lists are accepted and give the same result.
    assert np.array_equal(mrfmesh.smooth(np.asfortranarray(W), F.astype(np.int64)), S)
    assert np.array_equal(mrfmesh.smooth(W.tolist(), F.tolist()), S)
    assert mrfmesh.compare(V, F, S)["rms"] < mrfmesh.compare(V, F, W)["rms"]


def test_smooth_returns_labels_and_trace(cube):
    V, F, W = cube
    S, edges, labels, trace = mrfmesh.smooth(W, F, return_labels=True, return_trace=True)
    assert np.array_equal(edges, mrfmesh.unique_edges(F))
    assert labels.shape == (len(edges),) and 0 <= labels.min() and labels.max() <= 1
    # Most of the cube's 12 n ridge edges are found (the generator's truth; at sigma 0.3 on
    # this small cube a few ridge lines move to a neighbouring edge).
    _, _, te, tl = mrfmesh.generate("cube", n=6, return_labels=True)
    assert np.array_equal(te, edges)
    found, truth = labels < 0.5, tl < 0.5
    assert (found & truth).sum() >= 0.75 * truth.sum() and found.sum() <= 1.25 * truth.sum()
    assert list(trace) == ["round", "phi0", "normal_energy", "ridge_edges", "mean_displacement", "normal_move",
                           "ridge_vertices", "curve_vertices"]
    S, trace = mrfmesh.smooth(W, F, method="metropolis", iterations=5, return_trace=True)
    assert list(trace) == ["sweep", "temperature", "likelihood", "smoothness", "total", "accepted",
                           "accepted_fraction"]
    assert len(trace["sweep"]) <= 6
    S, e, l, trace = mrfmesh.smooth(W, F, method="metropolis", edges="linear", iterations=5, return_labels=True,
                                    return_trace=True)
    assert "updated_vertices" in trace and "changed_edges" in trace and len(l) == len(e)


def test_same_seed_same_result_and_threads(cube):
    V, F, W = cube
    a = mrfmesh.smooth(W, F, method="metropolis", seed=9, iterations=10, threads=1)
    b = mrfmesh.smooth(W, F, method="metropolis", seed=9, iterations=10, threads=2)
    c = mrfmesh.smooth(W, F, method="metropolis", seed=10, iterations=10)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_pin(cube):
    V, F, W = cube
    S = mrfmesh.smooth(W, F, pin=[0, 5])
    assert np.array_equal(S[[0, 5]], W[[0, 5]])
    with pytest.raises(mrfmesh.UsageError, match="vertex 100000"):
        mrfmesh.smooth(W, F, pin=[100000])


def test_presets():
    p = mrfmesh.presets()
    assert sorted(p) == [f"thesis-11.{i}" for i in range(5, 10)]
    assert p["thesis-11.6"]["edge_phi0"] == 80 and p["thesis-11.9"]["edges"] == "none"


def test_ridges(cube):
    V, F, W = cube
    edges, labels = mrfmesh.ridges(V, F, method="threshold")
    assert int((labels < 0.5).sum()) == 12 * 6
    edges, labels, trace = mrfmesh.ridges(W, F, method="linear", return_trace=True)
    assert "detected" in trace and len(edges) == len(labels)
    # The default: the default denoiser's ridges, the normal field's rounds as its trace.
    edges, labels, trace = mrfmesh.ridges(W, F, return_trace=True)
    assert "normal_move" in trace and len(edges) == len(labels)
    assert abs(int((labels < 0.5).sum()) - 12 * 6) <= 4
    with pytest.raises(mrfmesh.UsageError, match="edge process"):
        mrfmesh.ridges(W, F, phi0=40)


def test_read_write_roundtrip(tmp_path, cube):
    V, F, W = cube
    for ext in ("ply", "obj", "off"):
        mrfmesh.write(tmp_path / f"m.{ext}", W, F)
        R, G, report = mrfmesh.read(tmp_path / f"m.{ext}", return_report=True)
        assert np.array_equal(R, W) and np.array_equal(G, F) and report["repairs"] == []
    mrfmesh.write(tmp_path / "a.ply", W, F, encoding="ascii")
    assert np.array_equal(mrfmesh.read(tmp_path / "a.ply")[0], W)
    mrfmesh.write_labels(tmp_path / "l.csv", [[0, 1], [1, 2]], [0.0, 1.0])
    e, l = mrfmesh.read_labels(tmp_path / "l.csv")
    assert e.tolist() == [[0, 1], [1, 2]] and l.tolist() == [0.0, 1.0]


@pytest.mark.parametrize("V, F, match", [
    (np.zeros((4, 2)), [[0, 1, 2]], "n x 3"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]], "vertex 3"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, -1]], "vertex -1"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0.0, 1.0, 2.0]], "integer"),
    ([[0, 0, 0], [np.nan, 0, 0], [0, 1, 0]], [[0, 1, 2]], "NaN"),
    ([["a", 0, 0]], [[0, 0, 0]], "numeric"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 1]], "repeated corner"),
])
def test_bad_mesh_raises_input_error(V, F, match):
    with pytest.raises(mrfmesh.InputError, match=match):
        mrfmesh.smooth(V, F)
    assert issubclass(mrfmesh.InputError, ValueError)


def test_bad_options_raise_usage_error(cube):
    V, F, W = cube
    cases = [dict(method="simulated"), dict(alpha=0.3), dict(method="metropolis", rounds=3),
             dict(method="metropolis", prior="cubic"), dict(method="metropolis", alpha=-1),
             dict(method="metropolis", alpha=float("nan")), dict(method="metropolis", beta=0.3),
             dict(preset="thesis-12"), dict(preset="thesis-11.5", method="normal-field"),
             dict(method="metropolis", k=1.5), dict(phi0=0), dict(method="metropolis", iterations=0)]
    for kwargs in cases:
        with pytest.raises(mrfmesh.UsageError):
            mrfmesh.smooth(W, F, **kwargs)
    with pytest.raises(mrfmesh.UsageError, match="edge process"):
        mrfmesh.smooth(W, F, method="metropolis", return_labels=True)
    with pytest.raises(TypeError, match="sigmaN"):
        mrfmesh.smooth(W, F, sigmaN=1)
    with pytest.raises(mrfmesh.UsageError):
        mrfmesh.noise(V, F, -1)
    with pytest.raises(mrfmesh.UsageError):
        mrfmesh.generate("torus")
    with pytest.raises(mrfmesh.UsageError):
        mrfmesh.ridges(V, F, method="nope")
    assert issubclass(mrfmesh.UsageError, ValueError)


def test_unwritable_file_raises_input_error(tmp_path, cube):
    V, F, _ = cube
    with pytest.raises(mrfmesh.InputError):
        mrfmesh.write(tmp_path / "no" / "dir" / "m.ply", V, F)
    (tmp_path / "bad.off").write_text("OFF\n3 1 0\n0 0 0\n1 0 0\n")
    with pytest.raises(mrfmesh.InputError, match="bad.off"):
        mrfmesh.read(tmp_path / "bad.off")


def test_docstrings():
    for name in ("smooth", "ridges", "noise", "compare", "generate", "read", "write", "presets", "unique_edges"):
        doc = getattr(mrfmesh, name).__doc__
        assert doc and len(doc) > 80, name
    assert "metropolis" in mrfmesh.smooth.__doc__ and "preset" in mrfmesh.smooth.__doc__
    assert mrfmesh.__doc__ and mrfmesh.InputError.__doc__


def test_gil_released_during_sweeps():
    V, F = mrfmesh.generate("cube", n=20)
    W = mrfmesh.noise(V, F, 0.3)
    ticks = 0
    done = threading.Event()

    def work():
        mrfmesh.smooth(W, F, method="metropolis", iterations=60, early_stop=False, threads=1)
        done.set()

    t = threading.Thread(target=work)
    start = time.perf_counter()
    t.start()
    while not done.is_set():
        ticks += 1
        time.sleep(0.001)
    t.join()
    elapsed = time.perf_counter() - start
    # A held GIL would starve this loop; released, it ticks all along (>= a quarter of the ms).
    assert elapsed > 0.05, "the run was too short to tell"
    assert ticks > elapsed * 1000 / 4


def test_estimate_noise_measures_the_noise():
    # The default's noise measure (noise_estimate.h): close to the noise on a noisy sphere,
    # 0 on the clean cube (flat sides), 0 on a mesh too small to tell.
    V, F = mrfmesh.generate("cube", n=10)
    assert mrfmesh.estimate_noise(V, F) == 0.0
    W = mrfmesh.noise(V, F, 0.2, seed=4)
    assert abs(mrfmesh.estimate_noise(W, F) - 0.2) < 0.05
    small, sF = mrfmesh.generate("cube", n=2)
    assert mrfmesh.estimate_noise(mrfmesh.noise(small, sF, 0.2, seed=1), sF) == 0.0


def test_low_pass_has_no_labels(cube):
    V, F, W = cube
    with pytest.raises(mrfmesh.UsageError):
        mrfmesh.smooth(W, F, method="low-pass", return_labels=True)
    with pytest.raises(mrfmesh.UsageError):
        mrfmesh.smooth(W, F, method="low-pass", rounds=3)


def test_attributes_round_trip_and_follow_smooth(tmp_path, cube):
    V, F, W = cube
    n, m = len(W), len(F)
    attributes = {"vertex": {"red": (np.arange(n) % 256).astype(np.uint8),
                             "quality": np.linspace(0, 1, n, dtype=np.float32),
                             "nx": np.zeros(n, np.float32), "ny": np.zeros(n, np.float32), "nz": np.ones(n, np.float32)},
                  "face": {"label": (np.arange(m) % 7).astype(np.int32),
                           "texcoord": (np.arange(6 * m, dtype=np.float32) / 7, np.arange(0, 6 * m + 1, 6))}}
    for encoding in (None, "ascii"):
        mrfmesh.write(tmp_path / "a.ply", W, F, attributes=attributes, encoding=encoding)
        R, G, back = mrfmesh.read(tmp_path / "a.ply", attributes=True)
        for element in ("vertex", "face"):
            for name, value in attributes[element].items():
                got = back[element][name]
                if name in ("nx", "ny", "nz"):
                    continue
                if isinstance(value, tuple):
                    assert got[0].dtype == value[0].dtype and np.array_equal(got[0], value[0]) and np.array_equal(got[1], value[1])
                else:
                    assert got.dtype == value.dtype and np.array_equal(got, value), name
        # Normals are those of the written geometry, not the stale (0, 0, 1).
        assert not np.allclose(back["vertex"]["nz"], 1)
    with pytest.raises(mrfmesh.UsageError, match="cannot hold"):
        mrfmesh.write(tmp_path / "a.off", W, F, attributes=attributes)
    with pytest.raises(mrfmesh.InputError, match="one value per vertex"):
        mrfmesh.write(tmp_path / "b.ply", W, F, attributes={"vertex": {"red": np.zeros(3, np.uint8)}})


def test_obj_texture_coordinates_round_trip(tmp_path):
    (tmp_path / "q.obj").write_text("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0.25 1\n"
                                    "usemtl skin\nf 1/1 2/2 3/3 4/4\n")
    V, F, attributes = mrfmesh.read(tmp_path / "q.obj", attributes=True)
    obj = attributes["obj"]
    assert obj["statements"] == [(0, "mtllib m.mtl"), (0, "usemtl skin")]
    assert obj["corner_texcoords"].tolist() == F.tolist()  # vt i belongs to vertex i in this file
    mrfmesh.write(tmp_path / "out.obj", V + 0.5, F, attributes=attributes)
    _, G, back = mrfmesh.read(tmp_path / "out.obj", attributes=True)
    assert np.array_equal(back["obj"]["texcoords"], obj["texcoords"]) and back["obj"]["statements"] == obj["statements"]
    assert np.array_equal(back["obj"]["corner_texcoords"], obj["corner_texcoords"]) and np.array_equal(G, F)
    with pytest.raises(mrfmesh.UsageError, match="texture coordinates"):
        mrfmesh.write(tmp_path / "out.ply", V, F, attributes=attributes)
