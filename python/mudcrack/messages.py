"""Protobuf messages as plain Python values and pandas DataFrames: every field by its proto name,
int64 as int (not the JSON form's strings), enums as short lower-case names ("soil_soil", "tensile"),
nested messages as dicts, repeated ones as lists."""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Dict, Iterable

from google.protobuf.descriptor import FieldDescriptor

if TYPE_CHECKING:
    import pandas as pd


def _enum_name(fd: FieldDescriptor, number: int) -> str:
    value = fd.enum_type.values_by_number.get(number)
    if value is None:
        return str(number)
    # BOND_TYPE_SOIL_SOIL → soil_soil: drop the enum's own prefix
    prefix = "".join("_" + c if c.isupper() else c for c in fd.enum_type.name).lstrip("_").upper() + "_"
    name = value.name.removeprefix(prefix)
    return name.lower()


def _value(fd: FieldDescriptor, v: Any) -> Any:
    if fd.type == FieldDescriptor.TYPE_MESSAGE:
        return message_dict(v)
    if fd.type == FieldDescriptor.TYPE_ENUM:
        return _enum_name(fd, v)
    return v


def message_dict(msg: Any) -> Dict[str, Any]:
    """All fields of `msg` (set or default) as a dict; an unset sub-message of proto3 optional
    presence (e.g. first_macro_crack before the first macro-crack) is None."""
    out: Dict[str, Any] = {}
    for fd in msg.DESCRIPTOR.fields:
        v = getattr(msg, fd.name)
        if fd.label == FieldDescriptor.LABEL_REPEATED:
            out[fd.name] = [_value(fd, x) for x in v]
        elif fd.type == FieldDescriptor.TYPE_MESSAGE and not msg.HasField(fd.name):
            out[fd.name] = None
        else:
            out[fd.name] = _value(fd, v)
    return out


def frame(messages: Iterable[Any], descriptor: Any) -> "pd.DataFrame":
    """A pandas DataFrame with one row per message and one column per scalar field of `descriptor`
    (columns in the proto's order, typed even when there are no rows)."""
    import pandas as pd

    rows = list(messages)
    columns = {}
    for fd in descriptor.fields:
        if fd.label == FieldDescriptor.LABEL_REPEATED or fd.type == FieldDescriptor.TYPE_MESSAGE:
            continue
        values = [_value(fd, getattr(m, fd.name)) for m in rows]
        if fd.type == FieldDescriptor.TYPE_ENUM or fd.type in (FieldDescriptor.TYPE_STRING, FieldDescriptor.TYPE_BYTES):
            dtype = "object"
        elif fd.type in (FieldDescriptor.TYPE_DOUBLE, FieldDescriptor.TYPE_FLOAT):
            dtype = "float64"
        elif fd.type == FieldDescriptor.TYPE_BOOL:
            dtype = "bool"
        else:
            dtype = "int64"
        columns[fd.name] = pd.Series(values, dtype=dtype)
    return pd.DataFrame(columns)
