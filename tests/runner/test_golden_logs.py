"""The logs of fixed trials (a push, predictions by both predictors, an exploration, a poked scripted
push, replays of a prediction and of a push) are the stored ones message for message: a
restructuring of the code must not change them.
The digests were made by the code before the change (see golden.py for when and how to remake them)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from golden import CASES, DIGESTS, run_case


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_log_is_the_stored_one_message_for_message(case: str, tmp_path: Path) -> None:
    stored = json.loads(DIGESTS.read_text())[case]
    found = run_case(case, tmp_path)
    assert sorted(found) == sorted(stored), "the log's topics changed"
    changed = {topic: (stored[topic][0], found[topic][0]) for topic in stored if found[topic] != stored[topic]}
    assert not changed, f"topics whose messages changed (stored count, count now): {changed}"
