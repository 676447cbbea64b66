#!/usr/bin/python3
"""Peak memory of the default (`mrfmesh smooth IN -o OUT`) per vertex, beyond the input arrays
(issue 16, point 1), on generated noisy meshes, optionally side by side with another binary
whose output must be the same bytes.

The meshes: the cube of `mrfmesh generate cube --n N` with noise 0.2 (seed 1; the default keeps
its normal field), or with --torus V the bumpy torus of bench/organic.py of about V vertices
(noise 0.2, seed 1; the default smooths it with the low-pass). With --shuffle the vertices are
put in a random order first (seed 5), as scans often come: the default then reorders them
breadth-first. `smooth` runs under /usr/bin/time. Prints the vertices, the input arrays V and F
(24 bytes per vertex, 12 per face), the peak RSS, the bytes per vertex beyond V and F
((RSS - V - F) / #V: everything else the process holds, binary and stacks included), the wall
time, and whether the output equals the baseline's byte for byte.

  /usr/bin/python3 bench/memory.py [--mrfmesh build/mrfmesh] [--baseline OTHER] [--n 408 1291 | --torus 1000000]
                                   [--shuffle]

n = 408 is the 1M-vertex cube, 1291 the 10M-vertex cube (about 5 min and 5 GB a run; the
file is 0.5 GB). MRFMESH_MEMORY_LIMIT is raised for the runs: the reader's guard is sized
for the heaviest command (the coupled model, docs/limits.md), not for the default.
"""
import argparse, filecmp, os, subprocess, tempfile, time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def smooth(exe, inp, out, env):
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M", exe, "smooth", inp, "-o", out, "-q"], capture_output=True,
                       text=True, check=True, env=env)
    return time.perf_counter() - t, int(p.stderr.strip().splitlines()[-1]) * 1024


def shuffle_ply(path, seed=5):
    """Rewrites a binary PLY as mrfmesh writes it (double x y z, uchar-counted int triangles)
    with its vertices in a random order: the same mesh, renumbered."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    nv = int(header.split("element vertex ")[1].split()[0])
    nf = int(header.split("element face ")[1].split()[0])
    V = np.frombuffer(data, dtype="<f8", count=3 * nv, offset=end).reshape(nv, 3)
    faces = np.frombuffer(data, dtype=np.dtype([("n", "u1"), ("i", "<i4", 3)]), count=nf, offset=end + 24 * nv)
    order = np.random.default_rng(seed).permutation(nv)
    rank = np.empty_like(order)
    rank[order] = np.arange(nv)
    out = np.empty(nf, dtype=faces.dtype)
    out["n"] = 3
    out["i"] = rank[faces["i"]]
    with open(path, "wb") as f:
        f.write(data[:end])
        f.write(np.ascontiguousarray(V[order]).astype("<f8").tobytes())
        f.write(out.tobytes())
    return nv, nf


def make_input(a, size, work, env):
    """The noisy input of one row: its path, vertices and faces."""
    if a.torus:
        noisy = os.path.join(work, f"torus{size}_n.ply")
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "organic.py"), noisy, "--vertices", str(size)], check=True,
                       env=env, capture_output=True)
    else:
        clean, noisy = os.path.join(work, f"cube{size}.ply"), os.path.join(work, f"cube{size}_n.ply")
        subprocess.run([a.mrfmesh, "generate", "cube", "--n", str(size), "-o", clean, "-q"], check=True, env=env)
        subprocess.run([a.mrfmesh, "noise", clean, "-o", noisy, "--sigma", "0.2", "--seed", "1", "-q"], check=True,
                       env=env)
        os.remove(clean)
    nv, nf = shuffle_ply(noisy) if a.shuffle else (None, None)
    if nv is None:
        with open(noisy, "rb") as f:
            head = f.read(4096).split(b"end_header")[0].decode()
        nv = int(head.split("element vertex ")[1].split()[0])
        nf = int(head.split("element face ")[1].split()[0])
    return noisy, nv, nf


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mrfmesh", default=os.path.join(os.path.dirname(HERE), "build", "mrfmesh"))
    ap.add_argument("--baseline")
    ap.add_argument("--n", type=int, nargs="+", default=[408])
    ap.add_argument("--torus", type=int, nargs="+", default=None, help="bumpy tori of about these many vertices instead")
    ap.add_argument("--shuffle", action="store_true", help="the vertices in a random order (the default reorders them)")
    ap.add_argument("--dir", default=None, help="work directory (default: a fresh temporary one)")
    a = ap.parse_args()
    work = a.dir or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, MRFMESH_MEMORY_LIMIT=str(10**12))
    kind = ("torus V" if a.torus else "cube n") + (", shuffled" if a.shuffle else "")
    print(f"| {kind} | vertices | V + F MB | binary | peak RSS MB | bytes / vertex beyond V, F | wall s | same bytes as baseline |")
    print("|---|---|---|---|---|---|---|---|")
    for n in a.torus or a.n:
        noisy, nv, nf = make_input(a, n, work, env)
        inputs = 24 * nv + 12 * nf
        outs = {}
        for k, exe in [("default", a.mrfmesh)] + ([("baseline", a.baseline)] if a.baseline else []):
            outs[k] = os.path.join(work, f"out{n}_{k}.ply")
            wall, rss = smooth(exe, noisy, outs[k], env)
            same = ""
            if k == "baseline":
                same = "yes" if filecmp.cmp(outs["default"], outs["baseline"], shallow=False) else "NO"
            print(f"| {n} | {nv} | {inputs / 1e6:.1f} | {k} | {rss / 1e6:.1f} | {(rss - inputs) / nv:.0f} | "
                  f"{wall:.1f} | {same} |", flush=True)
        for p in [noisy] + list(outs.values()):
            os.remove(p)


if __name__ == "__main__":
    main()
