"""docs/results.md opens with the generated claims table (analysis/reports/claims.py), whose every
number comes from a generated report: a cell and its source may not differ."""
from __future__ import annotations

from pathlib import Path

import pytest

from saltation.analysis.reports import claims
from saltation.parameters import ConfigError

ROOT = Path(__file__).resolve().parents[1]


def test_results_md_opens_with_the_generated_claims_table():
    page = (ROOT / "docs" / "results.md").read_text()
    generated = claims.table(claims._load(ROOT / "docs"))
    assert generated in page, "the claims table is stale: run `make claims`"
    # the answer first: the table comes before the first section of evidence
    assert page.index(claims.BEGIN) < page.index("\n## ")


def test_the_verdicts_follow_their_numbers(tmp_path):
    """The rules, on the numbers as they stand: a flux interval that reaches 0 is no jump,
    the letter's form with q~_0 < 0 is no jump either, a focus interval without 5 mm
    differs."""
    src = claims._load(ROOT / "docs")
    rows = {r["claim"][:2]: r for r in claims.rows(src)}
    q = src["finite_size"]["rest"].get("q_edge_steady") or src["finite_size"]["rest"]["q_edge"]
    assert rows["1."]["verdict"].startswith("not shown") == (q["q_lo"] <= 0)
    assert ("q~_0 < 0" in rows["4."]["verdict"]) == (src["flux_law"]["bootstrap"]["letter"]
                                                      ["q_0"][1] < 0)
    focus = src["flux_law"]["focus"]
    assert ("not 5" in rows["6."]["verdict"]) == (not focus["low_mm"] <= 5 <= focus["high_mm"])


def test_a_page_without_the_markers_is_refused(tmp_path):
    page = tmp_path / "results.md"
    page.write_text("# no table here\n")
    with pytest.raises(ConfigError, match="no claims table markers"):
        claims.update(page, "table")
    assert page.read_text() == "# no table here\n"
