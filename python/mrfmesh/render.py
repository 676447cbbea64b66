"""Headless pictures in the style of the thesis: flat-shaded meshes with the detected ridge
edges (label < 0.5) in green, from several viewpoints, before/after pairs, and plots of the
per-sweep trace (energy terms, updated vertices and edges: Figs. 7.2 and 11.6).

Renderer: an orthographic projection done in numpy and a painter's algorithm drawn by
matplotlib's Agg backend as *one* 2-D PolyCollection (faces sorted back to front; ridge edges
as thin screen-space quads sorted in with a small depth bias, so that faces in front hide
them). This is ~3x faster than mpl_toolkits.mplot3d (which builds a Poly3DCollection and
re-projects and sorts per draw): 1.0 s per view of 100k faces against 2.9 s for one unshaded
mplot3d view (2 cores, Debian 12; bench numbers in the README).

Command line (``python3 -m mrfmesh.render --help``)::

    python3 -m mrfmesh.render mesh smoothed.ply -o views.png [--labels L.csv | --detect] [--before noisy.ply]
    python3 -m mrfmesh.render trace trace.csv -o trace.png
    python3 -m mrfmesh.render demo [--dir mrfmesh-demo] [--out mrfmesh-demo/images]
"""

import argparse
import math
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

import mrfmesh  # noqa: E402

#: (elevation, azimuth) in degrees of the default viewpoints.
VIEWS = ((25, -60), (25, 30), (-30, 150))
GREY = np.array([0.78, 0.80, 0.84])
GREEN = np.array([0.0, 0.75, 0.15])


def _rotation(elev, azim):
    """World -> camera: x right, y up, z towards the viewer (z up in the world)."""
    a, e = math.radians(azim), math.radians(elev)
    # The camera looks from direction d = (cos e cos a, cos e sin a, sin e) towards the origin.
    d = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
    right = np.array([-math.sin(a), math.cos(a), 0.0])
    up = np.cross(d, right)
    return np.stack([right, up, d])


def draw_mesh(ax, V, F, edges=None, labels=None, view=VIEWS[0], color=GREY, ridge_color=GREEN, ridge_width=None,
              title=None):
    """Draws the mesh (V, F) on a 2-D matplotlib axes, flat-shaded, seen from view = (elev, azim)
    degrees, with the edges whose label is < 0.5 as green lines (edges m x 2, labels m, e.g. from
    mrfmesh.smooth(..., return_labels=True) or mrfmesh.ridges)."""
    V = np.asarray(V, dtype=np.float64)
    F = np.asarray(F, dtype=np.int64)
    R = _rotation(*view)
    P = (V - V.mean(axis=0)) @ R.T
    tri = P[F]  # (m, 3, 3)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    norm = np.linalg.norm(n, axis=1)
    n = n / np.where(norm > 0, norm, 1)[:, None]
    light = np.array([-0.3, 0.5, 1.0])
    light /= np.linalg.norm(light)
    lambert = np.abs(n @ light)  # two-sided
    front = n[:, 2] >= 0
    shade = np.where(front, 0.30 + 0.70 * lambert, 0.18 + 0.35 * lambert)
    polys = [tri[:, :, :2]]
    colors = [np.clip(shade[:, None] * color[None, :], 0, 1)]
    depth = [tri[:, :, 2].mean(axis=1)]
    mean_edge = np.linalg.norm(tri[:, 0] - tri[:, 1], axis=1).mean() if len(F) else 1.0
    if edges is not None and labels is not None:
        edges = np.asarray(edges, dtype=np.int64)
        ridge = edges[np.asarray(labels) < 0.5]
        if len(ridge):
            # Visible only on a front-facing face (a closed mesh hides the rest).
            nv = len(V)
            fe = np.stack([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]], axis=1)  # (m, 3, 2)
            keys = np.sort(fe, axis=2)
            keys = keys[..., 0] * nv + keys[..., 1]
            front_keys = np.unique(keys[front].ravel())
            ridge = ridge[np.isin(ridge[:, 0] * nv + ridge[:, 1], front_keys)]
        if len(ridge):
            a, b = P[ridge[:, 0]], P[ridge[:, 1]]
            d2 = b[:, :2] - a[:, :2]
            length = np.linalg.norm(d2, axis=1, keepdims=True)
            perp = np.stack([-d2[:, 1], d2[:, 0]], axis=1) / np.where(length > 0, length, 1)
            w = (ridge_width if ridge_width is not None else 0.09) * mean_edge * perp
            # Two triangles per edge quad (so that one (k, 3, 2) array holds everything).
            q0, q1, q2, q3 = a[:, :2] - w, b[:, :2] - w, b[:, :2] + w, a[:, :2] + w
            polys += [np.stack([q0, q1, q2], axis=1), np.stack([q0, q2, q3], axis=1)]
            c = np.broadcast_to(ridge_color, (len(ridge), 3))
            colors += [c, c]
            dz = np.maximum(a[:, 2], b[:, 2]) + 0.5 * mean_edge
            depth += [dz, dz]
    polys = np.concatenate(polys)
    colors = np.concatenate(colors)
    order = np.argsort(np.concatenate(depth), kind="stable")
    pc = PolyCollection(polys[order], facecolors=colors[order], edgecolors=colors[order], linewidths=0.25,
                        antialiaseds=False)
    ax.add_collection(pc)
    lo, hi = P[:, :2].min(axis=0), P[:, :2].max(axis=0)
    pad = 0.03 * (hi - lo).max()
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.axis("off")
    if title:
        ax.set_title(title, fontsize=9)


