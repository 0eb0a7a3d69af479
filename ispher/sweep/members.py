"""Sweep members: ``--vary KEY=SPEC`` parsing, the Cartesian product, folder names, validation.

A *variation* is one case key with the values it takes; a *member* is one point of the
product of all variations: its parameters, the ``--set`` overrides that make its case,
and the name of its output folder. :func:`resolve_members` validates every member's case
up front and raises one :class:`SweepError` listing every problem before anything runs.

SPEC is a comma list of YAML values (``0,0.03,1`` or ``ruge_stuben,none``) or a range
``start:stop:step`` whose stop is included when the grid reaches it within float
round-off (``0:1:0.05`` has 21 values, the last exactly 1.0).
"""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

__all__ = ["SweepError", "Variation", "Member", "ResolvedMember", "parse_spec", "parse_vary",
           "expand", "member_overrides", "resolve_members", "case_fingerprint", "format_value", "warn_inert_options"]

#: grid points are rounded to this many significant digits (0.1 * 3 -> 0.3, not 0.30000000000000004)
SIGNIFICANT_DIGITS = 12
#: folder names longer than this fall back to a short stable name (the parameters are in sweep.csv)
MAX_NAME_LENGTH = 96
#: more members than this is almost surely a typo in a range
MAX_MEMBERS = 10000


class SweepError(ValueError):
    """Bad sweep input (a spec, a key, a member's case): ``problems`` has one line each."""

    def __init__(self, problems: Sequence[str]):
        self.problems = list(dict.fromkeys(problems)) or ["invalid sweep"]
        head = self.problems[0] if len(self.problems) == 1 else (
            f"{len(self.problems)} problems:\n" + "\n".join(f"  - {p}" for p in self.problems))
        super().__init__(head)


@dataclass(frozen=True)
class Variation:
    """One varied case key (dotted, as ``--set`` takes it) and its values, in order."""

    key: str
    values: tuple[Any, ...]


@dataclass(frozen=True)
class Member:
    """One point of the sweep: ``params`` maps each varied key to its value; ``name`` is its folder."""

    name: str
    params: dict[str, Any]

    @property
    def overrides(self) -> list[str]:
        return member_overrides(self.params)


@dataclass(frozen=True)
class ResolvedMember:
    """A member with its validated case, the case's resolved YAML text and fingerprint."""

    member: Member
    case: Any
    case_text: str
    fingerprint: str

    @property
    def name(self) -> str:
        return self.member.name


def _round(x: float) -> float:
    return float(f"{x:.{SIGNIFICANT_DIGITS}g}")


def _number(text: str, what: str, label: str) -> float:
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise SweepError([f"{label}: the range {what} {text.strip()!r} is not a finite number"])
    return float(value)


def parse_spec(spec: str, *, label: str = "--vary") -> tuple[Any, ...]:
    """The values of SPEC: ``a,b,c`` (each a YAML value) or ``start:stop:step`` (stop inclusive).

    A range counts ``n = (stop - start) / step`` steps and includes ``stop`` when ``n`` is
    within 1e-9 of an integer, so ``0:1:0.1`` gives 11 values ending at 1.0; each value is
    ``start + i step`` rounded to 12 significant digits. A negative step counts down.
    Raises :class:`SweepError` naming the spec and what is allowed.
    """
    text = spec.strip()
    if not text:
        raise SweepError([f"{label}: empty value list; give a comma list (0,0.03,1) or a range start:stop:step"])
    if ":" in text and "," not in text and not text.startswith(("[", "{", '"', "'")):
        parts = text.split(":")
        if len(parts) != 3:
            raise SweepError([f"{label}: the range {text!r} must be start:stop:step (three numbers)"])
        start, stop, step = (_number(p, w, label) for p, w in zip(parts, ("start", "stop", "step")))
        if step == 0 or (stop - start) * step < 0:
            raise SweepError([f"{label}: the range {text!r} never reaches its stop: the step must be non-zero "
                              "and point from start to stop"])
        n_float = (stop - start) / step
        n = math.floor(n_float + 1e-9)
        if n + 1 > MAX_MEMBERS:
            raise SweepError([f"{label}: the range {text!r} has {n + 1} values (at most {MAX_MEMBERS})"])
        values = [_round(start + i * step) for i in range(n + 1)]
        if abs(n_float - n) <= 1e-9:
            values[-1] = stop  # exactly the stop that was typed
        return tuple(values)
    raw = _split_commas(text)
    if any(not item for item in raw):
        raise SweepError([f"{label}: empty item in the list {text!r}"])
    try:
        items = [yaml.safe_load(item) for item in raw]  # 'null' is a value (e.g. turbulence off)
    except yaml.YAMLError as exc:
        raise SweepError([f"{label}: {text!r} is not a comma list of YAML values "
                          f"({getattr(exc, 'problem', None) or exc})"]) from None
    if len(set(map(format_value, items))) != len(items):
        raise SweepError([f"{label}: the list {text!r} repeats a value"])
    return tuple(items)


def _split_commas(text: str) -> list[str]:
    """Split on commas outside brackets, so ``[0,1],[2,3]`` is two list values."""
    out, depth, cur = [], 0, ""
    for ch in text:
        depth += ch in "[{"
        depth -= ch in "]}"
        if ch == "," and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    out.append(cur)
    return [s.strip() for s in out]


