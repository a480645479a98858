"""Sizes that cannot fit are refused up front; evaluation memory does not grow with --sim-hours."""

import os
import resource
import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest

import mrtanav
from mrtanav.cli import main
from mrtanav.env.config import load_scenario
from mrtanav.eval.protocol import run_protocol
from mrtanav.policies.scripted import RandomPolicy
from mrtanav.train.config import load_train_config
from mrtanav.train.trainer import Trainer
from mrtanav.utils.memory import cgroup_memory_left


def test_huge_batches_are_refused_with_the_estimate(capsys):
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss  # KiB
    with pytest.raises(ValueError, match=r"num_envs 10000000 needs about [\d,.]+ GB of memory .* this machine has"):
        mrtanav.make_vec_env("paper", 10_000_000)
    assert main(["eval", "--policy", "random", "--envs", "10000000", "--sim-hours", "0.01",
                 "--out", "/tmp/never-written-mrtanav"]) == 2
    assert "num_envs 10000000 needs about" in capsys.readouterr().err
    with pytest.raises(ValueError, match="ppo.rollout_steps 1000000 .* needs about"):
        Trainer(load_train_config({"ppo": {"rollout_steps": 1_000_000}}))
    # refused before allocating: the process's peak memory did not grow by anything like the estimate
    assert resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - peak < 1024 * 1024


class _StopAfter(RandomPolicy):
    """Acts randomly for a few steps, then is 'interrupted' (as Ctrl-C would)."""

    def __init__(self, calls):
        super().__init__(17, seed=0)
        self.calls = calls

    def act(self, obs, deterministic=True):
        self.calls -= 1
        if self.calls < 0:
            raise KeyboardInterrupt
        return super().act(obs, deterministic)


def test_evaluation_memory_does_not_grow_with_sim_hours():
    scen = load_scenario("paper-test")
    peaks = []
    for hours in (0.01, 1000.0):  # 1000 h over 2 envs used to preallocate 9M steps of poses and terms (~1 GB)
        tracemalloc.start()
        res = run_protocol(_StopAfter(20), scen, hours, num_envs=2, seed=0)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
        assert res.interrupted
    assert peaks[1] < 50e6 and peaks[1] < 3 * peaks[0] + 5e6


def test_cgroup_limits_are_read_v1_and_v2(tmp_path):
    """A container's memory limit, as cgroup v2 and v1 write it (files built here), minus its usage."""
    v2, v1 = tmp_path / "v2", tmp_path / "v1"
    (v2 / "job").mkdir(parents=True)
    (v2 / "job" / "memory.max").write_text("4294967296\n")
    (v2 / "job" / "memory.current").write_text("1073741824\n")
    (tmp_path / "cg2").write_text("0::/job\n")
    assert cgroup_memory_left(v2, tmp_path / "cg2") == 3 * 2**30
    (v2 / "job" / "memory.max").write_text("max\n")  # no limit
    assert cgroup_memory_left(v2, tmp_path / "cg2") is None
    (v1 / "memory").mkdir(parents=True)  # inside a container: the group's own folder is the mount
    (v1 / "memory" / "memory.limit_in_bytes").write_text("2147483648\n")
    (v1 / "memory" / "memory.usage_in_bytes").write_text("536870912\n")
    (tmp_path / "cg1").write_text("5:cpu:/\n4:memory:/docker/abc\n")
    assert cgroup_memory_left(v1, tmp_path / "cg1") == 3 * 2**29
    (v1 / "memory" / "memory.limit_in_bytes").write_text("9223372036854771712\n")  # v1's "no limit"
    assert cgroup_memory_left(v1, tmp_path / "cg1") is None


# the child limits its own address space to what it maps now plus 1 GiB, then asks for ~15 GB of envs
CHILD_RLIMIT = """
import resource, sys
from mrtanav.cli import main
from mrtanav.utils.memory import _mapped_bytes
limit = _mapped_bytes() + 2**30
resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
sys.exit(main(["eval", "--policy", "random", "--envs", "300000", "--sim-hours", "0.01", "--quiet",
                 "--out", sys.argv[1]]))
"""


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="VmSize is read from /proc (Linux)")
def test_the_process_address_space_limit_is_respected(tmp_path):
    proc = subprocess.run([sys.executable, "-c", CHILD_RLIMIT, str(tmp_path / "ev")], capture_output=True,
                          text=True, timeout=300, env={**os.environ, "OMP_NUM_THREADS": "1"})
    assert proc.returncode == 2, proc.stderr[-2000:]
    assert "num_envs 300000 needs about" in proc.stderr and "RLIMIT_AS" in proc.stderr
    assert "Traceback" not in proc.stderr and "MemoryError" not in proc.stderr
