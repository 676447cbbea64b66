#!/usr/bin/python3
"""A large noisy *curved* mesh for the scale benchmarks and tests (issue 16): a torus whose
tube carries smooth bumps, no ridge anywhere, so the default rejects the piecewise-flat normal
field and smooths it with the low-pass (the generated cube exercises the normal field).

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
    # Bumps of a few dozen edges across: curved everywhere, shape at every vertex.
    r = 1 + 0.15 * np.sin(7 * U) * np.sin(3 * W) + 0.05 * np.sin(23 * U + 11 * W)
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
