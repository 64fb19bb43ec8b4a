"""Hot reload: an edited behaviour file replaces the running one, or is refused whole.

The reloader polls the modification times of the workstation's chart and tree files on the
workstation clock.  A file that loads and resolves replaces its running chart or tree; a
running chart keeps its active state when the new file still has it.  A file with any error
is reported as one ``reload`` trace event, on one line, naming file and line, and the old
behaviour keeps running unchanged; so is a file over a bound of :mod:`.limits` (a NUL byte,
an alias bomb, 10 000 nested brackets), and even an unexpected exception while loading.
"""

from __future__ import annotations

import os
from pathlib import Path

from .errors import ConfigError, ConfigErrors, RosaError, Where
from .loop import Engine
from .statechart import load_chart
from .trees import load_tree
from .workstation import check_events, known_events, raised_events

POLL = 0.5  # seconds of workstation time between looks at the files


def _mtime(path: Path) -> float | None:
    try:
        return os.stat(path).st_mtime_ns
    except OSError:
        return None


class Reloader:
    """Call once per tick (``engine.extra_tick.append(reloader)``)."""

    def __init__(self, engine: Engine, poll: float = POLL) -> None:
        self.engine = engine
        self.poll = poll
        self.next_look = engine.clock.now() + poll
        self.kinds: dict[Path, str] = {}
        for chart in engine.loaded.charts:
            self.kinds[Path(chart.file)] = "chart"
        for tree in engine.loaded.trees.values():
            self.kinds[Path(tree.file)] = "tree"
        self.mtimes = {path: _mtime(path) for path in self.kinds}

    def __call__(self) -> None:
        now = self.engine.clock.now()
        if now < self.next_look:
            return
        self.next_look = now + self.poll
        for path in self.kinds:
            mtime = _mtime(path)
            if mtime != self.mtimes[path]:
                self.mtimes[path] = mtime
                self.reload(path)

    def reload(self, path: Path) -> bool:
        """Load ``path`` again and swap it in; False (and a trace event) if it is refused."""
        trace = self.engine.runtime.trace
        try:
            if self.kinds[path] == "chart":
                self._reload_chart(path)
            else:
                self._reload_tree(path)
        except ConfigErrors as exc:
            self._refused(path, "; ".join(str(e) for e in exc.errors))
            return False
        except RosaError as exc:
            self._refused(path, str(exc))
            return False
        except Exception as exc:  # a loader's bug (or a RecursionError) must not stop the loop
            self._refused(path, f"{path}: could not be loaded ({type(exc).__name__}: {exc})")
            return False
        trace.emit("reload", str(path), ok=True, message=f"reloaded {path.name}")
        return True

    def _refused(self, path: Path, message: str) -> None:
        """One ``reload`` trace event, on one line, for a file that is not swapped in."""
        message = " ".join(message.split())
        self.engine.runtime.trace.emit("reload", str(path), ok=False,
                                       message=f"{message} — the previous version keeps running")

    def _reload_chart(self, path: Path) -> None:
        engine = self.engine
        loaded = engine.loaded
        spec = load_chart(str(path), loaded.registry)
        old = next((c for c in engine.charts if Path(c.spec.file) == path), None)
        if old is not None and spec.name != old.spec.name and engine.chart(spec.name):
            raise ConfigError(_at(path), f"another chart is already named '{spec.name}'")
        charts = [spec if Path(c.file) == path else c for c in loaded.charts]
        for state in spec.all_states.values():
            if state.tree and state.tree not in loaded.trees:
                raise ConfigError(state.where.child("tree"), f"unknown tree '{state.tree}'")
        tmp = type(loaded)(**{**loaded.__dict__, "charts": charts})
        check_events([spec], known_events(loaded.registry, loaded.trees, raised_events(tmp)))
        loaded.charts = charts
        engine.replace_chart(path, spec)

    def _reload_tree(self, path: Path) -> None:
        engine = self.engine
        loaded = engine.loaded
        spec = load_tree(str(path), loaded.registry, engine.runtime)
        old_name = next(n for n, t in loaded.trees.items() if Path(t.file) == path)
        if spec.name != old_name:
            raise ConfigError(_at(path), f"a reloaded tree must keep its name '{old_name}' "
                                         f"(charts and run_trees name it), got '{spec.name}'")
        loaded.trees[old_name] = spec
        engine.replace_tree(spec)


def _at(path: Path) -> Where:
    return Where(str(path), 1, "tree")
