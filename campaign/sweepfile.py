"""Reading a sweep file into plain data, refusing what would silently mean something else.

A sweep file is YAML, read with YAML 1.2 numbers (5e6 is a float) and these rules, each a clear
SpecError before anything else happens:

- the file must be UTF-8 text (an editor's UTF-16 or Latin-1 is named as such);
- a key given twice in one mapping is an error naming both lines (YAML keeps the last silently);
- an integer written with a leading zero is refused (YAML 1.1 reads 0144 as octal 100);
- aliases may not expand the document past MAX_VALUES values, nor may it nest deeper than MAX_DEPTH
  (a kilobyte "billion laughs" file would otherwise grow past gigabytes in an error message).

`extends: other.yaml` (a path relative to the file) starts from another sweep and changes only what
the file gives: a section's keys replace the base's one by one, a list replaces a list. A variant of
the paper's campaign (the disks regime, a Bond-number scan) then says only how it differs, and a
correction to the base reaches every variant. The chain stays inside the folder of the sweep file the
command was given (its subfolders included, symbolic links resolved): an absolute path or one that
leaves that folder is refused, so a sweep file handed to someone cannot make the tool read their other
files. And an error in a file the chain reads is told by its line, column and kind only, never by
quoting the file: only the user's own top-level file is quoted.
"""

from __future__ import annotations

import errno
import re
from pathlib import Path
from typing import Any

import yaml

from .errors import SpecError

MAX_VALUES = 100_000
"""Scalars a sweep file may expand to (with its aliases); the paper's sweep has about 100."""

MAX_DEPTH = 20
"""Levels of nesting a sweep file may have; a sweep uses three."""

MAX_FILE_BYTES = 1_000_000

MAX_EXTENDS = 5
"""Files an `extends:` chain may hold; a variant of a variant is the most a campaign needs."""


class _SweepLoader(yaml.SafeLoader):
    """YAML 1.2 numbers; duplicate keys and leading-zero integers refused. With `quote` false (a file
    an `extends:` chain reads) a refusal names the line and column, never the file's text."""

    quote = True

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)
            line = key_node.start_mark.line + 1
            if key in seen:
                if not self.quote:
                    raise SpecError(f"line {line}, column {key_node.start_mark.column + 1}: a key is given twice "
                                    f"in one mapping (first at line {seen[key]}); remove one of them")
                raise SpecError(f"line {line}: the key {_short(key)} is given twice (first at line {seen[key]}); "
                                "YAML would keep the last one silently; remove one of them")
            seen[key] = line
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_int(self, node: yaml.ScalarNode) -> int:
        text = str(node.value).replace("_", "")
        if re.fullmatch(r"[-+]?0[0-9]+", text):
            if not self.quote:
                raise SpecError(f"line {node.start_mark.line + 1}, column {node.start_mark.column + 1}: an integer "
                                "with a leading zero, which YAML 1.1 reads as octal; write it without")
            raise SpecError(f"line {node.start_mark.line + 1}: {node.value!s} is an integer with a leading zero, "
                            f"which YAML 1.1 reads as octal; write {int(text, 10)} (or what you meant) without it")
        return super().construct_yaml_int(node)


