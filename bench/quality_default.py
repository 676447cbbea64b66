#!/usr/bin/python3
"""The default on every kind of mesh: the 27 development cases of ../shared/quality.

Makes the inputs with ../shared/quality/make_inputs.sh (the files the peers' numbers in its
reference.csv were measured on), runs `mrfmesh smooth IN -o OUT` (the default, no options) on
each, evaluates input and result with `mrfmesh compare`, and prints per case: MAD (mean face
normal error, degrees) and mean (symmetric mean distance, mean edge lengths) of the input, of
the default and of the best peer (lowest MAD, lowest mean: often two peers), how many of the
peers are better on both metrics, the model the default chose and its wall time; then the
counts of issue 13 (no harm, not dominated, best on both, within 1.5x of both lowest values).

  /usr/bin/python3 bench/quality_default.py [--mrfmesh build/mrfmesh] [--quality DIR] [--data DIR]
"""
import argparse, csv, json, os, re, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def measure(exe, gt, mesh):
    out = subprocess.run([exe, "compare", gt, mesh, "--json"], capture_output=True, text=True, check=True)
    d = json.loads(out.stdout)
    return d["normal_error_deg"], d["mean_l"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mrfmesh", default=os.path.join(ROOT, "build", "mrfmesh"))
    ap.add_argument("--quality", default=os.path.join(ROOT, "..", "shared", "quality"),
                    help="folder with make_inputs.sh and reference.csv")
    ap.add_argument("--data", default=os.path.join(tempfile.gettempdir(), "mrfmesh-quality-data"))
    a = ap.parse_args()
    if not os.path.exists(os.path.join(a.data, "in", "fandisk_n0.3.off")):
        subprocess.run(["bash", os.path.join(a.quality, "make_inputs.sh"), a.data], check=True, stdout=subprocess.DEVNULL)
    peers = {}
    for r in csv.DictReader(open(os.path.join(a.quality, "reference.csv"))):
        if r["method"] != "noisy":
            peers.setdefault((r["model"], r["sigma"]), []).append((float(r["mad_deg"]), float(r["mean_l"]), r["method"]))
    out_dir = tempfile.mkdtemp()
    rows, counts = [], dict(harm=0, nondom=0, best=0, within=0)
    print("| case | input MAD / mean | default MAD / mean | best peer MAD (method) | best peer mean (method) "
          "| peers better on both | model | wall s |")
    print("|---|---|---|---|---|---|---|---|")
    for name in sorted(os.listdir(os.path.join(a.data, "in"))):
        model, sigma = name[:-4].rsplit("_n", 1)
        gt, inp, res = (os.path.join(a.data, "gt", model + ".off"), os.path.join(a.data, "in", name),
                        os.path.join(out_dir, name))
        t = time.perf_counter()
        run = subprocess.run([a.mrfmesh, "smooth", inp, "-o", res], capture_output=True, text=True, check=True)
        wall = time.perf_counter() - t
        chosen = re.search(r"; ([a-z-]+)", run.stderr)
        n_mad, n_mean = measure(a.mrfmesh, gt, inp)
        mad, mean = measure(a.mrfmesh, gt, res)
        ps = peers[(model, sigma)]
        bm, bd = min(ps), min(ps, key=lambda p: p[1])
        dom = sum(1 for pa, pd, _ in ps if pa < mad and pd < mean)
        harm = not (mad < n_mad and mean < n_mean)
        best = mad <= bm[0] and mean <= bd[1]
        within = mad <= 1.5 * bm[0] and mean <= 1.5 * bd[1]
        counts["harm"] += harm
        counts["nondom"] += dom == 0
        counts["best"] += best
        counts["within"] += within
        flag = " **best**" if best else (" HARM" if harm else "")
        print(f"| {model} {sigma} | {n_mad:.2f} / {n_mean:.3f} | {mad:.2f} / {mean:.3f}{flag} | {bm[0]:.2f} ({bm[2]}) "
              f"| {bd[1]:.3f} ({bd[2]}) | {dom} | {chosen.group(1) if chosen else '?'} | {wall:.2f} |", flush=True)
    n = len(os.listdir(os.path.join(a.data, "in")))
    print(f"\nno harm (MAD and mean below the input's): {n - counts['harm']} of {n}")
    print(f"not dominated (no peer better on both): {counts['nondom']} of {n}")
    print(f"best on both (MAD <= lowest peer MAD and mean <= lowest peer mean): {counts['best']} of {n}")
    print(f"within 1.5x of both lowest peer values: {counts['within']} of {n}")


if __name__ == "__main__":
    main()