def parse_vary(text: str) -> Variation:
    """``KEY=SPEC`` -> :class:`Variation`; the key is a dotted case key (``ppe.alpha``)."""
    key, sep, spec = text.partition("=")
    key = key.strip()
    if not sep or not key or any(not p.strip() for p in key.split(".")):
        raise SweepError([f"--vary {text}: expected KEY=SPEC with a dotted case key, e.g. "
                          "--vary ppe.alpha=0:1:0.05 or --vary particles.spacing=0.02,0.01"])
    return Variation(key, parse_spec(spec, label=f"--vary {text}"))


def format_value(value: Any) -> str:
    """A value as ``--set`` reads it back (YAML flow style; JSON is YAML)."""
    if isinstance(value, str):
        return value
    if isinstance(value, float) and value.is_integer() and abs(value) < 1e15:
        return repr(value)  # 1.0, not 1: keeps the type in the folder name and override
    return json.dumps(value, separators=(",", ":"))


def member_overrides(params: dict[str, Any]) -> list[str]:
    """The ``--set`` strings of a member's parameters."""
    return [f"{k}={format_value(v)}" for k, v in params.items()]


_UNSAFE = re.compile(r"[^A-Za-z0-9._=+\-]")


_COMPACT = str.maketrans({"{": None, "}": None, "[": None, "]": None, '"': None, ":": "-", ",": "_"})


def _folder_name(params: dict[str, Any]) -> str:
    """``key=value`` pairs joined by ``__``; lists and mappings compacted (``[1,2]`` -> ``1_2``,
    ``{"model":"sps"}`` -> ``model-sps``); other unsafe characters become ``_``."""
    name = "__".join(f"{k}={format_value(v).translate(_COMPACT) if not isinstance(v, str) else v}"
                     for k, v in params.items())
    return _UNSAFE.sub("_", name)


def _short_name(index: int, params: dict[str, Any]) -> str:
    digest = hashlib.sha1(json.dumps(list(params.items()), default=str).encode()).hexdigest()[:8]
    return f"member{index:04d}-{digest}"


def expand(variations: Sequence[Variation]) -> list[Member]:
    """The Cartesian product of the variations (the first key varies slowest), named.

    Each member's folder is ``key1=v1__key2=v2`` (characters other than letters, digits
    and ``._=+-`` become ``_``), or ``member0007-<hash>`` when that is too long or two
    members would collide; sweep.csv records the folder of every member.
    """
    keys = [v.key for v in variations]
    dup = sorted({k for k in keys if keys.count(k) > 1})
    if dup:
        raise SweepError([f"--vary {k}: the key is varied twice; give one --vary per key" for k in dup])
    if not variations:
        return []
    combos = list(itertools.product(*(v.values for v in variations)))
    if len(combos) > MAX_MEMBERS:
        raise SweepError([f"the sweep has {len(combos)} members (at most {MAX_MEMBERS})"])
    params = [dict(zip(keys, combo)) for combo in combos]
    names = [_folder_name(p) for p in params]
    clash = {n for n in names if names.count(n) > 1}
    return [Member(name=(_short_name(i, p) if (len(n) > MAX_NAME_LENGTH or n in clash) else n), params=p)
            for i, (n, p) in enumerate(zip(names, params))]


def case_fingerprint(case) -> str:
    """A hash of the resolved case without provenance: equal for equal cases."""
    from ..case import dump_case

    return hashlib.sha256(dump_case(case, extra={}).encode()).hexdigest()[:16]


def resolve_members(case_file: str | Path, members: Sequence[Member], *, base_overrides: Sequence[str] = (),
                    varied_label: str = "--vary {key}") -> list[ResolvedMember]:
    """Load and validate every member's case; one :class:`SweepError` with all problems if any fail.

    The problem lines are the case loader's (file or ``--set KEY=VALUE``, key, value,
    what is allowed). A problem with a varied key is reported as ``--vary KEY: ...``
    (``varied_label``) once (an unknown key is unknown for every value); a problem that only some
    members have is prefixed with the member's folder name; the rest are listed once.
    """
    from ..case import CaseError, dump_case, load_case

    resolved, per_member = [], []
    for m in members:
        try:
            case = load_case(case_file, overrides=[*base_overrides, *m.overrides])
        except CaseError as err:
            lines = []
            for p in err.problems:
                for key, override in zip(m.params, m.overrides):
                    if p.startswith(f"--set {override}: "):
                        p = varied_label.format(key=key) + ": " + p[len(f"--set {override}: "):]
                        break
                lines.append(p)
            per_member.append((m, lines))
            continue
        resolved.append(ResolvedMember(m, case, dump_case(case), case_fingerprint(case)))
    if per_member:
        count: dict[str, int] = {}
        for _, lines in per_member:
            for p in set(lines):
                count[p] = count.get(p, 0) + 1
        varied = tuple(varied_label.format(key=k) + ": " for k in members[0].params)
        problems = [p if (p.startswith(varied) or count[p] == len(members)) else f"member {m.name}: {p}"
                    for m, lines in per_member for p in lines]
        raise SweepError(problems)
    return resolved


def warn_inert_options(resolved: Sequence[ResolvedMember], stream=None) -> list[str]:
    """Print (to stderr) each case option that has no effect in some members, once, with how many
    (:func:`ispher.case.inert.inert_options`); returns the lines printed."""
    from ..case.inert import inert_options

    where: dict[str, list[str]] = {}
    for r in resolved:
        for item in inert_options(r.case):
            where.setdefault(str(item), []).append(r.member.name)
    lines = []
    for text, names in where.items():
        scope = "" if len(names) == len(resolved) else \
            f" (in {len(names)} of {len(resolved)} members: {', '.join(names[:3])}{', ...' if len(names) > 3 else ''})"
        lines.append(f"ispher: warning: {text}{scope}")
    for line in lines:
        print(line, file=stream or sys.stderr)
    return lines
