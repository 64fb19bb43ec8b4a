import os
import sys
import tempfile
from pathlib import Path

# sample_plugins and helpers are imported by dotted path from workstation files in tests
sys.path.insert(0, str(Path(__file__).resolve().parent))
# MuJoCo picks its OpenGL platform when first imported: headless EGL, as the backend does,
# even when a test module imports mujoco itself first.
os.environ.setdefault("MUJOCO_GL", "egl")
# The users plugin's default database lives under $XDG_DATA_HOME: keep the tests' own.
os.environ["XDG_DATA_HOME"] = tempfile.mkdtemp(prefix="rosa-tests-")
