"""Speed of the current build against an earlier commit, on the states of overhead.py.

Plugin code cannot be compared inside one process (two builds of a LAMMPS plugin cannot
be loaded side by side), so each measurement is a process of its own
(benchmarks/time_state.py: 5 blocks of STEPS steps, their median), and the builds
alternate round by round, so that the drift of a shared machine hits both alike. The
earlier build is a git worktree of REV under results/benchmarks_work/ with its own
environment (`make setup` there, about a minute, once).

    python benchmarks/compare_builds.py REV [--rounds 6] [--steps 4000]
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

from common import ROOT, WORK, saltating_state, table, write_doc
from overhead import STATES, describe


def build_of(rev: str):
    """The Python of a worktree of ``rev``, set up once."""
    tree = WORK / f"build_{rev}"
    if not (tree / ".venv" / "bin" / "python").exists():
        if not tree.exists():
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(tree),
                            rev], check=True)
        print(f"setting up {tree} (make setup)", flush=True)
        subprocess.run(["make", "setup"], cwd=tree, check=True, stdout=subprocess.DEVNULL)
    return tree / ".venv" / "bin" / "python"


def measure(python, state, theta, steps, work):
    r = subprocess.run([str(python), str(ROOT / "benchmarks" / "time_state.py"), str(state),
                        str(theta), str(steps), str(work)], capture_output=True, text=True)
    if r.returncode:
        raise RuntimeError(f"{python} on {state.name} failed:\n{r.stderr[-2000:]}")
    us, speed = r.stdout.split()[-2:]
    return float(us), float(speed)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("rev", help="the earlier commit (any git revision)")
    ap.add_argument("--rounds", type=int, default=6)
    ap.add_argument("--steps", type=int, default=4000)
    args = ap.parse_args()
    rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", args.rev],
                         capture_output=True, text=True, check=True).stdout.strip()
    builds = {rev: build_of(rev), "current": sys.executable}
    states = {theta: saltating_state(theta=theta, duration=dur) for theta, dur in STATES.items()}
    res = {(b, t): [] for b in builds for t in states}
    for r in range(args.rounds):
        for name, python in builds.items():
            for theta, state in states.items():
                res[(name, theta)].append(
                    measure(python, state, theta, args.steps, WORK / f"compare_{name}"))
        print(f"round {r + 1}/{args.rounds}", flush=True)
    rows = []
    for theta, state in states.items():
        before = [u for u, _ in res[(rev, theta)]]
        after = [u for u, _ in res[("current", theta)]]
        sb = statistics.median(s for _, s in res[(rev, theta)])
        sa = statistics.median(s for _, s in res[("current", theta)])
        ratios = [b / a for b, a in zip(before, after)]
        rows.append([f"{theta} ({describe(state)})", f"{statistics.median(before):.1f}",
                     f"{statistics.median(after):.1f}", f"{sb:.4f}", f"{sa:.4f}",
                     f"{statistics.median(ratios):.3f} ({min(ratios):.3f} - "
                     f"{max(ratios):.3f})"])
    body = table(["theta (state)", f"us/step at {rev}", "us/step now",
                  f"physical s per wall s at {rev}", "now",
                  "speed-up: time per step before / now, median of the rounds (range)"], rows)
    body += (f"\n\n{args.rounds} rounds; in each, every build runs every state in a process "
             f"of its own: 5 blocks of {args.steps} steps after 200 untimed, the median "
             "block, timed by the process's CPU time (benchmarks/time_state.py: waiting for a "
             "core on a shared machine does not count). The new defaults of each build, the "
             "wind fix on.\n")
    write_doc("builds", f"This build against {rev}",
              f"python benchmarks/compare_builds.py {args.rev} --rounds {args.rounds} "
              f"--steps {args.steps}", body)


if __name__ == "__main__":
    t0 = time.time()
    main()
    print(f"took {time.time() - t0:.0f} s")
