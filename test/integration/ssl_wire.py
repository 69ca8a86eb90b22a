"""A protobuf wire writer of the tests' own (not the protobuf package), to pin the league's
field numbers and types by hand: ``field(3, f32(1.5))`` is field 3 as a 32-bit float.
A renumbered field, a changed type or a lost ``[packed = true]`` changes these bytes."""

from __future__ import annotations

import struct

VARINT, I64, LEN, I32 = 0, 1, 2, 5


def varint(value: int) -> bytes:
    if value < 0:
        value += 1 << 64  # int32/int64 negatives: ten bytes, as the wire format says
    out = bytearray()
    while True:
        byte = value & 0x7F
        value >>= 7
        if value:
            out.append(byte | 0x80)
        else:
            out.append(byte)
            return bytes(out)


def zigzag(value: int) -> int:
    return (value << 1) ^ (value >> 63)


class Value:
    def __init__(self, wire_type: int, payload: bytes):
        self.wire_type = wire_type
        self.payload = payload


def u(value: int) -> Value:
    """uint32/uint64/int32/int64/bool/enum"""
    return Value(VARINT, varint(int(value)))


def s64(value: int) -> Value:
    """sint64"""
    return Value(VARINT, varint(zigzag(value)))


def f32(value: float) -> Value:
    return Value(I32, struct.pack("<f", value))


def f64(value: float) -> Value:
    return Value(I64, struct.pack("<d", value))


def text(value: str) -> Value:
    data = value.encode()
    return Value(LEN, varint(len(data)) + data)


def msg(*fields: bytes) -> Value:
    data = b"".join(fields)
    return Value(LEN, varint(len(data)) + data)


def packed(*values: int) -> Value:
    data = b"".join(varint(v) for v in values)
    return Value(LEN, varint(len(data)) + data)


def field(number: int, value: Value) -> bytes:
    return varint((number << 3) | value.wire_type) + value.payload


def body(*fields: bytes) -> bytes:
    return b"".join(fields)
