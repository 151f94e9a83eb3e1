"""Builds the Python module uwbsim with the repository's CMake build (pyproject.toml says how to call it).

The extension is CMake's target uwbsim_python (python/CMakeLists.txt), built in the already-configured
build folder $UWBSIM_CMAKE_BUILD_DIR when that is set; else in the source tree's build/ when that is
configured for this Python (the README's build: only the module is left to build); else in build/pip, a
full build of its own. It says which on stderr (`pip install -v` shows it). The module is installed with
python/uwbsim/__init__.py and the built-in scenes and robots (package data uwbsim/data).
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


def cmake_cache(build_dir):
    """The entries of build_dir's CMakeCache.txt (name -> value), or None when it is not configured."""
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
            lines = f.read().splitlines()
    except OSError:
        return None
    entries = {}
    for line in lines:
        if "=" in line and not line.startswith(("#", "//")):  # NAME:TYPE=VALUE
            key, value = line.split("=", 1)
            entries[key.split(":", 1)[0]] = value
    return entries


def reusable_build(build_dir):
    """Why build_dir (the source tree's build/) cannot give this Python its module, or "" when it can: it is
    configured from this source tree, with the module, for the interpreter pip runs (or a venv's base)."""
    cache = cmake_cache(build_dir)
    if cache is None:
        return "not configured"
    if os.path.realpath(cache.get("CMAKE_HOME_DIRECTORY", "")) != os.path.realpath(ROOT):
        return "configured from another source tree"
    built_for = cache.get("UWB_PYTHON_EXECUTABLE")  # python/CMakeLists.txt's: none when the module is off
    if not built_for:
        return "it builds no Python module (UWB_BUILD_PYTHON off, or a sanitizer build)"
    base = getattr(sys, "_base_executable", sys.executable)
    if os.path.realpath(built_for) != os.path.realpath(base):
        return f"its module is for {built_for}, not {base}"
    return ""


def say(text):
    print(f"uwbsim setup.py: {text}", file=sys.stderr, flush=True)  # pip shows it with -v


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        # The fast path: the source tree's own build/ (configured as README's build steps do) only has to
        # build uwbsim_python, most of which it has built already; else build/pip, a build of its own.
        build_dir = os.environ.get("UWBSIM_CMAKE_BUILD_DIR")
        if build_dir:
            say(f"building uwbsim_python in {build_dir} (UWBSIM_CMAKE_BUILD_DIR)")
        else:
            tree_build = os.path.join(ROOT, "build")
            why_not = reusable_build(tree_build)
            build_dir = tree_build if not why_not else os.path.join(ROOT, "build", "pip")
            say(f"reusing the CMake build in {tree_build}: building only uwbsim_python" if not why_not else
                f"not reusing {tree_build} ({why_not}): building uwbsim_python in {build_dir}, a build of its own")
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
