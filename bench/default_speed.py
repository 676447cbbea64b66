#!/usr/bin/python3
"""Speed and memory of the default (`mrfmesh smooth IN -o OUT`), side by side with another
binary (e.g. the previous default), medians of several runs in one session.

Cases: fandisk and bunny00 (Debian's libcgal-demo) with isotropic noise 0.2, and with --big
the generated 1M-vertex cube (mrfmesh generate cube --n 408) with noise 0.2. Prints per case
and binary the median wall time of the whole process, the median of the time `smooth` reports
for itself (without reading and writing), the peak RSS (from /usr/bin/time), and the ratio.

  /usr/bin/python3 bench/default_speed.py [--mrfmesh build/mrfmesh] [--baseline OTHER] [--runs 5] [--big]
"""
import argparse, os, re, statistics, subprocess, tarfile, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))


def run(exe, inp, out):
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M", exe, "smooth", inp, "-o", out], capture_output=True, text=True,
                       check=True)
    wall = time.perf_counter() - t
    own = float(re.search(r" in ([0-9.]+) s", p.stderr).group(1))
    rss = int(p.stderr.strip().splitlines()[-1])
    return wall, own, rss


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mrfmesh", default=os.path.join(os.path.dirname(HERE), "build", "mrfmesh"))
    ap.add_argument("--baseline")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--big", action="store_true", help="also the 1M-vertex cube (about 25 s a run)")
    a = ap.parse_args()
    work = tempfile.mkdtemp()
    with tarfile.open("/usr/share/doc/libcgal-dev/data.tar.gz") as t:
        for m in ("fandisk", "bunny00"):
            t.extract(f"data/meshes/{m}.off", work)
    cases = []
    for m in ("fandisk", "bunny00"):
        noisy = os.path.join(work, f"{m}_n0.2.off")
        subprocess.run([a.mrfmesh, "noise", os.path.join(work, "data", "meshes", m + ".off"), "-o", noisy, "--sigma",
                        "0.2", "--seed", "1", "-q"], check=True)
        cases.append((f"{m} 0.2", noisy, a.runs))
    if a.big:
        cube = os.path.join(work, "cube.ply")
        subprocess.run([a.mrfmesh, "generate", "cube", "--n", "408", "-o", cube, "-q"], check=True)
        subprocess.run([a.mrfmesh, "noise", cube, "-o", cube, "--in-place", "--sigma", "0.2", "--seed", "1", "-q"], check=True)
        cases.append(("cube 1M 0.2", cube, max(1, min(a.runs, 3))))
    exes = [("default", a.mrfmesh)] + ([("baseline", a.baseline)] if a.baseline else [])
    print("| case | binary | wall s (median) | smooth s (median) | peak RSS MB | wall ratio to baseline |")
    print("|---|---|---|---|---|---|")
    for name, inp, runs in cases:
        med = {}
        for k, exe in exes:
            # Interleaved runs would be fairer on a busy machine; a warm-up run first.
            run(exe, inp, os.path.join(work, "out.ply"))
            r = [run(exe, inp, os.path.join(work, "out.ply")) for _ in range(runs)]
            med[k] = statistics.median(x[0] for x in r)
            ratio = f"{med[k] / med['baseline']:.2f}" if k == "default" and "baseline" in med else ""
            print(f"| {name} | {k} | {med[k]:.3f} | {statistics.median(x[1] for x in r):.3f} | "
                  f"{max(x[2] for x in r) / 1024:.0f} | {ratio} |", flush=True)
        if "baseline" in med:
            print(f"| {name} | ratio default / baseline | {med['default'] / med['baseline']:.2f} | | | |")


if __name__ == "__main__":
    main()
