"""`pip install --no-build-isolation ./python` into a temporary venv (system site packages
for numpy), then the installed package imported from another directory: its version is
the CMake project's, its stubs and py.typed are installed, and it computes. Slow (the
library is built once more, through ccache): ctest runs it alone as python_install."""
import os
import pathlib
import re
import subprocess
import sys

import pytest

pytestmark = pytest.mark.install


def test_pip_install_into_a_venv(source_dir, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    env = dict(os.environ, FLATFLIGHT_BUILD_DIR=str(tmp_path / "cmake"),
               CMAKE_BUILD_PARALLEL_LEVEL=os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL", "2"))
    env.pop("PYTHONPATH", None)
    subprocess.run([str(python), "-m", "pip", "install", "--no-build-isolation", "--no-index",
                    str(source_dir / "python")], check=True, env=env)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    script = ("import flatflight as ff, numpy as np, pathlib; "
              "print(ff.__version__); print(pathlib.Path(ff.__file__).parent); "
              "traj, cost = ff.plan(np.array([[0, 0, 1], [1, 0, 1]], float), [1.0]); "
              "print(ff.flat_state(ff.vehicle(), traj, [0.0, 0.5])['thrust'].shape)")
    out = subprocess.run([str(python), "-c", script], cwd=elsewhere, env=env, check=True,
                         capture_output=True, text=True).stdout.split("\n")
    version = re.search(r"project\(\s*flatflight\s+VERSION\s+([0-9.]+)",
                        (source_dir / "CMakeLists.txt").read_text()).group(1)
    assert out[0] == version
    installed = pathlib.Path(out[1])
    assert installed.is_relative_to(venv)
    assert (installed / "py.typed").exists() and (installed / "_core.pyi").exists()
    assert out[2] == "(2,)"
