"""ROS 2 messages as CDR bytes without ROS: rosbags' typestore, built at run time from the
installed .msg files, in the very ros2msg text a recording embeds as the channel's schema
(``mcap_record.schema_text``), so the bytes and the schema a reader decodes them with come
from one definition.

A message is a dict keyed by its .msg fields, nested messages as dicts, sequences of
messages as lists of dicts, numeric arrays as anything numpy takes (cast to the field's
type). Every field must be given and none may be unknown: a message that does not match its
definition fails here, naming the field, rather than on a reader's side.
"""

from functools import cache

import numpy as np
from rosbags.interfaces import Nodetype
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from .mcap_record import schema_text

BYTE_TYPES = {"byte": "uint8", "char": "uint8", "octet": "uint8"}
STRING_TYPES = {"string", "wstring"}


@cache
def definitions(type_name: str) -> dict:
    """``pkg/msg/Type`` and every type it nests: name -> (constants, fields), parsed from
    the installed .msg files by rosbags."""
    return get_types_from_msg(schema_text(type_name), type_name)


def constants(type_name: str) -> dict:
    """The constants a .msg defines (``uint8 WARN = 1``): name -> value."""
    return {name: value for name, _, value in definitions(type_name)[type_name][0]}


class CdrEncoder:
    """Serializes messages of any installed type (``pkg/msg/Type``) as rclpy would: little
    endian CDR with its 4-byte encapsulation header."""

    def __init__(self):
        self.typestore = get_typestore(Stores.EMPTY)

    def encode(self, type_name: str, fields: dict) -> bytes:
        """CDR of the message ``fields`` of type ``type_name``."""
        if type_name not in self.typestore.types:
            self.typestore.register(definitions(type_name))
        message = self._message(type_name, fields)
        return bytes(self.typestore.serialize_cdr(message, type_name))

    def _message(self, type_name: str, fields: dict):
        _, defined = self.typestore.fielddefs[type_name]
        unknown = set(fields) - {name for name, _ in defined}
        if unknown:
            raise ValueError(f"{type_name} has no field {sorted(unknown)}")
        values = {}
        for name, (kind, detail) in defined:
            if name not in fields:
                raise ValueError(f"{type_name}: field {name!r} not given")
            values[name] = self._value(kind, detail, fields[name], f"{type_name}.{name}")
        return self.typestore.types[type_name](**values)

    def _value(self, kind: Nodetype, detail, value, where: str):
        if kind == Nodetype.NAME:
            return self._message(detail, value)
        if kind == Nodetype.BASE:
            return value
        (item_kind, item), _ = detail  # an array or a sequence
        if item_kind == Nodetype.NAME:
            return [self._message(item, v) for v in value]
        if item[0] in STRING_TYPES:
            return [str(v) for v in value]
        if item_kind != Nodetype.BASE:
            raise ValueError(f"{where}: arrays of arrays are not ROS 2 messages")
        return np.asarray(value, dtype=BYTE_TYPES.get(item[0], item[0]))
