"""viser's websocket wire format, spoken from the client side.

Server → client frame (see ``viser.infra._infra._message_producer``)::

    [8 B] raw msgpack length (uint64 LE)   [8 B] zstd length (uint64 LE)
    [zstd(msgpack({"messages": [...], "timestampSec": t, "binaryBufferLengths": [...]}))]
    [binary buffers, each starting on an 8-byte boundary of the frame]

Arrays inside messages are placeholders ``{"__binary_index": i, "dtype": "<f4"}`` that point
into the binary section. Client → server frames are ``msgpack(message dict with "type")``.
Message classes, their field casting and their serialisation are viser's own (``viser._messages``):
nothing here re-types them, so a viser upgrade that changes the protocol fails loudly in the
version test instead of silently here.

Example:
    >>> frame = encode_server_frame([_messages.ResetGuiMessage()])
    >>> [type(m).__name__ for m in decode_server_frame(frame).messages]
    ['ResetGuiMessage']
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any, cast

import msgspec.msgpack
import numpy as np
import viser
import zstandard
from viser import _messages
from viser.infra._infra import _append_aligned_buffers
from viser.infra._messages import _non_init_field_names, is_binary_placeholder

from app.client.exceptions import WireFormatError

VISER_VERSION: str = viser.__version__
SUBPROTOCOL: str = f"viser-v{VISER_VERSION}"  # the server closes (1002) on any other version
_HEADER = 16  # raw length + compressed length


@dataclasses.dataclass(frozen=True)
class ServerFrame:
    """One decoded server frame: viser message objects and the server's send time (perf_counter s).

    Example:
        >>> sent = time.perf_counter()
        >>> frame = decode_server_frame(encode_server_frame([_messages.GuiCloseModalMessage("m1")]))
        >>> frame.messages, sent <= frame.timestamp <= time.perf_counter()
        ([GuiCloseModalMessage(uuid='m1')], True)
    """

    messages: list[_messages.Message]
    timestamp: float


def encode_client_message(message: _messages.Message) -> bytes:
    """msgpack of one message dict, exactly as the browser sends it."""
    return msgspec.msgpack.encode(message.as_serializable_dict())


def encode_server_frame(messages: list[_messages.Message]) -> bytes:
    """A frame as viser's server writes it (used by tests of the decoder)."""
    buffers: list[memoryview] = []
    inner = msgspec.msgpack.encode(
        {
            "messages": [m.as_serializable_dict(buffers) for m in messages],
            "timestampSec": time.perf_counter(),
            "binaryBufferLengths": [b.nbytes for b in buffers],
        }
    )
    compressed = zstandard.ZstdCompressor(level=1).compress(inner)
    parts: list[bytes | memoryview] = [
        len(inner).to_bytes(8, "little"),
        len(compressed).to_bytes(8, "little"),
        compressed,
    ]
    _append_aligned_buffers(parts, buffers, _HEADER + len(compressed))
    return b"".join(parts)


def decode_server_frame(data: bytes) -> ServerFrame:
    """Split, decompress and decode one server frame; arrays become zero-copy numpy views."""
    if not isinstance(data, (bytes, bytearray)) or len(data) < _HEADER:
        raise WireFormatError(f"server frame too short ({len(data)} bytes, need at least {_HEADER})")
    raw_len = int.from_bytes(data[0:8], "little")
    comp_len = int.from_bytes(data[8:16], "little")
    if _HEADER + comp_len > len(data):
        raise WireFormatError(
            f"server frame truncated: header says {comp_len} compressed bytes, {len(data) - _HEADER} present"
        )
    try:
        inner = zstandard.ZstdDecompressor().decompress(data[_HEADER : _HEADER + comp_len], max_output_size=raw_len)
        doc = msgspec.msgpack.decode(inner)
    except (zstandard.ZstdError, msgspec.DecodeError) as exc:
        raise WireFormatError(f"server frame does not decode: {exc}") from None
    arrays = _binary_views(data, _HEADER + comp_len, doc.get("binaryBufferLengths", ()))
    messages = [decode_message(_resolve_placeholders(m, arrays)) for m in doc.get("messages", ())]
    return ServerFrame(messages=[m for m in messages if m is not None], timestamp=float(doc.get("timestampSec", 0.0)))


def decode_message(mapping: dict[str, Any]) -> _messages.Message | None:
    """Build viser's message object from a decoded dict (``Message.deserialize`` minus the bytes).

    Returns None for a type this viser does not know (cannot happen with the pinned version).
    """
    mapping = dict(mapping)
    cls = _messages.Message._subclass_from_type_string().get(mapping.pop("type", None))
    if cls is None:
        return None
    kwargs = cls._from_serializable_dict(mapping)
    late = {k: kwargs.pop(k) for k in _non_init_field_names(cast(Any, cls)) if k in kwargs}  # owner/virtual stamps
    message = cls(**kwargs)
    for key, value in late.items():
        setattr(message, key, value)
    return message


def _binary_views(data: bytes, offset: int, lengths: Any) -> list[np.ndarray]:
    """One uint8 view per binary buffer; each buffer starts on an 8-byte boundary of the frame."""
    views = []
    whole = np.frombuffer(data, dtype=np.uint8)
    for length in lengths:
        offset += (8 - offset % 8) % 8
        if offset + length > len(data):
            raise WireFormatError(
                f"server frame truncated: binary buffer of {length} bytes at {offset} overruns {len(data)}"
            )
        views.append(whole[offset : offset + length])
        offset += length
    return views


def _resolve_placeholders(obj: Any, arrays: list[np.ndarray]) -> Any:
    """Replace ``{"__binary_index", "dtype"}`` placeholders by typed views (no copy)."""
    if isinstance(obj, dict):
        if is_binary_placeholder(obj):
            index = obj["__binary_index"]
            if not 0 <= index < len(arrays):
                raise WireFormatError(f"binary placeholder points at buffer {index}, frame has {len(arrays)}")
            return arrays[index].view(np.dtype(obj["dtype"]))
        return {k: _resolve_placeholders(v, arrays) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_resolve_placeholders(v, arrays) for v in obj]
    return obj
