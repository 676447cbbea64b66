"""Makes the build tree's package importable: <build>/python holds mrfmesh/ (the extension and
copies of python/mrfmesh/*.py). The build dir is $MRFMESH_BUILD_DIR, default <repo>/build
(what scripts/setup.sh builds); the CLI tests use <build>/mrfmesh."""
import os
import pathlib
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("MRFMESH_BUILD_DIR", REPO / "build")).resolve()
sys.path.insert(0, str(BUILD / "python"))

import mrfmesh  # noqa: E402

if not pathlib.Path(mrfmesh.__file__).resolve().is_relative_to(BUILD):
    raise RuntimeError(f"imported {mrfmesh.__file__}, not the build tree's {BUILD}/python: set MRFMESH_BUILD_DIR")


@pytest.fixture(scope="session")
def cli():
    exe = BUILD / "mrfmesh"
    if not exe.exists():
        pytest.fail(f"{exe} does not exist: build first (or set MRFMESH_BUILD_DIR)")
    return str(exe)


@pytest.fixture(scope="session")
def fandisk(tmp_path_factory):
    """fandisk.off: from the build tree's test data or Debian's libcgal-dev archive; skip if neither."""
    p = BUILD / "tests" / "data" / "meshes" / "fandisk.off"
    if p.exists():
        return str(p)
    import tarfile
    archive = pathlib.Path("/usr/share/doc/libcgal-dev/data.tar.gz")
    if not archive.exists():
        pytest.skip("fandisk not available (install libcgal-dev)")
    d = tmp_path_factory.mktemp("cgal")
    with tarfile.open(archive) as t:
        t.extract("data/meshes/fandisk.off", d)
    return str(d / "data" / "meshes" / "fandisk.off")
