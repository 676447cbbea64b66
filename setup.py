"""The build step of `pip install --no-build-isolation .` (pyproject.toml): configures the
CMake project, builds the pybind11 extension `_mrfmesh` for the interpreter pip runs, and
puts it into the package next to python/mrfmesh/*.py.

MRFMESH_CMAKE_BUILD_DIR=DIR reuses a configured build directory (the test of the package
does, so that CI compiles the library once); otherwise the build happens in build/pip.
"""
import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(os.environ.get("MRFMESH_CMAKE_BUILD_DIR") or ROOT / "build" / "pip" / "cmake")
        if not (build / "CMakeCache.txt").exists():
            subprocess.check_call(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                                   "-DMRFMESH_BUILD_TESTS=OFF", f"-DPython3_EXECUTABLE={sys.executable}"])
        subprocess.check_call(["cmake", "--build", str(build), "--target", "_mrfmesh", "-j", str(os.cpu_count() or 1)])
        built = sorted((build / "python" / "mrfmesh").glob("_mrfmesh*.so"))
        if not built:
            raise RuntimeError(f"CMake built no _mrfmesh*.so in {build}/python/mrfmesh")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)


setup(ext_modules=[Extension("mrfmesh._mrfmesh", sources=[])], cmdclass={"build_ext": CMakeExtension},
      options={"build": {"build_base": str(pathlib.Path("build") / "pip")}, "egg_info": {"egg_base": str(pathlib.Path("build") / "pip")}})
