"""Safe, atomic, checksummed tensor files (safetensors; nothing is ever unpickled).

A file holds named tensors plus string metadata. Three metadata keys are reserved: ``format``
(what kind of file it is), ``sha256`` (of the tensor payload) and ``sha256_file`` (of the whole
header, tensor names, shapes and metadata included, plus the payload), so that a truncated,
bit-flipped or edited file (say, a counter changed by hand in valid JSON) is refused with a clear
message instead of loading garbage. Files of the formats in ``legacy`` (written before
``sha256_file`` existed) are accepted with their payload checksum only.

Structure and size are checked at the boundary, before the payload is read: a file larger than
``max_bytes`` (default :data:`MAX_TENSOR_FILE_BYTES`, 4 GiB: far above any policy or checkpoint
the project ships or writes) is refused from ``os.stat`` alone, so a sparse 10 GB file costs nothing; the
header (at most :data:`MAX_HEADER_BYTES`) must be a JSON object with no key repeated (JSON's
"last one wins" would let a duplicated tensor entry load unnoticed, checksums included), and the
tensor data it declares must be exactly what the file holds.
"""

from __future__ import annotations

import hashlib
import json
import os
import struct
from pathlib import Path

import torch
from safetensors.torch import load as st_load
from safetensors.torch import save as st_save

MAX_TENSOR_FILE_BYTES = 4 * 2**30  # the shipped policies are 3-7 MB; a checkpoint adds optimizer and env state
MAX_HEADER_BYTES = 100 * 2**20  # safetensors' own bound on the JSON header


class TensorFileError(ValueError):
    """A tensor file is missing, truncated, corrupt or of the wrong kind."""


class _DuplicateKeyError(ValueError):
    """A JSON object of the header names a key twice."""


def _unique(pairs: list[tuple[str, object]]) -> dict:
    """``json`` object hook: refuse a repeated key instead of keeping the last."""
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise _DuplicateKeyError(key)
        out[key] = value
    return out


def _parse_header(raw: bytes, path: Path) -> dict:
    try:
        header = json.loads(raw, object_pairs_hook=_unique)
    except _DuplicateKeyError as err:
        raise TensorFileError(f"{path}: corrupt header: entry {err.args[0]!r} appears twice (a duplicated tensor or "
                              "metadata entry); refused") from None
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as err:
        raise TensorFileError(f"{path}: corrupt header ({err})") from None
    if not isinstance(header, dict):
        raise TensorFileError(f"{path}: corrupt header")
    meta = header.get("__metadata__") or {}
    if not isinstance(meta, dict) or not all(isinstance(v, str) for v in meta.values()):
        raise TensorFileError(f"{path}: corrupt header (__metadata__ is not a map of strings)")
    return header


def _data_length(header: dict, path: Path) -> int:
    """The bytes of tensor data the header declares (the largest end offset)."""
    end = 0
    for key, entry in header.items():
        if key == "__metadata__":
            continue
        offsets = entry.get("data_offsets") if isinstance(entry, dict) else None
        if (not isinstance(offsets, list) or len(offsets) != 2 or not all(type(o) is int for o in offsets)
                or not 0 <= offsets[0] <= offsets[1]):
            raise TensorFileError(f"{path}: corrupt header (tensor {key!r} has no valid data_offsets)")
        end = max(end, offsets[1])
    return end


def _split(blob: bytes, path: Path) -> tuple[dict, bytes]:
    if len(blob) < 8:
        raise TensorFileError(f"{path}: truncated ({len(blob)} bytes), not a safetensors file")
    (n,) = struct.unpack("<Q", blob[:8])
    if n > len(blob) - 8:
        raise TensorFileError(f"{path}: truncated or corrupt (header of {n} bytes in a {len(blob)}-byte file)")
    return _parse_header(blob[8:8 + n], path), blob[8 + n:]


