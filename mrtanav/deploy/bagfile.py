"""Reading a ROS 2 bag for replay, refusing every way the folder can be bad in one line naming it.

:func:`check_bag_folder` runs before rosbags opens anything: the path must be a folder (a ROS 2 bag
is a folder holding ``metadata.yaml`` and its ``.db3`` or ``.mcap`` files), its ``metadata.yaml``
is read strictly and bounded (:func:`mrtanav.utils.yamlio.read_yaml_file`: 1 MiB, UTF-8, plain
YAML) and must hold ``rosbag2_bagfile_information`` with its ``relative_file_paths``, each a
regular file, together at most :data:`MAX_BAG_BYTES` (replay holds the bag's messages in memory;
sizes are read from the file system, never by reading the files). :func:`read_bag` then checks
every topic replay reads against the scenario (``/goals`` a PoseArray; ``/tb3_<i>/scan``,
``/tb3_<i>/odom``, ``/tb3_<i>/cmd_vel`` of the standard types, ``i`` a robot of the team) before
any message is read, and turns what rosbags or the CDR decoder raise for a garbage or truncated
database into one line naming the bag.
"""

from __future__ import annotations

from pathlib import Path, PurePath
from typing import Any

from mrtanav.env.config import ScenarioConfig
from mrtanav.utils.yamlio import read_yaml_file

MAX_BAG_BYTES = 1 << 30  # 1 GiB of database files: replay holds every message in memory
GOALS = ("/goals", "geometry_msgs/msg/PoseArray")
ROBOT_TOPICS = {"scan": "sensor_msgs/msg/LaserScan", "odom": "nav_msgs/msg/Odometry",
                "cmd_vel": "geometry_msgs/msg/Twist"}
LAYOUT = "a ROS 2 bag is a folder holding metadata.yaml and its .db3 or .mcap files"


def _one_line(err: BaseException) -> str:
    text = " ".join(str(err).split()) or type(err).__name__
    return text if len(text) <= 200 else text[:197] + "..."


def check_bag_folder(bag: str | Path) -> dict[str, Any]:
    """The bag's ``rosbag2_bagfile_information``; ValueError naming the bag for every check in the module doc."""
    bag = Path(bag)
    if not bag.exists():
        raise ValueError(f"no such bag {str(bag)!r}")
    if not bag.is_dir():
        raise ValueError(f"bag {str(bag)!r} is a file, not a bag folder ({LAYOUT})")
    meta = bag / "metadata.yaml"
    if not meta.exists():
        raise ValueError(f"bag {str(bag)!r}: no metadata.yaml in the folder ({LAYOUT})")
    info = read_yaml_file(meta, "bag metadata").get("rosbag2_bagfile_information")
    if not isinstance(info, dict):
        raise ValueError(f"bag metadata file {meta}: no rosbag2_bagfile_information mapping (not a rosbag2 bag?)")
    files = info.get("relative_file_paths")
    if not isinstance(files, list) or not files or not all(isinstance(f, str) and f for f in files):
        raise ValueError(f"bag metadata file {meta}: relative_file_paths must be a non-empty list of file names, "
                         f"got {str(files)[:80]}")
    total = 0
    for f in files:
        p = bag / PurePath(f).name
        if not p.is_file():
            raise ValueError(f"bag {str(bag)!r}: its database file {PurePath(f).name!r} (metadata.yaml "
                             f"relative_file_paths) is {'not a regular file' if p.exists() else 'missing'}")
        total += p.stat().st_size
    if total > MAX_BAG_BYTES:
        raise ValueError(f"bag {str(bag)!r}: {total:,} bytes of database files; replay reads at most "
                         f"{MAX_BAG_BYTES:,} (it holds every message in memory): split the bag")
    return info


def robot_of(topic: str, bag: Path, scenario: ScenarioConfig) -> tuple[int, str] | None:
    """(robot, kind) of a ``/tb3_<i>/<kind>`` topic replay reads (kind scan, odom or cmd_vel), None for
    any other topic; ValueError for a topic that does not name a robot of the team."""
    name, kind = topic.strip("/").split("/")[0], topic.rsplit("/", 1)[-1]
    if not name.startswith("tb3_") or kind not in ROBOT_TOPICS:
        return None
    n, idx = scenario.n_robots, name[4:]
    if not (idx.isascii() and idx.isdigit()):
        raise ValueError(f"bag {str(bag)!r}: topic {topic[:80]!r} does not name a robot: expected /tb3_<i>/{kind} "
                         f"with i a robot index in 0..{n - 1}")
    if len(idx) > 6 or int(idx) >= n:
        raise ValueError(f"bag {str(bag)!r}: topic {topic[:80]!r} names robot {idx[:12]}, but scenario "
                         f"{scenario.name!r} has robots 0..{n - 1}")
    return int(idx), kind


def _check_connections(conns: list, bag: Path, scenario: ScenarioConfig) -> None:
    for c in conns:
        if c.topic == GOALS[0]:
            want = GOALS[1]
        else:
            rk = robot_of(c.topic, bag, scenario)
            if rk is None:
                continue  # a topic replay does not read (/tf, /rosout, /tb3_0/imu ...)
            want = ROBOT_TOPICS[rk[1]]
        if c.msgtype != want:
            raise ValueError(f"bag {str(bag)!r}: topic {c.topic} holds {c.msgtype}; replay reads {want} there")


def read_bag(bag: str | Path, scenario: ScenarioConfig, ts: Any) -> dict[int, list[tuple[str, object]]]:
    """Every message of the topics replay reads, decoded, by stamp (ns); ValueError naming the bag for
    a bad folder, topic or database (garbage, truncated, a message that does not decode)."""
    from rosbags.rosbag2 import Reader

    bag = Path(bag)
    check_bag_folder(bag)
    by_stamp: dict[int, list[tuple[str, object]]] = {}
    try:
        with Reader(bag) as r:
            _check_connections(list(r.connections), bag, scenario)
            wanted = [c for c in r.connections if c.topic == GOALS[0] or robot_of(c.topic, bag, scenario)]
            for conn, stamp, raw in r.messages(connections=wanted) if wanted else ():
                try:
                    msg = ts.deserialize_cdr(raw, conn.msgtype)
                except Exception as err:  # noqa: BLE001 - the CDR decoder raises struct errors, IndexError ...
                    raise ValueError(f"bag {str(bag)!r}: a {conn.msgtype} message on {conn.topic} at stamp "
                                     f"{stamp} ns does not decode ({_one_line(err)})") from None
                by_stamp.setdefault(stamp, []).append((conn.topic, msg))
    except ValueError:
        raise
    except Exception as err:  # noqa: BLE001 - rosbags' ReaderError, sqlite3 and mcap errors for a bad database
        raise ValueError(f"bag {str(bag)!r} cannot be read (a garbage or truncated database?): "
                         f"{_one_line(err)}") from None
    return by_stamp
