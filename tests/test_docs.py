"""The docs a user reads: a README short enough to read (100-150 lines), links that lead somewhere, and
every generated block the same as what `make docs` would write now."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

from campaign.plan import make_plan
from campaign.spec import parse_sweep
from campaign.sweepfile import read_yaml

from .conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from readme_blocks import exit_codes_block, sweeps_block  # noqa: E402
from splice_block import splice  # noqa: E402

README = ROOT / "README.md"
GUIDE = ROOT / "docs" / "guide"
README_LINES = (100, 150)

FENCE = re.compile(r"^```.*?^```", re.S | re.M)
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def relative_links(text: str) -> list[str]:
    """The targets of a Markdown page's links and images that are files of the checkout: no scheme, no
    bare anchor, outside code blocks (whose brackets are code)."""
    targets = LINK.findall(FENCE.sub("", text))
    return [t for t in targets if not re.match(r"^[a-z][a-z0-9+.-]*:", t) and not t.startswith("#")]


def broken_links(page: Path) -> list[str]:
    """The relative links of a page whose file (the part before any #anchor) does not exist."""
    return [t for t in relative_links(page.read_text()) if not (page.parent / t.split("#")[0]).exists()]


def test_the_readme_is_100_to_150_lines():
    low, high = README_LINES
    n = len(README.read_text().splitlines())
    assert low <= n <= high, f"README.md has {n} lines; a user's README has {low}-{high}"


PAGES = [README, *sorted(GUIDE.glob("*.md")), *sorted((ROOT / "docs" / "notebook").glob("*.md"))]


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_points_to_a_file(page):
    assert broken_links(page) == []


def test_broken_links_finds_a_missing_file_and_skips_urls_anchors_and_code(tmp_path):
    (tmp_path / "there.md").write_text("x")
    page = tmp_path / "page.md"
    page.write_text("[a](there.md) [b](there.md#part) [c](https://example.org/x) [d](#top) ![e](gone.png)\n"
                    "```sh\nls [f](in_code.md)\n```\n[g](sub/missing.md)\n")
    assert relative_links(page.read_text()) == ["there.md", "there.md#part", "gone.png", "sub/missing.md"]
    assert broken_links(page) == ["gone.png", "sub/missing.md"]


def test_the_guide_has_the_pages_the_readme_promises():
    for name in ("tutorial", "sweep_reference", "slurm", "modelling_choices", "splash_definitions",
                 "speed_against_error", "reproduction", "commands", "sweep_files"):
        assert (GUIDE / f"{name}.md").is_file(), name


def _current(text: str, name: str, block: str) -> bool:
    return splice(text, name, block) == text


def test_the_readme_blocks_are_the_generated_ones():
    """`make docs` splices them; a shipped sweep or an exit code changed without it fails here."""
    readme = README.read_text()
    assert _current(readme, "shipped_sweeps", sweeps_block()), "run `make docs`"
    assert _current(readme, "exit_codes", exit_codes_block()), "run `make docs`"
    assert not _current(readme, "exit_codes", exit_codes_block().replace("130", "131"))


def test_the_faithful_headline_is_the_studys_own_table():
    """`make faithful` and `make docs` splice docs/results/convergence_faithful_summary.md into the guide."""
    guide = (GUIDE / "speed_against_error.md").read_text()
    summary = (ROOT / "docs" / "results" / "convergence_faithful_summary.md").read_text()
    assert _current(guide, "convergence_faithful", summary)


def test_the_readme_example_sweep_validates_and_plans():
    block = re.search(r"^```yaml\n(.*?)^```", README.read_text(), re.S | re.M)
    assert block, "README.md shows no example sweep"
    lines = block.group(1).splitlines()
    assert 15 <= len(lines) <= 25
    plan = make_plan(parse_sweep(read_yaml(block.group(1)), "README.md"))
    assert plan.impacts and plan.beds


DATE = re.compile(r"\b\d{4}-\d\d-\d\d\b")


def dates_in(text: str) -> list[str]:
    """The dates a page says, link targets left out (a link may name a dated notebook file)."""
    return DATE.findall(re.sub(r"\]\([^)]*\)", "]()", text))


@pytest.mark.parametrize("page", [README, *sorted(GUIDE.glob("*.md"))], ids=lambda p: p.name)
def test_the_readme_and_the_guide_name_no_dates(page):
    """Dated measurements belong in docs/notebook/; a guide says how things are."""
    assert dates_in(page.read_text()) == []


def test_dates_in_skips_link_targets():
    assert dates_in("see [the study](../notebook/2026-12-16-x.md)") == []
    assert dates_in("measured on 2026-12-16 ([log](a.md))") == ["2026-12-16"]


def _blocks(page: Path, language: str) -> list[str]:
    return re.findall(rf"^```{language}\n(.*?)^```", page.read_text(), re.S | re.M)


def test_the_tutorials_sweep_is_the_shipped_one():
    """The tutorial shows sweeps/incident_angle.yaml as it is (test_shipped_sweeps runs its plan)."""
    shown = _blocks(GUIDE / "tutorial.md", "yaml")[0]
    assert shown == (ROOT / "sweeps" / "incident_angle.yaml").read_text()


def test_the_tutorials_figure_code_runs_on_a_summary_table(tmp_path, monkeypatch):
    """Its plot code on a constructed summary (one row per case, the angle a column) writes the figure;
    on a summary without the angle column it fails, as a reader's would."""
    import matplotlib

    matplotlib.use("Agg")
    import pandas as pd

    code = next(b for b in _blocks(GUIDE / "tutorial.md", "python") if "savefig" in b)
    (tmp_path / "runs" / "incident_angle" / "tables").mkdir(parents=True)
    cases = [(v, w, a) for v in (2.0, 6.0) for w in (0.0, 0.03) for a in (8.0, 11.5, 15.0)]
    summary = pd.DataFrame(cases, columns=["incident_velocity", "moisture", "impact.incident_angle_deg"])
    summary["n_ej_mean"] = range(len(summary))
    summary.to_csv(tmp_path / "runs" / "incident_angle" / "tables" / "summary.csv", index=False)
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "tutorial.md", "exec"), {})
    assert (tmp_path / "runs" / "incident_angle" / "n_ej_against_angle.png").stat().st_size > 0
    summary.drop(columns="impact.incident_angle_deg").to_csv(
        tmp_path / "runs" / "incident_angle" / "tables" / "summary.csv", index=False)
    with pytest.raises(KeyError, match="incident_angle_deg"):
        exec(compile(code, "tutorial.md", "exec"), {})
