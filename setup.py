"""Builds the Python module uwbsim with the repository's CMake build (pyproject.toml says how to call it).

The extension is CMake's target uwbsim_python (python/CMakeLists.txt), built in build/pip (or in the
already-configured build folder $UWBSIM_CMAKE_BUILD_DIR, which then only has to be up to date), and is
installed with python/uwbsim/__init__.py and the built-in scenes and robots (package data uwbsim/data).
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("UWBSIM_CMAKE_BUILD_DIR") or os.path.join(ROOT, "build", "pip")
        if not os.path.isfile(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.check_call(["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                                   "-DUWB_BUILD_TESTS=OFF", "-DUWB_BUILD_BENCH=OFF",
                                   f"-DPython3_EXECUTABLE={sys.executable}"])
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 2))
        subprocess.check_call(["cmake", "--build", build_dir, "--target", "uwbsim_python", "-j", jobs])
        built = os.path.join(build_dir, "python", "uwbsim")
        target = os.path.dirname(os.path.abspath(self.get_ext_fullpath(ext.name)))
        os.makedirs(target, exist_ok=True)
        for name in os.listdir(built):
            if name.startswith("_uwbsim") and name.endswith(".so"):
                shutil.copy2(os.path.join(built, name), self.get_ext_fullpath(ext.name))
        # The built-in scenes and robots, found through UWBSIM_DATA_DIR (set by __init__.py).
        for folder in ("scenes", "robots"):
            dest = os.path.join(target, "data", folder)
            shutil.rmtree(dest, ignore_errors=True)
            shutil.copytree(os.path.join(ROOT, folder), dest)


setup(
    packages=["uwbsim"],
    package_dir={"uwbsim": "python/uwbsim"},
    ext_modules=[CMakeExtension("uwbsim._uwbsim")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
    # setuptools' own scratch folders, inside the CMake build folder rather than beside the sources.
    options={"build": {"build_base": os.path.join("build", "setuptools")},
             "egg_info": {"egg_base": os.path.join("build", "setuptools")}},
)
