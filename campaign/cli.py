"""The `campaign` command: parses arguments and calls the library, nothing more.

Every problem the library raises is a campaign.errors.CampaignError carrying its exit code (0 all good,
1 some run failed, 2 the sweep file or the command line is wrong and nothing ran, 3 the environment
cannot run LIGGGHTS); it is reported here, in one place.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import math
import os
import re
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from .errors import EXIT_ENVIRONMENT, EXIT_INTERRUPTED, CampaignError, SpecError


def usable_cpus() -> int:
    """The CPUs this process may run on: in a cluster allocation or under taskset that is what was
    granted (sched_getaffinity), not every core of the node (os.cpu_count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def _with_sweep(sub: Any, name: str, help_: str) -> argparse.ArgumentParser:
    """A subcommand that reads a sweep file and works in a workspace."""
    sp = sub.add_parser(name, help=help_)
    sp.add_argument("sweep", type=Path, help="sweep file (YAML)")
    sp.add_argument("--workspace", type=Path, default=None, help="campaign folder (default: runs/<sweep name>)")
    return sp


def _schema_parser(sub: Any) -> None:
    """`campaign schema`: the sweep file's schema, needing no sweep file."""
    sp = sub.add_parser("schema", help="print or write the sweep file's JSON schema (for editors) or its "
                        "Markdown reference; runs nothing")
    sp.add_argument("--format", choices=["json", "markdown"], default="json",
                    help="json: the JSON schema editors complete YAML with (default); markdown: the reference")
    sp.add_argument("--out", type=Path, default=None, metavar="FILE", help="write to FILE (default: print)")


def _bed_store_flag(sp: argparse.ArgumentParser) -> None:
    """--bed-store: where finished beds are shared across workspaces (campaign/bedstore.py)."""
    sp.add_argument("--bed-store", metavar="DIR", default=None,
                    help="folder of finished beds shared across workspaces: a bed of the same id is taken from "
                    "it instead of settled, a bed settled here is published into it; 'none' disables it "
                    "(default: $CAMPAIGN_BED_STORE, else $XDG_CACHE_HOME/campaign/beds or ~/.cache/campaign/beds)")


def _parser() -> argparse.ArgumentParser:
    from . import __version__
    from .executors.registry import add_executor_arguments

    p = argparse.ArgumentParser(prog="campaign", description=__doc__.splitlines()[0])
    p.add_argument("--version", action="version", version=f"campaign {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    with_sweep = functools.partial(_with_sweep, sub)

    run = with_sweep("run", "run every unfinished bed and impact, then write the tables")
    run.add_argument("-j", "--jobs", type=int, default=usable_cpus(),
                     help="LIGGGHTS processes at a time (default: the CPUs this process may use)")
    run.add_argument("--dry-run", action="store_true", help="validate and render what can be rendered; run nothing")
    add_executor_arguments(run, "campaign report")
    _bed_store_flag(run)
    one = with_sweep("run-one", "run one bed or impact of the plan (what a scheduler's array task calls)")
    which = one.add_mutually_exclusive_group(required=True)
    which.add_argument("--bed", metavar="ID", nargs="+", help="bed id (`campaign status` lists them); several "
                       "are run one after the other")
    which.add_argument("--impact", metavar="ID", nargs="+", help="impact run id (`campaign plan` lists them); "
                       "several (a batched array task's) are run one after the other, a failed one recorded "
                       "and the next one run")
    _bed_store_flag(one)
    plan = with_sweep("plan", "print the impacts the sweep means, one row each; runs nothing")
    plan.add_argument("--format", choices=["csv", "table"], default="table")
    find = with_sweep("find", "print the folders (and state) of the impacts whose settings match; runs nothing")
    find.add_argument("--where", metavar="KEY=VALUE", nargs="+", action="extend", default=None,
                      help="a setting as section.field (e.g. liquid.target_bond_number=10), or case_id, "
                      "run_id, repeat, bed_id; numbers compare as numbers; every term must match")
    with_sweep("status", "summarise what the workspace holds for this sweep")
    report = with_sweep("report", "re-analyse finished runs and rebuild the tables and figures, without LIGGGHTS")
    report.add_argument("--tables-only", action="store_true",
                        help="rebuild the tables from the stored splash.json files, without re-reading dumps")
    report.add_argument("--reanalyse-all", action="store_true",
                        help="re-read every finished impact's dumps (default: only those whose splash.json is "
                        "missing, or was made with other analysis definitions or another version of the analysis code)")
    report.add_argument("--case", default=None,
                        help="run id (or case id) drawn in Figures 4-6 (default: V_in nearest 5 m/s, wettest)")
    report.add_argument("--time", type=_time_after_launch, default=None,
                        help="time after launch drawn in Figures 4-6, s (default: 10 ms after the impact)")
    with_sweep("validate", "check the sweep file and the numerics of every point; runs nothing")
    _schema_parser(sub)
    conv = with_sweep("converge", "run the sweep's convergence ladder on the same impacts and write the "
                      "speed-against-error tables and figure")
    conv.add_argument("-j", "--jobs", type=int, default=usable_cpus(),
                      help="LIGGGHTS processes at a time (default: the CPUs this process may use)")
    conv.add_argument("--rungs", metavar="NAMES", default=None,
                      help="run only these rungs (comma-separated names or shell patterns, e.g. 'faithful,depth*'); "
                      "the tables still show every rung that has finished runs")
    conv.add_argument("--no-run", action="store_true",
                      help="only rebuild the convergence tables and figure from what has finished")
    conv.add_argument("--import", dest="imports", metavar="FILE", action="append", default=None,
                      help="finished impacts of an earlier study (its tables/convergence_runs.csv, e.g. from "
                      "another machine): used for the runs of the same id this workspace has not finished, "
                      "which are then not run; repeatable")
    add_executor_arguments(conv, "campaign converge --no-run")
    _bed_store_flag(conv)
    scr = with_sweep("screen", "run the sweep's screen design (Morris and fractional factorial) on shared "
                     "beds and impact points, and write tables/screen.csv, the ranking and screen_best.yaml")
    scr.add_argument("-j", "--jobs", type=int, default=usable_cpus(),
                     help="LIGGGHTS processes at a time (default: the CPUs this process may use)")
    scr.add_argument("--no-run", action="store_true",
                     help="only rebuild the screen's tables, figure and screen_best.yaml from what has finished")
    add_executor_arguments(scr, "campaign screen --no-run")
    _bed_store_flag(scr)
    cal = with_sweep("calibrate", "run the rounds of the screen's Bayesian calibration (screen.calibrate) "
                     "and write tables/calibration.csv, calibration_posterior.csv and calibration_best.yaml")
    cal.add_argument("-j", "--jobs", type=int, default=usable_cpus(),
                     help="LIGGGHTS processes at a time (default: the CPUs this process may use)")
    cal.add_argument("--no-run", action="store_true",
                     help="only rebuild the calibration's tables, figure and calibration_best.yaml from what has "
                     "finished (the rounds it reaches)")
    add_executor_arguments(cal, "campaign calibrate --no-run")
    _bed_store_flag(cal)
    conv.add_argument("--reference", metavar="RUNG", default=None,
                      help="compare with this rung where the sweep compares with the faithful one (when the "
                      "faithful rung could not be afforded, the stiffest rung that ran); rungs with their own "
                      "compare_to keep it")
    return p


def _interrupt(signum, frame):
    raise KeyboardInterrupt(signal.Signals(signum).name)


def _time_after_launch(text: str) -> float:
    """--time: seconds after the launch, a finite number >= 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not math.isfinite(value) or value < 0:
        raise argparse.ArgumentTypeError(f"{text}: a time after the launch is a finite number of seconds >= 0")
    return value


def _workspace(args: argparse.Namespace, sweep) -> Path:
    return args.workspace or Path("runs") / sweep.name


_UNSHOWN = re.compile("[\x00-\x09\x0b-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")
"""What a message may not send to the terminal raw: the C0 and C1 control characters but the newline
(ESC starts an ANSI sequence that recolours, moves the cursor or retitles the window; a carriage return
overwrites the line it ends), the Unicode line separators, and the bidirectional overrides and isolates
that reorder the text a reader sees."""


_ESCAPES = {"\t": "\\t", "\r": "\\r"}


def shown(text: str) -> str:
    """A message as the terminal may print it: every character of _UNSHOWN escaped as Python writes it
    (\\x1b, \\r, \\u202e), the rest (text, Unicode letters, the message's own line breaks) as it is. A
    message quotes what the user gave (a sweep's key, a path, an option), which may hold any of them."""
    return _UNSHOWN.sub(lambda m: _ESCAPES.get(m[0]) or (f"\\x{ord(m[0]):02x}" if ord(m[0]) < 0x100
                                                      else f"\\u{ord(m[0]):04x}"), text)



def _print_message(line: str, first: str, rest: str) -> None:
    """One message to stderr, escaped; where it holds a line break (a key of the sweep may), the lines
    after the first are indented under it, so a quoted line break cannot pose as a message of its own."""
    head, *more = shown(line).split("\n")
    print(first + head, file=sys.stderr)
    for part in more:
        print(rest + part, file=sys.stderr)


@contextlib.contextmanager
def _command_signals() -> Iterator[None]:
    """The command's signal handlers, for the command's duration only: SIGPIPE as default (`campaign plan
    ... | head` ends quietly), SIGTERM and SIGHUP as Ctrl-C (stop LIGGGHTS, keep what finished). The
    previous handlers come back after, so main() called in a long-lived process (a notebook, a test)
    leaves that process's handlers as they were; the library (campaign.api) installs none."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    signals = (signal.SIGPIPE, signal.SIGTERM, signal.SIGHUP)
    previous = {s: signal.getsignal(s) for s in signals}
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    for stop in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(stop, _interrupt)
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler if handler is not None else signal.SIG_DFL)


def main(argv: list[str] | None = None) -> int:
    with _command_signals():
        return _main(argv)


def _main(argv: list[str] | None) -> int:
    args = _parser().parse_args(argv)
    try:
        return _dispatch(args)
    except SpecError as exc:
        _print_message(f"{args.sweep}: the sweep cannot be run:", "campaign: ", "    ")
        for line in exc.messages:
            _print_message(line, "  - ", "    ")
        return exc.exit_code
    except CampaignError as exc:
        for line in exc.messages:
            indent = line[:len(line) - len(line.lstrip(" "))]
            if indent:
                _print_message(line[len(indent):], indent, indent + "  ")
            else:
                _print_message(line, "campaign: ", "    ")
        return exc.exit_code
    except KeyboardInterrupt:
        print("campaign: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:  # the workspace's files: a full disk, a file where a folder must be, ...
        from .workspace import os_reason

        where = exc.filename2 or exc.filename or "the workspace"  # a rename's target, not its temporary file
        print(f"campaign: {where}: {os_reason(exc)}", file=sys.stderr)
        return EXIT_ENVIRONMENT


def _schema(args: argparse.Namespace) -> int:
    from .schema_doc import render
    from .workspace import atomic_write_text

    text = render(args.format)
    if args.out is None:
        sys.stdout.write(text)
    else:
        atomic_write_text(args.out, text)
    return 0


def _dispatch(args: argparse.Namespace) -> int:
    if args.command == "schema":
        return _schema(args)
    from . import commands
    from .adaptive_run import sweep_plan
    from .executors.base import preflight
    from .spec import load_sweep

    sweep = load_sweep(args.sweep)
    root = _workspace(args, sweep)
    if sweep.screen is not None:  # every command plans the screen's design (campaign/screen.py)
        from .screen import screen_plan

        plan = screen_plan(sweep).plan
    else:
        plan = sweep_plan(sweep, root)  # an adaptive sweep's: the points its rounds have reached
    preflight(plan)
    handler = getattr(commands, f"cmd_{args.command.replace('-', '_')}")
    return handler(plan, root, args)


if __name__ == "__main__":
    sys.exit(main())
