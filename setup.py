"""Package discovery: every package under symblade/, its data folders (symblade.data,
symblade.data.blades: files only, no __init__.py) among them, plus the kernels that `symblade
generate` writes to generated/, installed as symblade.generated (metadata in pyproject.toml)."""
from setuptools import find_namespace_packages, setup

setup(packages=[*find_namespace_packages(include=["symblade", "symblade.*"],
                                         exclude=["*.__pycache__"]), "symblade.generated"],
      package_dir={"symblade.generated": "generated"})