def _save(fig, path, dpi):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=dpi, facecolor="white")
    plt.close(fig)
    return path


def render_views(path, V, F, edges=None, labels=None, views=VIEWS, title=None, size=2.6, dpi=100):
    """PNG of the mesh from each of `views` ((elev, azim) degrees), side by side, ridges green."""
    fig, axes = plt.subplots(1, len(views), figsize=(size * len(views), size), squeeze=False)
    for ax, view in zip(axes[0], views):
        draw_mesh(ax, V, F, edges, labels, view=view)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(pad=0.2, rect=(0, 0, 1, 0.93 if title else 1))
    return _save(fig, path, dpi)


def render_before_after(path, before, after, edges=None, labels=None, view=VIEWS[0], titles=("before", "after"),
                        size=3.2, dpi=100):
    """PNG of two meshes side by side (before, after: (V, F) pairs), the after one with its ridges."""
    fig, axes = plt.subplots(1, 2, figsize=(2 * size, size))
    draw_mesh(axes[0], *before, view=view, title=titles[0])
    draw_mesh(axes[1], *after, edges, labels, view=view, title=titles[1])
    fig.tight_layout(pad=0.2, rect=(0, 0, 1, 0.95))
    return _save(fig, path, dpi)


def read_trace(path):
    """A trace CSV of the CLI (smooth --trace, ridges --trace) as a dict of numpy columns."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def plot_trace(path, trace, title=None, dpi=100):
    """PNG of a trace (a dict from smooth(..., return_trace=True) or read_trace): the energy terms
    per sweep (left) and the updated vertices / changed edge labels per sweep (right), as in
    thesis Fig. 7.2 (vertex process) and Fig. 11.6 (coupled model)."""
    if isinstance(trace, (str, os.PathLike)):
        trace = read_trace(trace)
    x = trace["sweep"] if "sweep" in trace else trace["round"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(8, 3))
    styles = {"likelihood": ("tab:blue", "likelihood $U_L$"), "smoothness": ("tab:green", "smoothness $U_V$"),
              "sharpness": ("tab:orange", "sharpness"), "support": ("tab:purple", "support"),
              "total": ("tab:red", "total"), "normal_energy": ("tab:red", "$U_N$")}
    for key, (c, label) in styles.items():
        if key in trace:
            a.plot(x, trace[key], color=c, label=label, lw=1.3)
    a.set_xlabel("sweep" if "sweep" in trace else "round")
    a.set_ylabel("energy")
    a.legend(fontsize=7)
    a.grid(alpha=0.3)
    if "updated_vertices" in trace:
        b.plot(x[1:], trace["updated_vertices"][1:], color="tab:blue", label="updated vertices", lw=1.3)
        b.plot(x[1:], trace["changed_edges"][1:], color="tab:orange", label="changed edge labels", lw=1.3)
        b.plot(x, trace["detected"], color="tab:green", ls="--", label="ridge edges (label < 0.5)", lw=1)
        b.set_ylabel("count")
    elif "accepted" in trace:
        b.plot(x[1:], trace["accepted"][1:], color="tab:blue", label="accepted moves", lw=1.3)
        b.set_ylabel("updated vertices")
        if "temperature" in trace:
            t = b.twinx()
            t.plot(x, trace["temperature"], color="tab:gray", ls=":", label="temperature")
            t.set_ylabel("temperature", color="tab:gray")
    elif "changed" in trace:
        b.plot(x[1:], trace["changed"][1:], color="tab:orange", label="changed labels", lw=1.3)
        b.plot(x, trace["detected"], color="tab:green", ls="--", label="detected", lw=1)
    elif "ridge_edges" in trace:
        b.plot(x, trace["ridge_edges"], color="tab:green", label="ridge edges", lw=1.3)
    b.set_xlabel(a.get_xlabel())
    b.legend(fontsize=7, loc="upper right")
    b.grid(alpha=0.3)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(pad=0.3)
    return _save(fig, path, dpi)


# --- demo -------------------------------------------------------------------------------

def _fandisk_path(explicit=None):
    if explicit:
        return explicit
    here = os.path.dirname(os.path.abspath(__file__))
    for p in (os.path.join(here, "..", "..", "tests", "data", "meshes", "fandisk.off"),
              "/tmp/cgaldata/data/meshes/fandisk.off"):
        if os.path.exists(p):
            return p
    archive = "/usr/share/doc/libcgal-dev/data.tar.gz"
    if os.path.exists(archive):
        import tarfile
        with tarfile.open(archive) as t:
            t.extract("data/meshes/fandisk.off", "/tmp/cgaldata")
        return "/tmp/cgaldata/data/meshes/fandisk.off"
    return None


def demo(directory="mrfmesh-demo", out=None, fandisk=None, log=print):
    """The figures of the README: the demo cube (``mrfmesh demo`` files in `directory`, made
    here with the same functions when missing) and fandisk (noise 0.1, seed 1). Returns the PNG
    paths. Writes to `out` (default directory/images)."""
    out = out or os.path.join(directory, "images")
    os.makedirs(out, exist_ok=True)
    paths = []

    def timed(what, f, *args, **kwargs):
        t = time.perf_counter()
        r = f(*args, **kwargs)
        log(f"{what}: {time.perf_counter() - t:.2f} s")
        return r

    # Cube: the files of `mrfmesh demo` (noise 0.3, seed 1, default smoothing).
    noisy_path = os.path.join(directory, "cube_noisy.off")
    if os.path.exists(noisy_path):
        W, F = mrfmesh.read(noisy_path)
    else:
        V, F = mrfmesh.generate("cube")
        W = mrfmesh.noise(V, F, 0.3, seed=1)
    S, edges, labels = mrfmesh.smooth(W, F, return_labels=True)
    sm_path = os.path.join(directory, "cube_smoothed.off")
    if os.path.exists(sm_path) and not np.array_equal(mrfmesh.read(sm_path)[0], S):
        log(f"warning: {sm_path} differs from mrfmesh.smooth of {noisy_path}")
    paths.append(timed("cube views", render_views, os.path.join(out, "cube_views.png"), S, F, edges, labels,
                       title="cube (noise 0.3), smoothed (default method); green: ridge edges (label < 0.5)"))
    paths.append(timed("cube before/after", render_before_after, os.path.join(out, "cube_before_after.png"), (W, F),
                       (S, F), edges, labels, titles=("noisy (sigma 0.3 l)", "mrfmesh smooth")))
    _, trace = mrfmesh.smooth(W, F, method="metropolis", seed=1, return_trace=True)
    paths.append(timed("cube trace", plot_trace, os.path.join(out, "cube_trace.png"), trace,
                       title="cube, --method metropolis (curvature prior, thesis 7.1; cf. Fig. 7.2)"))

    f = _fandisk_path(fandisk)
    if f is None:
        log("fandisk not found (libcgal-dev's data.tar.gz): fandisk figures skipped")
        return paths
    V, F = mrfmesh.read(f)
    W = mrfmesh.noise(V, F, 0.1, seed=1)
    S, edges, labels = mrfmesh.smooth(W, F, return_labels=True)
    views = ((30, -50), (20, 60), (-25, 200))
    paths.append(timed(f"fandisk views ({len(F)} faces)", render_views, os.path.join(out, "fandisk_views.png"), S, F,
                       edges, labels, views=views, size=3.0,
                       title="fandisk (noise 0.1), smoothed (default method); green: ridge edges"))
    paths.append(timed("fandisk before/after", render_before_after, os.path.join(out, "fandisk_before_after.png"),
                       (W, F), (S, F), edges, labels, view=views[0], titles=("noisy (sigma 0.1 l)", "mrfmesh smooth")))
    S6, e6, l6, trace = timed("fandisk thesis-11.6 run", mrfmesh.smooth, W, F, preset="thesis-11.6", seed=1,
                              return_labels=True, return_trace=True)
    paths.append(timed("fandisk trace", plot_trace, os.path.join(out, "fandisk_trace.png"), trace,
                       title="fandisk, --preset thesis-11.6 (coupled model; cf. Fig. 11.6)"))
    paths.append(timed("fandisk thesis-11.6 views", render_views, os.path.join(out, "fandisk_coupled_views.png"), S6, F,
                       e6, l6, views=views[:2], size=3.0, title="fandisk, --preset thesis-11.6 (coupled model)"))
    return paths


def main(argv=None):
    p = argparse.ArgumentParser(prog="python3 -m mrfmesh.render", description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("mesh", help="views of a mesh with its ridges, optionally before/after")
    m.add_argument("input")
    m.add_argument("-o", "--output", required=True)
    g = m.add_mutually_exclusive_group()
    g.add_argument("--labels", help="edge labels CSV (smooth/ridges --labels)")
    g.add_argument("--detect", action="store_true", help="detect ridges with mrfmesh.ridges (default method)")
    m.add_argument("--before", help="also write OUTPUT with _before_after: this mesh left, INPUT right")
    m.add_argument("--views", default=None, help="elev,azim;elev,azim;... degrees")
    t = sub.add_parser("trace", help="plot a --trace CSV")
    t.add_argument("input")
    t.add_argument("-o", "--output", required=True)
    t.add_argument("--title")
    d = sub.add_parser("demo", help="the README figures for the cube demo and fandisk")
    d.add_argument("--dir", default="mrfmesh-demo", help="the `mrfmesh demo` output directory")
    d.add_argument("--out", help="where the PNGs go (default DIR/images)")
    d.add_argument("--fandisk", help="path of fandisk.off (default: from libcgal-dev)")
    a = p.parse_args(argv)
    try:
        if a.cmd == "mesh":
            V, F = mrfmesh.read(a.input)
            edges = labels = None
            if a.labels:
                edges, labels = mrfmesh.read_labels(a.labels)
            elif a.detect:
                edges, labels = mrfmesh.ridges(V, F)
            views = VIEWS if not a.views else tuple(tuple(float(x) for x in v.split(",")) for v in a.views.split(";"))
            print(render_views(a.output, V, F, edges, labels, views=views))
            if a.before:
                root, ext = os.path.splitext(a.output)
                print(render_before_after(root + "_before_after" + ext, mrfmesh.read(a.before), (V, F), edges, labels,
                                          view=views[0]))
        elif a.cmd == "trace":
            print(plot_trace(a.output, a.input, title=a.title))
        else:
            for path in demo(a.dir, a.out, a.fandisk, log=lambda s: print(s, file=sys.stderr)):
                print(path)
    except ValueError as e:  # InputError, UsageError
        print(f"error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
