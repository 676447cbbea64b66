#!/usr/bin/python3
"""The default's choice of model against the two models forced (issue 13, point 9).

Every mesh of Debian's libcgal-demo data with at least --min-vertices vertices, with noise of
each --levels sigma (mean edge lengths; --kind iso: isotropic Gaussian, `mrfmesh noise`, seed 5;
--kind normal: Gaussian along the vertex normals, made as bench/generalize.py makes it), is smoothed
three times: by the default, by `--method normal-field` and by `--method low-pass`. Prints the
cases where the model the default did not take is better on both metrics (MAD and mean, as
`mrfmesh compare`) than the default's result: a wrong choice. Then per level how many cases
the default took each model in, and how many of its choices were wrong. (The normal field
forced here runs without the default's noise ball and step 0, so where the default takes it
the two differ by a little; that is not counted.)

  /usr/bin/python3 bench/model_choice.py [--mrfmesh build/mrfmesh] [--levels 0.1,0.2,0.3]
"""
import argparse, os, subprocess, sys, tarfile, tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import generalize  # noqa: E402  (its OFF reader and writer, normals and mean edge length)
CGAL_TAR = "/usr/share/doc/libcgal-dev/data.tar.gz"


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--mrfmesh", default=os.path.join(os.path.dirname(HERE), "build", "mrfmesh"))
    ap.add_argument("--levels", default="0.1,0.2,0.3")
    ap.add_argument("--min-vertices", type=int, default=200)
    ap.add_argument("--kind", choices=["iso", "normal"], default="iso")
    a = ap.parse_args()
    exe = a.mrfmesh
    work = tempfile.mkdtemp()
    with tarfile.open(CGAL_TAR) as t:
        members = [m for m in t.getmembers() if m.name.startswith("data/meshes/") and m.isfile()]
        t.extractall(work, members)
    counts = {}
    print("| case | vertices | input MAD / mean | default (model) | normal field | low-pass | better on both |")
    print("|---|---|---|---|---|---|---|")
    for name in sorted(os.listdir(os.path.join(work, "data", "meshes"))):
        gt = os.path.join(work, name + ".gt.off")
        if run([exe, "convert", os.path.join(work, "data", "meshes", name), "-o", gt, "-q"]).returncode != 0:
            continue
        with open(gt) as f:
            f.readline()
            nv = int(f.readline().split()[0])
        if nv < a.min_vertices:
            continue
        for level in a.levels.split(","):
            inp = os.path.join(work, f"{name}.{level}.in.off")
            if a.kind == "iso":
                run([exe, "noise", gt, "-o", inp, "--sigma", level, "--seed", "5", "-q"])
            else:
                V, F = generalize.read_off(gt)
                rng = np.random.default_rng(5)
                N = generalize.vertex_normals(V, F)
                generalize.write_off(inp, V + rng.normal(0, float(level) * generalize.mean_edge(V, F), len(V))[:, None] * N, F)
            res = {}
            model = "?"
            for method in ("auto", "normal-field", "low-pass"):
                out = os.path.join(work, f"{name}.{level}.{method}.off")
                p = run([exe, "smooth", inp, "-o", out, "--method", method])
                if p.returncode != 0:
                    break
                res[method] = generalize.measure(exe, gt, out)
                if method == "auto":
                    model = "normal-field" if "; normal-field" in p.stderr + p.stdout else "low-pass" if "low-pass" in p.stderr + p.stdout else "unchanged"
            if len(res) < 3:
                continue
            c = counts.setdefault(level, {"cases": 0, "normal-field": 0, "low-pass": 0, "unchanged": 0, "beaten": 0})
            c["cases"] += 1
            c[model] += 1
            d = res["auto"]
            other = {"normal-field": "low-pass", "low-pass": "normal-field"}.get(model)
            beaten = [other] if other and res[other][0] < d[0] and res[other][1] < d[1] else []
            if beaten:
                c["beaten"] += 1
                i = generalize.measure(exe, gt, inp)
                cell = lambda m: f"{res[m][0]:.2f} / {res[m][1]:.4f}"
                print(f"| {name} {level} | {nv} | {i[0]:.2f} / {i[1]:.4f} | {cell('auto')} ({model}) | {cell('normal-field')} | "
                      f"{cell('low-pass')} | {', '.join(beaten)} |", flush=True)
    print()
    for level, c in counts.items():
        print(f"sigma {level}: {c['cases']} cases; the default took the normal field in {c['normal-field']}, the low-pass in "
              f"{c['low-pass']}, left {c['unchanged']} unchanged; the other model was better on both in {c['beaten']}")


if __name__ == "__main__":
    main()
