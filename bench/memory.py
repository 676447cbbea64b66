#!/usr/bin/python3
"""Peak memory of the default (`mrfmesh smooth IN -o OUT`) per vertex, beyond the input arrays
(issue 16, point 1), on generated noisy cubes, optionally side by side with another binary
whose output must be the same bytes.

For each size: `mrfmesh generate cube --n N`, noise 0.2 (seed 1), then `smooth` under
/usr/bin/time. Prints the vertices, the input arrays V and F (24 bytes per vertex, 12 per
face), the peak RSS, the bytes per vertex beyond V and F ((RSS - V - F) / #V: everything
else the process holds, binary and stacks included), the wall time, and whether the
output equals the baseline's byte for byte.

  /usr/bin/python3 bench/memory.py [--mrfmesh build/mrfmesh] [--baseline OTHER] [--n 408 1291]

n = 408 is the 1M-vertex cube, 1291 the 10M-vertex cube (about 5 min and 5 GB a run; the
file is 0.5 GB). MRFMESH_MEMORY_LIMIT is raised for the runs: the reader's guard is sized
for the heaviest command (the coupled model, docs/limits.md), not for the default.
"""
import argparse, filecmp, os, subprocess, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))


def smooth(exe, inp, out, env):
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M", exe, "smooth", inp, "-o", out, "-q"], capture_output=True,
                       text=True, check=True, env=env)
    return time.perf_counter() - t, int(p.stderr.strip().splitlines()[-1]) * 1024


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mrfmesh", default=os.path.join(os.path.dirname(HERE), "build", "mrfmesh"))
    ap.add_argument("--baseline")
    ap.add_argument("--n", type=int, nargs="+", default=[408])
    ap.add_argument("--dir", default=None, help="work directory (default: a fresh temporary one)")
    a = ap.parse_args()
    work = a.dir or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, MRFMESH_MEMORY_LIMIT=str(10**12))
    print("| cube n | vertices | V + F MB | binary | peak RSS MB | bytes / vertex beyond V, F | wall s | same bytes as baseline |")
    print("|---|---|---|---|---|---|---|---|")
    for n in a.n:
        clean, noisy = os.path.join(work, f"cube{n}.ply"), os.path.join(work, f"cube{n}_n.ply")
        subprocess.run([a.mrfmesh, "generate", "cube", "--n", str(n), "-o", clean, "-q"], check=True, env=env)
        subprocess.run([a.mrfmesh, "noise", clean, "-o", noisy, "--sigma", "0.2", "--seed", "1", "-q"], check=True,
                       env=env)
        os.remove(clean)
        nv, nf = 6 * n * n + 2, 12 * n * n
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
