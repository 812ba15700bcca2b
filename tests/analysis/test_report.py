"""Tests of analysis.report on the synthetic workspace of tests/analysis/figures/test_figures.py."""

from __future__ import annotations

import ast
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from analysis import figures as F
from analysis import report as R

from ..analysis.figures import test_figures as H


class _Collect(HTMLParser):
    def __init__(self):
        super().__init__()
        self.imgs, self.links, self.tables, self.h1 = [], [], 0, ""
        self._in_h1 = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "img":
            self.imgs.append(a.get("src"))
        elif tag == "a":
            self.links.append(a.get("href"))
        elif tag == "table":
            self.tables += 1
        elif tag == "h1":
            self._in_h1 = True

    def handle_endtag(self, tag):
        if tag == "h1":
            self._in_h1 = False

    def handle_data(self, data):
        if self._in_h1:
            self.h1 += data


def _parse(path: Path) -> tuple[str, _Collect]:
    text = path.read_text(encoding="utf-8")
    p = _Collect()
    p.feed(text)
    return text, p


@pytest.fixture
def fast(monkeypatch):
    monkeypatch.setattr(F, "DPI", 60)


def test_report_full_workspace(tmp_path, fast):
    ws = H.make_workspace(tmp_path)
    (ws / "cases" / "r5_0_0" / "status.json").write_text(json.dumps({"state": "failed"}))
    out = R.write_report(ws)
    assert out == ws / "report.html"
    text, p = _parse(out)
    assert text.startswith("<!DOCTYPE html>") and text.rstrip().endswith("</html>")
    # the campaign name, escaped
    assert "synthetic &lt;test&gt; campaign" in text and "synthetic <test> campaign" in p.h1
    # every figure, referenced relatively, and the file exists
    # every figure but the wet diagnostics, which need a capillary block the synthetic tables lack
    diagnostics = {F.FIGURE_FILES[k] for k in ("escape_filter", "bridge_ruptures")}
    assert sorted(p.imgs) == sorted(f"figures/{n}" for n in set(F.FIGURE_FILES.values()) - diagnostics)
    for src in p.imgs:
        assert not src.startswith(("/", "file:", "http")) and (ws / src).exists()
    # captions
    assert text.count("<figcaption>") == len(F.FIGURE_FILES) - len(diagnostics)
    assert "run <code>r5_0.03_0</code>" in text  # the run of Figures 4-6
    # the summary table: one row per case, units in the headers, rounded numbers
    summary = pd.read_parquet(ws / "tables" / "summary.parquet")
    assert p.tables == 1
    tbody = text[text.index("<tbody>"):text.index("</tbody>")]
    assert tbody.count("<tr") == len(summary)
    for header in ("V_in (m/s)", "w (kg/kg)", "e_r (–)", "V_ej (m/s)", "N_ej (grains)", "95% CI"):
        assert header in text, header
    body = text[text.index("<table"):text.index("</table>")]
    for tok in re.findall(r"\d+\.\d+(?:e[-+]\d+)?", body):  # at most 3 significant digits
        mantissa = tok.split("e")[0].replace(".", "").lstrip("0")
        assert len(mantissa) <= 3, f"{tok} is not rounded"
    # the value of one cell equals the table's mean to 3 significant digits
    first = summary.sort_values(["incident_velocity", "moisture"]).iloc[0]
    assert R._sig(first["e_r_mean"]) in body
    # counts of finished runs and run folders by state
    assert f"<b>{len(pd.read_parquet(ws / 'tables' / 'runs.parquet'))}</b> finished impact runs" in text
    assert "done: 1" in text and "failed: 1" in text
    # links to the tables
    for name in ("runs", "summary", "ejecta"):
        for ext in ("csv", "parquet"):
            assert f"tables/{name}.{ext}" in p.links


