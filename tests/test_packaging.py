"""The installed package is complete: a wheel, installed without the source tree, imports every
subpackage, finds its data and loads its kernels (what `pip install .` gives a newcomer; the
README's first command runs on such an install in CI)."""
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

CHECK = """
import importlib, pkgutil, symblade
from importlib import resources
assert "site-packages" in symblade.__file__ or "{target}" in symblade.__file__, symblade.__file__
for info in pkgutil.walk_packages(symblade.__path__, "symblade."):
    if not info.name.endswith("__main__"):
        importlib.import_module(info.name)
assert resources.files("symblade").joinpath("data", "princeton_IV.toml").is_file()
from symblade.fem import kernels
for order in kernels.orders():  # present and as generated (compiling them is the tests' work)
    assert kernels.element_module(order).N_DOFS > 0
assert symblade.princeton_blade("IV").section.EA > 0
assert symblade.data_path("DTU_10MW_RWT_Blade_st.dat").is_file()
print("ok")
"""


def built_and_installed(directory: Path, environment: dict) -> tuple:
    """(the wheel built from the files a clone has, no build/ left over from an earlier layout;
    pip installing it into a target directory; CHECK run there with only that on the path; the
    build's output, verbose: setuptools' warnings)."""
    source = directory / "source" / "symblade"
    ignore = shutil.ignore_patterns("build", "dist", "*.egg-info", "__pycache__", ".git", ".*venv*")
    shutil.copytree(ROOT, source, ignore=ignore)
    # a working tree's byte-code folder (Python's, Numba's): importable by name, never shipped
    (source / "symblade" / "fem" / "__pycache__").mkdir()
    (source / "symblade" / "fem" / "__pycache__" / "kernels.nbi").write_bytes(b"")
    out = directory / "wheel"
    done = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--verbose",
                           "--wheel-dir", str(out), str(source)], capture_output=True, text=True,
                          env=environment)
    assert done.returncode == 0, done.stderr
    (path,) = out.glob("symblade-*.whl")
    target = directory / "site"
    installed = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--quiet",
                                "--target", str(target), str(path)], capture_output=True,
                               text=True, env=environment)
    checked = None
    if installed.returncode == 0:
        env = {"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"}
        checked = subprocess.run([sys.executable, "-c", CHECK.format(target=target)],
                                 cwd=directory, capture_output=True, text=True, env=env)
    return path, installed, checked, done.stdout + done.stderr


# building and installing run beside the other tests (tests/conftest.py)
BACKGROUND = {"wheel": built_and_installed}


@pytest.fixture(scope="module")
def wheel(background):
    return background["wheel"].result()[0]


def test_wheel_holds_every_package_and_the_kernels(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    packages = {str(p.parent.relative_to(ROOT)).replace("\\", "/")
                for p in (ROOT / "symblade").rglob("__init__.py")}
    for package in packages:
        assert f"{package}/__init__.py" in names, package
    assert "symblade/generated/element_order3.py" in names
    assert not any(name.startswith("generated/") for name in names)
    shipped = {str(p.relative_to(ROOT)).replace("\\", "/")
               for p in (ROOT / "symblade" / "data").rglob("*") if p.is_file()}
    assert shipped and shipped <= set(names), sorted(shipped - set(names))
    assert not any("__pycache__" in name for name in names)


def test_the_build_finds_every_package_it_ships(background):
    """setuptools warns of a folder Python can import but the package list leaves out (the data
    folders, which have no __init__.py): none is left out."""
    build_output = background["wheel"].result()[3]
    assert "Successfully built symblade" in build_output
    assert "absent from the `packages` configuration" not in build_output, build_output[-3000:]


def test_installed_wheel_works_outside_the_source_tree(background):
    _, installed, checked, _ = background["wheel"].result()
    assert installed.returncode == 0, installed.stderr
    assert checked.returncode == 0 and "ok" in checked.stdout, checked.stderr
