"""Builds the package `flatflight` with setuptools driving the project's own CMake build
(Debian's python3-setuptools; no other build backend, nothing from the package index):

    /usr/bin/python3 -m pip install --no-build-isolation ./python

CMake configures the repository root (this folder's parent: the extension needs the C++
library's sources), builds only the library and the extension (tests, benchmarks and the
CLI off) and assembles the package straight into setuptools' build folder. The version is
the CMake project's. FLATFLIGHT_BUILD_DIR (optional) keeps the CMake tree between builds;
ccache (when installed) makes a rebuild cheap.
"""

import os
import pathlib
import re
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent


def project_version():
    text = (ROOT / "CMakeLists.txt").read_text()
    match = re.search(r"project\(\s*flatflight\s+VERSION\s+([0-9.]+)", text)
    if not match:
        raise RuntimeError("CMakeLists.txt: no project(flatflight VERSION ...)")
    return match.group(1)


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        package_dir = pathlib.Path(self.get_ext_fullpath(ext.name)).resolve().parent
        build_dir = pathlib.Path(
            os.environ.get("FLATFLIGHT_BUILD_DIR", pathlib.Path(self.build_temp).resolve() / "cmake"))
        build_dir.mkdir(parents=True, exist_ok=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2")
        subprocess.run(
            ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
             "-DFLATFLIGHT_BUILD_TESTS=OFF", "-DFLATFLIGHT_BUILD_BENCH=OFF",
             "-DFLATFLIGHT_BUILD_APPS=OFF", "-DFLATFLIGHT_BUILD_PYTHON=ON",
             f"-DPython_EXECUTABLE={sys.executable}",
             f"-DFLATFLIGHT_PYTHON_PACKAGE_DIR={package_dir}"],
            check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "flatflight_python",
                        "-j", jobs], check=True)


setup(
    name="flatflight",
    version=project_version(),
    description="Plan and fly aggressive quadrotor trajectories: differential flatness, "
                "minimum snap, geometric control (the flatflight C++ library)",
    python_requires=">=3.9",
    install_requires=["numpy"],
    packages=["flatflight"],
    package_data={"flatflight": ["py.typed", "*.pyi"]},
    ext_modules=[CMakeExtension("flatflight._core")],
    cmdclass={"build_ext": CMakeBuild},
    zip_safe=False,
)
