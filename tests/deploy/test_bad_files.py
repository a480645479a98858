"""Every bad bag and ONNX graph handed to ``mrtanav replay`` (and ``--check`` of ``export``) is refused
in one line naming the file and what is wrong, never with a traceback (issue 38). The bad files are
built in tmp_path from one good recording; oversized ones are sparse (nothing is written)."""

import math
import shutil

import numpy as np
import pytest
import torch
from rosbags.rosbag2 import StoragePlugin, Writer
from torch import nn

from mrtanav.cli import main
from mrtanav.deploy.bagfile import MAX_BAG_BYTES
from mrtanav.deploy.bags import _typestore, record_bag
from mrtanav.deploy.export import MAX_CHECK, export
from mrtanav.deploy.onnx_graph import MAX_ONNX_BYTES

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")  # the TorchScript exporter's notices


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """A paper-test policy graph and a one-episode bag of it."""
    d = tmp_path_factory.mktemp("good")
    export("pretrained", "paper-test", d / "p.onnx", check=0)
    record_bag("pretrained", "paper-test", d / "bag", episodes=1, seed=0)
    return d


def _replay(bag, policy, out, *extra) -> int:
    return main(["replay", str(bag), "--policy", str(policy), "--out", str(out), "--quiet", *extra])


def _refused(capsys, code: int, *phrases: str) -> str:
    """The command failed with exit 2 and one error line holding every phrase, no traceback."""
    got = capsys.readouterr()
    lines = got.err.strip().splitlines()
    assert code == 2 and len(lines) == 1 and "Traceback" not in got.err + got.out, got.err
    for p in phrases:
        assert p in lines[0], (p, lines[0])
    return lines[0]


