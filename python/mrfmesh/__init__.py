"""mrfmesh: feature-preserving mesh denoising and ridge detection with Markov Random Fields
(V. Andersen, *Smoothing 3D Meshes using Markov Random Fields*, 2007).

Meshes are numpy arrays: ``V`` float64 of shape (n, 3) (positions) and ``F`` integer of shape
(m, 3) (0-based vertex indices of each triangle, counter-clockwise seen from outside). Every
function mirrors a subcommand of the ``mrfmesh`` command line, with the same option names
(``--sigma-n`` is ``sigma_n``, ``--lambda`` is ``lambda_``) and defaults, and gives the same
result for the same input, options and seed::

    import mrfmesh
    V, F = mrfmesh.read("scan.ply")
    W = mrfmesh.smooth(V, F)                              # mrfmesh smooth scan.ply -o ...
    W, edges, labels = mrfmesh.smooth(V, F, return_labels=True)
    mrfmesh.write("clean.ply", W, F)

Errors: :class:`InputError` (a file or mesh that cannot be used) and :class:`UsageError`
(an option outside its domain), both subclasses of ``ValueError``. The C++ work runs with the
GIL released, so several meshes can be processed by Python threads at once.

Pictures: :mod:`mrfmesh.render` (matplotlib, headless).
"""

import math as _math

import numpy as _np

from . import _mrfmesh
from ._mrfmesh import InputError, UsageError

__all__ = ["smooth", "ridges", "noise", "compare", "generate", "read", "write", "read_labels", "write_labels",
           "unique_edges", "presets", "edge_method_names", "estimate_noise", "InputError", "UsageError"]
__version__ = "0.1.0"

InputError.__doc__ = "A file or mesh that cannot be used (the CLI's exit code 1). A ValueError."
UsageError.__doc__ = "An option outside its domain or an unknown name (the CLI's exit code 2). A ValueError."

_DEG = _math.pi / 180.0


def _vertices(V, name="V"):
    try:
        V = _np.ascontiguousarray(V, dtype=_np.float64)
    except (TypeError, ValueError) as e:
        raise InputError(f"{name} must be a numeric n x 3 array: {e}") from None
    if V.ndim != 2 or V.shape[1] != 3:
        raise InputError(f"{name} must be an n x 3 array, got shape {V.shape}")
    if not _np.isfinite(V).all():
        raise InputError(f"{name} has a NaN or infinite coordinate (row {int(_np.argwhere(~_np.isfinite(V))[0][0])})")
    return V


def _triangles(F, n, name="F"):
    F = _np.asarray(F)
    if F.size == 0:
        F = _np.zeros((0, 3), dtype=_np.int32)
    if F.dtype.kind not in "iu":
        raise InputError(f"{name} must be an integer array, got dtype {F.dtype}")
    if F.ndim != 2 or F.shape[1] != 3:
        raise InputError(f"{name} must be an m x 3 array of vertex indices, got shape {F.shape}")
    if F.size and (F.min() < 0 or F.max() >= n):
        bad = F.min() if F.min() < 0 else F.max()
        raise InputError(f"{name} refers to vertex {bad}, but V has {n} rows (indices are 0-based)")
    return _np.ascontiguousarray(F, dtype=_np.int32)


def _mesh(V, F, vname="V", fname="F"):
    V = _vertices(V, vname)
    return V, _triangles(F, V.shape[0], fname)


def _choice(name, value, choices):
    if value not in choices:
        raise UsageError(f"{name} must be one of {', '.join(map(str, choices))}; got {value!r}")
    return value


def _number(name, value, lo=None, hi=None, positive=False):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise UsageError(f"{name} must be a number, got {value!r}") from None
    if not _math.isfinite(x) or (positive and x <= 0) or (lo is not None and x < lo) or (hi is not None and x > hi):
        rng = "> 0" if positive else ""
        if lo is not None:
            rng += f" >= {lo}"
        if hi is not None:
            rng += f" <= {hi}"
        raise UsageError(f"{name} = {value!r} is out of range: must be a finite number{rng}")
    return x


