"""Safe, atomic, checksummed tensor files (safetensors; nothing is ever unpickled).

A file holds named tensors plus string metadata. Three metadata keys are reserved: ``format``
(what kind of file it is), ``sha256`` (of the tensor payload) and ``sha256_file`` (of the whole
header, tensor names, shapes and metadata included, plus the payload), so that a truncated,
bit-flipped or edited file (say, a counter changed by hand in valid JSON) is refused with a clear
message instead of loading garbage. Files of the formats in ``legacy`` (written before
``sha256_file`` existed) are accepted with their payload checksum only.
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


class TensorFileError(ValueError):
    """A tensor file is missing, truncated, corrupt or of the wrong kind."""


def _split(blob: bytes, path: Path) -> tuple[dict, bytes]:
    if len(blob) < 8:
        raise TensorFileError(f"{path}: truncated ({len(blob)} bytes), not a safetensors file")
    (n,) = struct.unpack("<Q", blob[:8])
    if n > len(blob) - 8:
        raise TensorFileError(f"{path}: truncated or corrupt (header of {n} bytes in a {len(blob)}-byte file)")
    try:
        header = json.loads(blob[8:8 + n])
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise TensorFileError(f"{path}: corrupt header ({err})") from None
    if not isinstance(header, dict):
        raise TensorFileError(f"{path}: corrupt header")
    return header, blob[8 + n:]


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


def read_tensors(path: str | Path, fmt: str | tuple[str, ...], legacy: tuple[str, ...] = ()
                 ) -> tuple[dict[str, torch.Tensor], dict[str, str]]:
    """Read and verify a file written by :func:`write_tensors` whose ``format`` is ``fmt`` (or one
    of the ``legacy`` formats, whose header is not covered by a checksum)."""
    path = Path(path)
    if not path.is_file():
        raise TensorFileError(f"{path}: no such file")
    blob = path.read_bytes()
    header, payload = _split(blob, path)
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
