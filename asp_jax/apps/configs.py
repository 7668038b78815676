"""The config's applications: ``asp-jax config --help`` (every field's default, range and doc; the sweep's
check of its fields) and ``asp-jax config --migrate FILE`` (a config file of before issue 38 rewritten in
today's layout). The schema, validation and in-memory migration are ``asp_jax.config``.
"""

from __future__ import annotations

import dataclasses
import re
import typing
from pathlib import Path
from typing import Any

import yaml

from asp_jax import config as C
from asp_jax.files import atomic_write_text


def migrate_file(path: str | Path) -> list[str]:
    """``asp-jax config --migrate``: rewrites a config file of before issue 38 in today's layout (atomically,
    after validating it) and returns one line per change; [] for a file already in it. Only the top-level
    entries that change (``curriculum``, and ``train``/``ppo`` where single-task keys leave them) are
    rewritten, so every other line and comment stays; comments mentioning an old dotted key get its new name."""
    path = Path(path)
    data = C.read(path)
    new, notes = C.migrate(data)
    if new == data:
        return []
    C.from_dict({"name": path.stem, **new}, source=str(path))  # refuse to write a config that would not load

    def renamed(m: re.Match) -> str:
        moved = C.moved_to(m.group(1))
        return f"curriculum.{moved[0]}.{moved[1]}" if moved else m.group(0)

    lines = [re.sub(r"curriculum\.(\w+)", renamed, ln) if ln.lstrip().startswith("#") else ln
             for ln in path.read_text().splitlines()]
    for key in [k for k in new if new[k] != data.get(k)]:
        start = next((i for i, ln in enumerate(lines) if ln.startswith(f"{key}:")), None)
        if start is None:  # not a block mapping at the top: the whole file in block style, its comments first
            lines = [ln for ln in lines if ln.lstrip().startswith("#")] + [yaml.safe_dump(new, sort_keys=False)]
            break
        end = next((i for i in range(start + 1, len(lines)) if lines[i][:1] not in ("", " ", "\t", "#")), len(lines))
        while end > start + 1 and lines[end - 1][:1] in ("", "#"):  # the comments after the entry stay
            end -= 1
        entry = yaml.safe_dump({key: new[key]}, sort_keys=False, default_flow_style=None, width=100)
        lines = lines[:start] + entry.rstrip("\n").splitlines() + lines[end:]
    atomic_write_text(path, "\n".join(lines).rstrip("\n") + "\n")
    return notes or ["curriculum: sections reordered"]


def field_docs(cls=C.Config, prefix: str = "") -> list[tuple[str, Any, str, str]]:
    """(dotted name, default, allowed, doc) for every field: used by ``asp-jax config --help``."""
    rows = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        typ = hints[f.name]
        if typ is C.CurriculumConfig:
            C.teacher_schema("random")  # the built-in teachers' names and sections
            rows += field_docs(typ, prefix + f.name + ".")
            for name, schema in C.TEACHER_SCHEMAS.items():
                if schema.options is not None:
                    rows += field_docs(schema.options, f"{prefix}{f.name}.{name}.")
        elif f.name == "options" and cls is C.CurriculumConfig:
            continue
        elif dataclasses.is_dataclass(typ):
            rows += field_docs(typ, prefix + f.name + ".")
        else:
            rows.append((prefix + f.name, f.default, C.allowed(f), f.metadata.get("doc", "")))
    return rows

