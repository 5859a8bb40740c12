"""Every study config the repository ships is one the workflow accepts, and every study
whose records are meant to outlive a session has them kept by .gitignore (a record that
git ignores is lost with the machine)."""
import subprocess
from pathlib import Path

import pytest

from saltation import study_config

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = sorted(p.relative_to(ROOT) for p in (ROOT / "config").rglob("*.yaml"))
# the study groups whose per-run records are committed (docs/model.md, "What a run measures")
RECORDED = ("statistics", "sensitivity", "sensitivity_saltating", "finite_size", "flux_law",
            "field_site")


@pytest.mark.parametrize("path", CONFIGS, ids=str)
def test_every_shipped_config_validates(path):
    config = study_config.load_and_validate(ROOT / path)
    assert config["thetas"] and config["seeds"]


@pytest.mark.parametrize("group", RECORDED)
def test_the_records_of_every_recorded_study_are_kept_by_git(group):
    configs = sorted((ROOT / "config" / group).glob("*.yaml"))
    assert configs, f"config/{group}/ has no study"
    for cfg in configs:
        name = study_config.load_and_validate(cfg)["name"]
        record = f"studies/{group}/{cfg.stem}/records/rest/plain/theta0.01/seed1.json"
        result = f"studies/{group}/{cfg.stem}/results/runs/plain/theta0.01/seed1.json"
        kept = subprocess.run(["git", "check-ignore", "-q", record], cwd=ROOT).returncode == 1
        dropped = subprocess.run(["git", "check-ignore", "-q", result], cwd=ROOT).returncode == 0
        assert kept, f"{record} (study {name}) would be ignored by .gitignore: keep its records"
        assert dropped, f"{result} would be committed: .gitignore must drop a study's results"
