"""``rosa-engine users``: look at the user store and forget a person.

::

    rosa-engine users [--db PATH] list            everyone, with status and progress
    rosa-engine users [--db PATH] show NAME       one person in full
    rosa-engine users [--db PATH] forget NAME [--yes]

``forget`` removes the person from the store and the voice adaptation kept beside it
(``voices/user-<id>.*``, where the speech plugin keeps voices unless its ``voices:`` says
otherwise).  It asks first; without a terminal to ask on (a script, a pipe)
it needs ``--yes``.  A mistake prints one line ``error: ...`` and exits with 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from datetime import datetime
from pathlib import Path

from rich import box
from rich.console import Console
from rich.table import Table
from rich.text import Text

from .records import User
from .store import UserStore, UserStoreError, default_path


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="rosa-engine users", description="The RoSA user store.")
    p.add_argument("--db", metavar="PATH", default=str(default_path()),
                   help="users database (default: %(default)s)")
    sub = p.add_subparsers(dest="command", required=True, metavar="list|show|forget")
    sub.add_parser("list", help="list every user")
    sub.add_parser("show", help="show one user").add_argument("name")
    forget = sub.add_parser("forget", help="remove every trace of a user, biometric data included")
    forget.add_argument("name")
    forget.add_argument("--yes", action="store_true", help="do not ask for confirmation")
    return p


def _time(value: float | None) -> str:
    """Wall-clock times as dates; a simulated clock's seconds as they are."""
    if value is None:
        return "-"
    if value >= 1e9:
        return datetime.fromtimestamp(value).strftime("%Y-%m-%d %H:%M")
    return f"{value:g} s"


def _list(store: UserStore, out: Console) -> int:
    users = store.list()
    table = Table(title=Text(f"{len(users)} users in {store.path}"), box=box.SIMPLE_HEAD,
                  pad_edge=False, collapse_padding=True)
    for column in ("id", "name", "hand", "signed in", "last seen", "faces", "tutorial", "survey"):
        wraps = column in ("name", "tutorial", "survey")
        table.add_column(column, no_wrap=not wraps, overflow="fold", min_width=8 if wraps else None)
    for user in users:
        progress = store.all_progress(user.id)
        cells = [str(user.id), user.name, user.preferred_hand, user.workstation or "-",
                 _time(user.last_seen), str(sum(store.embedding_views(user.id).values())),
                 *(str(progress[k].step) if k in progress else "-" for k in ("tutorial", "survey"))]
        table.add_row(*map(Text, cells))   # Text: a name is never read as rich markup
    out.print(table)
    return 0


def _show(store: UserStore, user: User, out: Console) -> int:
    table = Table(title=Text(user.name), show_header=False)
    table.add_column("field", style="bold")
    table.add_column("value")
    views = store.embedding_views(user.id)
    rows = [("id", str(user.id)), ("preferred hand", user.preferred_hand),
            ("status", user.session_status), ("created", _time(user.created)),
            ("last seen", _time(user.last_seen)),
            ("face embeddings", ", ".join(f"{v} {n}" for v, n in views.items()) or "none")]
    for kind, progress in store.all_progress(user.id).items():
        rows.append((kind, f"{progress.step} (at {_time(progress.updated)})"))
    state = store.get_state(user.id)
    rows.append(("saved state", json.dumps(state, sort_keys=True) if state else "none"))
    for field, value in rows:
        table.add_row(field, Text(value))
    out.print(table)
    return 0


def _forget(store: UserStore, name: str, yes: bool, out: Console) -> int:
    user = store.by_name(name)
    if not yes:
        if not sys.stdin.isatty():
            raise UserStoreError(store.path, f"not forgetting '{user.name}' without --yes, "
                                             "since there is no terminal to ask on")
        views = sum(store.embedding_views(user.id).values())
        try:
            answer = input(f"Forget {user.name} (id {user.id}) with {views} face embeddings and "
                           "their progress? This cannot be undone. [y/N] ")
        except (EOFError, KeyboardInterrupt):
            answer = ""
        if answer.strip().lower() not in ("y", "yes"):
            out.print("nothing removed")
            return 1
    gone = store.forget(user.name)
    # what other modules keep of this person beside the store, by user id (the speech
    # plugin's adapted voice, voices/user-<id>.means)
    kept = sorted((Path(store.path).parent / "voices").glob(f"user-{gone.user.id}.*"))
    for path in kept:
        path.unlink()
    extra = ", their voice adaptation" if kept else ""
    out.print(f"forgot {gone.user.name} (id {gone.user.id}): user record, {gone.embeddings} face "
              f"embeddings, {gone.progress} progress entries{extra}", highlight=False, markup=False)
    if not gone.wiped:
        out.print("warning: another process holds the database open; old copies of the pages "
                  "leave its write-ahead log at the next checkpoint", highlight=False)
    return 0


def main(argv: list[str]) -> int:
    try:
        args = _parser().parse_args(argv)
    except SystemExit as exc:  # --help, or a usage error argparse already printed
        return int(exc.code or 0)
    out, err = Console(soft_wrap=True), Console(stderr=True, soft_wrap=True)
    try:
        with UserStore(args.db, create=False) as store:
            if args.command == "list":
                return _list(store, out)
            if args.command == "show":
                return _show(store, store.by_name(args.name), out)
            return _forget(store, args.name, args.yes, out)
    except UserStoreError as exc:
        err.print(f"error: {exc}", highlight=False, markup=False)
        return 2
