"""Bad SB3 model zips (``--policy sb3:FILE.zip``): each is one ValueError naming the file and the
member, never a traceback, and nothing is unpickled or read past its bound. Every bad zip is built
in tmp_path from a real tiny SB3 zip."""

import io
import json
import pickle
import resource
import struct
import zipfile

import numpy as np
import pytest
import torch
from stable_baselines3 import PPO

from mrtanav.env.config import load_scenario
from mrtanav.integrations.gymnasium import MRTAVectorEnv
from mrtanav.integrations.sb3 import MEMBER_BYTES, SB3VecEnv, load_sb3_zip
from mrtanav.policies.registry import make_policy

SCEN = "paper-test"


@pytest.fixture(scope="module")
def model_zip(tmp_path_factory):
    """A real SB3 PPO MlpPolicy zip (untrained, seeded) of the paper-test scenario."""
    venv = SB3VecEnv(MRTAVectorEnv(SCEN, num_worlds=1, seed=0))
    model = PPO("MlpPolicy", venv, n_steps=8, batch_size=8, seed=0, device="cpu", policy_kwargs={"net_arch": [8]})
    path = tmp_path_factory.mktemp("sb3") / "model.zip"
    model.save(path)
    return path


def _members(src):
    with zipfile.ZipFile(src) as zf:
        return {n: zf.read(n) for n in zf.namelist()}


def _rewrite(src, dst, **replace):
    """``src`` with members replaced (bytes) or dropped (None); ``policy_pth`` names ``policy.pth``."""
    members = _members(src)
    for key, blob in replace.items():
        name = "policy.pth" if key == "policy_pth" else key
        if blob is None:
            members.pop(name)
        else:
            members[name] = blob
    with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, blob in members.items():
            zf.writestr(name, blob)
    return dst


def _torch_bytes(obj):
    buf = io.BytesIO()
    torch.save(obj, buf)
    return buf.getvalue()


def _set_declared_size(path, member, size):
    """Patch the uncompressed size ``member`` declares in its local and central headers."""
    blob = bytearray(path.read_bytes())
    name = member.encode()
    for sig, size_at, name_len_at, name_at in ((b"PK\x01\x02", 24, 28, 46), (b"PK\x03\x04", 22, 26, 30)):
        at = blob.find(sig)
        while at >= 0:
            (n,) = struct.unpack_from("<H", blob, at + name_len_at)
            if bytes(blob[at + name_at:at + name_at + n]) == name:
                struct.pack_into("<I", blob, at + size_at, size)
            at = blob.find(sig, at + 4)
    path.write_bytes(bytes(blob))


class _Evil:
    def __reduce__(self):
        return (print, ("pickle payload ran",))


def test_the_real_zip_loads_and_acts(model_zip):
    policy = load_sb3_zip(model_zip, load_scenario(SCEN))
    obs = np.random.default_rng(0).uniform(-1, 1, (4, policy.policy.observation_space.shape[0])).astype(np.float32)
    assert policy.policy.predict(obs, deterministic=True)[0].shape == (4, 2)


def _cases(model_zip, tmp):
    data = json.loads(_members(model_zip)["data"])
    return {
        "pickle": (dict(policy_pth=pickle.dumps({"w": _Evil()})),
                   "member policy.pth is not a plain tensor state dict .pickled objects are never loaded."),
        "torch-pickle": (dict(policy_pth=_torch_bytes({"w": _Evil()})),
                         "member policy.pth is not a plain tensor state dict"),
        "data-list": (dict(data=b"[1, 2, 3]"), "member data holds a JSON list, not SB3's object of fields"),
        "policy-class-str": (dict(data=json.dumps({**data, "policy_class": "ActorCriticPolicy"}).encode()),
                             "member data: policy_class is a str, not SB3's serialized class object"),
        "pth-int": (dict(policy_pth=_torch_bytes(7)), "member policy.pth holds a int, not a tensor state dict"),
        "pth-list": (dict(policy_pth=_torch_bytes([torch.zeros(2)])),
                     "member policy.pth holds a list, not a tensor state dict"),
        "pth-non-tensor": (dict(policy_pth=_torch_bytes({"w": 3})), "member policy.pth: entry 'w' is not a named"),
        "data-not-utf8": (dict(data=b"{\"a\": \"\xff\xfe\"}"), r"member data is not UTF-8 text \(byte 7\)"),
        "data-not-json": (dict(data=b"{nope"), "member data is not JSON"),
        "no-data": (dict(data=None), r"not a Stable-Baselines3 model zip \(member data is missing\)"),
        "no-pth": (dict(policy_pth=None), r"not a Stable-Baselines3 model zip \(member policy.pth is missing\)"),
    }


