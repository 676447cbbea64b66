#!/usr/bin/python3
"""A large noisy *curved* mesh for the scale benchmarks and tests (issue 16): a torus whose
tube carries smooth bumps of a fixed size in edge lengths, no ridge anywhere, so the default
rejects the piecewise-flat normal field and smooths it with the low-pass at every size (the
generated cube exercises the normal field).

The torus is a grid of rows x columns vertices (the tube's circumference along the columns),
written row after row: a spatially coherent order, so a binary PLY of it runs from the file.
Noise: isotropic Gaussian of sigma mean edge lengths (seed 1).

  /usr/bin/python3 bench/organic.py OUT.ply --vertices 1000000 [--sigma 0.2] [--clean CLEAN.ply]
"""
import argparse

import numpy as np


def torus(vertices):
    # Tube radius 1, centre radius 3: rows around the centre line, columns around the tube,
    # rows = 3 columns for triangles close to equilateral.
    cols = max(8, int(round(np.sqrt(vertices / 3))))
    rows = max(8, int(round(vertices / cols)))
    u = 2 * np.pi * np.arange(rows) / rows
    v = 2 * np.pi * np.arange(cols) / cols
    U, W = np.meshgrid(u, v, indexing="ij")
    # Bumps of a few dozen edges across and a few edges high, fixed in edge lengths (l = 2 pi /
    # columns), so the mesh looks alike at every size: curved everywhere, shape at every vertex.
    # (Bumps fixed in size became flat per edge at 2M vertices, and the normal field took them.)
    l = 2 * np.pi / cols
    k = lambda count, edges: max(1, int(round(count / edges)))  # whole periods around the torus
    r = 1 + l * (3 * np.sin(k(rows, 55) * U) * np.sin(k(cols, 43) * W) + np.sin(k(rows, 17) * U + k(cols, 12) * W))
    X = np.stack([(3 + r * np.cos(W)) * np.cos(U), (3 + r * np.cos(W)) * np.sin(U), r * np.sin(W)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = i * cols + j
    b = ((i + 1) % rows) * cols + j
    c = ((i + 1) % rows) * cols + (j + 1) % cols
    d = i * cols + (j + 1) % cols
    F = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return X, F


def mean_edge(X, F):
    e = np.concatenate([X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 1]], X[F[:, 0]] - X[F[:, 2]]])
    return np.linalg.norm(e, axis=1).mean()  # each edge twice on a closed mesh: the same mean


def write_ply(path, X, F):
    head = (f"ply\nformat binary_little_endian 1.0\nelement vertex {len(X)}\nproperty double x\nproperty double y\n"
            f"property double z\nelement face {len(F)}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    faces = np.zeros(len(F), dtype=[("n", "u1"), ("i", "<i4", 3)])
    faces["n"] = 3
    faces["i"] = F
    with open(path, "wb") as out:
        out.write(head)
        out.write(X.astype("<f8").tobytes())
        out.write(faces.tobytes())


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("output")
    p.add_argument("--vertices", type=int, default=1000000)
    p.add_argument("--sigma", type=float, default=0.2)
    p.add_argument("--clean", help="also write the clean mesh here")
    a = p.parse_args()
    X, F = torus(a.vertices)
    if a.clean:
        write_ply(a.clean, X, F)
    noisy = X + np.random.default_rng(1).normal(0, a.sigma * mean_edge(X, F), X.shape)
    write_ply(a.output, noisy, F)
    print(f"{a.output}: {len(X)} vertices, {len(F)} faces, noise {a.sigma} l")


if __name__ == "__main__":
    main()
