"""Load a case: YAML file -> ``--set`` overrides -> validation -> frozen ``Case``.

Every problem (YAML, overrides, field validation, geometry consistency) is collected and
raised as one ``CaseError`` whose lines name the source (file or ``--set KEY=VALUE``),
the dotted key, the value and what is allowed, e.g.::

    cases/x.yaml: ppe.alpha = 1.5: must be <= 1 (weight of the density-invariant
        source term, 0..1) [line 12]
    cases/x.yaml: ppe.alpah: unknown key; did you mean 'alpha'? (allowed: alpha, tol, ...)
"""
from __future__ import annotations

import copy
import difflib
import json
import math
import re
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, TypeAdapter, ValidationError

from .errors import CaseError
from .schema import (
    SKIP_SEMANTICS, Case, FreeSurface, Geometry, Loc, Particles, Physics, Probe, Time, Waves, _list_item, _model_in,
    _strip_annotated, _union_args, _walk, check_semantics, format_loc,
)

__all__ = ["load_case", "case_from_dict", "apply_overrides", "dump_case", "CaseError"]


# --------------------------------------------------------------------------- YAML
def _read_yaml(path: Path, source: str) -> tuple[Any, dict[Loc, int], list[str]]:
    """Parsed data, the line of every key, and problems (duplicate keys)."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise CaseError([f"{source}: file not found"], source=source) from None
    except IsADirectoryError:
        raise CaseError([f"{source}: is a directory, not a case file"], source=source) from None
    except UnicodeDecodeError:
        raise CaseError([f"{source}: not a UTF-8 text file"], source=source) from None
    except OSError as exc:
        raise CaseError([f"{source}: cannot read file: {exc.strerror or exc}"],
                        source=source) from None
    try:
        data = yaml.safe_load(text)
        root = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        what = str(getattr(exc, "problem", None) or exc).strip()
        context, cmark = getattr(exc, "context", None), getattr(exc, "context_mark", None)
        if context and getattr(exc, "problem", None):
            what += f" ({context}" + (f" at line {cmark.line + 1})" if cmark else ")")
        raise CaseError([f"{source}: YAML syntax error{where}: {what}"], source=source) from None
    lines: dict[Loc, int] = {}
    problems: list[str] = []
    if root is not None:
        _index_nodes(root, (), lines, problems, source, set())
    return data, lines, problems


def _index_nodes(node: yaml.Node, loc: Loc, lines: dict[Loc, int], problems: list[str],
                 source: str, active: set[int]) -> None:
    if id(node) in active:  # recursive alias
        return
    active = active | {id(node)}
    if isinstance(node, yaml.MappingNode):
        first: dict[str, int] = {}
        for knode, vnode in node.value:
            if knode.tag == "tag:yaml.org,2002:merge":
                continue
            key = str(knode.value)
            line = knode.start_mark.line + 1
            if key in first:
                problems.append(f"{source}: {format_loc(loc + (key,))}: duplicate key (lines "
                                f"{first[key]} and {line}); give each key once")
            else:
                first[key] = line
            lines.setdefault(loc + (key,), line)
            _index_nodes(vnode, loc + (key,), lines, problems, source, active)
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            lines.setdefault(loc + (i,), item.start_mark.line + 1)
            _index_nodes(item, loc + (i,), lines, problems, source, active)


# --------------------------------------------------------------------------- overrides
def _apply(data: dict, overrides: Sequence[str], source: str
           ) -> tuple[dict, list[str], dict[Loc, str]]:
    """Apply ``--set`` overrides to a copy: (data, problems, origin of each touched path)."""
    data = copy.deepcopy(data)
    problems: list[str] = []
    origins: dict[Loc, str] = {}
    for raw in overrides:
        label = f"--set {raw}"
        key, sep, text = str(raw).partition("=")
        key = key.strip()
        if not sep or not key:
            problems.append(f"{label}: expected KEY=VALUE with a dotted key, e.g. "
                            "--set ppe.alpha=0.3")
            continue
        parts = key.split(".")
        if any(not p.strip() for p in parts):
            problems.append(f"{label}: empty part in the dotted key {key!r}")
            continue
        try:
            value = yaml.safe_load(text) if text.strip() else None
        except yaml.YAMLError as exc:
            problems.append(f"{label}: the value {text!r} is not valid YAML "
                            f"({getattr(exc, 'problem', None) or exc})")
            continue
        node: Any = data
        loc: Loc = ()
        ok = True
        for n, part in enumerate(parts):
            last = n == len(parts) - 1
            if isinstance(node, dict):
                step: str | int = part.strip()
                if last:
                    node[step] = value
                elif not isinstance(node.get(step), (dict, list)):
                    if node.get(step) is not None:
                        problems.append(f"{label}: {format_loc(loc + (step,))} is "
                                        f"{_show(node[step])} in {source}, not a mapping or a "
                                        f"list, so it has no key {parts[n + 1]!r}")
                        ok = False
                        break
                    node[step] = [] if parts[n + 1].strip().isdigit() else {}
                    origins.setdefault(loc + (step,), label)
            elif isinstance(node, list):
                if not re.fullmatch(r"\d+", part.strip()):
                    problems.append(f"{label}: {format_loc(loc)} is a list; address its items "
                                    f"by index 0..{len(node) - 1}, not {part!r}")
                    ok = False
                    break
                step = int(part)
                if step > len(node):
                    problems.append(f"{label}: {format_loc(loc)} has {len(node)} items; index "
                                    f"{step} is out of range (use 0..{len(node)}, where "
                                    f"{len(node)} appends an item)")
                    ok = False
                    break
                if step == len(node):
                    node.append(None)
                    origins.setdefault(loc + (step,), label)
                if last:
                    node[step] = value
                elif not isinstance(node[step], (dict, list)):
                    if node[step] is not None:
                        problems.append(f"{label}: {format_loc(loc + (step,))} is "
                                        f"{_show(node[step])}, not a mapping or a list")
                        ok = False
                        break
                    node[step] = [] if parts[n + 1].strip().isdigit() else {}
                    origins.setdefault(loc + (step,), label)
            loc = loc + (step,)
            if not last:
                node = node[step]
        if ok:
            origins[loc] = label
    return data, problems, origins


def apply_overrides(data: dict, overrides: Sequence[str], *, source: str) -> dict:
    """A copy of ``data`` with ``--set`` style overrides ``"a.b.c=value"`` applied.

    The value is parsed with ``yaml.safe_load`` ("0.3" -> 0.3, "[1, 2]" -> list,
    "true" -> bool, "" -> null). List items are addressed by index
    ("probes.0.position=[1.18, 0.02]"; index len(list) appends). Missing intermediate
    keys create mappings, so a misspelt key reaches validation and is reported there
    with a suggestion. ``source`` names where ``data`` came from, for messages.
    Raises ``CaseError`` listing every malformed override.
    """
    out, problems, _ = _apply(data, overrides, source)
    if problems:
        raise CaseError(problems, source=source)
    return out


# --------------------------------------------------------------------------- errors
def _show(v: Any) -> str:
    if isinstance(v, bool):
        s = "true" if v else "false"
    elif v is None:
        s = "null"
    elif isinstance(v, tuple):
        s = repr(list(v))
    else:
        s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def _resolve(loc: tuple) -> tuple[Loc, Any, type[BaseModel] | None, Any]:
    """Map a pydantic error location to (key path, FieldInfo, parent model, type).

    Drops pydantic's union-member tags (e.g. ``"literal['auto']"``) so a key's errors from
    every union member group under one path; FieldInfo is that of the last named key.
    """
    tp: Any = Case
    keys: list[str | int] = []
    finfo = None
    parent: type[BaseModel] | None = None
    for item in loc:
        model = _model_in(tp) if tp is not None else None
        if model is not None:
            parent = model
            keys.append(item)
            if isinstance(item, str) and item in model.model_fields:
                finfo = model.model_fields[item]
                tp = finfo.annotation
            else:
                tp = None
            continue
        bare = _strip_annotated(tp) if tp is not None else None
        if bare is not None and _union_args(bare) and isinstance(item, str):
            continue  # union member tag
        if isinstance(item, int) and bare is not None:
            keys.append(item)
            item_tp = _list_item(bare)
            if item_tp is None:
                args = getattr(bare, "__args__", ())
                item_tp = args[item] if item < len(args) else None
            tp = item_tp
            continue
        keys.append(item)
        args = getattr(bare, "__args__", ()) if bare is not None else ()
        tp = args[1] if getattr(bare, "__origin__", None) is dict and len(args) == 2 else None
    return tuple(keys), finfo, parent, tp


def _hint(finfo: Any) -> str:
    if finfo is None:
        return ""
    extra = finfo.json_schema_extra if isinstance(finfo.json_schema_extra, dict) else {}
    unit, allowed = extra.get("unit"), extra.get("allowed")
    label = unit
    if not label and finfo.description:
        label = re.split(r"\. | \(|; |\.$|: ", finfo.description, maxsplit=1)[0]
        label = label[:1].lower() + label[1:]
    parts = [p for p in (label, allowed) if p]
    return f" ({', '.join(parts)})" if parts else ""


def _fixed_tuple_len(tp: Any) -> int | None:
    bare = _strip_annotated(tp) if tp is not None else None
    if getattr(bare, "__origin__", None) is tuple and _list_item(bare) is None:
        return len(bare.__args__)
    return None


def _items(n: Any) -> str:
    return f"{n} item" if n == 1 else f"{n} items"


def _requirement(err: dict, tp: Any) -> str | None:
    """What the value must be, as a phrase ('>= 1', 'a number'), or None if not a type/range."""
    t, ctx = err["type"], err.get("ctx") or {}
    num = lambda x: f"{x:g}" if isinstance(x, (int, float)) else str(x)  # noqa: E731
    n = _fixed_tuple_len(tp)
    table = {
        "greater_than": lambda: f"> {num(ctx.get('gt'))}",
        "greater_than_equal": lambda: f">= {num(ctx.get('ge'))}",
        "less_than": lambda: f"< {num(ctx.get('lt'))}",
        "less_than_equal": lambda: f"<= {num(ctx.get('le'))}",
        "float_type": lambda: "a number", "float_parsing": lambda: "a number",
        "bool_not_number": lambda: "a number", "finite_number": lambda: "a finite number",
        "int_type": lambda: "an integer", "int_parsing": lambda: "an integer",
        "int_from_float": lambda: "an integer", "bool_not_int": lambda: "an integer",
        "bool_type": lambda: "true or false", "bool_parsing": lambda: "true or false",
        "string_type": lambda: "a string", "string_too_short": lambda: "a non-empty string",
        "literal_error": lambda: str(ctx.get("expected", "")),
        "model_type": lambda: "a mapping of keys", "model_attributes_type":
            lambda: "a mapping of keys", "dict_type": lambda: "a mapping of keys",
        "tuple_type": lambda: f"a list of {n} numbers" if n else "a list",
        "list_type": lambda: f"a list of {n} numbers" if n else "a list",
        "too_short": lambda: (f"a list of exactly {n} numbers" if n else
                              f"a list of at least {_items(ctx.get('min_length'))}"),
        "too_long": lambda: (f"a list of exactly {n} numbers" if n else
                             f"a list of at most {_items(ctx.get('max_length'))}"),
    }
    fn = table.get(t)
    return fn() if fn else None


def _suggest(key: str, model: type[BaseModel] | None) -> str:
    if model is None:
        return f"{key}: unknown key"
    names = list(model.model_fields)
    close = difflib.get_close_matches(str(key), names, n=1, cutoff=0.6)
    if close:
        tip = f"did you mean {close[0]!r}?"
    else:
        # A key put in the wrong section: look for it under every section.
        leaves = {k: k.rsplit(".", 1)[-1] for k, *_ in _walk(Case, "") if "[]" not in k}
        hits = [k for k, leaf in leaves.items()
                if difflib.get_close_matches(str(key), [leaf], n=1, cutoff=0.8)]
        tip = f"did you mean {hits[0]!r}?" if hits else "no similar key"
    return f"unknown key; {tip} (allowed: {', '.join(names)})"


def _source_for(loc: Loc, origins: dict[Loc, str], default: str) -> str:
    best: Loc | None = None
    for o in origins:
        if loc[: len(o)] == o and (best is None or len(o) > len(best)):
            best = o
    return origins[best] if best is not None else default


def _line_for(loc: Loc, lines: dict[Loc, int] | None) -> str:
    if not lines:
        return ""
    for n in range(len(loc), 0, -1):
        if loc[:n] in lines:
            return f" [line {lines[loc[:n]]}]"
    return ""


def _required_leaves(model: type[BaseModel], prefix: Loc) -> list[tuple[Loc, Any]]:
    out = []
    for name, finfo in model.model_fields.items():
        if not finfo.is_required():
            continue
        sub = _model_in(finfo.annotation)
        if sub is not None:
            out += _required_leaves(sub, prefix + (name,))
        else:
            out.append((prefix + (name,), finfo))
    return out


class _Reporter:
    def __init__(self, source: str, origins: dict[Loc, str], lines: dict[Loc, int] | None):
        self.source, self.origins, self.lines = source, origins, lines
        self.problems: list[str] = []

    def add(self, loc: Loc, text: str) -> None:
        src = _source_for(loc, self.origins, self.source)
        line = _line_for(loc, self.lines) if src == self.source else ""
        self.problems.append(f"{src}: {format_loc(loc)}{'' if text.startswith('=') else ':'}"
                             f"{' ' if text else ''}{text}{line}")

    def pydantic(self, err: ValidationError, prefix: Loc = ()) -> None:
        errors = err.errors(include_url=False)
        resolved = [(e, *_resolve(prefix + tuple(e["loc"]))) for e in errors]
        all_keys = [r[1] for r in resolved]
        groups: dict[Loc, dict[str, Any]] = {}
        for e, keys, finfo, parent, tp in resolved:
            t = e["type"]
            if t == "too_short" and any(k[: len(keys)] == keys and len(k) > len(keys)
                                        for k in all_keys):
                continue  # items that failed were dropped; their own errors say why
            g = groups.setdefault(keys, {"req": [], "other": [], "finfo": finfo,
                                         "input": e.get("input")})
            if t == "extra_forbidden":
                g["other"].append(_suggest(keys[-1], parent))
            elif t == "missing":
                sub = _model_in(tp)
                if sub is not None:
                    for leaf, lf in _required_leaves(sub, keys):
                        groups.setdefault(leaf, {"req": [], "other": [], "finfo": lf,
                                                 "input": None})["other"].append(
                            "required key missing" + _hint(lf))
                else:
                    g["other"].append("required key missing" + _hint(finfo))
            else:
                req = _requirement(e, tp)
                if req is not None:
                    if req not in g["req"]:
                        g["req"].append(req)
                else:
                    msg = str(e.get("msg", "invalid"))
                    msg = re.sub(r"^(Value error|Assertion failed), ", "", msg)
                    g["other"].append(f"= {_show(e.get('input'))}: {msg}")
        for keys, g in groups.items():
            if g["req"]:
                reqs = g["req"]
                self.add(keys, f"= {_show(g['input'])}: must be {' or '.join(reqs)}"
                               f"{_hint(g['finfo'])}")
            for text in g["other"]:
                self.add(keys, text)


def _semantic_inputs(data: dict) -> dict[str, Any]:
    """Validate the sections the semantic checks need one by one; None where invalid. A section
    left out counts as ``missing``: None (skip its checks), or its defaults where it has them."""
    ctx = {SKIP_SEMANTICS: True}
    out: dict[str, Any] = {}
    for key, model, missing in (("geometry", Geometry, None), ("particles", Particles, None),
                                ("probes", tuple[Probe, ...], ()), ("time", Time, None), ("waves", Waves, None),
                                ("physics", Physics, {}), ("free_surface", FreeSurface, {})):
        adapter = TypeAdapter(model)
        try:
            value = data.get(key, missing)
            out[key] = None if value is None else adapter.validate_python(value, context=ctx)
        except ValidationError:
            out[key] = None
    return out


def _absolute_references(data: dict, base_dir: Path) -> None:
    """Make each probe's ``reference.csv`` path absolute (relative to ``base_dir``), in place,
    so that the resolved case a run saves elsewhere still finds the file."""
    probes = data.get("probes")
    for probe in probes if isinstance(probes, list) else ():
        ref = probe.get("reference") if isinstance(probe, dict) else None
        if isinstance(ref, dict) and isinstance(ref.get("csv"), str) and ref["csv"].strip():
            ref["csv"] = str((base_dir / Path(ref["csv"]).expanduser()).resolve())
    waves = data.get("waves")
    paddle = waves.get("paddle") if isinstance(waves, dict) else None
    series = paddle.get("series") if isinstance(paddle, dict) else None
    if isinstance(series, dict) and isinstance(series.get("file"), str) and series["file"].strip():
        series["file"] = str((base_dir / Path(series["file"]).expanduser()).resolve())


def _reference_problems(case: Case) -> list[tuple[Loc, str]]:
    """A probe's reference CSV must exist and name the columns t and value in its header."""
    out: list[tuple[Loc, str]] = []
    for i, probe in enumerate(case.probes):
        if probe.reference is None or probe.reference.csv is None:
            continue
        loc, path = ("probes", i, "reference", "csv"), Path(probe.reference.csv)
        try:
            with path.open(encoding="utf-8") as fh:
                line = fh.readline()
                while line.startswith("#"):  # leading comment lines: the data's source and conversion
                    line = fh.readline()
                header = [c.strip() for c in line.strip().split(",")]
        except FileNotFoundError:
            out.append((loc, f"= {str(path)!r}: file not found (a relative path is relative to "
                        "the case file); give a CSV with a header row t,value"))
            continue
        except (OSError, UnicodeDecodeError) as exc:
            out.append((loc, f"= {str(path)!r}: cannot read the file ({exc})"))
            continue
        missing = [c for c in ("t", "value") if c not in header]
        if missing:
            out.append((loc, f"= {str(path)!r}: the header row {','.join(header)!r} lacks the "
                        f"column{'s' if len(missing) > 1 else ''} {' and '.join(missing)}; the first line "
                        "must name the columns t (s) and value"))
    return out