def _integer(name, value, lo=None):
    if isinstance(value, bool) or not isinstance(value, (int, _np.integer)):
        raise UsageError(f"{name} must be an integer, got {value!r}")
    if lo is not None and value < lo:
        raise UsageError(f"{name} = {value} is out of range: must be >= {lo}")
    return int(value)


# `mrfmesh smooth` options: the library's table (request_options.h), one row per keyword.
_OPTIONS = _mrfmesh.smooth_options()
_OPTION_NAMES = {row["name"] for row in _OPTIONS}


def presets():
    """The parameter sets of ``smooth(preset=...)`` / ``mrfmesh smooth --preset``: a dict from
    name ("thesis-11.5" ... "thesis-11.9", thesis Figs. 11.5-11.9) to the smooth() options it
    sets (angles in degrees). A preset also sets t0 = 0 and k = 1 unless they are given."""
    return _mrfmesh.presets()


def estimate_noise(V, F, *, threads=0):
    """The noise of a mesh from local cubic fits (the default's measurement, noise_estimate.h).

    Returns the standard deviation of the noise along the normal in mean edge lengths; 0 when
    the mesh shows none or is too small to tell (fewer than 10 disjoint fit patches, about
    200 vertices).
    """
    V, F = _mesh(V, F)
    return _mrfmesh.estimate_noise(V, F, _integer("threads", threads, 0))[0]


def edge_method_names():
    """Every accepted edge-process name (``ridges(method=...)``, ``smooth(edges=...)``)."""
    return list(_mrfmesh.edge_method_names())


def smooth(V, F, *, method=None, preset=None, return_labels=False, return_trace=False, **options):
    """Denoises a mesh while keeping its sharp features; ``mrfmesh smooth``.

    Returns the new positions (float64, n x 3, the input's vertex order). With
    ``return_labels=True`` returns ``(V, edges, labels)``: every edge (m x 2 int, v0 < v1,
    sorted) with its final label in [0, 1] (0 = ridge; detected when < 0.5). With
    ``return_trace=True`` the trace (a dict of numpy columns, the CSV columns of ``--trace``)
    is appended: ``(V, trace)`` or ``(V, edges, labels, trace)``.

    method: "auto" (default, no parameters needed): the noise is measured; the coupled MRF on
        face normals ("normal-field") is used where it explains the data within the noise, else
        "low-pass" (Taubin's filter bank, filter and iterations chosen by SURE; no options).
        Trace columns: round, phi0 (radians), normal_energy, ridge_edges, mean_displacement,
        normal_move (RMS move from the input along the normals, mean edge lengths).
    method="metropolis": the thesis's vertex process (ch. 6), defaults of thesis 7.1. Trace
        columns: sweep, temperature, likelihood, smoothness, total, accepted, accepted_fraction.
        With ``edges=METHOD`` (see edge_method_names()) the coupled model of thesis ch. 10;
        trace columns: sweep, likelihood, smoothness, sharpness, support, total,
        updated_vertices, changed_edges, detected, t_v, t_e.
    preset: "thesis-11.5" ... "thesis-11.9" (see presets()): the parameters of that thesis
        figure; implies method="metropolis"; options given explicitly override it.
    The options, their defaults and domains are listed below (from the library's table, the
    same as ``mrfmesh smooth --help``; ``early_stop=False`` is the CLI's --no-early-stop).

    An option of the other method, an unknown option or a value outside its domain raises
    UsageError; a mesh that cannot be used raises InputError.
    """
    V, F = _mesh(V, F)
    if "lambda" in options:  # smooth(V, F, **{"lambda": 0.2})
        options["lambda_"] = options.pop("lambda")
    for key in options:
        if key not in _OPTION_NAMES:
            raise TypeError(f"smooth() got an unexpected keyword argument {key!r}")
    # Names, domains, presets and which option belongs to which method: the library's rules.
    q = _mrfmesh.make_request("" if method is None else method, "" if preset is None else preset, options)
    if return_labels and not _mrfmesh.has_edge_process(q):
        if q.method == "low-pass":
            raise UsageError("return_labels needs an edge process: use method='auto' or 'normal-field'")
        raise UsageError("return_labels needs an edge process: give edges=METHOD or use method='normal-field'")
    W, edges, labels, trace, _info = _mrfmesh.smooth(V, F, q)
    out = (W,)
    if return_labels:
        out += (edges, labels)
    if return_trace:
        out += (trace,)
    return out[0] if len(out) == 1 else out


