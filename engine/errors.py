"""Errors a user can cause, each naming the file, the line and what was expected."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Where:
    """A place in a YAML file: file name, 1-based line and the YAML path to the node."""

    file: str = "<input>"
    line: int = 0
    path: str = ""

    def child(self, key: str | int, line: int | None = None) -> Where:
        if isinstance(key, int):
            path = f"{self.path}[{key}]"
        else:
            path = f"{self.path}.{key}" if self.path else str(key)
        return Where(self.file, self.line if line is None else line, path)

    def __str__(self) -> str:
        head = f"{self.file}:{self.line}" if self.line else self.file
        return f"{head}: {self.path}" if self.path else head


class RosaError(Exception):
    """Base class for every error the engine reports to a user as one sentence."""


class ConfigError(RosaError):
    """A YAML file (workstation, statechart, tree, scenario) or plugin config is wrong."""

    def __init__(self, where: Where, message: str):
        self.where = where
        self.message = message
        super().__init__(f"{where}: {message}")


class ConfigErrors(RosaError):
    """Several ConfigErrors collected while loading, reported together."""

    def __init__(self, errors: list[ConfigError]):
        self.errors = list(errors)
        super().__init__("\n".join(str(e) for e in self.errors))


class MessageError(RosaError, ValueError):
    """A message field is missing, of the wrong type or out of range."""


class PluginError(RosaError):
    """A plugin could not be found, loaded or configured."""


class ExitRequest(BaseException):
    """Plugin code raised SystemExit or KeyboardInterrupt: the workstation ends, cleanly.

    A BaseException, as the exceptions it stands for, so that no handler of plugin errors
    takes it for a bug to isolate on its way to the loop, which stops the charts and every
    plugin before it goes on."""

    def __init__(self, plugin: str, where: str, cause: BaseException):
        self.plugin = plugin
        self.cause = cause
        what = type(cause).__name__ + (f" {cause}" if str(cause) else "")
        super().__init__(f"plugin '{plugin}' asked the workstation to end ({what} in {where})")
