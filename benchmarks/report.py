"""What every benchmark prints around its figures: machine, command, revision, tables."""

from __future__ import annotations

import os
import platform
import shlex
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
Row = tuple[str, str, str, str]     # figure, measured, target, PASS/MISS/info
HEADER: Row = ("figure", "measured", "target", "result")


def progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def machine(*packages: str) -> str:
    """CPU, core count, Python, and the versions of ``packages``."""
    cpu = platform.processor()
    if not cpu:
        try:
            for line in Path("/proc/cpuinfo").read_text().splitlines():
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
        except OSError:
            pass
    cpu = cpu or platform.machine()
    libs = ", ".join(f"{p} {version(p)}" for p in packages)
    return (f"{cpu} ({platform.machine()}), {os.cpu_count()} CPUs, "
            f"{platform.python_implementation()} {platform.python_version()}, {libs}")


def revision() -> str:
    try:
        out = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, text=True,
                             capture_output=True, timeout=5)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return out.stdout.strip() or "unknown"


def command() -> str:
    exe = sys.executable
    try:
        rel = os.path.relpath(exe)
        exe = rel if not rel.startswith("..") else exe
    except ValueError:
        pass
    return shlex.join([exe, *sys.argv])


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


def text_report(title: str, r: dict, table: list[Row], notes: list[str]) -> str:
    widths = [max(len(row[i]) for row in [HEADER, *table]) for i in range(4)]
    line = "  ".join("-" * w for w in widths)

    def fmt(row: Row) -> str:
        return "  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip()

    out = [f"{title} — {r['date']}", f"machine: {r['machine']}",
           f"command: {r['command']}  (git {r['revision']})", "",
           fmt(HEADER), line, *map(fmt, table), "", *notes]
    return "\n".join(out)


def markdown_report(r: dict, table: list[Row], notes: list[str]) -> str:
    out = [f"- machine: {r['machine']}", f"- command: `{r['command']}` (git {r['revision']})",
           f"- date: {r['date']}", "",
           "| figure | measured | target | result |", "|---|---|---|---|"]
    out += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in table]
    out += [""] + [f"- {n}" for n in notes]
    return "\n".join(out)
