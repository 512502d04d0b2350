"""What every run's summary.json must say consistently (docs/config.md, "How a run ends"), the
same rules as tests/core/summary_checks.hpp: one status; `completed` and `arrived` only where
it says so and never with a fall; the trajectory analyser's arrival the run's; the status
time within the simulated time; a detail sentence; an error only for a divergence or a
plugin's failure.

    from summary_checks import contradictions
    problems = contradictions(json.load(open("run/summary.json")))
"""


def contradictions(summary):
    """The ways `summary` (a parsed summary.json) contradicts itself, as sentences; [] if none."""
    run = summary["run"]
    status = run["status"]
    found = []
    if run["completed"] != (status in ("completed", "arrived")):
        found.append(f"completed is {run['completed']} with status {status}")
    if run["arrived"] != (status == "arrived"):
        found.append(f"arrived is {run['arrived']} with status {status}")
    if run["fell"] and status != "fell":
        found.append(f"fell is true with status {status}")
    if run["status_time"] > run["sim_time"] + 1e-12:
        found.append(f"status_time {run['status_time']} is after sim_time {run['sim_time']}")
    if not run.get("status_detail"):
        found.append("no status_detail")
    if ("error" in run) != (status in ("diverged", "plugin_failed")):
        found.append(f"error {'given' if 'error' in run else 'missing'} with status {status}")
    trajectory = summary.get("analyser.trajectory", {})
    # The analyser sees the planner's arrival; a fall takes it back in the run's.
    if "arrived" in trajectory and status != "fell" and trajectory["arrived"] != run["arrived"]:
        found.append(f"the trajectory's arrived is {trajectory['arrived']}, the run's "
                     f"{run['arrived']}")
    return found
