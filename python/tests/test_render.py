"""The pictures: PNGs are written headless, ridges are green, traces of the CLI plot."""
import subprocess
import sys

import matplotlib.image as mpimg
import numpy as np
import pytest

import mrfmesh
from mrfmesh import render


def green_pixels(path):
    img = mpimg.imread(path)[..., :3]
    return int(((img[..., 1] > 0.6) & (img[..., 0] < 0.2) & (img[..., 2] < 0.35)).sum())


@pytest.fixture(scope="module")
def smoothed():
    V, F = mrfmesh.generate("cube", n=6)
    W = mrfmesh.noise(V, F, 0.3)
    S, e, l = mrfmesh.smooth(W, F, return_labels=True)
    return W, S, F, e, l


def test_views_and_before_after(tmp_path, smoothed):
    W, S, F, e, l = smoothed
    p = render.render_views(str(tmp_path / "v.png"), S, F, e, l)
    assert green_pixels(p) > 500
    q = render.render_views(str(tmp_path / "plain.png"), S, F)
    assert green_pixels(q) == 0
    b = render.render_before_after(str(tmp_path / "ba.png"), (W, F), (S, F), e, l)
    img = mpimg.imread(b)
    assert img.shape[1] > img.shape[0] * 1.5 and green_pixels(b) > 200


def test_hidden_ridges_not_drawn(tmp_path):
    # A ridge edge on the back of the cube must not show through.
    V, F, e, l = mrfmesh.generate("cube", n=4, return_labels=True)
    back = np.zeros_like(l) + 1
    # The ridge x = y = -2: both its faces look away from the viewpoint (20, 30).
    on_back = (V[e, 0] == -2).all(axis=1) & (V[e, 1] == -2).all(axis=1) & (l < 0.5)
    back[on_back] = 0
    assert on_back.any()
    p = render.render_views(str(tmp_path / "b.png"), V, F, e, back, views=((20, 30),))
    assert green_pixels(p) == 0
    p = render.render_views(str(tmp_path / "f.png"), V, F, e, back, views=((20, 210),))
    assert green_pixels(p) > 50


@pytest.mark.parametrize("extra", [[], ["--edges", "linear"]])
def test_trace_plot_from_cli_csv(tmp_path, cli, extra):
    run = lambda *a: subprocess.run([cli, *map(str, a), "-q"], check=True)
    run("generate", "cube", "--n", "5", "-o", tmp_path / "c.ply")
    run("noise", tmp_path / "c.ply", "-o", tmp_path / "n.ply", "--sigma", "0.3")
    run("smooth", tmp_path / "n.ply", "-o", tmp_path / "s.ply", "--method", "metropolis", "--iterations", "10",
        "--trace", tmp_path / "t.csv", *extra)
    trace = render.read_trace(str(tmp_path / "t.csv"))
    assert ("updated_vertices" in trace) == bool(extra)
    out = subprocess.run([sys.executable, "-m", "mrfmesh.render", "trace", str(tmp_path / "t.csv"), "-o",
                          str(tmp_path / "t.png")], check=True, capture_output=True, text=True,
                         env={**__import__("os").environ, "PYTHONPATH": str(__import__("pathlib").Path(
                             mrfmesh.__file__).parents[1])})
    assert (tmp_path / "t.png").stat().st_size > 10000, out.stderr


def test_mesh_command(tmp_path, smoothed):
    W, S, F, e, l = smoothed
    mrfmesh.write(tmp_path / "s.ply", S, F)
    mrfmesh.write(tmp_path / "w.ply", W, F)
    mrfmesh.write_labels(tmp_path / "l.csv", e, l)
    assert render.main(["mesh", str(tmp_path / "s.ply"), "-o", str(tmp_path / "m.png"), "--labels",
                        str(tmp_path / "l.csv"), "--before", str(tmp_path / "w.ply")]) == 0
    assert green_pixels(str(tmp_path / "m.png")) > 500 and (tmp_path / "m_before_after.png").exists()
    assert render.main(["mesh", str(tmp_path / "missing.ply"), "-o", str(tmp_path / "x.png")]) == 1
