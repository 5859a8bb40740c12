"""The letter's page (analysis/reports/letter.py): its verdicts and its table."""
from __future__ import annotations

import math

from saltation.analysis.reports import letter


def test_a_verdict_says_whether_the_letters_number_lies_in_our_interval():
    assert letter._row("theta_c", "theta_c", 0.049, 0.045, 0.052)["verdict"] == "agrees"
    assert letter._row("theta_c", "theta_c", 0.06, 0.055, 0.065)["verdict"] == "differs"
    assert letter._row("theta_c", "theta_c")["verdict"] == "not measured yet"
    assert letter._row("q0", "q_0", 0.01, 0.0, 0.02)["verdict"] == \
        "no number of the letter's here"
    running = letter._row("theta_c", "theta_c", 0.049, 0.045, 0.052, final=False)
    assert running["verdict"] == "preliminary: agrees"


def test_the_csv_has_the_issues_columns_and_a_row_per_quantity():
    rows = [letter._row("theta_c (plain, from rest)", "theta_c", 0.049, 0.045, 0.052,
                        "config/x.yaml", 56),
            letter._row("A", "A", source="studies/y, theta_c held at ours")]
    lines = letter.csv_text(rows).splitlines()
    assert lines[0] == "quantity,letter,ours,lo,hi,verdict,source"
    assert lines[1] == '"theta_c (plain, from rest)",0.048,0.049,0.045,0.052,agrees,' \
                       'config/x.yaml (56 runs)'  # (a cell with a comma is quoted)
    assert lines[2] == 'A,,,,,not measured yet,"studies/y, theta_c held at ours"'
    md = letter.markdown(rows)
    assert "Measured so far: 1 of 2." in md and "| A |  |  |  | not measured yet |" in md
    assert math.isclose(letter.LETTER["band_perturb"], 0.037 / 0.048)
