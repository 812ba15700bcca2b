"""history.csv: every local `campaign run` leaves a row, an interrupted one too, and an older file
gains a new column without its rows moving under the wrong header."""

from __future__ import annotations

import pandas as pd

from analysis.files import HISTORY, HISTORY_COLUMNS
from campaign.commands import _append_history
from campaign.workspace import Workspace


def test_a_new_history_has_the_contract_columns_and_rows_append_in_order(tmp_path):
    ws = Workspace(tmp_path)
    _append_history(ws, {"started_utc": "a", "wall_s": 12.5, "jobs": 2, "host": "h", "ended": "interrupted"})
    _append_history(ws, {"started_utc": "b", "wall_s": 30.0, "tool_s": 1.0, "impacts_done": 4, "impacts_failed": 0,
                         "beds_failed": 0, "jobs": 2, "host": "h", "ended": "finished"})
    frame = pd.read_csv(tmp_path / HISTORY)
    assert tuple(frame.columns) == HISTORY_COLUMNS
    assert list(frame.ended) == ["interrupted", "finished"] and list(frame.wall_s) == [12.5, 30.0]
    assert pd.isna(frame.impacts_done.iloc[0]) and frame.impacts_done.iloc[1] == 4


def test_an_older_history_gains_the_ended_column_without_shifting_its_rows(tmp_path):
    old = pd.DataFrame([{"started_utc": "a", "wall_s": 10.0, "tool_s": 0.5, "impacts_done": 3, "impacts_failed": 0,
                         "beds_failed": 0, "jobs": 1, "host": "h"}])
    old.to_csv(tmp_path / HISTORY, index=False)
    _append_history(Workspace(tmp_path), {"started_utc": "b", "wall_s": 20.0, "jobs": 2, "host": "h",
                                          "ended": "interrupted"})
    frame = pd.read_csv(tmp_path / HISTORY)
    assert list(frame.wall_s) == [10.0, 20.0] and frame.impacts_done.iloc[0] == 3
    assert pd.isna(frame.ended.iloc[0]) and frame.ended.iloc[1] == "interrupted"


def test_an_empty_history_is_kept_aside_and_a_new_one_started(tmp_path):
    (tmp_path / HISTORY).write_text("")
    _append_history(Workspace(tmp_path), {"started_utc": "a", "wall_s": 5.0, "jobs": 1, "host": "h",
                                          "ended": "finished"})
    assert list(pd.read_csv(tmp_path / HISTORY).wall_s) == [5.0]
    assert (tmp_path / (HISTORY + ".damaged")).exists()
