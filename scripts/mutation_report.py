"""Mutation score per module from mutmut's results, and the mutants the tests let through.

`make mutation` runs mutmut over the modules that [tool.mutmut] only_mutate names (pyproject.toml), then
this, from the project root: it reads mutmut's per-file results under mutants_dir and writes

- runs/mutation/score.json: per module and in total, how many mutants were killed out of how many;
- runs/mutation/survivors.txt: every mutant the tests did not kill, with its module, its line in the
  source and the diff of the mutated function.

A mutant counts as killed when a test failed on it (or it timed out: the tests noticed it looping);
it survives when every test that calls the mutated function passed, or when no selected test calls
the function at all ("no tests"). If runs/mutation/equivalent.md names mutants (a line starting with
"- `name`"), they are reported as judged equivalent and a second score leaves them out. It exits 1
when the total is under the floor, so a drop shows.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import tomllib
from collections import Counter
from pathlib import Path

FLOOR_PERCENT = 85.0
KILLED = {"killed", "timeout", "caught by type check"}
SURVIVED = {"survived", "no tests"}
EQUIVALENT_LINE = re.compile(r"^\s*[-*]\s+`([^`]+)`")


def mutmut_config(root: Path) -> dict:
    return tomllib.loads((root / "pyproject.toml").read_text())["tool"]["mutmut"]


def module_name(path: str) -> str:
    return path.removesuffix(".py").replace("/", ".")


def read_results(root: Path, mutants_dir: Path, modules: list[str]) -> dict[str, dict[str, dict]]:
    """{module file: {mutant name: {"status", "line"}}} from mutmut's .meta files."""
    from mutmut.stats import status_by_exit_code

    results: dict[str, dict[str, dict]] = {}
    for path in modules:
        meta_path = mutants_dir / (path + ".meta")
        if not meta_path.exists():
            raise SystemExit(f"no mutmut results for {path} ({meta_path} missing): run `make mutation`")
        meta = json.loads(meta_path.read_text())
        spans = meta.get("source_span_by_key", {})
        results[path] = {
            name: {"status": status_by_exit_code[code], "line": spans[name][0] if name in spans else None}
            for name, code in meta["exit_code_by_key"].items()
        }
    return results


def read_equivalent(path: Path) -> set[str]:
    if not path.exists():
        return set()
    return {m.group(1) for line in path.read_text().splitlines() if (m := EQUIVALENT_LINE.match(line))}


def tally(mutants: dict[str, dict], equivalent: set[str]) -> dict:
    counts = Counter(m["status"] for m in mutants.values())
    total = len(mutants)
    killed = sum(counts[s] for s in KILLED)
    judged = sum(1 for name, m in mutants.items() if name in equivalent and m["status"] not in KILLED)
    return {
        "total": total,
        "killed": killed,
        "survived": sum(counts[s] for s in SURVIVED),
        "percent": round(100.0 * killed / total, 1) if total else None,
        "judged_equivalent": judged,
        "percent_without_equivalent": round(100.0 * killed / (total - judged), 1) if total > judged else None,
        "by_status": dict(sorted(counts.items())),
    }


def diff_of(name: str, path: str) -> str:
    from mutmut.mutation.diff_apply import get_diff_for_mutant

    try:
        return get_diff_for_mutant(name, path=path)
    except Exception as exc:  # the report should list a survivor even if mutmut cannot show it
        return f"(no diff: {type(exc).__name__}: {exc})"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("runs/mutation"), help="where to write the report")
    parser.add_argument("--runtime-s", type=float, default=None, help="wall time of the mutmut run, recorded")
    args = parser.parse_args(argv)
    root = Path.cwd()
    cfg = mutmut_config(root)
    mutants_dir = root / cfg.get("mutants_dir", "mutants")
    modules = list(cfg["only_mutate"])
    results = read_results(root, mutants_dir, modules)
    equivalent = read_equivalent(args.out / "equivalent.md")

    every = {name: m for mutants in results.values() for name, m in mutants.items()}
    score = {
        "floor_percent": FLOOR_PERCENT,
        "runtime_s": args.runtime_s,
        "total": tally(every, equivalent),
        "modules": {path: tally(mutants, equivalent) for path, mutants in results.items()},
    }
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "score.json").write_text(json.dumps(score, indent=2) + "\n")

    sources = {path: (root / path).read_text().splitlines() for path in modules}
    blocks = []
    for path, mutants in results.items():
        for name, m in sorted(mutants.items(), key=lambda kv: (kv[1]["line"] or 0, kv[0])):
            if m["status"] in KILLED:
                continue
            line = m["line"]
            text = sources[path][line - 1].strip() if line and line <= len(sources[path]) else ""
            tag = " (judged equivalent)" if name in equivalent else ""
            blocks.append(f"## {module_name(path)} line {line}: {name} [{m['status']}]{tag}\n"
                          f"   {text}\n{diff_of(name, path)}\n")
    (args.out / "survivors.txt").write_text("\n".join(blocks) or "no survivors\n")

    width = max(len(p) for p in modules)
    print(f"{'module':<{width}}  killed / total  score")
    for path, t in score["modules"].items():
        pct = f"{t['percent']:5.1f}%" if t["percent"] is not None else "    -"
        print(f"{path:<{width}}  {t['killed']:6d} / {t['total']:5d}  {pct}")
    t = score["total"]
    print(f"{'total':<{width}}  {t['killed']:6d} / {t['total']:5d}  {t['percent']:5.1f}%"
          + (f"  ({t['percent_without_equivalent']:.1f}% without {t['judged_equivalent']} judged equivalent)"
             if t["judged_equivalent"] else ""))
    print(f"survivors: {args.out / 'survivors.txt'} ({t['survived']}); score: {args.out / 'score.json'}")
    return 0 if (t["percent"] or 0.0) >= FLOOR_PERCENT else 1


if __name__ == "__main__":
    sys.exit(main())
