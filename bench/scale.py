#!/usr/bin/python3
"""The default in blocks and on MPI ranks (issue 16): wall time, peak RSS, bytes written to
and read from the scratch directory and from the input file, and whether the output is the
in-core run's bytes.

On a generated noisy cube (`mrfmesh generate cube --n N`, noise 0.2, seed 1; a binary PLY: the
default keeps its normal field), or with --torus V a noisy bumpy torus of about V vertices
(bench/organic.py: the default smooths it with the low-pass), it runs
  - `mrfmesh smooth` in core,
  - `mrfmesh smooth --memory M` (blocks on disk, cut out of the file; M below the in-core need),
  - `mpirun -np P mrfmesh-mpi smooth` for each P of --np (blocks in memory, one per rank),
and prints one table row per run, with the time ratio to the in-core run (and, for -np > 1,
to -np 1).

  /usr/bin/python3 bench/scale.py [--build build] [--n 408 | --torus 1000000] [--memory 300M] [--np 1 2]

n = 408 is the 1M-vertex cube (about 4 minutes for the four runs), 1291 the 10M one, 1830 the
20M one (`--n 1830 --memory 2G --np`: about an hour).
"""
import argparse, filecmp, os, re, subprocess, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))


def timed(cmd, env):
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t
    if p.returncode != 0:
        raise SystemExit(f"failed: {' '.join(cmd)}\n{p.stderr}")
    lines = p.stderr.strip().splitlines()
    return wall, int(lines[-1]) * 1024, "\n".join(lines[:-1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(os.path.dirname(HERE), "build"))
    ap.add_argument("--n", type=int, default=408)
    ap.add_argument("--torus", type=int, default=0, help="a bumpy torus of about this many vertices instead of the cube")
    ap.add_argument("--memory", default="300M", help="budget of the out-of-core run ('none': no such run)")
    ap.add_argument("--np", type=int, nargs="*", default=[1, 2])
    ap.add_argument("--dir", default=None, help="work directory (default: a fresh temporary one)")
    a = ap.parse_args()
    exe, mpi = os.path.join(a.build, "mrfmesh"), os.path.join(a.build, "mrfmesh-mpi")
    work = a.dir or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    env = dict(os.environ, MRFMESH_MEMORY_LIMIT=str(10**12))
    clean, noisy = os.path.join(work, "cube.ply"), os.path.join(work, "cube_n.ply")
    if a.torus:
        subprocess.run(["/usr/bin/python3", os.path.join(HERE, "organic.py"), noisy, "--vertices", str(a.torus)], check=True,
                       stdout=subprocess.DEVNULL)
        nv = int(re.search(rb"element vertex (\d+)", open(noisy, "rb").read(4096)).group(1))
        nf = 2 * nv
    else:
        subprocess.run([exe, "generate", "cube", "--n", str(a.n), "-o", clean, "-q"], check=True, env=env)
        subprocess.run([exe, "noise", clean, "-o", noisy, "--sigma", "0.2", "--seed", "1", "-q"], check=True, env=env)
        os.remove(clean)
        nv = 6 * a.n * a.n + 2
        nf = 2 * (nv - 2)
    runs = [("in core", [exe, "smooth", noisy, "-o"])]
    if a.memory != "none":
        runs.append((f"--memory {a.memory}", [exe, "smooth", noisy, "--memory", a.memory, "--scratch", work, "-o"]))
    if os.path.exists(mpi):
        for p in a.np:
            runs.append((f"mpirun -np {p}", ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-np", str(p), mpi,
                                             "smooth", noisy, "-o"]))
    print(f"bumpy torus: {nv} vertices, {nf} faces" if a.torus else f"cube n = {a.n}: {nv} vertices, {nf} faces")
    # What a run from the file read from the input, as it counts it. One process: the positions
    # twice per cut of a block (its own cells, its candidates) and the region's rows, the faces
    # once per cut and once to copy them to the output. Several ranks: each reads its share
    # once (the most any rank read).
    print("| run | wall s | ratio to in core | peak RSS MB | blocks (halo rings) | vertices held per vertex | "
          "scratch MB written | scratch MB read | input MB read (passes over its faces: cuts + output) | same bytes as in core |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    base, first_np = None, None
    for name, cmd in runs:
        out = os.path.join(work, "out_" + re.sub(r"\W+", "_", name) + ".ply")
        wall, rss, log = timed(cmd + [out], env)
        m = re.search(r"(\d+) blocks with (\d+)-ring halos(?: \(([\d.]+) vertices per vertex)?", log)
        batches = re.search(r"low-pass in (\d+) batches", log)
        blocks = f"{m.group(1)} ({m.group(2)})" if m else "-"
        if batches:
            blocks += f", low-pass in {batches.group(1)} batches"
        held = m.group(3) if m and m.group(3) else "-"
        w = re.search(r"([\d.]+) MB written and ([\d.]+) MB read", log)
        f = re.search(r"cut from the file in (\d+) passes", log)
        mb = re.search(r"passes over its faces \(([\d.]+) MB read from it\)", log)
        read = f"{float(mb.group(1)):.0f} ({f.group(1)} + 1)" if f and mb else "-"
        # Several ranks: the most one rank read (each reads its share, src/block/rank_share.h).
        ranked = re.search(r"at most ([\d.]+) MB read by a rank, ([\d.]+) times its share of the file; (\d+) cuts", log)
        if ranked:
            read = f"{float(ranked.group(1)):.0f} per rank ({ranked.group(2)} x its share; {ranked.group(3)} cuts read it all)"
        if base is None:
            base = out
            ratio, same = "1", "-"
        else:
            ratio = f"{wall / base_wall:.2f}"
            same = "yes" if filecmp.cmp(base, out, shallow=False) else "NO"
        if name.startswith("mpirun") and first_np is None:
            first_np = wall
        elif name.startswith("mpirun"):
            ratio += f" ({wall / first_np:.2f} of -np {a.np[0]})"
        if base == out:
            base_wall = wall
        print(f"| {name} | {wall:.1f} | {ratio} | {rss / 1e6:.0f} | {blocks} | {held} | "
              f"{w.group(1) if w else '-'} | {w.group(2) if w else '-'} | {read} | {same} |", flush=True)
    for f in os.listdir(work):
        if f.startswith("out_") or f == "cube_n.ply":
            os.remove(os.path.join(work, f))


if __name__ == "__main__":
    main()
