"""Statecharts and behaviour trees drawn as Mermaid or Graphviz text (``rosa-engine graph``)."""

from __future__ import annotations

from typing import Any

from .statechart import ChartSpec, StateSpec
from .trees import TreeSpec

SHAPES = {"sequence": "→", "selector": "?", "parallel": "⇉"}


def _id(full: str) -> str:
    return full.replace(".", "__")


def _label(t: Any) -> str:
    event = f"after {t.event.split('.')[-1]}" if t.event.startswith("_after") else t.event
    if t.guard is not None:
        event += f" [{t.guard.text}]"
    return event.replace('"', "'")


def chart_mermaid(spec: ChartSpec) -> str:
    lines = ["stateDiagram-v2", f"  %% statechart {spec.name} ({spec.file})"]

    def block(states: dict[str, StateSpec], initial: str, indent: str) -> None:
        lines.append(f"{indent}[*] --> {_id(initial)}")
        for s in states.values():
            lines.append(f'{indent}state "{s.name}{" ⟳ " + s.tree if s.tree else ""}" as {_id(s.full)}')
            if s.children:
                lines.append(f"{indent}state {_id(s.full)} {{")
                block(s.children, s.initial or "", indent + "  ")
                lines.append(f"{indent}}}")

    block(spec.states, spec.initial, "  ")
    for s in spec.all_states.values():
        timers = [t for _, t in s.timers]
        for delay, t in s.timers:
            label = f"after {delay:g}s" + (f" [{t.guard.text}]" if t.guard else "")
            lines.append(f"  {_id(s.full)} --> {_id(t.target or s.full)} : {label}")
        for t in s.transitions:
            if t not in timers:
                lines.append(f"  {_id(s.full)} --> {_id(t.target or s.full)} : {_label(t)}")
    return "\n".join(lines)


def chart_dot(spec: ChartSpec) -> str:
    lines = [f'digraph "{spec.name}" {{', "  compound=true; node [shape=box, style=rounded];"]

    def block(states: dict[str, StateSpec], indent: str) -> None:
        for s in states.values():
            if s.children:
                lines.append(f'{indent}subgraph "cluster_{_id(s.full)}" {{ label="{s.name}";')
                lines.append(f'{indent}  "{_id(s.full)}" [shape=point];')
                block(s.children, indent + "  ")
                lines.append(f"{indent}}}")
            else:
                tree = f"\\n⟳ {s.tree}" if s.tree else ""
                lines.append(f'{indent}"{_id(s.full)}" [label="{s.name}{tree}"];')

    block(spec.states, "  ")
    lines.append(f'  "__start" [shape=circle, label="", width=0.15, style=filled]; '
                 f'"__start" -> "{_id(spec.initial)}";')
    for s in spec.all_states.values():
        for delay, t in s.timers:
            lines.append(f'  "{_id(s.full)}" -> "{_id(t.target or s.full)}" [label="after {delay:g}s"];')
        for t in s.transitions:
            lines.append(f'  "{_id(s.full)}" -> "{_id(t.target or s.full)}" [label="{_label(t)}"];')
    lines.append("}")
    return "\n".join(lines)


def _tree_nodes(node: Any, path: str, out: list, edges: list) -> None:
    kind, body = next(iter(node.items()))
    label = kind
    if isinstance(body, dict) and "name" in body:
        label = f"{body['name']} ({SHAPES.get(kind, kind)})"
    elif isinstance(body, str):
        label = f"{kind}: {body}"
    elif kind == "do" and isinstance(body, list):
        label = "do: " + ", ".join(next(iter(a)) if isinstance(a, dict) else str(a) for a in body)
    elif kind in SHAPES:
        label = f"{kind} {SHAPES[kind]}"
    out.append((path, label.replace('"', "'")))
    children = []
    if isinstance(body, dict):
        children = list(body.get("children") or []) + ([body["child"]] if "child" in body else [])
    for i, child in enumerate(children):
        cpath = f"{path}_{i}"
        edges.append((path, cpath))
        _tree_nodes(child, cpath, out, edges)


def tree_mermaid(spec: TreeSpec) -> str:
    nodes: list = []
    edges: list = []
    _tree_nodes(spec.data["root"], f"{spec.name}", nodes, edges)
    lines = ["flowchart TD", f"  %% tree {spec.name} ({spec.file})"]
    lines += [f'  {p}["{label}"]' for p, label in nodes]
    lines += [f"  {a} --> {b}" for a, b in edges]
    return "\n".join(lines)


def tree_dot(spec: TreeSpec) -> str:
    nodes: list = []
    edges: list = []
    _tree_nodes(spec.data["root"], f"{spec.name}", nodes, edges)
    lines = [f'digraph "{spec.name}" {{', "  node [shape=box];"]
    lines += [f'  "{p}" [label="{label}"];' for p, label in nodes]
    lines += [f'  "{a}" -> "{b}";' for a, b in edges]
    lines.append("}")
    return "\n".join(lines)


def draw(charts: list[ChartSpec], trees: list[TreeSpec], fmt: str = "mermaid") -> str:
    """Every chart and tree of a workstation, one diagram after another."""
    if fmt == "mermaid":
        parts = [chart_mermaid(c) for c in charts] + [tree_mermaid(t) for t in trees]
        return "\n\n".join(f"```mermaid\n{p}\n```" for p in parts)
    parts = [chart_dot(c) for c in charts] + [tree_dot(t) for t in trees]
    return "\n\n".join(parts)
