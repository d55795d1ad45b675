#!/usr/bin/env python3
"""Regression fixture: the metrics of every shipped scenario, as computed by
ffsim before the flight-software boundary of issue #10 (commit 6f982cf).

This is not an independent truth: it pins the results of the validated
closed loop of issue #4 so that a restructuring that should change no
physics (the measurement/command boundary, the event queue, metrics from the
truth) is shown to change none. Intended physics changes regenerate it and
say so in docs/validation.md.

Produced by
-----------
* ffsim at git commit 6f982cf (built with rustc 1.95.0, release profile),
  `ffsim run scenarios/<file> --out <dir>` for each shipped scenario;
* Python 3.11.7 (json) to pick the numbers out of each summary.json.

Output (path relative to the repository root)
---------------------------------------------
    crates/ffsim/tests/data/shipped_metrics.json

Run (from the repository root; needs git and cargo):
    python3 tools/reference/shipped_metrics.py
"""
import json
import os
import subprocess
import tempfile

COMMIT = "6f982cf"
SCENARIOS = [
    "leo-formation-keeping",
    "leo-orbital-reconfiguration",
    "leo-attitude-reconfiguration",
    "leo-trailing",
    "leo-pair",
]
CONTROL_KEYS = [
    "ticks",
    "settling_time_s",
    "position_error_rms_m",
    "position_error_max_m",
    "position_error_rms_hill_m",
    "position_error_max_hill_m",
    "attitude_error_rms_rad",
    "attitude_error_max_rad",
    "delta_v_m_s",
    "delta_v_after_settling_m_s",
    "delta_v_per_day_after_settling_m_s",
]


def main():
    root = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp:
        tree = os.path.join(tmp, "tree")
        subprocess.run(["git", "worktree", "add", "--detach", tree, COMMIT], check=True, cwd=root)
        try:
            subprocess.run(["cargo", "build", "--release", "-p", "ffsim-cli"], check=True, cwd=tree)
            fixture = {"commit": COMMIT, "scenarios": {}}
            for name in SCENARIOS:
                out = os.path.join(tmp, name)
                subprocess.run(
                    [os.path.join(tree, "target/release/ffsim"), "run", f"scenarios/{name}.toml", "--out", out],
                    check=True,
                    cwd=tree,
                    stdout=subprocess.DEVNULL,
                )
                summary = json.load(open(os.path.join(out, "summary.json")))
                deputies = []
                for d in summary["deputies"]:
                    entry = {
                        "name": d["name"],
                        "final_position_hill_m": d["final_position_hill_m"],
                        "final_velocity_hill_m_s": d["final_velocity_hill_m_s"],
                    }
                    if d["control"] is not None:
                        entry["control"] = {k: d["control"][k] for k in CONTROL_KEYS}
                    deputies.append(entry)
                fixture["scenarios"][name] = {
                    "output_rows": summary["output_rows"],
                    "chief_final_position_eci_m": summary["chief_final_position_eci_m"],
                    "deputies": deputies,
                }
        finally:
            subprocess.run(["git", "worktree", "remove", "--force", tree], check=True, cwd=root)
    path = os.path.join(root, "crates/ffsim/tests/data/shipped_metrics.json")
    with open(path, "w") as f:
        json.dump(fixture, f, indent=1)
        f.write("\n")
    print("wrote", path)


if __name__ == "__main__":
    main()
