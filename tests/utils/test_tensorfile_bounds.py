"""Tensor files at the boundary: a repeated header key, a sparse or padded file and a header
whose declared data is not the file's are refused in one line, before the payload is read."""

import hashlib
import json
import resource

import pytest
import torch

from mrtanav.policies.io import POLICY_FORMAT, load_policy, save_policy
from mrtanav.policies.networks import PaperActorCritic
from mrtanav.utils.tensorfile import (
    MAX_TENSOR_FILE_BYTES,
    TensorFileError,
    read_tensors,
    write_tensors,
)

FMT = "test-v1"


def _parts(path):
    blob = path.read_bytes()
    n = int.from_bytes(blob[:8], "little")
    return json.loads(blob[8:8 + n]), blob[8 + n:]


def _write_raw(path, text: str, payload: bytes):
    raw = text.encode()
    path.write_bytes(len(raw).to_bytes(8, "little") + raw + payload)


def _small(tmp_path):
    path = tmp_path / "t.safetensors"
    gen = torch.Generator().manual_seed(0)
    write_tensors(path, {"a": torch.randn(4, generator=gen), "b": torch.randn(4, generator=gen)}, {}, FMT)
    return path


def test_a_duplicated_tensor_entry_is_refused_naming_it(tmp_path):
    """``a`` appears twice, the first pointing at ``b``'s bytes; JSON's last-one-wins would load the
    file with its checksums valid (they are recomputed over what json.loads keeps)."""
    path = _small(tmp_path)
    header, payload = _parts(path)
    body = json.dumps(header)
    text = '{"a": ' + json.dumps(header["b"]) + ", " + body[1:]
    assert json.loads(text) == header  # last-one-wins reads the original header: its checksums hold
    bad = tmp_path / "dup.safetensors"
    _write_raw(bad, text, payload)
    with pytest.raises(TensorFileError, match=rf"{bad}: corrupt header: entry 'a' appears twice"):
        read_tensors(bad, FMT)
    text = body.replace('"format": ', '"format": "other", "format": ', 1)  # a metadata key repeated
    _write_raw(bad, text, payload)
    with pytest.raises(TensorFileError, match="entry 'format' appears twice"):
        read_tensors(bad, FMT)
    assert set(read_tensors(path, FMT)[0]) == {"a", "b"}  # the original still loads


def test_a_duplicated_policy_tensor_is_refused_by_load_policy(tmp_path):
    path = tmp_path / "policy.safetensors"
    save_policy(path, PaperActorCritic(2, 5, 360, 17, seed=1))
    header, payload = _parts(path)
    key = "model/actor_mean_weight" if "model/actor_mean_weight" in header else sorted(header)[0]
    text = "{" + json.dumps(key) + ": " + json.dumps(header[key]) + ", " + json.dumps(header)[1:]
    bad = tmp_path / "dup.safetensors"
    _write_raw(bad, text, payload)
    with pytest.raises(TensorFileError, match=f"entry '{key}' appears twice"):
        load_policy(bad)


def test_a_sparse_10_gb_file_is_refused_from_its_size(tmp_path):
    big = tmp_path / "policy.safetensors"
    with open(big, "wb") as fh:
        fh.write(_small(tmp_path).read_bytes())
        fh.truncate(10 * 2**30)  # sparse: no disk, no memory
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    with pytest.raises(TensorFileError, match=rf"{big}: 10,737,418,240 bytes, over the {MAX_TENSOR_FILE_BYTES:,}-byte "
                                              "bound on a policy or checkpoint file; refused before reading"):
        load_policy(big)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 64 * 1024


def test_declared_data_must_be_the_files_data(tmp_path):
    """Padded (sparse, 1 GiB: under the size bound) or cut short, the header's declared data
    length and the file's disagree: refused, both named, before the payload is read."""
    path = _small(tmp_path)
    size = path.stat().st_size
    header, payload = _parts(path)
    padded = tmp_path / "padded.safetensors"
    padded.write_bytes(path.read_bytes())
    with open(padded, "r+b") as fh:
        fh.truncate(2**30)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    with pytest.raises(TensorFileError, match=rf"its header declares {len(payload)} bytes of tensor data, the file "
                                              rf"holds {2**30 - (size - len(payload)):,}\); refused before reading"):
        read_tensors(padded, FMT)
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 64 * 1024
    short = tmp_path / "short.safetensors"
    short.write_bytes(path.read_bytes()[:-3])
    with pytest.raises(TensorFileError, match=rf"truncated or corrupt \(its header declares {len(payload)} bytes"):
        read_tensors(short, FMT)


def test_the_size_bound_is_a_parameter(tmp_path):
    path = _small(tmp_path)
    size = path.stat().st_size
    with pytest.raises(TensorFileError, match=rf"{size:,} bytes, over the {size - 1:,}-byte bound"):
        read_tensors(path, FMT, max_bytes=size - 1)
    assert set(read_tensors(path, FMT, max_bytes=size)[0]) == {"a", "b"}


@pytest.mark.parametrize("header", [
    {"a": {"dtype": "F32", "shape": [1], "data_offsets": [0, "4"]}},
    {"a": {"dtype": "F32", "shape": [1], "data_offsets": [8, 4]}},
    {"a": [0, 4]},
    {"__metadata__": {"format": 3}},
], ids=["offset-text", "offsets-reversed", "entry-list", "metadata-not-text"])
def test_malformed_header_entries_are_refused(tmp_path, header):
    bad = tmp_path / "bad.safetensors"
    _write_raw(bad, json.dumps(header), b"\0" * 4)
    with pytest.raises(TensorFileError, match=rf"{bad}: corrupt header"):
        read_tensors(bad, FMT)


def test_files_written_before_still_read(tmp_path):
    """Policy files as save_policy writes them, and their v1 form, are unchanged by the bounds."""
    net = PaperActorCritic(2, 5, 360, 17, seed=2)
    path = tmp_path / "p.safetensors"
    save_policy(path, net)
    tensors, meta = read_tensors(path, POLICY_FORMAT)
    assert meta["sha256"] == hashlib.sha256(_parts(path)[1]).hexdigest()
    assert all(torch.equal(v, net.state_dict()[k]) for k, v in load_policy(path).net.state_dict().items())
