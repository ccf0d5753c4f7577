"""Builds the native part of the scenemark package with the project's CMake (pyproject.toml).

The extension is the CMake target scenemark_python; it is built in build/pip under the source
tree (or in the build folder SCENEMARK_CMAKE_BUILD_DIR names: one already configured, as
`scripts/build.sh` leaves it, is only brought up to date) for the Python running pip.
"""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

SOURCE = pathlib.Path(__file__).resolve().parent.parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        given = os.environ.get("SCENEMARK_CMAKE_BUILD_DIR")
        build = pathlib.Path(given) if given else SOURCE / "build" / "pip"
        if not given:
            subprocess.run(["cmake", "-S", str(SOURCE), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                            "-DSM_BUILD_TESTS=OFF", "-DSM_BUILD_BENCH=OFF", "-DSM_BUILD_APP=OFF",
                            "-DSM_BUILD_PYTHON=ON", f"-DPython3_EXECUTABLE={sys.executable}"], check=True)
        jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build), "--target", "scenemark_python", "-j", jobs], check=True)
        built = next((build / "python" / "scenemark").glob("_scenemark*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built, target)


setup(
    ext_modules=[Extension("scenemark._scenemark", sources=[])],
    cmdclass={"build_ext": CMakeBuild},
)