def _options_doc():
    import textwrap
    lines = []
    for row in _OPTIONS:
        facts = [row["kind"], f"default {row['default']}"] + ([row["domain"]] if row["domain"] else [])
        if row["choices"]:
            facts.append("one of " + "|".join(row["choices"]))
        text = f"``{row['name']}`` ({', '.join(facts)}): " + (f"{row['methods']}: " if row["methods"] else "") + row["help"]
        lines += textwrap.wrap(text, 96, initial_indent="    ", subsequent_indent="        ")
    return "\n" + "\n".join(lines) + "\n"


smooth.__doc__ += _options_doc()


_RIDGES = _mrfmesh.ridges_defaults()  # from EdgeOptions (one source with `mrfmesh ridges`)


def ridges(V, F, *, method="auto", phi0=None, theta0=None, beta=None, s=None, gamma=None, temperature=None, k=None,
           iterations=None, step=None, seed=None, threads=0, return_trace=False):
    """Detects ridges; ``mrfmesh ridges``.

    Returns ``(edges, labels)``: every edge (m x 2 int32, v0 < v1, sorted) and its label in
    [0, 1] (0 = ridge; an edge is detected when its label is < 0.5). With ``return_trace=True``
    also the trace dict.

    method: "auto" (default, no parameters): the ridges of the default denoiser's result (the
    edges its normal field labels ridges along which the denoised surface bends more than the
    field's feature threshold; none when it finds the surface smooth); trace: the normal
    field's rounds. Or one of edge_method_names(): the thesis's edge process on the fixed mesh,
    threshold, cutoff, support, or SHARPNESS-SUPPORT[-binary] ("linear" = linear-linear, the
    edge process of Fig. 11.5), with phi0 / theta0 in degrees (theta0 None: 90 for linear
    support, 40 for difference support), beta support weight, s, gamma steepness of h and g,
    temperature T_E of the first sweep with cooling k, iterations sweeps at most, step the
    Metropolis step of continuous labels, seed; those default to the values of
    ``mrfmesh ridges --help`` and are refused with "auto". Trace: sweep, temperature,
    sharpness, support, total, changed, flipped, detected. threads: 0 = all cores; the result
    does not depend on it.
    """
    V, F = _mesh(V, F)
    method = _choice("method", method, ["auto"] + edge_method_names())
    threads = _integer("threads", threads, 0)
    fixed = dict(phi0=phi0, theta0=theta0, beta=beta, s=s, gamma=gamma, temperature=temperature, k=k,
                 iterations=iterations, step=step, seed=seed)
    if method == "auto":
        for key, value in fixed.items():
            if value is not None:
                raise UsageError(f"{key} applies to the edge process (method='linear', ...), not to method='auto'")
        edges, labels, trace = _mrfmesh.default_ridges(V, F, threads)
        return (edges, labels, trace) if return_trace else (edges, labels)
    o = {key: (_RIDGES[key] if value is None and key in _RIDGES else value) for key, value in fixed.items()}
    th = None if o["theta0"] is None else _number("theta0", o["theta0"], lo=0.0, hi=180.0) * _DEG
    edges, labels, trace, _converged, _flickering = _mrfmesh.ridges(
        V, F, method, _number("phi0", o["phi0"], hi=180.0, positive=True) * _DEG, th, _number("beta", o["beta"], lo=0.0),
        _number("s", o["s"], positive=True), _number("gamma", o["gamma"], positive=True),
        _number("temperature", o["temperature"], lo=0.0), _number("k", o["k"], hi=1.0, positive=True),
        _integer("iterations", o["iterations"], 0), _number("step", o["step"], positive=True),
        _integer("seed", o["seed"], 0), threads)
    return (edges, labels, trace) if return_trace else (edges, labels)


