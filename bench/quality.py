#!/usr/bin/python3
"""Quality benchmark: mrfmesh against peer denoisers, one table, one run.

Inputs: the 10x10x10 cube (mrfmesh generate cube) and fandisk (Debian libcgal-demo data),
each with isotropic Gaussian noise of sigma = 0.1, 0.2, 0.3 mean edge lengths (seed 1).
Rows per case: the noisy input; the five pure priors (metropolis vertex process); the thesis
presets; the default (`mrfmesh smooth IN -o OUT`); MeshLab (meshlabserver under xvfb-run:
Taubin, HC Laplacian, TwoStep, each at its defaults) and Open3D Taubin (its default of one
iteration, and ten iterations). See bench/README.md, "Quality benchmark: mrfmesh against peer denoisers".

Run with Debian's python: /usr/bin/python3 bench/quality.py [--mrfmesh PATH] [--fandisk PATH]
Progress goes to stderr, the table to stdout.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PEERS_DIR = os.path.join(HERE, "peers")
CGAL_TAR = "/usr/share/doc/libcgal-dev/data.tar.gz"
FANDISK_MEMBER = "data/meshes/fandisk.off"
FANDISK_DEFAULT = "/tmp/cgaldata/" + FANDISK_MEMBER

SIGMAS = (0.1, 0.2, 0.3)
NOISE_SEED = 1
# Detection threshold of the dihedral angle (degrees) for ridge F1, per model. The cube's
# truth is mrfmesh's ground truth (its 120 ridge edges); fandisk's truth is the set of edges
# of the clean mesh whose dihedral angle exceeds the same 30 degrees.
RIDGE_THRESHOLD_DEG = {"cube": 60.0, "fandisk": 30.0}

# Best published feature-preserving denoisers at their defaults on such inputs (issue text):
# (mean normal error in degrees, symmetric mean distance in mean edge lengths).
TARGETS = {
    ("cube", 0.1): (0.49, 0.018),
    ("cube", 0.2): (2.18, 0.048),
    ("cube", 0.3): (12.1, 0.095),
    ("fandisk", 0.1): (1.62, 0.025),
    ("fandisk", 0.2): (3.79, 0.047),
    ("fandisk", 0.3): (10.3, 0.072),
}

PRIORS = ("curvature", "angle", "quadratic", "sqrt", "thresholded")
PRESETS = ("thesis-11.5", "thesis-11.6", "thesis-11.7", "thesis-11.9")
MESHLAB_FILTERS = (
    ("MeshLab Taubin", "meshlab_taubin.mlx", "lambda 0.5, mu -0.53, 10 steps"),
    ("MeshLab HC Laplacian", "meshlab_hc_laplacian.mlx", "1 iteration (no parameters)"),
    ("MeshLab TwoStep", "meshlab_twostep.mlx", "3 steps, 60 deg, 20 normal, 20 fit steps"),
)
OPEN3D_ITERATIONS = ((1, "its default"), (10, ""))

RUN_TIMEOUT_S = 600


# ----------------------------------------------------------------------------- mesh I/O

def read_off(path):
    """Small OFF reader: returns V (n x 3 float) and F (m x 3 int); polygons are fan-split,
    anything after a vertex's coordinates or a face's indices ([ST][C][N]OFF columns, colours)
    is ignored, '#' starts a comment."""
    with open(path, "r") as fh:
        lines = [ln.split("#", 1)[0].split() for ln in fh]
    lines = [ln for ln in lines if ln]
    if not lines or not lines[0][0].endswith("OFF"):
        raise ValueError(f"{path}: not an OFF file")
    head = lines[0][1:] if len(lines[0]) > 1 else None
    pos = 1
    if head is None:
        head, pos = lines[1], 2
    nv, nf = int(head[0]), int(head[1])
    V = np.array([ln[:3] for ln in lines[pos:pos + nv]], dtype=float).reshape(nv, 3)
    pos += nv
    tris = []
    for ln in lines[pos:pos + nf]:
        k = int(ln[0])
        idx = [int(t) for t in ln[1:1 + k]]
        for j in range(1, k - 1):
            tris.append((idx[0], idx[j], idx[j + 1]))
    if len(V) != nv or len(lines) < pos + nf:
        raise ValueError(f"{path}: truncated OFF file")
    F = np.array(tris, dtype=np.int64).reshape(-1, 3)
    return V, F


def write_off(path, V, F):
    with open(path, "w") as fh:
        fh.write(f"OFF\n{len(V)} {len(F)} 0\n")
        for x, y, z in V:
            fh.write(f"{x!r} {y!r} {z!r}\n")
        for a, b, c in F:
            fh.write(f"3 {a} {b} {c}\n")


# ----------------------------------------------------------------------------- geometry

def face_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    length = np.linalg.norm(n, axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        n = np.where(length > 0, n / np.where(length > 0, length, 1), 0.0)
    return n


def interior_edges(F, nv):
    """Edges shared by exactly two faces: keys v0*nv+v1 (v0<v1) and the two faces."""
    a = F.reshape(-1)
    b = F[:, [1, 2, 0]].reshape(-1)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    keys = lo * nv + hi
    faces = np.repeat(np.arange(len(F)), 3)
    order = np.argsort(keys, kind="stable")
    keys, faces = keys[order], faces[order]
    uniq, start, count = np.unique(keys, return_index=True, return_counts=True)
    two = count == 2  # boundary (1) and non-manifold (>2) edges carry no dihedral angle
    s = start[two]
    return uniq[two], faces[s], faces[s + 1]


def dihedral_deg(V, F):
    """Angle between the normals of the two faces of every interior edge (0 = flat)."""
    keys, f1, f2 = interior_edges(F, len(V))
    n = face_normals(V, F)
    dots = np.clip(np.einsum("ij,ij->i", n[f1], n[f2]), -1.0, 1.0)
    return keys, np.degrees(np.arccos(dots))


def f1_score(detected, truth):
    tp = np.intersect1d(detected, truth).size
    if tp == 0:
        return 0.0
    p, r = tp / detected.size, tp / truth.size
    return 2 * p * r / (p + r)


def normal_error_and_flips(V_ref, V_res, F):
    n_ref, n_res = face_normals(V_ref, F), face_normals(V_res, F)
    dots = np.einsum("ij,ij->i", n_ref, n_res)
    ang = np.degrees(np.arccos(np.clip(dots, -1.0, 1.0)))
    # Zero-area faces have the zero normal: angle 0, not flipped (as mrfmesh compare).
    zero = (np.abs(n_ref).sum(1) == 0) | (np.abs(n_res).sum(1) == 0)
    ang[zero] = 0.0
    return float(ang.mean()), int((dots < 0).sum())


def read_labels_csv(path, nv):
    """mrfmesh label CSV (header v0,v1,label): keys of the edges with label < 0.5."""
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    v0 = np.minimum(data[:, 0], data[:, 1]).astype(np.int64)
    v1 = np.maximum(data[:, 0], data[:, 1]).astype(np.int64)
    return np.unique((v0 * nv + v1)[data[:, 2] < 0.5])


# ----------------------------------------------------------------------------- running

def log(msg):
    print(msg, file=sys.stderr, flush=True)


def run(cmd, timeout=RUN_TIMEOUT_S):
    """Run a whole process; returns (returncode, wall seconds, stderr + stdout text)."""
    t0 = time.perf_counter()
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return -1, time.perf_counter() - t0, f"timed out after {timeout} s"
    except OSError as e:
        return -1, time.perf_counter() - t0, str(e)
    return p.returncode, time.perf_counter() - t0, (p.stderr or "") + (p.stdout or "")


def last_line(text):
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    return lines[-1] if lines else "(no message)"


def first_line(text):
    for line in text.splitlines():
        if line.strip():
            return line.strip()
    return "(no message)"


class Notes:
    """Reasons for n/a and other remarks, each printed once."""

    def __init__(self):
        self.items = []
        self.keys = set()

    def add(self, text, key=None):
        """Keep text unless a note with the same key (default: the text) was kept."""
        key = text if key is None else key
        if key not in self.keys:
            self.keys.add(key)
            self.items.append(text)


class Bench:
    def __init__(self, args, work):
        self.args = args
        self.work = work
        self.mrf = args.mrfmesh
        self.notes = Notes()
        self.method_flag = True  # cleared when smooth rejects --method
        self.labels_supported = False
        self.labels_rejected = set()  # rows (e.g. "prior angle") whose smooth rejects --labels
        self.labels_rejected_by_kind = {}
        self.labels_reject_msg = {}
        self.meshlab_ok = None   # None = not tried yet
        self.load_start = os.getloadavg()[0]
        self.open3d_ok = None

    # -- helpers -------------------------------------------------------------------------

    def timed(self, make_cmd, out_path):
        """Run make_cmd(out) `repeats` times; keep the first output at out_path.
        Returns (ok, median wall time, message)."""
        times = []
        for i in range(self.args.repeats):
            out = out_path if i == 0 else out_path + f".rep{i}.off"
            rc, dt, msg = run(make_cmd(out, i))
            if rc != 0 or not os.path.exists(out):
                if i == 0:
                    return False, None, f"exit {rc}: {first_line(msg)}"
                self.notes.add(f"a timing repeat failed ({first_line(msg)}); median of fewer "
                               "runs", key="repeat")
                break
            times.append(dt)
            if i > 0:
                os.remove(out)
        return True, statistics.median(times), ""

    # -- mrfmesh -------------------------------------------------------------------------

    def probe_mrfmesh(self):
        if not (os.path.isfile(self.mrf) and os.access(self.mrf, os.X_OK)):
            sys.exit(f"mrfmesh binary not found or not executable: {self.mrf} (use --mrfmesh)")
        rc, _, msg = run([self.mrf, "smooth", "--help"])
        if rc == 0 and "--labels" in msg:
            self.labels_supported = True
        rc, _, ver = run([self.mrf, "--version"])
        return first_line(ver) if rc == 0 else "unknown version"

    def mrf_smooth(self, noisy, out, extra, labels_out, kind, row):
        """Run `mrfmesh smooth noisy -o out EXTRA...` (with --labels when smooth has it and
        this kind of row accepts it); returns (ok, time, message, labels CSV or None)."""
        def make(with_labels):
            def cmd(o, i):
                c = [self.mrf, "smooth", noisy, "-o", o, "-q"] + extra
                if self.args.threads is not None:
                    c += ["--threads", str(self.args.threads)]
                if with_labels:
                    c += ["--labels", labels_out if i == 0 else labels_out + f".rep{i}"]
                return c
            return cmd

        use_labels = self.labels_supported and row not in self.labels_rejected
        ok, t, msg = self.timed(make(use_labels), out)
        if not ok and use_labels:
            ok2, t2, msg2 = self.timed(make(False), out)
            if ok2:
                self.labels_rejected.add(row)
                self.labels_rejected_by_kind.setdefault(kind, []).append(row)
                self.labels_reject_msg.setdefault(kind, msg)
                use_labels = False
                ok, t, msg = ok2, t2, msg2
        for i in range(1, self.args.repeats):
            if os.path.exists(labels_out + f".rep{i}"):
                os.remove(labels_out + f".rep{i}")
        labels = labels_out if (ok and use_labels and os.path.exists(labels_out)) else None
        return ok, t, msg, labels

    def mrf_prior(self, noisy, out, prior, labels_out):
        if self.method_flag:
            extra = ["--method", "metropolis", "--prior", prior]
            ok, t, msg, lab = self.mrf_smooth(noisy, out, extra, labels_out, "prior",
                                              "prior " + prior)
            if ok:
                return ok, t, msg, lab
            ok2, t2, msg2, lab2 = self.mrf_smooth(noisy, out, ["--prior", prior], labels_out,
                                                  "prior", "prior " + prior)
            if ok2:
                self.method_flag = False
                self.notes.add(
                    f"`smooth --method metropolis` is rejected by this mrfmesh ({msg}); the "
                    "pure priors ran without --method (the current CLI's smooth is the "
                    "metropolis vertex process)")
                return ok2, t2, msg2, lab2
            return ok, t, msg, lab
        return self.mrf_smooth(noisy, out, ["--prior", prior], labels_out, "prior",
                               "prior " + prior)

    def mrf_compare(self, ref, res):
        p = subprocess.run([self.mrf, "compare", ref, res, "--json", "-q"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           timeout=RUN_TIMEOUT_S)
        if p.returncode != 0:
            raise RuntimeError(f"mrfmesh compare failed: {first_line(p.stderr + p.stdout)}")
        try:
            return json.loads(p.stdout)
        except ValueError as e:
            raise RuntimeError(f"mrfmesh compare printed no JSON ({e})")

    # -- peers ---------------------------------------------------------------------------

    def meshlab_available(self):
        if self.meshlab_ok is None:
            missing = [p for p in ("meshlabserver", "xvfb-run") if shutil.which(p) is None]
            scripts = [m for _, m, _ in MESHLAB_FILTERS
                       if not os.path.isfile(os.path.join(PEERS_DIR, m))]
            if missing:
                self.meshlab_ok = False
                self.notes.add(f"MeshLab rows n/a: {' and '.join(missing)} not installed "
                               "(Debian: apt-get install meshlab xvfb)")
            elif scripts:
                self.meshlab_ok = False
                self.notes.add(f"MeshLab rows n/a: filter scripts missing in {PEERS_DIR}: "
                               + ", ".join(scripts))
            else:
                self.meshlab_ok = True
        return self.meshlab_ok

    def meshlab(self, noisy, out, mlx):
        script = os.path.join(PEERS_DIR, mlx)

        def cmd(o, i):
            return ["xvfb-run", "-a", "meshlabserver", "-i", noisy, "-o", o, "-s", script]
        return self.timed(cmd, out)

    def open3d_available(self):
        if self.open3d_ok is None:
            rc, _, msg = run([sys.executable, "-c", "import open3d"])
            self.open3d_ok = rc == 0
            if not self.open3d_ok:
                self.notes.add(f"Open3D rows n/a: `import open3d` failed with {sys.executable} "
                               f"({last_line(msg)}; Debian: apt-get install python3-open3d)")
        return self.open3d_ok

    def open3d(self, noisy, out, iterations):
        def cmd(o, i):
            return [sys.executable, os.path.abspath(__file__), "--open3d-worker", noisy, o,
                    str(iterations)]
        return self.timed(cmd, out)

    # -- inputs --------------------------------------------------------------------------

    def fandisk_path(self):
        path = self.args.fandisk
        if os.path.exists(path):
            return path
        if path == FANDISK_DEFAULT and os.path.exists(CGAL_TAR):
            log(f"extracting {FANDISK_MEMBER} from {CGAL_TAR}")
            root = FANDISK_DEFAULT[: -len(FANDISK_MEMBER)]
            os.makedirs(root, exist_ok=True)
            with tarfile.open(CGAL_TAR, "r:gz") as tar:
                tar.extract(tar.getmember(FANDISK_MEMBER), root)
            return path
        return None

    def prepare_models(self):
        """Clean reference (re-encoded by mrfmesh convert) and ridge truth per model."""
        models = {}
        if "cube" in self.args.models:
            ref = os.path.join(self.work, "cube.off")
            truth_csv = os.path.join(self.work, "cube_truth.csv")
            rc, _, msg = run([self.mrf, "generate", "cube", "-o", ref, "--labels", truth_csv, "-q"])
            if rc != 0:
                sys.exit(f"mrfmesh generate cube failed: {first_line(msg)}")
            V, F = read_off(ref)
            truth = read_labels_csv(truth_csv, len(V))
            models["cube"] = (ref, V, F, truth, "mrfmesh generate cube --labels (label 0)")
        if "fandisk" in self.args.models:
            src = self.fandisk_path()
            if src is None:
                if self.args.fandisk != FANDISK_DEFAULT:
                    why = f"(only the default path {FANDISK_DEFAULT} is extracted from {CGAL_TAR})"
                else:
                    why = f"and {CGAL_TAR} is missing (Debian: apt-get install libcgal-demo)"
                self.notes.add(f"fandisk skipped: {self.args.fandisk} not found {why}")
            else:
                ref = os.path.join(self.work, "fandisk.off")
                rc, _, msg = run([self.mrf, "convert", src, "-o", ref, "-q"])
                if rc != 0:
                    sys.exit(f"mrfmesh convert {src} failed: {first_line(msg)}")
                V, F = read_off(ref)
                V0, F0 = read_off(src)
                if V0.shape != V.shape or not np.array_equal(F0, F):
                    self.notes.add("mrfmesh convert changed fandisk's connectivity; the "
                                   "converted mesh is the reference")
                keys, ang = dihedral_deg(V, F)
                truth = keys[ang > RIDGE_THRESHOLD_DEG["fandisk"]]
                models["fandisk"] = (ref, V, F, truth,
                                     "edges of the clean mesh with dihedral angle > 30 deg")
        return models

    # -- evaluation ----------------------------------------------------------------------

    def evaluate(self, model, ref, Vref, Fref, truth, result, labels_csv):
        row = {"nerr": None, "mean": None, "haus": None, "f1": None, "f1l": None,
               "flips": None}
        c = self.mrf_compare(ref, result)
        row["mean"], row["haus"] = c.get("mean_l"), c.get("hausdorff_l")
        try:
            V, F = read_off(result)
        except (ValueError, IndexError) as e:
            self.notes.add(f"could not read {os.path.basename(result)} ({e}): F1 n/a")
            return row
        shared = V.shape == Vref.shape and np.array_equal(F, Fref)
        if not shared:
            row["shared"] = False
            return row
        nerr_py, flips_py = normal_error_and_flips(Vref, V, F)
        row["nerr"] = c.get("normal_error_deg", nerr_py)
        if "normal_error_deg" in c and abs(c["normal_error_deg"] - nerr_py) > 1e-3:
            self.notes.add("mrfmesh compare's normal error differs from this script's "
                           f"({c['normal_error_deg']:.4f} vs {nerr_py:.4f} on "
                           f"{os.path.basename(result)}); the table shows compare's", key="nerr-diff")
        if "flipped_faces" in c:
            row["flips"] = c["flipped_faces"]
        else:
            row["flips"] = flips_py
            self.notes.add("this mrfmesh compare prints no flipped_faces: flipped faces are "
                           "counted by the script (face normal at > 90 deg from the clean one)")
        keys, ang = dihedral_deg(V, F)
        row["f1"] = f1_score(keys[ang > RIDGE_THRESHOLD_DEG[model]], truth)
        if labels_csv:
            try:
                row["f1l"] = f1_score(read_labels_csv(labels_csv, len(V)), truth)
            except (ValueError, OSError) as e:
                self.notes.add(f"could not read the --labels CSV ({e}): F1(labels) n/a",
                               key="labels-csv")
        return row

    # -- one case ------------------------------------------------------------------------

    def case(self, model, sigma, models):
        ref, Vref, Fref, truth, _ = models[model]
        tag = f"{model}_s{sigma:g}"
        d = os.path.join(self.work, tag)
        os.makedirs(d, exist_ok=True)
        noisy = os.path.join(d, "noisy.off")
        rc, _, msg = run([self.mrf, "noise", ref, "-o", noisy, "--sigma", f"{sigma:g}",
                          "--seed", str(NOISE_SEED), "-q"])
        if rc != 0:
            sys.exit(f"mrfmesh noise failed: {first_line(msg)}")
        rows = []

        def add(name, group, ok, t, msg, out, labels=None):
            r = {"name": name, "group": group, "time": t, "ok": ok, "msg": msg}
            if ok:
                try:
                    r.update(self.evaluate(model, ref, Vref, Fref, truth, out, labels))
                except RuntimeError as e:
                    ok, msg = False, str(e)
                    r.update(ok=False, msg=msg)
                    self.notes.add(f"{name} n/a: {msg} ({tag})", key="eval-" + name)
                if r.get("shared") is False:
                    self.notes.add(f"{name} changed the vertex count or the faces "
                                   f"({tag}): normal error, flipped faces and F1 n/a, "
                                   "distances still shown", key="shared-" + name)
            rows.append(r)
            status = "ok" if ok else "n/a: " + msg
            log(f"  {tag:14s} {name:26s} {status}" + (f" ({t:.2f} s)" if t else ""))

        add("noisy input", "input", True, None, "", noisy)

        for prior in PRIORS:
            out = os.path.join(d, f"prior_{prior}.off")
            ok, t, msg, lab = self.mrf_prior(noisy, out, prior, out[:-4] + "_labels.csv")
            add(f"prior {prior}", "prior", ok, t, msg, out, lab)
        for preset in PRESETS:
            out = os.path.join(d, f"preset_{preset}.off")
            ok, t, msg, lab = self.mrf_smooth(noisy, out, ["--preset", preset],
                                              out[:-4] + "_labels.csv", "preset",
                                              "preset " + preset)
            if not ok:
                self.notes.add(f"preset rows n/a where smooth --preset exits non-zero "
                               f"(first: {preset}, {tag}: {msg})", key="preset")
            add(f"preset {preset}", "preset", ok, t, msg, out, lab)
        out = os.path.join(d, "default.off")
        ok, t, msg, lab = self.mrf_smooth(noisy, out, [], out[:-4] + "_labels.csv", "default",
                                          "default")
        if not ok:
            self.notes.add(f"default row n/a where `mrfmesh smooth IN -o OUT` fails "
                           f"(first: {tag}: {msg})", key="default")
        add("DEFAULT (smooth)", "default", ok, t, msg, out, lab)

        for name, mlx, _ in MESHLAB_FILTERS:
            out = os.path.join(d, mlx.replace(".mlx", ".off"))
            if self.meshlab_available():
                ok, t, msg = self.meshlab(noisy, out, mlx)
                if not ok:
                    self.notes.add(f"{name} n/a (first: {tag}: {msg})", key=name)
            else:
                ok, t, msg = False, None, "MeshLab not available"
            add(name, "peer", ok, t, msg, out)
        for iters, why in OPEN3D_ITERATIONS:
            name = f"Open3D Taubin {iters} it" + ("" if iters == 1 else "s")
            out = os.path.join(d, f"open3d_taubin_{iters}.off")
            if self.open3d_available():
                ok, t, msg = self.open3d(noisy, out, iters)
                if not ok:
                    self.notes.add(f"{name} n/a (first: {tag}: {msg})", key=name)
            else:
                ok, t, msg = False, None, "Open3D not available"
            add(name, "peer", ok, t, msg, out)

        # Note when the default is the very same output as a pure prior (same bytes).
        default_out = os.path.join(d, "default.off")
        if os.path.exists(default_out):
            with open(default_out, "rb") as fh:
                dbytes = fh.read()
            for prior in PRIORS:
                p = os.path.join(d, f"prior_{prior}.off")
                if os.path.exists(p):
                    with open(p, "rb") as fh:
                        if fh.read() == dbytes:
                            typical = (": the default is still the thesis's typical "
                                       "smoothing" if prior == "curvature" else "")
                            self.notes.add(f"the default's output is byte-identical to prior "
                                           f"{prior}'s (e.g. {tag}){typical}",
                                           key="same-" + prior)
        return rows


# ----------------------------------------------------------------------------- report

def fmt(v, spec, width):
    if v is None:
        return "n/a".rjust(width)
    return format(v, spec).rjust(width)


def best_peer(rows, key):
    peers = [r for r in rows if r["group"] == "peer" and r["ok"] and r.get(key) is not None]
    return min(peers, key=lambda r: r[key]) if peers else None


def print_report(bench, models, results, version, wall_total):
    a = bench.args
    built = time.strftime("%Y-%m-%d %H:%M", time.localtime(os.path.getmtime(a.mrfmesh)))
    print(f"mrfmesh quality benchmark - {a.mrfmesh} ({version}, built {built})")
    print(f"noise: isotropic Gaussian per coordinate, seed {NOISE_SEED}; quality from the first "
          f"run, time = median wall time of {a.repeats} whole-process runs (s); smooth threads: "
          + (str(a.threads) if a.threads is not None else "mrfmesh's default (all cores)"))
    print(f"load average (1 min) at start {bench.load_start:.2f}, at end "
          f"{os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    print("nerr: mean face-normal error (deg); mean / Haus: symmetric mean and Hausdorff "
          "distance in mean edge lengths of the clean mesh (mrfmesh compare); F1: ridge F1 "
          "of edges whose dihedral angle exceeds the model's threshold; F1(lab): F1 of "
          "smooth --labels (label < 0.5); flips: faces whose normal turned > 90 deg")
    for m, (ref, V, F, truth, how) in models.items():
        print(f"{m}: {len(V)} vertices, {len(F)} faces, {truth.size} truth ridge edges "
              f"({how}); detection threshold {RIDGE_THRESHOLD_DEG[m]:g} deg")
    show_lab = bench.labels_supported
    head = (f"{'method':26s} {'nerr':>7s} {'mean':>7s} {'Haus':>7s} {'F1':>6s}"
            + (f" {'F1(lab)':>7s}" if show_lab else "") + f" {'flips':>6s} {'time':>7s}")
    summary = []
    for (model, sigma), rows in results.items():
        print()
        print(f"== {model}, sigma {sigma:g} ==")
        print(head)
        print("-" * len(head))
        prev_group = None
        for r in rows:
            if prev_group is not None and r["group"] != prev_group:
                print()
            prev_group = r["group"]
            ok = r["ok"]
            line = (f"{r['name']:26s} "
                    f"{fmt(r.get('nerr') if ok else None, '.2f', 7)} "
                    f"{fmt(r.get('mean') if ok else None, '.4f', 7)} "
                    f"{fmt(r.get('haus') if ok else None, '.3f', 7)} "
                    f"{fmt(r.get('f1') if ok else None, '.3f', 6)}")
            if show_lab:
                line += f" {fmt(r.get('f1l') if ok else None, '.3f', 7)}"
            if r["group"] == "input":
                tcell = "-".rjust(7)
            else:
                tcell = fmt(r["time"] if ok else None, ".2f", 7)
            line += f" {fmt(r.get('flips') if ok else None, 'd', 6)} {tcell}"
            print(line)
        tn, tm = TARGETS[(model, sigma)]
        dflt = next(r for r in rows if r["group"] == "default")
        if dflt["ok"] and dflt.get("nerr") is not None and dflt.get("mean") is not None:
            bn, bm = dflt["nerr"] < tn, dflt["mean"] < tm
            verdict = ("BEATS BOTH" if bn and bm else
                       f"does not beat both (normal error {'beaten' if bn else 'NOT beaten'}, "
                       f"mean distance {'beaten' if bm else 'NOT beaten'})")
            print(f"target (best published): nerr {tn:g} / mean {tm:g}; default "
                  f"{dflt['nerr']:.2f} / {dflt['mean']:.4f}: {verdict}")
        else:
            verdict = "n/a"
            print(f"target (best published): nerr {tn:g} / mean {tm:g}; default n/a")
        summary.append((model, sigma, dflt, best_peer(rows, "nerr"), best_peer(rows, "mean"),
                        (tn, tm), verdict))

    print()
    print("== default vs best peer (best peer chosen separately per column) ==")
    h = (f"{'case':13s} {'default nerr/mean':>18s} {'best peer nerr':>30s} "
         f"{'best peer mean':>30s} {'target':>13s}  default beats")
    print(h)
    print("-" * len(h))
    for model, sigma, d, pn, pm, (tn, tm), verdict in summary:
        ds = (f"{d['nerr']:.2f} / {d['mean']:.4f}" if d["ok"] and d.get("nerr") is not None
              else "n/a")
        pns = f"{pn['nerr']:.2f} ({pn['name']})" if pn else "n/a"
        pms = f"{pm['mean']:.4f} ({pm['name']})" if pm else "n/a"
        beats = []
        if d["ok"] and d.get("nerr") is not None:
            beats.append("target: " + ("yes" if verdict == "BEATS BOTH" else "no"))
            if pn and pm:
                bp = d["nerr"] < pn["nerr"] and d["mean"] < pm["mean"]
                beats.append("best peers: " + ("yes" if bp else "no"))
        print(f"{model + ' ' + format(sigma, 'g'):13s} {ds:>18s} {pns:>30s} {pms:>30s} "
              f"{format(tn, 'g') + ' / ' + format(tm, 'g'):>13s}  {', '.join(beats) or 'n/a'}")

    print()
    print("Peers: " + "; ".join(f"{n}: {p}" for n, _, p in MESHLAB_FILTERS)
          + "; Open3D filter_smooth_taubin lambda 0.5, mu -0.53, 1 iteration (its default) "
          "and 10. MeshLab times include xvfb-run and meshlabserver start-up, Open3D times "
          "a python start-up and `import open3d`.")
    for kind, rows_ in bench.labels_rejected_by_kind.items():
        bench.notes.add(f"F1(labels) n/a for {', '.join(rows_)}: smooth rejects --labels "
                        f"there ({bench.labels_reject_msg[kind]})", key="labels-" + kind)
    if bench.notes.items:
        print("Notes:")
        for n in bench.notes.items:
            print(f"- {n}")
    print(f"total wall time {wall_total:.0f} s")


# ----------------------------------------------------------------------------- main

def open3d_worker(src, dst, iterations):
    import open3d as o3d
    V, F = read_off(src)
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(V),
                                     o3d.utility.Vector3iVector(F.astype(np.int32)))
    out = mesh.filter_smooth_taubin(number_of_iterations=iterations)
    write_off(dst, np.asarray(out.vertices), np.asarray(out.triangles))


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "--open3d-worker":
        open3d_worker(sys.argv[2], sys.argv[3], int(sys.argv[4]))
        return
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--mrfmesh", default="/work/main/build/mrfmesh", help="mrfmesh binary")
    ap.add_argument("--fandisk", default=FANDISK_DEFAULT,
                    help=f"fandisk OFF (default {FANDISK_DEFAULT}, extracted from {CGAL_TAR} "
                         "when missing)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per row for the median time")
    ap.add_argument("--models", nargs="+", choices=("cube", "fandisk"),
                    default=["cube", "fandisk"])
    ap.add_argument("--sigmas", nargs="+", type=float, default=list(SIGMAS),
                    choices=list(SIGMAS))
    ap.add_argument("--threads", type=int, help="pass --threads N to every mrfmesh smooth "
                    "(default: not passed, i.e. all cores)")
    ap.add_argument("--workdir", help="keep all meshes in this directory (default: a "
                                      "temporary directory, removed at the end)")
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error("--repeats must be >= 1")
    args.mrfmesh = os.path.abspath(args.mrfmesh)

    t0 = time.perf_counter()
    if args.workdir:
        os.makedirs(args.workdir, exist_ok=True)
        work = os.path.abspath(args.workdir)
    else:
        work = tempfile.mkdtemp(prefix="mrfmesh-quality-")
    try:
        bench = Bench(args, work)
        version = bench.probe_mrfmesh()
        models = bench.prepare_models()
        results = {}
        for model in ("cube", "fandisk"):
            if model not in models:
                continue
            for sigma in args.sigmas:
                log(f"{model}, sigma {sigma:g}")
                results[(model, sigma)] = bench.case(model, sigma, models)
        print_report(bench, models, results, version, time.perf_counter() - t0)
    finally:
        if not args.workdir:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
