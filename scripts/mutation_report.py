"""Mutation score per module from mutmut's results, and the mutants the tests let through.

`make mutation` runs mutmut over the modules that [tool.mutmut] only_mutate names (pyproject.toml), then
this, from the project root: it reads mutmut's per-file results under mutants_dir and writes

- runs/mutation/score.json: per module and in total, how many mutants were killed out of how many, and
  the date mutmut's results were written (results_date);
- runs/mutation/survivors.txt: every mutant the tests did not kill, with its module, its line in the
  source and the diff of the mutated function.

A mutant counts as killed when a test failed on it (or it timed out: the tests noticed it looping);
it survives when every test that calls the mutated function passed, or when no selected test calls
the function at all ("no tests").

Judged survivors. docs/mutation_survivors.md lists every survivor of a run, one line each,
"- `name` — equivalent: why", "- `name` — harmless: why", "- `name` — gap: why" or
"- `name` — killed by test_x: why"; the lines marked equivalent or harmless name the judged mutants
(gap and killed lines do not: a gap is a real hole, a killed one dies on the next run). If
runs/mutation/equivalent.md (in --out) also exists, every mutant it names (any line starting with
"- `name`") is judged equivalent too. Judged survivors are tagged in survivors.txt, and a second score
leaves them out. It exits 1 when the total (counting judged survivors as survived) is under the floor,
so a drop shows.

It only reads mutmut's result files (it never runs mutmut): run it again to recount after editing the
judgements, with --out elsewhere (e.g. /tmp/report) to leave runs/mutation as it is.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
import tomllib
from collections import Counter
from datetime import UTC, datetime
from pathlib import Path

FLOOR_PERCENT = 85.0
KILLED = {"killed", "timeout", "caught by type check"}
SURVIVED = {"survived", "no tests"}
EQUIVALENT_LINE = re.compile(r"^\s*[-*]\s+`([^`]+)`")
JUDGED_LINE = re.compile(r"^\s*[-*]\s+`([^`]+)`\s*(?:—|–|-{1,2}|:)\s*(equivalent|harmless|gap|killed)\b", re.I)
JUDGED_CLASSES = {"equivalent", "harmless"}
JUDGEMENTS = Path("docs/mutation_survivors.md")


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
    """Every mutant named by a "- `name`" line of an equivalent.md (all of them judged equivalent)."""
    if not path.exists():
        return set()
    return {m.group(1) for line in path.read_text().splitlines() if (m := EQUIVALENT_LINE.match(line))}


def read_judgements(path: Path) -> dict[str, str]:
    """{mutant name: class} from docs/mutation_survivors.md: equivalent, harmless, gap or killed."""
    if not path.exists():
        return {}
    return {m.group(1): m.group(2).lower() for line in path.read_text().splitlines() if (m := JUDGED_LINE.match(line))}


def judged_survivors(judgements: dict[str, str], equivalent_md: set[str]) -> dict[str, str]:
    """{mutant name: equivalent|harmless}: the survivors that count as judged (not the gaps)."""
    judged = {name: "equivalent" for name in equivalent_md}
    judged.update({name: cls for name, cls in judgements.items() if cls in JUDGED_CLASSES})
    return judged


def results_date(mutants_dir: Path, modules: list[str]) -> str | None:
    """The UTC date of the newest mutmut result file: when the run being reported finished."""
    times = [p.stat().st_mtime for m in modules if (p := mutants_dir / (m + ".meta")).exists()]
    return datetime.fromtimestamp(max(times), UTC).date().isoformat() if times else None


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
    parser.add_argument("--judgements", type=Path, default=JUDGEMENTS,
                        help="the survivors judged one by one (lines marked equivalent or harmless count)")
    args = parser.parse_args(argv)
    root = Path.cwd()
    cfg = mutmut_config(root)
    mutants_dir = root / cfg.get("mutants_dir", "mutants")
    modules = list(cfg["only_mutate"])
    results = read_results(root, mutants_dir, modules)
    judged = judged_survivors(read_judgements(args.judgements), read_equivalent(args.out / "equivalent.md"))
    equivalent = set(judged)

    every = {name: m for mutants in results.values() for name, m in mutants.items()}
    score = {
        "floor_percent": FLOOR_PERCENT,
        "runtime_s": args.runtime_s,
        "results_date": results_date(mutants_dir, modules),
        "judgements": str(args.judgements) if args.judgements.exists() else None,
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
            tag = f" (judged {judged[name]})" if name in judged else ""
            blocks.append(f"## {module_name(path)} line {line}: {name} [{m['status']}]{tag}\n"
                          f"   {text}\n{diff_of(name, path)}\n")
    (args.out / "survivors.txt").write_text("\n".join(blocks) or "no survivors\n")

    width = max(len(p) for p in modules)
    print(f"{'module':<{width}}  killed / total  score  without judged")
    for path, t in score["modules"].items():
        pct = f"{t['percent']:5.1f}%" if t["percent"] is not None else "    -"
        pct_j = f"{t['percent_without_equivalent']:5.1f}%" if t["percent_without_equivalent"] is not None else "    -"
        print(f"{path:<{width}}  {t['killed']:6d} / {t['total']:5d}  {pct}  {pct_j} ({t['judged_equivalent']} judged)")
    t = score["total"]
    print(f"{'total':<{width}}  {t['killed']:6d} / {t['total']:5d}  {t['percent']:5.1f}%"
          + (f"  ({t['percent_without_equivalent']:.1f}% without {t['judged_equivalent']} judged equivalent "
             f"or harmless)" if t["judged_equivalent"] else ""))
    unjudged = [n for n, m in every.items() if m["status"] not in KILLED and n not in judged]
    print(f"judged survivors: {t['judged_equivalent']} of {t['survived']} ({args.judgements}); "
          f"not judged equivalent or harmless: {len(unjudged)}")
    print(f"survivors: {args.out / 'survivors.txt'} ({t['survived']}); score: {args.out / 'score.json'}")
    return 0 if (t["percent"] or 0.0) >= FLOOR_PERCENT else 1


if __name__ == "__main__":
    sys.exit(main())
