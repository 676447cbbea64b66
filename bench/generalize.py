#!/usr/bin/python3
"""The default on meshes and noise it was not chosen on (issue 13, point 9).

Models of Debian's libcgal-demo data that are not in the development set (organic scans and
sculptures, CAD parts, smooth and coarse solids), each with three kinds of noise the
development set does not have or has only on other models, made here with numpy (seed 7):
  iso     isotropic Gaussian, sigma 0.2 mean edge lengths (the development set's kind)
  normal  Gaussian along the vertex normal, sigma 0.2
  impulse 5% of the vertices moved 1 mean edge length along the normal (random sign),
          the rest isotropic Gaussian of sigma 0.05
Prints, per case, the input's and each binary's MAD / mean (as `mrfmesh compare`), and
counts the cases where each binary does harm (MAD or mean not below the input's).

  /usr/bin/python3 bench/generalize.py [--mrfmesh build/mrfmesh] [--baseline OTHER_MRFMESH]
"""
import argparse, json, os, subprocess, sys, tarfile, tempfile, time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
CGAL_TAR = "/usr/share/doc/libcgal-dev/data.tar.gz"
MODELS = ["armadillo", "cow", "ChineseDragon-10kv", "hand", "femur", "camel", "dino", "homer", "knot2",
          "refined_elephant", "cheese", "mech-holes-shark", "fandisk_large", "cylinder_locally_refined", "b9_mesh"]


def read_off(path):
    """V (n x 3) and F (m x 3) of an OFF that `mrfmesh convert` wrote: triangles, one element
    per line; the extra columns of [ST][C][N]OFF (kept by convert) are ignored."""
    lines = [ln.split() for ln in open(path) if ln.strip() and not ln.lstrip().startswith("#")]
    nv, nf = int(lines[1][0]), int(lines[1][1])
    V = np.array([ln[:3] for ln in lines[2:2 + nv]], float).reshape(nv, 3)
    F = np.array([ln[1:4] for ln in lines[2 + nv:2 + nv + nf]], int).reshape(nf, 3)
    return V, F


def write_off(path, V, F):
    with open(path, "w") as f:
        f.write(f"OFF\n{len(V)} {len(F)} 0\n")
        np.savetxt(f, V, fmt="%.17g")
        np.savetxt(f, np.c_[np.full(len(F), 3), F], fmt="%d")


def vertex_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    N = np.zeros_like(V)
    for k in range(3):
        np.add.at(N, F[:, k], n)
    return N / np.maximum(np.linalg.norm(N, axis=1), 1e-300)[:, None]


def mean_edge(V, F):
    E = np.unique(np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1), axis=0)
    return np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1).mean()


def noisy(V, F, kind, rng):
    l = mean_edge(V, F)
    N = vertex_normals(V, F)
    if kind == "iso":
        return V + rng.normal(0, 0.2 * l, V.shape)
    if kind == "normal":
        return V + rng.normal(0, 0.2 * l, len(V))[:, None] * N
    hit = rng.random(len(V)) < 0.05
    W = V + rng.normal(0, 0.05 * l, V.shape)
    return W + (hit * rng.choice([-1.0, 1.0], len(V)) * l)[:, None] * N


def measure(exe, gt, mesh):
    d = json.loads(subprocess.run([exe, "compare", gt, mesh, "--json"], capture_output=True, text=True,
                                  check=True).stdout)
    return d["normal_error_deg"], d["mean_l"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mrfmesh", default=os.path.join(os.path.dirname(HERE), "build", "mrfmesh"))
    ap.add_argument("--baseline", help="a second mrfmesh binary to compare (e.g. an older default)")
    ap.add_argument("--kinds", default="iso,normal,impulse", help="comma-separated noise kinds to run")
    a = ap.parse_args()
    exes = [("default", a.mrfmesh)] + ([("baseline", a.baseline)] if a.baseline else [])
    work = tempfile.mkdtemp()
    with tarfile.open(CGAL_TAR) as t:
        for m in MODELS:
            t.extract(f"data/meshes/{m}.off", work)
    rng = np.random.default_rng(7)
    harm = {k: 0 for k, _ in exes}
    cases = 0
    print("| case | input MAD / mean | " + " | ".join(f"{k} MAD / mean (s)" for k, _ in exes) + " |")
    print("|---|---|" + "---|" * len(exes))
    for m in MODELS:
        src = os.path.join(work, "data", "meshes", m + ".off")
        gt = os.path.join(work, m + "_gt.off")
        subprocess.run([a.mrfmesh, "convert", src, "-o", gt, "-q"], check=True)  # repaired, as smooth reads it
        V, F = read_off(gt)
        for kind in ("iso", "normal", "impulse"):
            noisy_V = noisy(V, F, kind, rng)  # drawn for every kind: the same inputs whatever --kinds
            if kind not in a.kinds.split(","):
                continue
            inp = os.path.join(work, f"{m}_{kind}.off")
            write_off(inp, noisy_V, F)
            n_mad, n_mean = measure(a.mrfmesh, gt, inp)
            cells = []
            for k, exe in exes:
                out = os.path.join(work, f"{m}_{kind}_{k}.off")
                t0 = time.perf_counter()
                subprocess.run([exe, "smooth", inp, "-o", out, "-q"], check=True)
                dt = time.perf_counter() - t0
                mad, mean = measure(a.mrfmesh, gt, out)
                bad = not (mad < n_mad and mean < n_mean)
                harm[k] += bad
                cells.append(f"{mad:.2f} / {mean:.3f}{' HARM' if bad else ''} ({dt:.2f})")
            cases += 1
            print(f"| {m} {kind} | {n_mad:.2f} / {n_mean:.3f} | " + " | ".join(cells) + " |", flush=True)
    print()
    for k, _ in exes:
        print(f"{k}: harm in {harm[k]} of {cases} cases")


if __name__ == "__main__":
    main()
