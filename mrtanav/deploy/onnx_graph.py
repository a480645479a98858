"""Opening an exported ONNX graph for the deployment core, refusing a bad file in one line naming it.

:func:`open_session` refuses a path that is not a regular file, a file over :data:`MAX_ONNX_BYTES`
(checked before reading: the exported graphs are a few MB) and a file ONNX Runtime cannot load
(garbage, truncated). :func:`check_graph` compares the graph's inputs and outputs with what the
scenario's MRTA policy needs (``mrtanav export``: inputs ``o_e``, ``o_o``, ``o_l``, ``o_aux`` of
the scenario's q, N - 1, G and beams, output ``actions`` int64), and names every missing or
unexpected input or output and every fixed dimension that does not match (e.g. a graph exported for
another team or goal count, another lidar, or a Long et al. graph). The expected shapes are those of
the observation :class:`~mrtanav.deploy.observation.ObservationBuilder` builds, so they cannot
drift from what the controller feeds.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from mrtanav.deploy.observation import ObservationBuilder
from mrtanav.env.config import ScenarioConfig

MAX_ONNX_BYTES = 256 << 20  # 256 MiB: an exported policy graph is 1-3 MB; a larger file is refused unread
INPUTS = ("o_e", "o_o", "o_l", "o_aux")  # an MRTA policy's graph (mrtanav/deploy/export.py)
ACTIONS = "actions"


def _one_line(err: BaseException) -> str:
    text = " ".join(str(err).split())
    return text if len(text) <= 200 else text[:197] + "..."


def open_session(path: str | Path) -> Any:
    """An ONNX Runtime session (one thread, CPU) of the graph in ``path``; ValueError naming the file
    for a missing path, a folder or device, a file over :data:`MAX_ONNX_BYTES`, or one that does not load."""
    import onnxruntime as ort

    p = Path(path)
    if not p.exists():
        raise ValueError(f"ONNX graph {str(p)!r}: no such file")
    if not p.is_file():
        raise ValueError(f"ONNX graph {str(p)!r} is not a regular file (a folder, FIFO or device)")
    size = p.stat().st_size
    if size > MAX_ONNX_BYTES:
        raise ValueError(f"ONNX graph {p}: {size:,} bytes; policy graphs are limited to {MAX_ONNX_BYTES:,} "
                         f"(an exported policy is a few MB)")
    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    try:
        return ort.InferenceSession(str(p), opts, providers=["CPUExecutionProvider"])
    except Exception as err:  # noqa: BLE001 - ONNX Runtime raises its own types for a bad file
        raise ValueError(f"ONNX graph {p}: not a readable ONNX model (garbage or truncated?): "
                         f"{_one_line(err)}") from None


def expected_inputs(scenario: ScenarioConfig) -> dict[str, tuple[int, ...]]:
    """The shape (without the batch axis) of each input the controller feeds for ``scenario``."""
    lid = scenario.lidar
    b = ObservationBuilder(scenario, 0)
    b.reset(np.zeros((scenario.n_robots, 3), np.float32), np.zeros((scenario.G, 2), np.float32),
            np.full(lid.beams, lid.range_max, np.float32))
    obs = b.observation(0, (0.0, 0.0))
    return {k: tuple(int(s) for s in v.shape[2:]) for k, v in obs.items()}


def _shape_text(shape: Any) -> str:
    return "[" + ", ".join(str(s) if isinstance(s, int) else "M" for s in shape) + "]"


def check_graph(sess: Any, path: str | Path, scenario: ScenarioConfig) -> None:
    """ValueError naming ``path`` when the graph's inputs and outputs do not fit ``scenario``'s policy."""
    want = expected_inputs(scenario)
    ins = {i.name: i for i in sess.get_inputs()}
    outs = {o.name: o for o in sess.get_outputs()}
    about = (f"scenario {scenario.name!r} (N={scenario.n_robots}, G={scenario.G}, q={scenario.observation.q}, "
             f"beams={scenario.lidar.beams}) needs inputs {', '.join(want)} and output {ACTIONS!r} "
             f"(an MRTA policy exported by mrtanav export)")
    missing, unexpected = [k for k in want if k not in ins], [k for k in ins if k not in want]
    if missing or unexpected or ACTIONS not in outs:
        parts = [f"missing inputs {missing}" if missing else "", f"unexpected inputs {unexpected}" if unexpected
                 else "", f"no output {ACTIONS!r} (outputs: {list(outs)})" if ACTIONS not in outs else ""]
        raise ValueError(f"ONNX graph {path}: {'; '.join(x for x in parts if x)}; {about}")
    for k, shape in want.items():
        got = list(ins[k].shape)
        fits = len(got) == len(shape) + 1 and all(not isinstance(g, int) or g == s  # dynamic axes fit anything
                                                  for g, s in zip(got, (1, *shape)))  # the node feeds batch 1
        if not fits or ins[k].type != "tensor(float)":
            raise ValueError(f"ONNX graph {path}: input {k} is {ins[k].type} {_shape_text(got)}, but scenario "
                             f"{scenario.name!r} (N={scenario.n_robots}, G={scenario.G}, q={scenario.observation.q}, "
                             f"beams={scenario.lidar.beams}) needs {k} tensor(float) {_shape_text(['M', *shape])} "
                             f"(a graph exported for another scenario?)")
    if outs[ACTIONS].type != "tensor(int64)":
        raise ValueError(f"ONNX graph {path}: output {ACTIONS!r} is {outs[ACTIONS].type}, not the int64 action "
                         f"classes; {about}")
