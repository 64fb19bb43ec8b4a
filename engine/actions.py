"""Actions named in YAML: their specs, compiled argument lists and running them.

An action is written as a bare name (``greet``) or a one-key mapping (``say: Hello`` or
``set: {user: "=face.identity"}``).  A string argument that starts with ``=`` is an
expression (see :mod:`rosa.engine.expr`), evaluated when the action runs; everything else
is a literal checked against the action's schema when the file is loaded.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .errors import ConfigError, RosaError, Where
from .expr import Expr, compile_expr
from .runtime import ActionContext, Registry
from .schema import Validator, suggest
from .yamlfile import line_of

# check(args, where, registry) -> None: stage-two checks an action does itself
Checker = Callable[[Any, Where, Registry], None]


@dataclass(frozen=True)
class ActionSpec:
    """An action a plugin offers: ``fn(ctx, **args)``; returning False means it failed."""

    fn: Callable[..., Any]
    schema: dict = field(default_factory=lambda: {"type": "object"})
    primary: str | None = None     # a scalar argument binds to this name
    check: Checker | None = None
    description: str = ""


def is_expression(value: Any) -> bool:
    return isinstance(value, str) and value.startswith("=")


def _compile_args(value: Any, where: Where, registry: Registry) -> Any:
    """Replace every ``=expr`` string by a compiled :class:`Expr`, checking its names."""
    if is_expression(value):
        expr = compile_expr(value[1:].strip(), where, registry.functions)
        check_names(expr, where, registry)
        return expr
    if isinstance(value, dict):
        out = {k: _compile_args(v, where.child(str(k), line_of(value, k, where.line)), registry)
               for k, v in value.items()}
        return out
    if isinstance(value, list):
        return [_compile_args(v, where.child(i, line_of(value, i, where.line)), registry)
                for i, v in enumerate(value)]
    return value


def _has_expr(value: Any) -> bool:
    if isinstance(value, Expr):
        return True
    if isinstance(value, dict):
        return any(_has_expr(v) for v in value.values())
    if isinstance(value, list):
        return any(_has_expr(v) for v in value)
    return False


def _evaluate(value: Any, scope: Any) -> Any:
    if isinstance(value, Expr):
        return value.eval(scope)
    if isinstance(value, dict):
        return {k: _evaluate(v, scope) for k, v in value.items()}
    if isinstance(value, list):
        return [_evaluate(v, scope) for v in value]
    return value


def check_names(expr: Expr, where: Where, registry: Registry) -> None:
    """Stage two for an expression: every root name is a blackboard key, topic or builtin."""
    allowed = registry.scope_names()
    for name in sorted(expr.names - allowed):
        raise ConfigError(
            where,
            f"in expression '{expr.text}': unknown name '{name}'{suggest(name, sorted(allowed))}; "
            f"expected a blackboard key, a topic, event, now or state",
        )


@dataclass
class CompiledAction:
    name: str
    spec: ActionSpec
    args: dict
    dynamic: bool
    where: Where
    owner: str

    def run(self, ctx: ActionContext, scope: Any) -> bool:
        """Run the action; False if it failed (the failure is already in the trace)."""
        runtime = ctx.runtime
        if self.owner in runtime.failed_plugins:
            runtime.trace.emit("error", ctx.source, message=(
                f"{self.where}: action '{self.name}' skipped: plugin '{self.owner}' has failed"))
            return False
        try:
            args = _evaluate(self.args, scope) if self.dynamic else self.args
            if runtime.trace.active:
                runtime.trace.emit("action", ctx.source, action=self.name, args=args,
                                   state=ctx.state)
            result = self.spec.fn(ctx, **args)
        except RosaError as exc:
            runtime.trace.emit("error", ctx.source, message=f"{self.where}: {self.name}: {exc}")
            return False
        except Exception as exc:  # a plugin's bug: isolate the plugin, keep the loop going
            if runtime.on_plugin_error is not None and self.owner != "core":
                runtime.on_plugin_error(self.owner, f"action {self.name}", exc)
            runtime.trace.emit("error", ctx.source, message=(
                f"{self.where}: action '{self.name}' raised {type(exc).__name__}: {exc}"))
            return False
        return result is not False


def compile_action(item: Any, where: Where, registry: Registry) -> CompiledAction:
    """Resolve one action item from YAML against the registry (stage two)."""
    raw: Any
    if isinstance(item, str):
        name, raw = item, {}
    elif isinstance(item, dict) and len(item) == 1:
        name, raw = next(iter(item.items()))
        where = where.child(str(name), line_of(item, name, where.line))
    else:
        raise ConfigError(where, "expected an action: a name, or a mapping {name: arguments}")
    spec = registry.actions.get(name)
    if spec is None:
        known = sorted(registry.actions)
        raise ConfigError(where, f"unknown action '{name}'{suggest(name, known)}; "
                                 f"expected one of: {', '.join(known)}")
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        if spec.primary is None:
            raise ConfigError(where, f"action '{name}' takes a mapping of arguments")
        raw = {spec.primary: raw}
    Validator(spec.schema, accept=is_expression).validate(raw, where)
    if spec.check is not None:
        spec.check(raw, where, registry)
    args = _compile_args(raw, where, registry)
    owner = registry.owners.get(f"action:{name}", "core")
    return CompiledAction(name, spec, args, _has_expr(args), where, owner)


def compile_actions(items: Any, where: Where, registry: Registry) -> list[CompiledAction]:
    if items is None:
        return []
    if not isinstance(items, list):
        items = [items]
    return [compile_action(item, where.child(i, line_of(items, i, where.line)), registry)
            for i, item in enumerate(items)]


def run_actions(actions: list[CompiledAction], ctx: ActionContext, scope: Any,
                stop_on_failure: bool = True) -> bool:
    """Run actions in order; False if one failed.

    A tree's ``do`` stops at the first failure (the node fails); a chart's enter, exit and
    transition actions run on past a failed one, so the session goes on degraded.
    """
    ok = True
    for action in actions:
        if not action.run(ctx, scope):
            ok = False
            if stop_on_failure:
                break
    return ok