def noise(V, F, sigma, *, seed=1, direction="iso"):
    """Returns V plus Gaussian noise of standard deviation ``sigma`` mean edge lengths
    (thesis 7.1); ``mrfmesh noise``. direction: "iso" (each coordinate) or "normal" (along the
    vertex normal). The noise of vertex i depends only on (seed, i)."""
    V, F = _mesh(V, F)
    return _mrfmesh.noise(V, F, _number("sigma", sigma, lo=0.0), _integer("seed", seed, 0),
                          _choice("direction", direction, ("iso", "normal")))


def compare(V_ref, F_ref, V, F=None):
    """Distances of a result (V, F; F defaults to F_ref) to a reference mesh, thesis App. B;
    ``mrfmesh compare --json``. Returns a dict: hausdorff, mean, rms (symmetric: the max of both
    directions) and the same divided by the reference's mean edge length (``*_l``),
    reference_mean_edge, result_to_reference and reference_to_result (dicts of the same keys),
    and with the same connectivity normal_error_deg and flipped_faces."""
    V_ref, F_ref = _mesh(V_ref, F_ref, "V_ref", "F_ref")
    V, F = _mesh(V, F_ref if F is None else F)
    return _mrfmesh.compare(V_ref, F_ref, V, F)


def generate(model, *, n=10, angle=60.0, return_labels=False):
    """A thesis test model; ``mrfmesh generate``. model: "cube" (n x n x n, Fig. 7.1), "ridge"
    (dihedral ``angle`` degrees, Figs. 7.13/7.14), "edgy" (Fig. 11.8), "zigzag" (Fig. 9.3),
    "sphere". Returns ``(V, F)``; with ``return_labels=True`` ``(V, F, edges, labels)``: the
    ground truth, every edge with label 0 on the model's ridges and 1 elsewhere."""
    _choice("model", model, ("cube", "ridge", "edgy", "zigzag", "sphere"))
    n = _integer("n", n, 1)
    if n > 1000:
        raise UsageError(f"n = {n} is out of range: must be <= 1000")
    V, F, edges, labels = _mrfmesh.generate(model, n, _number("angle", angle, lo=0.0, hi=179.0))
    return (V, F, edges, labels) if return_labels else (V, F)


# PLY types of attributes and their numpy dtypes (attributes.h).
_PLY_DTYPES = {"char": _np.int8, "uchar": _np.uint8, "short": _np.int16, "ushort": _np.uint16, "int": _np.int32,
               "uint": _np.uint32, "float": _np.float32, "double": _np.float64}


def _attributes_from_rows(rows):
    out = {"vertex": {}, "face": {}}
    for element, name, ply_type, count_type, values, offsets in rows:
        values = _np.asarray(values).astype(_PLY_DTYPES[ply_type])
        out[element][name] = values if offsets is None else (values, _np.asarray(offsets, dtype=_np.int64))
    return out


def _attributes_to_rows(attributes, n_vertices, n_faces):
    if attributes is None:
        return []
    if not isinstance(attributes, dict) or set(attributes) - {"vertex", "face", "obj"}:
        raise UsageError("attributes must be a dict with the keys 'vertex', 'face' and/or 'obj'")
    by_dtype = {_np.dtype(d): t for t, d in _PLY_DTYPES.items()}
    rows = []
    for element, n in (("vertex", n_vertices), ("face", n_faces)):
        for name, value in attributes.get(element, {}).items():
            offsets = None
            if isinstance(value, tuple):  # a list property: (values, offsets)
                value, offsets = value
                offsets = _np.asarray(offsets, dtype=_np.int64)
                if offsets.ndim != 1 or len(offsets) != n + 1:
                    raise InputError(f"{element} attribute {name!r}: offsets must have {n + 1} entries")
            value = _np.asarray(value)
            if value.dtype not in by_dtype:
                value = value.astype(_np.float64)
            if value.ndim != 1 or (offsets is None and len(value) != n):
                raise InputError(f"{element} attribute {name!r} must be one value per {element} ({n}), got shape {value.shape}")
            count_type = "" if offsets is None else ("uchar" if len(offsets) < 2 or _np.diff(offsets).max() < 256 else "int")
            rows.append((element, str(name), by_dtype[value.dtype], count_type, value.astype(_np.float64),
                         None if offsets is None else offsets.astype(_np.int32)))
    return rows


