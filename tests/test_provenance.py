"""Which code made a result (saltation/provenance.py): source_commit() on a git repository
made here, whose commit and edits are known, not on the checkout compared with itself."""
import shutil
import subprocess

import pytest

import saltation
from saltation import provenance

pytestmark = pytest.mark.skipif(shutil.which("git") is None, reason="needs git")


def _git(repo, *args):
    return subprocess.run(["git", "-C", str(repo), "-c", "user.name=test",
                           "-c", "user.email=test@example.org", "-c", "commit.gpgsign=false",
                           *args], capture_output=True, text=True, check=True).stdout.strip()


def test_source_commit_names_the_commit_and_marks_edited_tracked_files(tmp_path, monkeypatch):
    repo = tmp_path / "repo"
    (repo / "pkg").mkdir(parents=True)
    (repo / "pkg" / "__init__.py").write_text("x = 1\n")
    _git(repo, "init", "-q")
    _git(repo, "add", "pkg/__init__.py")
    _git(repo, "commit", "-q", "-m", "first")
    head = _git(repo, "rev-parse", "HEAD")
    assert len(head) == 40
    # the package as if installed from that checkout (source_commit looks beside it)
    monkeypatch.setattr(saltation, "__file__", str(repo / "pkg" / "__init__.py"))
    assert provenance.source_commit() == head  # clean: the commit alone
    (repo / "notes.txt").write_text("untracked\n")
    assert provenance.source_commit() == head  # an untracked file is no edit of the code
    (repo / "pkg" / "__init__.py").write_text("x = 2\n")
    assert provenance.source_commit() == head + "+modified"
    (repo / "pkg" / "__init__.py").write_text("x = 1\n")  # the edit undone
    assert provenance.source_commit() == head
    # outside any git checkout
    (tmp_path / "elsewhere").mkdir()
    monkeypatch.setattr(saltation, "__file__", str(tmp_path / "elsewhere" / "__init__.py"))
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path))
    assert provenance.source_commit() == "unknown"