CASES = ["pickle", "torch-pickle", "data-list", "policy-class-str", "pth-int", "pth-list", "pth-non-tensor",
         "data-not-utf8", "data-not-json", "no-data", "no-pth"]


@pytest.mark.parametrize("case", CASES)
def test_each_bad_zip_is_one_line_naming_file_and_member(model_zip, tmp_path, case, capsys):
    replace, message = _cases(model_zip, tmp_path)[case]
    bad = _rewrite(model_zip, tmp_path / f"{case}.zip", **replace)
    with pytest.raises(ValueError, match=message) as err:
        make_policy(f"sb3:{bad}", load_scenario(SCEN))
    text = str(err.value)
    assert type(err.value) is ValueError and str(bad) in text and "\n" not in text
    assert "pickle payload ran" not in capsys.readouterr().out  # nothing was unpickled


def test_not_a_zip_and_a_folder(tmp_path):
    bad = tmp_path / "model.zip"
    bad.write_bytes(b"PK\x03\x04 but not a zip at all")
    with pytest.raises(ValueError, match=rf"{bad}: not a Stable-Baselines3 model zip"):
        load_sb3_zip(bad, load_scenario(SCEN))
    with pytest.raises(ValueError, match=rf"{tmp_path}: not a Stable-Baselines3 model zip"):
        load_sb3_zip(tmp_path, load_scenario(SCEN))


@pytest.mark.parametrize("member", ["policy.pth", "data"])
def test_a_zip_bomb_is_refused_from_its_declared_size(model_zip, tmp_path, member):
    """A member declaring 3 GB uncompressed is refused before a byte of it is inflated."""
    bomb = _rewrite(model_zip, tmp_path / "bomb.zip")
    _set_declared_size(bomb, member, 3_000_000_000)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    with pytest.raises(ValueError, match=rf"{bomb}: member {member} declares 3,000,000,000 bytes uncompressed, over "
                                         rf"the {MEMBER_BYTES[member]:,}-byte bound .a zip bomb\?.; refused"):
        load_sb3_zip(bomb, load_scenario(SCEN))
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 64 * 1024


def test_a_header_that_understates_the_size_reads_no_further(model_zip, tmp_path):
    """``data`` declares 100 bytes but inflates to 4 MB: the read stops at the declared size, and
    the damage (CRC mismatch) is one line naming the member."""
    liar = _rewrite(model_zip, tmp_path / "liar.zip", data=b"{" + b" " * (4 * 2**20) + b"}")
    _set_declared_size(liar, "data", 100)
    with pytest.raises(ValueError, match=rf"{liar}: member data is damaged or unreadable \(.*CRC"):
        load_sb3_zip(liar, load_scenario(SCEN))


def test_an_oversized_zip_is_refused_before_it_is_opened(tmp_path, monkeypatch):
    import mrtanav.integrations.sb3 as sb3

    big = tmp_path / "big.zip"
    with open(big, "wb") as fh:
        fh.truncate(sb3.MAX_ZIP_BYTES + 1)  # sparse: no disk, no memory
    with pytest.raises(ValueError, match=rf"{big}: {sb3.MAX_ZIP_BYTES + 1:,} bytes, over the "
                                         rf"{sb3.MAX_ZIP_BYTES:,}-byte bound on a Stable-Baselines3 model zip"):
        load_sb3_zip(big, load_scenario(SCEN))
