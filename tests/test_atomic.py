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
