"""What every benchmark shares: timed sections, side-by-side rounds, the machine, command,
date and revision around its figures, the tables, and its section of RESULTS.md."""

from __future__ import annotations

import gc
import os
import platform
import re
import shlex
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from datetime import UTC, datetime
from importlib.metadata import version
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "RESULTS.md"
Row = tuple[str, str, str, str]     # figure, measured, target, PASS/MISS/info
HEADER: Row = ("figure", "measured", "target", "result")


def progress(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


# -- timing ----------------------------------------------------------------------------

class Timed:
    """A timed section: the cyclic GC off, after a collection, as ``timeit`` does."""

    def __init__(self) -> None:
        self.enabled = gc.isenabled()

    def __enter__(self) -> None:
        gc.collect()
        gc.disable()

    def __exit__(self, *exc: Any) -> None:
        if self.enabled:
            gc.enable()


def side_by_side(sides: dict[str, Callable[[], Any]], block: int, rounds: int,
                 check: Callable[[], None] = lambda: None) -> dict[str, list[float]]:
    """µs per call of each side, one list entry per round.

    Each round times one block of ``block`` calls per side, in alternating order, after a
    tenth as many warm-up rounds: on a shared machine a long block is often slowed for one
    side only, and short interleaved blocks share the slow-downs.  ``check`` runs after each
    round (it raises when the sides are no longer in the state measured)."""
    keys = list(sides)
    times: dict[str, list[float]] = {k: [] for k in keys}
    warm_up = max(2, rounds // 10)
    for i in range(warm_up + rounds):
        us = {}
        with Timed():
            for key in (keys if i % 2 == 0 else keys[::-1]):
                fn = sides[key]
                t0 = time.perf_counter_ns()
                for _ in range(block):
                    fn()
                us[key] = (time.perf_counter_ns() - t0) / block / 1000.0
        check()
        if i >= warm_up:
            for key in keys:
                times[key].append(us[key])
    return times


def median_ratio(a: list[float], b: list[float]) -> float:
    """The median of per-round ratios a/b (steadier than the ratio of medians)."""
    return statistics.median(x / y for x, y in zip(a, b))


# -- what the figures were measured on ----------------------------------------------------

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
    load = ""
    if hasattr(os, "getloadavg"):
        load = ", load average " + " ".join(f"{x:.1f}" for x in os.getloadavg())
    return (f"{cpu} ({platform.machine()}), {os.cpu_count()} CPUs{load}, "
            f"{platform.python_implementation()} {platform.python_version()}"
            + (f", {libs}" if libs else ""))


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


def now() -> str:
    return datetime.now(UTC).strftime("%a %b %d %H:%M:%S UTC %Y")


def stamp(r: dict, *packages: str) -> dict:
    """Add date, machine, command and revision to the results ``r``."""
    r.update(date=now(), machine=machine(*packages), command=command(), revision=revision())
    return r


def verdict(ok: bool) -> str:
    return "PASS" if ok else "MISS"


# -- printing ----------------------------------------------------------------------------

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


# -- RESULTS.md ----------------------------------------------------------------------------

def write_results(name: str, block: str, path: Path = RESULTS) -> None:
    """Put ``block`` (a ``--markdown`` report) into ``name``'s section of RESULTS.md.

    The figures of a section lie between ``<!-- name: latest run -->`` and
    ``<!-- name: end -->``; the prose around them is kept.  A script without a section gets
    one at the end.  Move the run replaced into docs/benchmark-history.md by hand when it
    is worth keeping."""
    begin, end = f"<!-- {name}: latest run -->", f"<!-- {name}: end -->"
    text = path.read_text(encoding="utf-8") if path.exists() else "# Benchmark results\n"
    fresh = f"{begin}\n{block.strip()}\n{end}"
    pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
    if pattern.search(text):
        text = pattern.sub(lambda _: fresh, text, count=1)
    else:
        text = text.rstrip() + f"\n\n## {name}\n\n{fresh}\n"
    path.write_text(text if text.endswith("\n") else text + "\n", encoding="utf-8")


def main_options(parser: Any) -> None:
    """The options every benchmark takes besides its own."""
    parser.add_argument("--markdown", action="store_true", help="print a markdown block")
    parser.add_argument("--write", action="store_true",
                        help="also put the markdown block into benchmarks/RESULTS.md")


def publish(name: str, args: Any, r: dict, table: list[Row], notes: list[str]) -> None:
    """Print the report (text, or markdown with ``--markdown``) and write RESULTS.md with
    ``--write``."""
    block = markdown_report(r, table, notes)
    print(block if args.markdown else text_report(name, r, table, notes))
    if args.write:
        write_results(name, block)
        progress(f"{name}: wrote its section of {RESULTS.relative_to(ROOT)}")
