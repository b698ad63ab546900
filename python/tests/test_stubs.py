"""The type stubs cannot drift: _core.pyi is what make_stubs.py generates from the built
extension, and mypy.stubtest (Debian python3-mypy) finds no mismatch between them."""
import os
import subprocess
import sys

import pytest

pytest.importorskip("mypy")


def test_stubs_are_regenerated_identically(source_dir, tmp_path):
    out = tmp_path / "_core.pyi"
    subprocess.run([sys.executable, str(source_dir / "python" / "tools" / "make_stubs.py"),
                    str(out)], check=True, capture_output=True)
    committed = (source_dir / "python" / "flatflight" / "_core.pyi").read_text()
    assert out.read_text() == committed, "run python/tools/make_stubs.py and commit the result"


def test_stubtest_finds_no_mismatch(source_dir, tmp_path):
    env = dict(os.environ, MYPYPATH=str(source_dir / "python"))
    r = subprocess.run([sys.executable, "-m", "mypy.stubtest", "flatflight._core"],
                       env=env, capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stdout + r.stderr


def test_py_typed_ships(source_dir):
    assert (source_dir / "python" / "flatflight" / "py.typed").exists()
