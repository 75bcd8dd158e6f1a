"""`cmake --install` puts an importable package under PREFIX/DRNSIM_PYTHON_INSTALL_DIR."""

import os
import subprocess
import sys

import pytest


def test_install_and_import(tmp_path):
    build = os.environ.get("DRNSIM_BUILD_DIR", "")
    rel = os.environ.get("DRNSIM_PYTHON_INSTALL_DIR", "")
    if not build or not rel:
        pytest.skip("DRNSIM_BUILD_DIR / DRNSIM_PYTHON_INSTALL_DIR not set (run through CTest)")
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], check=True,
                   stdout=subprocess.DEVNULL)
    site = prefix / rel
    assert (site / "drnsim" / "__init__.py").exists()
    env = {**os.environ, "PYTHONPATH": str(site)}
    out = subprocess.run([sys.executable, "-c",
                          "import drnsim; print(drnsim.__file__); "
                          "print(drnsim.load_scene('paper-single').name)"],
                         env=env, check=True, capture_output=True, text=True).stdout.split()
    assert out[0].startswith(str(site)) and out[1] == "paper-single"
