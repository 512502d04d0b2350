"""gaitlab.load_run and gaitlab.load_study against the files themselves, read here without
pandas (csv, json): every value the frames hold is the file's."""

import csv
import json
import math
import re

import pytest
import yaml

import gaitlab


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


class Yaml12Loader(yaml.SafeLoader):
    """PyYAML with YAML 1.2's float form (1e-09 is a float there, a string in YAML 1.1)."""


Yaml12Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?$|^[-+]?\.(inf|Inf|INF)$|^\.(nan|NaN|NAN)$"),
    list("-+0123456789."),
)


def test_a_run_holds_its_summary_timeseries_events_and_config(cli_run):
    run = gaitlab.load_run(cli_run)
    assert run.summary == json.loads((cli_run / "summary.json").read_text())
    # The config typed as the core read it: YAML 1.2, where 1e-09 is a number.
    assert run.config == yaml.load((cli_run / "config.resolved.yaml").read_text(), Loader=Yaml12Loader)
    assert isinstance(run.config["physics"]["params"]["cfm"], float)
    assert run.config["gait"]["type"] == "gait.ripple"

    header, rows = read_csv(cli_run / "timeseries.csv")
    frame = run.timeseries
    assert len(frame) == len(rows) > 50  # 2 s at 50 Hz
    assert frame.index.name == "time"
    assert list(frame.index) == [float(r[0]) for r in rows]
    # Names without units, the units apart, the columns in the file's order.
    assert [f"{name}[{run.units[name]}]" for name in frame.columns] == header[1:]
    assert run.units["L1_femur_torque"] == "N m" and frame.attrs["units"] is run.units
    assert run.units["time"] == "s"
    # A bool channel is a bool column, true where the file has 1.
    contact = header.index("L1_contact[bool]")
    assert frame["L1_contact"].dtype == bool
    assert list(frame["L1_contact"]) == [float(r[contact]) == 1.0 for r in rows]
    for name in ("body_x", "L1_femur_torque", "R3_normal_force"):
        column = header.index(f"{name}[{run.units[name]}]")
        assert list(frame[name]) == [float(r[column]) for r in rows], name  # exactly

    ev_header, ev_rows = read_csv(cli_run / "events.csv")
    assert ev_header[0] == "time[s]"
    assert list(run.events.columns)[:4] == ["time", "type", "subject", "detail"]
    assert len(run.events) == len(ev_rows) == run.summary["run"]["events"]
    # The events' numbers are typed columns: a slip's are the ones its detail says in words.
    slips = run.events[run.events["type"] == "slip"]
    assert len(slips) > 0 and run.events.attrs["units"]["duration"] == "s"
    for _, slip in slips.iterrows():
        said = re.match(r"from ([0-9.]+) s for ([0-9.]+) s, peak ratio ([0-9.]+), slipped ([0-9.]+) m",
                        slip["detail"])
        assert said, slip["detail"]
        for column, text in zip(("start", "duration", "peak_ratio", "slipped"), said.groups()):
            assert slip[column] == pytest.approx(float(text), abs=0.6 * 10.0 ** -len(text.split(".")[1]))
    others = run.events[run.events["type"] != "slip"]
    assert others["peak_ratio"].isna().all()


def test_a_folder_without_a_summary_is_refused(tmp_path):
    try:
        gaitlab.load_run(tmp_path)
    except FileNotFoundError as e:
        assert "no summary.json" in str(e)
    else:
        raise AssertionError("no error")


def test_a_study_is_one_row_per_run_with_the_grid_and_every_summary_number(study_folder):
    study = gaitlab.load_study(study_folder)
    header, rows = read_csv(study_folder / "study.csv")
    assert len(study) == len(rows) == 8
    assert list(study.index) == [r[0] for r in rows]
    assert study.attrs["axes"] == ["gait.type", "physics.type", "task.seed"]
    assert set(study["gait.type"]) == {"gait.wave", "gait.ripple"}
    assert (study["status"] == "completed").all()
    for key in ("analyser.trajectory.mean_speed", "analyser.slip.slip_share", "run.sim_time"):
        column = header.index(key)
        assert list(study[key]) == [float(r[column]) for r in rows], key
    # Each row's run, loaded from its folder, is the run the row summarises.
    name = study.index[3]
    run = study.gaitlab.run(name)
    assert run.summary["analyser.trajectory"]["mean_speed"] == study.loc[name, "analyser.trajectory.mean_speed"]
    assert run.config["gait"]["type"] == study.loc[name, "gait.type"]
    assert len(list(study.gaitlab.runs())) == 8
    assert not any(math.isnan(v) for v in study["analyser.trajectory.mean_speed"])
    # How each run ended, as bools: the file's 0 and 1.
    for key in ("run.completed", "run.arrived", "run.fell"):
        column = header.index(key)
        assert str(study[key].dtype) == "boolean", key
        assert list(study[key]) == [r[column] == "1" for r in rows], key


def test_a_run_killed_outright_reads_as_interrupted_with_the_rows_it_flushed(tmp_path):
    # SIGKILL mid-run: nothing can be written then, but the rows flushed survive whole under
    # timeseries.partial.csv, and load_run reads the folder as an interrupted run.
    import signal
    import subprocess
    import time

    import gaitlab
    from conftest import CLI, SOURCE
    out = tmp_path / "killed"
    proc = subprocess.Popen([CLI, "run", str(SOURCE / "configs/default.yaml"), "--set",
                             "task.duration=600", "--set", "gait.type=gait.wave", "--set",
                             "task.waypoints=[[0, 0], [4, 0]]", "--out", str(out),
                             "--no-plots", "--no-replay"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    partial = out / "timeseries.partial.csv"
    deadline = time.time() + 120
    while (not partial.exists() or partial.stat().st_size < 200_000) and time.time() < deadline:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not (out / "summary.json").exists()
    run = gaitlab.load_run(out)
    assert run.status == "interrupted"
    assert len(run.timeseries) > 10
    assert run.summary["run"]["sim_time"] == run.timeseries.index[-1] > 0


def test_load_study_refuses_a_folder_that_is_not_a_study_and_names_a_broken_study_json(
        study_folder, tmp_path):
    import shutil

    import pytest
    with pytest.raises(FileNotFoundError, match="not a study folder"):
        gaitlab.load_study(tmp_path)
    broken = tmp_path / "broken"
    shutil.copytree(study_folder, broken)
    (broken / "study.json").write_text('{"name": "wave_vs_ripple", "runs": [')
    with pytest.raises(ValueError, match=r"study\.json:1:\d+: not a study's JSON"):
        gaitlab.load_study(broken)


def test_a_runs_replay_is_its_page_where_it_was_written(cli_run, study_folder):
    assert gaitlab.load_run(cli_run).replay is None  # run with --no-replay
    study = gaitlab.load_study(study_folder)
    page = study.gaitlab.run(study.index[0]).replay
    assert page is not None and page.name == "replay.html" and page.stat().st_size > 100000
