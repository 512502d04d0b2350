"""Reading run and study folders into pandas: what ``gaitlab run`` and ``gaitlab study`` wrote.

A run folder holds summary.json, timeseries.csv (one column per channel, headed
``name[unit]``), events.csv and config.resolved.yaml; a study folder holds study.csv (a row per
run: the grid's values, the status and every summary number), study.json and runs/NAME/.
"""

from __future__ import annotations

import io
import json
import os
from functools import cached_property
from pathlib import Path
from typing import Dict, Iterator, Optional

import pandas as pd
import yaml

__all__ = ["Run", "load_run", "load_study"]


def _split_unit(header: str) -> tuple[str, str]:
    """"L1_coxa_torque[N m]" -> ("L1_coxa_torque", "N m"); a header without one -> (it, "")."""
    if header.endswith("]") and "[" in header:
        at = header.rindex("[")
        return header[:at], header[at + 1 : -1]
    return header, ""


def _read_channels(path: Path) -> tuple[pd.DataFrame, Dict[str, str]]:
    # float_precision="round_trip": the numbers exactly as written (gaitlab writes the
    # shortest text that reads back to the same double), not pandas' faster approximation.
    source = path
    if path.name.endswith(".partial.csv"):
        # A killed run's rows: whole lines only (the last may have been cut by the kill).
        text = path.read_text()
        source = io.StringIO(text[: text.rfind("\n") + 1])
    frame = pd.read_csv(source, float_precision="round_trip")
    units: Dict[str, str] = {}
    names = []
    for header in frame.columns:
        name, unit = _split_unit(header)
        names.append(name)
        units[name] = unit
    frame.columns = names
    return frame, units


class Run:
    """One run folder, read lazily: each part is read the first time it is asked for."""

    def __init__(self, folder: os.PathLike | str):
        self.folder = Path(folder).resolve()
        # A run killed outright (SIGKILL) wrote no summary, only the rows it had flushed.
        self.killed = (not (self.folder / "summary.json").is_file()
                       and (self.folder / "timeseries.partial.csv").is_file())
        if not (self.folder / "summary.json").is_file() and not self.killed:
            raise FileNotFoundError(
                f"{self.folder}: not a run folder (no summary.json, no timeseries.partial.csv)"
            )

    @cached_property
    def summary(self) -> dict:
        """summary.json: the run's outcome and each analyser's section. A killed run's is
        only its ending: interrupted, at the last row it flushed."""
        if self.killed:
            rows = self.timeseries
            reached = float(rows.index[-1]) if len(rows) else 0.0
            return {"run": {"status": "interrupted", "status_time": reached, "sim_time": reached,
                            "completed": False, "arrived": False, "fell": False,
                            "status_detail": "killed before it wrote its summary; the rows it "
                                             "had flushed are in timeseries.partial.csv"}}
        return json.loads((self.folder / "summary.json").read_text())

    @property
    def status(self) -> str:
        """How the run ended: arrived, completed, fell, left_terrain, sank, diverged,
        interrupted or plugin_failed (summary.json's run.status)."""
        return self.summary.get("run", {}).get("status", "unknown")

    @property
    def status_detail(self) -> str:
        """The ending in a sentence, with its time and, where there is one, the place."""
        return self.summary.get("run", {}).get("status_detail", "")

    @cached_property
    def timeseries(self) -> pd.DataFrame:
        """Every recorded channel, indexed by time (s); names without their units, which are
        in ``.units`` and in the frame's ``attrs["units"]``."""
        name = "timeseries.partial.csv" if self.killed else "timeseries.csv"
        frame, units = _read_channels(self.folder / name)
        frame = frame.set_index("time")
        frame.attrs["units"] = {k: v for k, v in units.items() if k != "time"}
        return frame

    @property
    def units(self) -> Dict[str, str]:
        """Each channel's unit, by channel name ("N m", "rad", "bool", ...)."""
        return self.timeseries.attrs["units"]

    @cached_property
    def events(self) -> pd.DataFrame:
        """events.csv: time (s), type (slip, unreachable, fall, ...), subject, detail (none for a
        killed run: events are written at the end)."""
        if self.killed and not (self.folder / "events.csv").is_file():
            return pd.DataFrame(columns=["time", "type", "subject", "detail"])
        frame, units = _read_channels(self.folder / "events.csv")
        frame.attrs["units"] = units
        return frame

    @cached_property
    def config(self) -> dict:
        """The resolved config the run ran (every default filled in), as a dict."""
        return yaml.safe_load((self.folder / "config.resolved.yaml").read_text())

    @property
    def replay(self) -> Optional[Path]:
        """The run's replay.html (the 3D playback page), when it was written."""
        page = self.folder / "replay.html"
        return page if page.is_file() else None

    def __repr__(self) -> str:
        run = self.summary.get("run", {})
        return (
            f"<gaitlab.Run {self.folder.name}: {run.get('gait', '?')} on "
            f"{run.get('backend', '?')}, {self.status}>"
        )


def load_run(folder: os.PathLike | str) -> Run:
    """Reads a run folder (``gaitlab run``'s, or one of a study's runs/NAME)."""
    return Run(folder)


def load_study(folder: os.PathLike | str) -> pd.DataFrame:
    """Reads a study folder into one tidy DataFrame: a row per run, indexed by the run's name,
    with the grid's values (one column per varied key, as study.csv labels them), the
    status, every number of the run's summary (flattened: "analyser.slip.slip_ratio") and
    the run's folder. ``df.gaitlab.run(name)`` loads one run; ``df.attrs`` holds the study's
    name, axes and metrics from study.json."""
    folder = Path(folder).resolve()
    if not (folder / "study.csv").is_file():
        raise FileNotFoundError(f"{folder}: not a study folder (no study.csv)")
    frame = pd.read_csv(folder / "study.csv", float_precision="round_trip", dtype={"run": str})
    frame = frame.set_index("run")
    meta_file = folder / "study.json"
    if not meta_file.is_file():
        raise FileNotFoundError(f"{folder}: not a study folder (no study.json)")
    try:
        meta = json.loads(meta_file.read_text())
    except json.JSONDecodeError as e:
        raise ValueError(f"{meta_file}:{e.lineno}:{e.colno}: not a study's JSON ({e.msg})") from e
    by_name = {r["name"]: r for r in meta.get("runs", [])}
    # The runs' folders where the study keeps them now (runs/NAME), so a moved study still reads.
    frame["folder"] = [
        str(folder / "runs" / name)
        if (folder / "runs" / name).is_dir()
        else by_name.get(name, {}).get("folder", "")
        for name in frame.index
    ]
    frame.attrs["study"] = meta.get("name", folder.name)
    frame.attrs["folder"] = str(folder)
    frame.attrs["axes"] = [a["key"] for a in meta.get("axes", [])]
    frame.attrs["metrics"] = meta.get("metrics", [])
    return frame


@pd.api.extensions.register_dataframe_accessor("gaitlab")
class _StudyAccessor:
    """``df.gaitlab`` on a frame from :func:`load_study`: its runs."""

    def __init__(self, frame: pd.DataFrame):
        if "folder" not in frame.columns:
            raise AttributeError("df.gaitlab needs a frame from gaitlab.load_study (a 'folder' column)")
        self._frame = frame

    def run(self, name: str) -> Run:
        """The run called `name` (a row's index)."""
        return Run(self._frame.loc[name, "folder"])

    def runs(self) -> Iterator[Run]:
        """Every run that finished (has a summary.json), in the table's order."""
        for folder in self._frame["folder"]:
            if (Path(folder) / "summary.json").is_file():
                yield Run(folder)
