"""The Python functions give bit-for-bit the CLI's results for the same input, options and seed."""
import subprocess

import numpy as np
import pytest

import mrfmesh


def run(cli, *args):
    subprocess.run([cli, *map(str, args), "-q"], check=True)


@pytest.fixture(scope="module")
def noisy_cube(tmp_path_factory, cli):
    d = tmp_path_factory.mktemp("cube")
    run(cli, "generate", "cube", "-o", d / "cube.ply")
    run(cli, "noise", d / "cube.ply", "-o", d / "noisy.ply", "--sigma", "0.3", "--seed", "7")
    return d


def same_bits(a, b):
    a, b = np.ascontiguousarray(a), np.ascontiguousarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


def test_generate_and_noise_equal_cli(noisy_cube):
    V, F = mrfmesh.generate("cube")
    Vc, Fc = mrfmesh.read(noisy_cube / "cube.ply")
    assert same_bits(V, Vc) and same_bits(F, Fc)
    Vn, _ = mrfmesh.read(noisy_cube / "noisy.ply")
    assert same_bits(mrfmesh.noise(V, F, 0.3, seed=7), Vn)


@pytest.mark.parametrize("args, kwargs", [
    ([], {}),
    (["--method", "normal-field"], {"method": "normal-field"}),
    (["--method", "low-pass"], {"method": "low-pass"}),
    (["--method", "metropolis", "--seed", "3", "--iterations", "20"], {"method": "metropolis", "seed": 3, "iterations": 20}),
    (["--method", "metropolis", "--seed", "5", "--edges", "linear", "--iterations", "10"],
     {"method": "metropolis", "seed": 5, "edges": "linear", "iterations": 10}),
    (["--preset", "thesis-11.6", "--iterations", "8"], {"preset": "thesis-11.6", "iterations": 8}),
    (["--phi0", "40", "--rounds", "4"], {"phi0": 40, "rounds": 4}),
    (["--method", "normal-field", "--vertex-iterations", "2"], {"method": "normal-field", "vertex_iterations": 2}),
])
def test_smooth_equals_cli(noisy_cube, cli, tmp_path, args, kwargs):
    out = tmp_path / "smoothed.ply"
    run(cli, "smooth", noisy_cube / "noisy.ply", "-o", out, *args)
    V, F = mrfmesh.read(noisy_cube / "noisy.ply")
    W = mrfmesh.smooth(V, F, **kwargs)
    Wc, Fc = mrfmesh.read(out)
    assert same_bits(F, Fc)
    assert same_bits(W, Wc), f"max difference {np.abs(W - Wc).max()}"
    assert not same_bits(W, V)


def test_smooth_labels_equal_cli(noisy_cube, cli, tmp_path):
    run(cli, "smooth", noisy_cube / "noisy.ply", "-o", tmp_path / "s.ply", "--labels", tmp_path / "l.csv")
    V, F = mrfmesh.read(noisy_cube / "noisy.ply")
    _, edges, labels = mrfmesh.smooth(V, F, return_labels=True)
    e, l = mrfmesh.read_labels(tmp_path / "l.csv")
    assert np.array_equal(edges, e)
    np.testing.assert_allclose(labels, l, rtol=0, atol=1e-12)  # the CSV is text


def test_trace_equals_cli_csv(noisy_cube, cli, tmp_path):
    run(cli, "smooth", noisy_cube / "noisy.ply", "-o", tmp_path / "s.ply", "--method", "metropolis", "--seed", "2",
        "--iterations", "15", "--trace", tmp_path / "t.csv")
    V, F = mrfmesh.read(noisy_cube / "noisy.ply")
    _, trace = mrfmesh.smooth(V, F, method="metropolis", seed=2, iterations=15, return_trace=True)
    csv = np.genfromtxt(tmp_path / "t.csv", delimiter=",", names=True)
    assert list(csv.dtype.names) == list(trace)
    for name in trace:
        np.testing.assert_allclose(trace[name], csv[name], rtol=1e-9, atol=1e-12)


def test_ridges_equal_cli(noisy_cube, cli, tmp_path):
    run(cli, "ridges", noisy_cube / "noisy.ply", "-o", tmp_path / "r.obj", "--labels", tmp_path / "l.csv",
        "--method", "linear-binary", "--seed", "4")
    V, F = mrfmesh.read(noisy_cube / "noisy.ply")
    edges, labels = mrfmesh.ridges(V, F, method="linear-binary", seed=4)
    e, l = mrfmesh.read_labels(tmp_path / "l.csv")
    assert np.array_equal(edges, e) and np.array_equal(labels, l)


def test_compare_equals_cli_json(noisy_cube, cli):
    import json
    out = subprocess.run([cli, "compare", noisy_cube / "cube.ply", noisy_cube / "noisy.ply", "--json"], check=True,
                         capture_output=True, text=True).stdout
    j = json.loads(out)
    V, F = mrfmesh.read(noisy_cube / "cube.ply")
    W, _ = mrfmesh.read(noisy_cube / "noisy.ply")
    c = mrfmesh.compare(V, F, W)
    assert set(c) == set(j)
    for key in ("hausdorff", "mean", "rms", "rms_l", "normal_error_deg", "flipped_faces"):
        assert c[key] == pytest.approx(j[key], rel=1e-12)


def test_every_library_option_reaches_both_front_ends(cli):
    """One table (request_options.h): each row is a keyword of smooth(), documented there, and
    an option of `mrfmesh smooth`."""
    help_text = subprocess.run([cli, "smooth", "--help"], capture_output=True, text=True, check=True).stdout
    rows = mrfmesh._mrfmesh.smooth_options()
    assert len(rows) > 20
    for row in rows:
        assert f"``{row['name']}``" in mrfmesh.smooth.__doc__, row["name"]
        assert f"  {row['flag']} " in help_text, row["flag"]