def _build(data: Any, *, source: str, overrides: Sequence[str],
           lines: dict[Loc, int] | None, problems: list[str], base_dir: Path | None = None) -> Case:
    if data is None:
        data = {}
    if not isinstance(data, dict):
        kind = type(data).__name__
        raise CaseError(problems + [f"{source}: the top level must be a mapping of keys "
                                    f"(name:, particles:, geometry:, time:, ...), not a {kind}"],
                        source=source)
    data, oproblems, origins = _apply(data, overrides, source)
    _absolute_references(data, base_dir if base_dir is not None else Path.cwd())
    rep = _Reporter(source, origins, lines)
    rep.problems = list(problems) + oproblems
    case = None
    try:
        case = Case.model_validate(data, context={SKIP_SEMANTICS: True})
    except ValidationError as err:
        rep.pydantic(err)
        sem = check_semantics(**_semantic_inputs(data))
    else:
        sem = check_semantics(geometry=case.geometry, particles=case.particles,
                              probes=case.probes, time=case.time, waves=case.waves, physics=case.physics,
                              free_surface=case.free_surface) + _reference_problems(case)
    for loc, msg in sem:
        rep.add(loc, msg)
    if rep.problems or case is None:
        raise CaseError(rep.problems, source=source)
    return case


def case_from_dict(data: dict, *, source: str = "<dict>", overrides: Sequence[str] = ()) -> Case:
    """Validate a case given as a mapping (as parsed from YAML), after ``--set`` overrides.

    ``source`` names the origin in messages; relative file paths in it are relative to
    the current directory. Raises ``CaseError`` with every problem.
    """
    return _build(data, source=source, overrides=overrides, lines=None, problems=[])


