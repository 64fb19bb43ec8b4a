import sys
from pathlib import Path

# sample_plugins and helpers are imported by dotted path from workstation files in tests
sys.path.insert(0, str(Path(__file__).resolve().parent))
