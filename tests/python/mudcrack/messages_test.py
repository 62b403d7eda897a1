"""Tests for python/mudcrack/messages.py: messages as dicts (int64 as int, enums by short name, an
unset sub-message as None) and as typed DataFrames, empty ones included."""
from __future__ import annotations

from mudcrack.stubs import results_pb2
from mudcrack.messages import frame, message_dict


def test_a_message_becomes_a_dict_with_ints_short_enum_names_and_none_for_an_unset_part() -> None:
    h = results_pb2.CrackHistory(initial_blocks=1, max_blocks=3)
    h.rises.add(blocks=2, break_index=17)
    d = message_dict(h)
    assert d["initial_blocks"] == 1 and isinstance(d["initial_blocks"], int)
    assert d["rises"][0]["break_index"] == 17
    assert d["first_macro_crack"] is None
    e = message_dict(results_pb2.BreakEvent(type=results_pb2.BOND_TYPE_SOIL_BOUNDARY, mode=results_pb2.BREAK_MODE_MIXED))
    assert (e["type"], e["mode"]) == ("soil_boundary", "mixed")


def test_a_frame_has_a_typed_column_per_field_even_with_no_rows() -> None:
    empty = frame([], results_pb2.TimeSeriesPoint.DESCRIPTOR)
    assert len(empty) == 0
    assert list(empty.columns) == [f.name for f in results_pb2.TimeSeriesPoint.DESCRIPTOR.fields]
    assert empty["blocks"].dtype == "int64" and empty["time_h"].dtype == "float64"
    rows = [results_pb2.BreakEvent(index=k, time_h=0.5 * k, type=results_pb2.BOND_TYPE_SOIL_SOIL) for k in range(3)]
    b = frame(rows, results_pb2.BreakEvent.DESCRIPTOR)
    assert list(b["index"]) == [0, 1, 2] and list(b["time_h"]) == [0.0, 0.5, 1.0]
    assert list(b["type"]) == ["soil_soil"] * 3