def load_case(path: str | Path, overrides: Sequence[str] = ()) -> Case:
    """Read, override, validate: the typed, frozen ``Case`` of a YAML case file.

    Raises ``CaseError`` listing every problem (missing file, YAML syntax, unknown keys,
    out-of-range values, geometry inconsistencies, malformed overrides).
    """
    source = str(path)
    data, lines, problems = _read_yaml(Path(path), source)
    return _build(data, source=source, overrides=overrides, lines=lines, problems=problems,
                  base_dir=Path(path).resolve().parent)


# --------------------------------------------------------------------------- dump
_PLAIN = re.compile(r"[A-Za-z_][A-Za-z0-9_.\-/]*")


def _scalar(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            return ".nan" if math.isnan(v) else (".inf" if v > 0 else "-.inf")
        return yaml.safe_dump(v).splitlines()[0]
    if isinstance(v, str):
        if _PLAIN.fullmatch(v) and yaml.safe_load(v) == v:
            return v
        return json.dumps(v, ensure_ascii=False)  # a JSON string is a YAML double-quoted one
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_scalar(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_scalar(str(k))}: {_scalar(x)}" for k, x in v.items()) + "}"
    return json.dumps(str(v))


def _emit(model: BaseModel, indent: int, out: list[str], comments: bool) -> None:
    pad = " " * indent
    for name, finfo in type(model).model_fields.items():
        if name == "provenance":
            continue
        value = getattr(model, name)
        if comments and finfo.description:
            out += [f"{pad}# {line}" for line in
                    textwrap.wrap(finfo.description, width=max(40, 86 - indent),
                                       break_on_hyphens=False)]
        if isinstance(value, BaseModel):
            out.append(f"{pad}{name}:")
            _emit(value, indent + 2, out, comments)
        elif isinstance(value, tuple) and value and all(isinstance(v, BaseModel) for v in value):
            out.append(f"{pad}{name}:")
            for item in value:
                sub: list[str] = []
                _emit(item, indent + 4, sub, comments=False)
                sub[0] = f"{pad}  - " + sub[0][indent + 4:]
                out += sub
        else:
            out.append(f"{pad}{name}: {_scalar(value)}")


def dump_case(case: Case, *, extra: dict | None = None) -> str:
    """The resolved case as YAML text: every key with the value used, defaults filled.

    Each key is preceded by its description as a comment. ``extra`` (e.g.
    ``{"ispher_version": ..., "git": ...}``) is written under a top-level
    ``provenance:`` key (replacing any provenance the case carried); the text loads
    back with ``load_case`` into an equal ``Case`` (with ``provenance = extra``).
    """
    out = ["# ispher case file, resolved: every key with the value used for the run",
           "# (defaults filled in, --set overrides applied). Re-run it as is with",
           "#   ispher run <this file>", ""]
    _emit(case, 0, out, comments=True)
    prov = extra if extra is not None else case.provenance
    if prov is not None:
        prov = json.loads(json.dumps(prov, default=str))
        out += ["", "# Where this run came from; not read by the solver.", "provenance:"]
        block = yaml.safe_dump(prov, sort_keys=False, default_flow_style=False,
                               allow_unicode=True, width=10**6) if prov else "{}\n"
        if prov:
            out += ["  " + line for line in block.rstrip("\n").splitlines()]
        else:
            out[-1] = "provenance: {}"
    return "\n".join(out) + "\n"