def test_report_without_pairs_and_tables(tmp_path, fast):
    ws = H.make_workspace(tmp_path, pairs=False, moistures=(0.0,), velocities=(5,), repeats=1)
    (ws / "sweep.json").unlink()  # no campaign name: the folder's name is used
    for ext in ("csv", "parquet"):
        (ws / "tables" / f"summary.{ext}").unlink()
    out = R.write_report(ws)
    text, p = _parse(out)
    assert "ws" in p.h1
    assert sorted(p.imgs) == sorted(f"figures/{F.FIGURE_FILES[k]}" for k in ("grains_speed", "ejecta_hist"))
    assert "has no dump.pairs" in text  # the reason the force figures are missing
    assert "no summary table in tables/" in text and "No summary table yet" in text
    assert p.tables == 0 and "tables/runs.csv" in p.links and "tables/summary.csv" not in p.links
    # an empty workspace (no tables, no runs) still gives a page, without drawing
    empty = tmp_path / "empty"
    empty.mkdir()
    text, p = _parse(R.write_report(empty, draw=False))
    assert p.imgs == [] and p.tables == 0
    assert "No summary table yet" in text and "no tables in" in text
    assert "<b>0</b> finished impact runs" in text


def test_summary_display_table_formatting():
    s = pd.DataFrame({"incident_velocity": [1.0, 1.0], "moisture": [0.0, 0.025], "impacts": [10, 1],
                      "e_r_mean": [0.5512345, np.nan], "e_r_ci95_low": [0.5, np.nan], "e_r_ci95_high": [0.6012, np.nan],
                      "n_ej_mean": [12.34, 0.0], "n_ej_ci95_low": [10.0, np.nan], "n_ej_ci95_high": [14.7, np.nan],
                      "rebounded_mean": [1.0, 0.0]})
    t = R.summary_display_table(s)
    assert t[("w (kg/kg)", "")].tolist() == ["0", "0.025"]
    assert t[("e_r (–)", "mean")].tolist() == ["0.551", "–"]
    assert t[("e_r (–)", "95% CI")].tolist() == ["0.500 – 0.601", "–"]
    assert t[("N_ej (grains)", "mean")].tolist() == ["12.3", "0"]
    assert ("V_ej (m/s)", "mean") not in t.columns  # absent observable: no column
    assert R._sig(1.23456e-6) == "1.23e-06" and R._sig(float("inf")) == "–"