def _scan_bag(path, topic: str, msgtype: str = "sensor_msgs/msg/LaserScan", storage=StoragePlugin.SQLITE3):
    """A bag with one message on ``topic`` (a 360-ray LaserScan, or an empty Twist)."""
    ts = _typestore()
    t = ts.types
    if msgtype == "sensor_msgs/msg/LaserScan":
        hdr = t["std_msgs/msg/Header"](stamp=t["builtin_interfaces/msg/Time"](sec=1, nanosec=0), frame_id="laser")
        msg = t[msgtype](header=hdr, angle_min=0.0, angle_max=2 * math.pi, angle_increment=2 * math.pi / 360,
                         time_increment=0.0, scan_time=0.2, range_min=0.12, range_max=3.5,
                         ranges=np.full(360, 2.0, np.float32), intensities=np.zeros(0, np.float32))
    else:
        v = t["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)
        msg = t[msgtype](linear=v, angular=v)
    with Writer(path, version=8, storage_plugin=storage) as w:
        c = w.add_connection(topic, msgtype, typestore=ts)
        w.write(c, 10**9, ts.serialize_cdr(msg, msgtype))
    return path


def _copy(good, tmp_path):
    return shutil.copytree(good / "bag", tmp_path / "bag")


def test_bag_folder_refusals(good, tmp_path, capsys):
    out, p = tmp_path / "c.csv", good / "p.onnx"
    (tmp_path / "file").write_text("not a bag")
    _refused(capsys, _replay(tmp_path / "file", p, out), "file", "is a file, not a bag folder")
    (tmp_path / "empty").mkdir()
    _refused(capsys, _replay(tmp_path / "empty", p, out), "empty", "no metadata.yaml")
    bag = _copy(good, tmp_path)
    meta = (bag / "metadata.yaml").read_bytes()
    (bag / "metadata.yaml").write_bytes(b"\x00\xff{ garbage")
    _refused(capsys, _replay(bag, p, out), "metadata.yaml", "not UTF-8")
    (bag / "metadata.yaml").write_bytes(meta[:300])  # cut mid-mapping
    _refused(capsys, _replay(bag, p, out), "metadata.yaml", "not valid YAML")
    (bag / "metadata.yaml").write_bytes(b"just: a mapping\n")
    _refused(capsys, _replay(bag, p, out), "metadata.yaml", "rosbag2_bagfile_information")
    with open(bag / "metadata.yaml", "wb") as fh:
        fh.truncate(2 << 20)  # sparse: 2 MiB of nothing
    _refused(capsys, _replay(bag, p, out), "metadata.yaml", "limited to 1,048,576")
    (bag / "metadata.yaml").write_bytes(meta)
    assert not out.exists()


def test_bag_database_refusals(good, tmp_path, capsys):
    out, p = tmp_path / "c.csv", good / "p.onnx"
    bag = _copy(good, tmp_path)
    db = (bag / "bag.db3").read_bytes()
    (bag / "bag.db3").write_bytes(db[:5000])
    _refused(capsys, _replay(bag, p, out), str(bag), "cannot be read", "malformed")
    (bag / "bag.db3").write_bytes(np.random.default_rng(0).bytes(8192))
    _refused(capsys, _replay(bag, p, out), str(bag), "cannot be read", "not a database")
    (bag / "bag.db3").unlink()
    _refused(capsys, _replay(bag, p, out), str(bag), "'bag.db3'", "missing")
    with open(bag / "bag.db3", "wb") as fh:
        fh.truncate(MAX_BAG_BYTES + 1)  # sparse: refused from its size, never read
    _refused(capsys, _replay(bag, p, out), str(bag), f"replay reads at most {MAX_BAG_BYTES:,}")
    mcap = _scan_bag(tmp_path / "m", "/tb3_0/scan", storage=StoragePlugin.MCAP)
    f = next(mcap.glob("*.mcap"))
    f.write_bytes(f.read_bytes()[:40])
    _refused(capsys, _replay(mcap, p, out), str(mcap), "cannot be read")
    assert not out.exists()


def test_bag_topic_refusals(good, tmp_path, capsys):
    out, p = tmp_path / "c.csv", good / "p.onnx"
    line = _refused(capsys, _replay(_scan_bag(tmp_path / "b9", "/tb3_9/scan"), p, out), "b9")
    assert "topic '/tb3_9/scan' names robot 9, but scenario 'paper-test' has robots 0..1" in line
    line = _refused(capsys, _replay(_scan_bag(tmp_path / "bx", "/tb3_x/scan"), p, out), "bx")
    assert "topic '/tb3_x/scan' does not name a robot: expected /tb3_<i>/scan" in line
    _refused(capsys, _replay(_scan_bag(tmp_path / "bt", "/tb3_0/scan", "geometry_msgs/msg/Twist"), p, out),
             "bt", "topic /tb3_0/scan holds geometry_msgs/msg/Twist; replay reads sensor_msgs/msg/LaserScan")
    _refused(capsys, _replay(_scan_bag(tmp_path / "ns", "/chatter", "geometry_msgs/msg/Twist"), p, out),
             "ns", "no sensor_msgs/LaserScan on /tb3_<i>/scan", "nothing to replay")
    assert not out.exists()


def test_a_bag_of_another_team_is_refused_naming_the_bag(good, tmp_path, capsys):
    record_bag("nearest-goal", "scale-4", tmp_path / "b4", episodes=1)  # 4 robots, 4 goals
    _refused(capsys, _replay(tmp_path / "b4", good / "p.onnx", tmp_path / "c.csv"), "b4",
             "topic '/tb3_2/scan' names robot 2, but scenario 'paper-test' has robots 0..1")


def test_a_goal_list_of_another_size_is_refused_naming_the_bag(good, tmp_path, capsys):
    ts = _typestore()
    t = ts.types
    pose = t["geometry_msgs/msg/Pose"](position=t["geometry_msgs/msg/Point"](x=1.0, y=1.0, z=0.0),
                                       orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
    hdr = t["std_msgs/msg/Header"](stamp=t["builtin_interfaces/msg/Time"](sec=1, nanosec=0), frame_id="map")
    msg = t["geometry_msgs/msg/PoseArray"](header=hdr, poses=[pose] * 3)
    with Writer(tmp_path / "g3", version=8) as w:
        c = w.add_connection("/goals", "geometry_msgs/msg/PoseArray", typestore=ts)
        w.write(c, 10**9, ts.serialize_cdr(msg, "geometry_msgs/msg/PoseArray"))
    _refused(capsys, _replay(tmp_path / "g3", good / "p.onnx", tmp_path / "c.csv"), "g3",
             "/goals at stamp 1000000000 ns (scenario 'paper-test'): goals must be 2 finite (x, y) rows")


class _Tiny(nn.Module):
    def forward(self, o_e, o_o, o_l, o_aux):  # noqa: ANN001, ANN201
        s = o_e.flatten(1).sum(1) + o_o.flatten(1).sum(1) + o_l.flatten(1).sum(1) + o_aux.sum(1)
        return torch.stack([s, s], 1).long(), s


def _tiny_onnx(path, beams: int = 360, outputs=("actions", "logits")):
    """A graph with the MRTA inputs of paper-test (N=2, G=2, q=5) but ``beams`` lidar beams, fixed shapes."""
    ex = (torch.zeros(1, 5, 2, 2), torch.zeros(1, 1, 5, 2, 2), torch.zeros(1, 5, beams), torch.zeros(1, 3))
    torch.onnx.export(_Tiny(), ex, str(path), input_names=["o_e", "o_o", "o_l", "o_aux"], output_names=list(outputs),
                      dynamo=False)
    return path


def test_onnx_refusals(good, tmp_path, capsys):
    bag, out = good / "bag", tmp_path / "c.csv"
    g = tmp_path / "g.onnx"
    g.write_bytes(np.random.default_rng(1).bytes(4000))
    _refused(capsys, _replay(bag, g, out), str(g), "not a readable ONNX model")
    g.write_bytes((good / "p.onnx").read_bytes()[:100_000])
    _refused(capsys, _replay(bag, g, out), str(g), "not a readable ONNX model")
    with open(g, "wb") as fh:
        fh.truncate(MAX_ONNX_BYTES + 1)  # sparse
    _refused(capsys, _replay(bag, g, out), str(g), f"limited to {MAX_ONNX_BYTES:,}")
    line = _refused(capsys, _replay(bag, _tiny_onnx(tmp_path / "b90.onnx", beams=90), out), "b90.onnx")
    assert "input o_l is tensor(float) [1, 5, 90], but scenario 'paper-test'" in line and "[M, 5, 360]" in line
    line = _refused(capsys, _replay(bag, _tiny_onnx(tmp_path / "no.onnx", outputs=("a", "b")), out), "no.onnx")
    assert "no output 'actions' (outputs: ['a', 'b'])" in line
    line = _refused(capsys, _replay(bag, good / "p.onnx", out, "--scenario", "scale-4"), "p.onnx")
    assert "input o_e is tensor(float) [M, 5, 2, 2], but scenario 'scale-4' (N=4, G=4" in line
    assert not out.exists()


def test_onnx_of_a_long_policy_names_the_inputs(good, tmp_path, capsys):
    class Long(nn.Module):
        def forward(self, o_z, o_g, o_v):  # noqa: ANN001, ANN201
            return o_g + o_v, o_z.sum()
    path = tmp_path / "long.onnx"
    torch.onnx.export(Long(), (torch.zeros(1, 3, 360), torch.zeros(1, 2), torch.zeros(1, 2)), str(path),
                      input_names=["o_z", "o_g", "o_v"], output_names=["actions", "means"], dynamo=False)
    line = _refused(capsys, _replay(good / "bag", path, tmp_path / "c.csv"), "long.onnx")
    assert "missing inputs ['o_e', 'o_o', 'o_l', 'o_aux']; unexpected inputs ['o_z', 'o_g', 'o_v']" in line


def test_export_check_is_bounded(tmp_path, capsys):
    from mrtanav.cli.export import MAX_CHECK as CLI_MAX

    assert CLI_MAX == MAX_CHECK == 100_000
    with pytest.raises(SystemExit) as e:
        main(["export", "--policy", "pretrained", "--out", str(tmp_path / "p.onnx"), "--check", "1000000000"])
    assert e.value.code == 2
    assert "--check must be an integer in [0, 100000], got 1000000000" in capsys.readouterr().err
    with pytest.raises(ValueError, match=r"--check must be an integer in \[0, 100000\]"):
        export("pretrained", "paper-test", tmp_path / "p.onnx", check=MAX_CHECK + 1)
    assert not (tmp_path / "p.onnx").exists()