def _read_bounded(path: Path, max_bytes: int) -> tuple[dict, bytes, bytes]:
    """The header, the payload and the whole file, each size checked before it is read."""
    size = os.stat(path).st_size
    if size > max_bytes:
        raise TensorFileError(f"{path}: {size:,} bytes, over the {max_bytes:,}-byte bound on a policy or checkpoint "
                              "file; refused before reading")
    with open(path, "rb") as fh:
        first = fh.read(8)
        if len(first) < 8:
            raise TensorFileError(f"{path}: truncated ({len(first)} bytes), not a safetensors file")
        (n,) = struct.unpack("<Q", first)
        if n > size - 8:
            raise TensorFileError(f"{path}: truncated or corrupt (header of {n} bytes in a {size}-byte file)")
        if n > MAX_HEADER_BYTES:
            raise TensorFileError(f"{path}: corrupt (a header of {n:,} bytes, over the "
                                  f"{MAX_HEADER_BYTES:,}-byte bound)")
        raw = fh.read(n)
        header = _parse_header(raw, path)
        declared, have = _data_length(header, path), size - 8 - n
        if declared != have:
            raise TensorFileError(f"{path}: truncated or corrupt (its header declares {declared:,} bytes of tensor "
                                  f"data, the file holds {have:,}); refused before reading")
        payload = fh.read(have)
    if len(payload) != have:
        raise TensorFileError(f"{path}: truncated while it was read ({len(payload):,} of {have:,} bytes)")
    return header, payload, first + raw + payload


def write_tensors(path: str | Path, tensors: dict[str, torch.Tensor], metadata: dict[str, str],
                  fmt: str) -> None:
    """Write atomically: a temporary file in the same folder, fsync, then rename over ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {k: v.detach().to("cpu").contiguous().clone() for k, v in tensors.items()}
    meta = {**metadata, "format": fmt}
    header, payload = _split(st_save(data, metadata=meta), path)
    meta["sha256"] = hashlib.sha256(payload).hexdigest()
    meta["sha256_file"] = _file_hash(header, payload)
    blob = st_save(data, metadata=meta)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        with open(tmp, "wb") as fh:
            fh.write(blob)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    try:
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError:
        pass  # some filesystems cannot fsync a directory; the rename is still atomic


def _file_hash(header: dict, payload: bytes) -> str:
    """sha256 of the header (without the two checksum keys; canonical JSON) and the payload."""
    head = {k: v for k, v in header.items() if k != "__metadata__"}
    head["__metadata__"] = {k: v for k, v in (header.get("__metadata__") or {}).items()
                            if k not in ("sha256", "sha256_file")}
    canon = json.dumps(head, sort_keys=True, separators=(",", ":")).encode()
    return hashlib.sha256(len(canon).to_bytes(8, "little") + canon + payload).hexdigest()


def read_tensors(path: str | Path, fmt: str | tuple[str, ...], legacy: tuple[str, ...] = (),
                 max_bytes: int = MAX_TENSOR_FILE_BYTES) -> tuple[dict[str, torch.Tensor], dict[str, str]]:
    """Read and verify a file written by :func:`write_tensors` whose ``format`` is ``fmt`` (or one
    of the ``legacy`` formats, whose header is not covered by a checksum); a file over
    ``max_bytes``, a repeated header key or declared data that is not the file's are refused first."""
    path = Path(path)
    if not path.is_file():
        raise TensorFileError(f"{path}: no such file")
    try:
        header, payload, blob = _read_bounded(path, max_bytes)
    except OSError as err:
        raise TensorFileError(f"{path}: cannot be read ({err.strerror or err})") from None
    meta = header.get("__metadata__") or {}
    formats = ((fmt,) if isinstance(fmt, str) else tuple(fmt)) + tuple(legacy)
    if meta.get("format") not in formats:
        raise TensorFileError(f"{path}: not a {' or '.join(formats)} file (format {meta.get('format')!r})")
    if hashlib.sha256(payload).hexdigest() != meta.get("sha256"):
        raise TensorFileError(f"{path}: corrupt (checksum mismatch); the file was truncated or modified")
    if "sha256_file" in meta or meta.get("format") not in legacy:
        if meta.get("sha256_file") != _file_hash(header, payload):
            raise TensorFileError(f"{path}: its header (tensor names, shapes or metadata) was modified or damaged "
                                  "(header checksum mismatch)")
    try:
        tensors = st_load(blob)
    except Exception as err:  # safetensors raises its own error types
        raise TensorFileError(f"{path}: corrupt ({err})") from None
    return tensors, dict(meta)