def test_analysis_is_standalone():
    """figures.py and report.py must not import the campaign package."""
    for mod in (F, R):
        tree = ast.parse(Path(mod.__file__).read_text())
        names = [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
        names += [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.level == 0]
        assert not [m for m in names if m.split(".")[0] == "campaign"], mod.__file__


# --------------------------------------------------------------------------- the template


CLAIMS = pd.DataFrame([
    {"id": "a", "section": "3.3", "statement": "e_r <script>alert(1)</script> & friends", "observable": "e_r",
     "test": "mean of dry impacts", "paper": "0.5-0.6", "measured": 0.55123, "ci95_low": 0.5, "ci95_high": 0.6,
     "n": 12, "verdict": "reproduced", "why": "within"},
    {"id": "b", "section": "3.1", "statement": "N_ej falls with w", "observable": "n_ej", "test": "paired slope",
     "paper": "< 0", "measured": np.nan, "ci95_low": np.nan, "ci95_high": np.nan, "n": 1,
     "verdict": "not testable here", "why": "too few values"},
    {"id": "c", "section": "3.2", "statement": "P rises", "observable": "energy_ratio", "test": "paired",
     "paper": "> 0", "measured": 0.2, "ci95_low": -0.1, "ci95_high": 0.5, "n": 20, "verdict": "not shown",
     "why": "undecided", "min_detectable_effect": 0.42, "points_needed": 23.0},
])

CONVERGENCE_MD = """| rung | vs | settings | CPU s/impact | speedup | e_r |
|---|---|---|---|---|---|
| stiff | stiff | numerics.max_overlap_fraction=0.02 | 0.753 | 1x | ref 0.646 (n=12) |
| soft <b>bold</b> | stiff | (the sweep's own) | 0.209 | 3.6x | -10.0 ± 6.2% ** (n=12) |
"""


def test_report_template_sections_and_escaping(tmp_path, fast):
    ws = H.make_workspace(tmp_path)
    CLAIMS.to_csv(ws / "tables" / "claims.csv", index=False)
    (ws / "tables" / "convergence.md").write_text(CONVERGENCE_MD)
    pd.DataFrame({"rung": ["stiff"]}).to_csv(ws / "tables" / "convergence.csv", index=False)
    pd.DataFrame({"bed_id": ["bed<1>", "bed2"], "moisture": [0.0, 0.03], "youngs_modulus_pa": [5e6, 5e6],
                  "packing.porosity": [0.21, np.nan], "packing.coordination": [3.9, 4.1],
                  "packing.surface_roughness_diameters": [0.49, 0.5], "packing.depth_diameters": [5.8, 5.7],
                  "wall_time_s": [1.5, 2.25], "cpu_time_s": [0.4, 0.5]}).to_csv(ws / "tables" / "beds.csv", index=False)
    out = R.write_report(ws)
    (ws / "figures" / "convergence.png").write_bytes((ws / "figures" / F.FIGURE_FILES["e_r"]).read_bytes())
    out = R.write_report(ws, draw=False)
    text, p = _parse(out)
    # claims: user text escaped, the verdict cell coloured, the value with its interval and n
    assert "<script>" not in text and "e_r &lt;script&gt;alert(1)&lt;/script&gt; &amp; friends" in text
    assert '<td class="ok">reproduced</td>' in text and '<td class="na">not testable here</td>' in text
    assert "0.551 [0.500, 0.600], n = 12" in text
    assert '<td class="open">not shown</td>' in text and "<td>0.420; 23 points</td>" in text
    # speed against error: the figure and the Markdown table as an HTML table (escaped, no separator row)
    assert "Speed against error" in text and "figures/convergence.png" in p.imgs
    conv = text[text.index("Speed against error"):text.index("<h2>Tables")]
    assert "<th>CPU s/impact</th>" in conv and conv.count("<tr>") == 3  # header + 2 rungs
    assert "soft &lt;b&gt;bold&lt;/b&gt;" in conv and "---" not in conv and "(the sweep&#39;s own)" in conv
    # beds: the listed columns only, escaped
    beds = text[text.index("<h2>Beds"):text.index("<h2>Summary")]
    assert "bed&lt;1&gt;" in beds and "porosity (–)" in beds and "surface roughness (&lt;d&gt;)" in beds
    assert "cpu" not in beds
    assert "0.210" in beds and "–" in beds
    # one more table each, and the links to them
    assert p.tables == 4
    for name in ("tables/claims.csv", "tables/beds.csv", "tables/convergence.md", "tables/convergence.csv"):
        assert name in p.links, name
    # the captions of Figures 4-6 name each panel's run and time after launch and after the impact
    assert "one panel per moisture level" in text
    assert "w = 0: run <code>r5_0_0</code>" in text and "w = 0.03: run <code>r5_0.03_0</code>" in text
    assert "No run of this repeat with a dump at w = 0.01." in text  # the synthetic workspace has no such dump
    assert "fewer than 3 values" in text


def test_report_without_optional_sections(tmp_path, fast):
    ws = H.make_workspace(tmp_path, moistures=(0.0,), velocities=(5,), repeats=1)
    text, p = _parse(R.write_report(ws))
    assert "Speed against error" not in text and "<h2>Beds" not in text and "No claims table yet" in text
    assert "one panel per moisture level" not in text and "run <code>r5_0_0</code>, V<sub>in</sub> = 5 m/s" in text


def test_report_renders_the_template_once_chosen(tmp_path, fast, monkeypatch):
    """The page comes from analysis/templates/report.html.j2 with autoescape; the runs of
    Figures 4-6 are chosen once, by draw_all."""
    env = R._environment()
    assert env.autoescape is True
    assert Path(env.get_template(R.TEMPLATE).filename) == Path(R.__file__).parent / "templates" / "report.html.j2"
    ws = H.make_workspace(tmp_path, moistures=(0.0, 0.03), velocities=(5,), repeats=1)
    calls = []
    real = F.select_panels
    monkeypatch.setattr(F, "select_panels", lambda *a, **k: calls.append(a) or real(*a, **k))
    monkeypatch.setattr(F, "choose_run", lambda *a, **k: pytest.fail("choose_run called by the report"))
    R.write_report(ws, case_run_id="r5_0_0")
    assert len(calls) == 1
    text = (ws / "report.html").read_text()
    assert "run <code>r5_0_0</code>" in text and "r5_0.03_0" not in text.split("<h2>Figures")[1].split("<h2>Tables")[0]
