"""How the folders become the ``rosa`` package: a normal install carries every plugin folder
and data file without a hand-kept list, importing a folder by its own name is refused with a
sentence saying what to import instead, and the type checker resolves ``rosa.*`` and passes.
"""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
# The folders pyproject.toml maps into rosa.* (its package-dir).
MAPPED = ("engine", "plugins", "behaviours", "workstations", "scenarios", "scenes", "calibration")
SKIP = shutil.ignore_patterns(".venv", ".git", "build", "dist", "*.egg-info", "__pycache__", "*.pyc",
                              ".mypy_cache", ".pytest_cache", ".ruff_cache", "out")


@pytest.mark.parametrize("module, package", [("engine.messages", "rosa.engine"),
                                             ("plugins.cubes.plugin", "rosa.plugins")])
def test_importing_a_folder_by_its_own_name_says_what_to_import(module, package):
    done = subprocess.run([sys.executable, "-c", f"import {module}"], cwd=ROOT,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode != 0
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError:")
    assert f"import it as '{package}'" in last and "./setup.sh" in last


def test_the_rosa_package_imports_as_installed():
    done = subprocess.run([sys.executable, "-c", "import rosa.engine.messages, rosa.plugins.cubes.plugin"],
                          cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


@pytest.mark.slow
def test_a_wheel_carries_every_plugin_folder_and_data_file(tmp_path):
    """A normal install from a checkout with one new plugin folder (and a data file in it) that
    nothing in pyproject.toml names: the wheel has it, and every file of the mapped folders."""
    src = tmp_path / "src"
    src.mkdir()
    for path in ROOT.iterdir():
        if path.is_file():  # pyproject.toml, setup.py, README.md, ...
            shutil.copy(path, src / path.name)
    for folder in MAPPED:
        shutil.copytree(ROOT / folder, src / folder, ignore=SKIP)
    new = src / "plugins" / "newmodality"
    new.mkdir()
    (new / "__init__.py").write_text('"""A plugin folder added after the packaging was written."""\n')
    (new / "words.yaml").write_text("hello: [hi]\n")

    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps",
                            "--disable-pip-version-check", "-w", str(tmp_path / "dist"), str(src)],
                           capture_output=True, text=True, timeout=300)
    assert built.returncode == 0, built.stderr[-3000:]
    (wheel,) = (tmp_path / "dist").glob("rosa_engine-*.whl")
    shipped = set(zipfile.ZipFile(wheel).namelist())

    expected = {f"rosa/{path.relative_to(src).as_posix()}"
                for folder in MAPPED for path in (src / folder).rglob("*") if path.is_file()}
    missing = sorted(expected - shipped)
    assert not missing, f"a normal install leaves out {missing}"
    assert "rosa/plugins/newmodality/__init__.py" in shipped


@pytest.mark.slow
def test_the_type_check_resolves_rosa_and_passes_on_the_engine():
    """``mypy`` as configured in pyproject.toml (the engine and its plugin API, by their rosa.*
    names); an error names the file and line."""
    done = subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stdout[-4000:] + done.stderr[-2000:]
    assert "Success: no issues found" in done.stdout