_SweepLoader.add_constructor("tag:yaml.org,2002:int", _SweepLoader.construct_yaml_int)
_SweepLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def _short(value: Any, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[:limit] + "...'"


def _check_size(node: yaml.Node, budget: list[int], depth: int = 0) -> None:
    """Walk the composed document as aliases expand it: refuse it past MAX_VALUES or MAX_DEPTH."""
    if depth > MAX_DEPTH:
        raise SpecError(f"the file nests deeper than {MAX_DEPTH} levels; a sweep file needs three")
    if isinstance(node, yaml.ScalarNode):
        budget[0] -= 1
        if budget[0] < 0:
            raise SpecError(f"the file expands to more than {MAX_VALUES} values (YAML aliases?); a sweep needs a "
                            "few hundred")
        return
    children = node.value if isinstance(node, yaml.SequenceNode) else [v for kv in node.value for v in kv]
    for child in children:
        _check_size(child, budget, depth + 1)


def read_yaml(text: str, quote: bool = True) -> Any:
    """Parse sweep YAML under the rules of this module (SpecError for what they refuse); `quote` false:
    the refusals do not quote the text."""
    loader = _SweepLoader(text)
    loader.quote = quote
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_size(node, [MAX_VALUES])
        return loader.construct_document(node)
    finally:
        loader.dispose()


def decode(raw: bytes, source: str) -> str:
    """The file as text: UTF-8 only, with a hint at the encoding it looks like otherwise."""
    if raw.startswith((b"\xff\xfe", b"\xfe\xff")) or raw[:200].count(b"\x00") > 10:
        raise SpecError(f"{source}: the file is UTF-16 (saved by a Windows editor?); save it as UTF-8")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SpecError(f"{source}: byte {exc.start} is not UTF-8 (the file looks like Latin-1 or another "
                        "8-bit encoding); save it as UTF-8") from None


def merge_sections(base: Any, changes: Any) -> Any:
    """`changes` over `base`: mappings merged key by key (recursively), anything else replaced."""
    if not isinstance(base, dict) or not isinstance(changes, dict):
        return changes
    merged = dict(base)
    for key, value in changes.items():
        merged[key] = merge_sections(base[key], value) if key in base else value
    return merged


def read_sweep_file(path: str | Path, _chain: tuple[Path, ...] = (), _root: Path | None = None) -> Any:
    """The sweep file's data, `extends:` resolved, every refusal a SpecError naming the file.

    `_root` is the folder of the file the chain starts from (the one the command was given): every file
    the chain reads must lie inside it once symbolic links are resolved."""
    path = Path(path)
    top = _root is None
    data = _read_one(path, quote=top)
    if not isinstance(data, dict) or "extends" not in data:
        return data
    if top:
        _root = _resolved(path.absolute().parent, path, "the folder of the sweep file")
    base_name = data.pop("extends")
    if not isinstance(base_name, str) or not base_name.strip():
        shown = _short(base_name) if top else f"a {type(base_name).__name__}"
        raise SpecError(f"{path}: extends: must be the path of another sweep file (relative to this one), "
                        f"not {shown}")
    if "name" not in data:
        raise SpecError(f"{path}: a sweep with extends: needs its own name: (with the base's it would share "
                        f"the base's workspace runs/<name>/)")
    if "\x00" in base_name or Path(base_name).is_absolute():
        raise SpecError(f"{path}: extends: {_short(base_name)} is not a relative path; give the base's path "
                        f"relative to this file, inside {_root}")
    base = _resolved(path.parent / base_name, path, f"extends: {base_name}")
    if not base.is_relative_to(_root):
        raise SpecError(f"{path}: extends: {base_name} leads out of the sweep's folder (to {base}); a sweep "
                        f"extends only files inside {_root}, the folder of the sweep file given")
    chain = _chain + (_resolved(path, path, "the sweep file"),)
    if base in chain:
        raise SpecError(f"{path}: extends: {base_name} leads back to a file already in the chain "
                        f"({' -> '.join(p.name for p in chain + (base,))})")
    if len(chain) >= MAX_EXTENDS:
        raise SpecError(f"{path}: extends: more than {MAX_EXTENDS} files in the chain")
    if not base.is_file():
        raise SpecError(f"{path}: extends: {base_name} is not a file (looked for {base})")
    inherited = read_sweep_file(base, chain, _root)
    if not isinstance(inherited, dict):
        raise SpecError(f"{path}: extends: {base_name} is not a sweep file (its top level is not a mapping of "
                        "settings)")
    return merge_sections(inherited, data)


def _resolved(path: Path, source: Path, what: str) -> Path:
    """`path` with every symbolic link resolved; a link that leads back to itself (directly or through
    others) is a SpecError naming `what`, not the RuntimeError or OSError pathlib raises."""
    try:
        return path.resolve(strict=True)
    except (FileNotFoundError, NotADirectoryError):
        return path.resolve()  # nothing there: refused by the caller as not a file
    except RuntimeError:  # Python < 3.13 on a loop
        pass
    except OSError as exc:
        if exc.errno != errno.ELOOP:
            raise SpecError(f"{source}: {what} cannot be read ({exc.strerror})") from None
    raise SpecError(f"{source}: {what} is a symbolic link that leads back to itself (a loop of links); "
                    "point it at a sweep file")


def _read_one(path: Path, quote: bool = True) -> Any:
    """One file's data under the rules of this module; `quote` false (a file an `extends:` chain reads):
    an error gives the line, column and kind of the problem, never the file's text."""
    try:
        if path.stat().st_size > MAX_FILE_BYTES:
            raise SpecError(f"{path}: {path.stat().st_size} bytes; a sweep file is a few kilobytes (at most "
                            f"{MAX_FILE_BYTES})")
        raw = path.read_bytes()
    except OSError as exc:
        raise SpecError(f"{path}: cannot read the sweep file ({exc.strerror})") from None
    try:
        return read_yaml(decode(raw, str(path)), quote=quote)
    except SpecError as exc:
        raise SpecError([m if m.startswith(str(path)) else f"{path}: {m}" for m in exc.messages]) from None
    except yaml.YAMLError as exc:
        if not quote:
            raise SpecError(f"{path}: not valid YAML: {_unquoted(exc)}") from None
        raise SpecError(f"{path}: not valid YAML: {_short(str(exc), 400)}") from None
    except RecursionError:
        raise SpecError(f"{path}: the file nests too deeply to read") from None


def _unquoted(exc: yaml.YAMLError) -> str:
    """Where a YAML error is and what kind it is, without a character of the file: PyYAML's own message
    quotes the offending line (and an alias's name, a character, a tag) from the text."""
    if isinstance(exc, yaml.reader.ReaderError):
        return f"byte {exc.position}: a character YAML does not accept ({exc.reason})"
    if not isinstance(exc, yaml.MarkedYAMLError):
        return "the parser stopped"
    mark = exc.problem_mark or exc.context_mark
    where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "somewhere"
    kind = "; ".join(_without_text(part) for part in (exc.context, exc.problem) if part)
    return f"{where}: {kind or 'the parser stopped'}"


_TEXT_IN_QUOTES = re.compile(r"'[^']*'|\"[^\"]*\"")


def _without_text(message: str) -> str:
    """A PyYAML message with every quoted part that may come from the file replaced by '...'. Kept: the
    grammar a parser error says it expected ("expected ',' or ']', but ..."), and token names
    ('<stream end>', '?'); what it found instead may be the file's own text (an alias's name, a character)."""
    grammar, found = "", message
    if message.startswith("expected ") and ", but " in message:
        grammar, found = message.split(", but ", 1)
        grammar += ", but "
    return grammar + _TEXT_IN_QUOTES.sub(lambda m: m[0] if re.fullmatch(r"'(<[a-z ]+>|[-?:,\[\]{}])'", m[0]) else "'...'", found)
