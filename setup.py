"""Package discovery for the folders that ``pyproject.toml`` maps into ``rosa.*``.

``[tool.setuptools] package-dir`` says which folder becomes which ``rosa`` package; every
subfolder with an ``__init__.py`` under one of them is installed too, so a new plugin folder
needs no edit here or in ``pyproject.toml`` (``tests/test_packaging.py`` checks a wheel).
setuptools' own ``find`` cannot do this: it names packages after their folders.
"""

import tomllib
from pathlib import Path

from setuptools import find_packages, setup

HERE = Path(__file__).parent
package_dir = tomllib.loads((HERE / "pyproject.toml").read_text())["tool"]["setuptools"]["package-dir"]
packages = [name for name in package_dir]
for name, folder in package_dir.items():
    packages += [f"{name}.{sub}" for sub in find_packages(str(HERE / folder))]

setup(packages=sorted(packages))