def read(path, *, return_report=False, attributes=False):
    """Reads and validates a mesh (OBJ, OFF, PLY, STL by extension; polygons are
    triangulated). Returns ``(V, F)``; with ``attributes=True`` ``(V, F, attributes)``; with
    ``return_report=True`` the report dict is appended: repairs (list of what was repaired),
    vertices_renumbered (bool). Raises InputError naming the file and the problem when it
    cannot be used (docs/input.md).

    attributes: what the file carries besides positions and faces (PLY: every other vertex and
    face property), ``{"vertex": {name: array}, "face": {name: array}}``, each array one value
    per vertex / face in the dtype of the file's type (uchar -> uint8, float -> float32, ...);
    a list property is a pair ``(values, offsets)``, element i holding
    ``values[offsets[i]:offsets[i + 1]]``. An OBJ adds ``"obj"``: ``texcoords`` (k x 3),
    ``texcoord_dims``, ``corner_texcoords`` (m x 3 indices into texcoords, -1 none, or None),
    ``normals`` (the file had vn; written again, recomputed) and ``statements`` (mtllib, usemtl,
    g, o, s as ``(faces before it, text)``). They follow the repairs (a split vertex's copy has
    its values, each triangle of a polygon the polygon's, each corner its texture coordinate)."""
    V, F, repairs, renumbered, rows, obj = _mrfmesh.read(str(path), bool(attributes))
    if attributes:
        found = _attributes_from_rows(rows)
        if obj is not None:
            found["obj"] = obj
    out = (V, F) + ((found,) if attributes else ())
    if return_report:
        out += ({"repairs": list(repairs), "vertices_renumbered": renumbered},)
    return out


def write(path, V, F, *, encoding=None, attributes=None):
    """Writes a mesh, the format from the extension, atomically (temporary file + rename).
    encoding: None (binary PLY with exact float64 and binary STL; OBJ/OFF text, exact),
    "ascii" or "binary". attributes: as read(..., attributes=True) returns them; PLY writes
    each with the type of its dtype (normals nx, ny, nz recomputed from V and F); other formats
    hold some (OBJ: vertex colours; OFF: vertex normals, colours, s t and face colours) and
    refuse the rest (UsageError names them). Raises InputError when the file cannot be written."""
    V, F = _mesh(V, F)
    rows = _attributes_to_rows(attributes, V.shape[0], F.shape[0])
    obj = None if attributes is None else attributes.get("obj")
    dropped = _mrfmesh.attributes_dropped(str(path), rows, obj)
    if dropped:
        raise UsageError(f"{path}: this format cannot hold these attributes (PLY holds every one): {dropped}")
    _mrfmesh.write(str(path), V, F, "" if encoding is None else _choice("encoding", encoding, ("ascii", "binary")), rows,
                   obj)


def unique_edges(F, num_vertices=None):
    """Every undirected edge of F once as (lo, hi), sorted (m x 2 int32): the order of the
    edges/labels returned by smooth() and ridges()."""
    F = _np.asarray(F)
    n = int(F.max()) + 1 if num_vertices is None and F.size else (num_vertices or 0)
    return _mrfmesh.unique_edges(_triangles(F, n), n)


def read_labels(path):
    """Reads an edge-labels CSV ("v0,v1,label", as written by --labels): ``(edges, labels)``."""
    return _mrfmesh.read_labels(str(path))


def write_labels(path, edges, labels):
    """Writes edges (m x 2) and labels (m) as the CSV of ``--labels`` ("v0,v1,label")."""
    _mrfmesh.write_labels(str(path), _np.asarray(edges, dtype=_np.int32), _np.asarray(labels, dtype=_np.float64))
