"""One atomic-write helper: a file appears complete or not at all."""
import pytest

from saltation.atomic import atomic_path, partial_path, write_text


def test_the_file_appears_only_when_complete(tmp_path):
    out = tmp_path / "r.csv"
    with atomic_path(out) as tmp:
        tmp.write_text("half")
        assert not out.exists() and tmp == tmp_path / "r.csv.partial"
    assert out.read_text() == "half" and not tmp.exists()


def test_an_error_leaves_neither_the_file_nor_the_partial(tmp_path):
    out = tmp_path / "r.json"
    out.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_path(out) as tmp:
            tmp.write_text("new, but broken")
            raise RuntimeError("killed")
    assert out.read_text() == "old" and not tmp.exists()


def test_suffix_kept_for_writers_that_read_it(tmp_path):
    assert partial_path(tmp_path / "f.png", keep_suffix=True).name == "f.partial.png"
    write_text(tmp_path / "a.txt", "x")
    assert (tmp_path / "a.txt").read_text() == "x"


def test_rows_are_counted_per_kind_of_page():
    from saltation.atomic import page_rows
    assert page_rows("a.csv", "x,y\n1,2\n3,4\n\n") == 2
    assert page_rows("a.md", "# t\n\n| a |\n|---|\n| 1 |\ntext\n") == 3
    assert page_rows("a.json", '{"a": [1, 2], "b": {"c": 3}}') == 3


def test_a_page_that_would_lose_rows_is_not_written(tmp_path):
    """A report run on a mistyped path or on a clone without records must not empty the
    committed page: nothing is written, and the message says how to mean it."""
    from saltation.atomic import write_pages
    from saltation.parameters import ConfigError
    csv_page, md_page = tmp_path / "t.csv", tmp_path / "t.md"
    csv_page.write_text("x\n1\n2\n")
    md_page.write_text("| a |\n| 1 |\n")
    with pytest.raises(ConfigError, match=r"t.csv would lose rows \(2 now, 1 .*--allow-shrink"):
        write_pages({md_page: "| a |\n| 1 |\n| 2 |\n", csv_page: "x\n1\n"})
    # the check of every page comes before any is written: the growing page is untouched too
    assert csv_page.read_text() == "x\n1\n2\n" and md_page.read_text() == "| a |\n| 1 |\n"
    write_pages({csv_page: "x\n1\n3\n"})  # as many rows: written
    assert csv_page.read_text() == "x\n1\n3\n"
    write_pages({csv_page: "x\n"}, allow_shrink=True)
    assert csv_page.read_text() == "x\n"


def test_a_report_on_a_path_without_records_exits_without_writing(tmp_path, capsys):
    from saltation.analysis.survival import records as survival_records
    out = tmp_path / "runs.csv"
    out.write_text("a\n1\n")
    (tmp_path / "empty").mkdir()
    assert survival_records.main([str(tmp_path / "empty"), "--out", str(out)]) == 2
    assert "no record of a plain run" in capsys.readouterr().err
    assert out.read_text() == "a\n1\n"
