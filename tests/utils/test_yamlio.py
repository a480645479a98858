"""Config and scenario files that could hang, exhaust memory or recurse are refused in one line."""

import os

import pytest

from mrtanav.env.config import load_scenario
from mrtanav.utils.config import ConfigError
from mrtanav.utils.yamlio import MAX_DEPTH, parse_yaml, read_yaml_file


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
def test_a_fifo_is_refused_without_reading_it(tmp_path):
    fifo = tmp_path / "world.yaml"
    os.mkfifo(fifo)  # reading it would block for ever
    with pytest.raises(ConfigError, match="is not a regular file"):
        read_yaml_file(fifo, "scenario")


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_device_is_refused():
    with pytest.raises(ConfigError, match="is not a regular file"):
        load_scenario("/dev/zero")


def test_deep_nesting_is_refused_before_it_is_built():
    with pytest.raises(ConfigError, match=f"nested 20000 levels deep; config files are limited to {MAX_DEPTH}"):
        parse_yaml("[" * 20000 + "]" * 20000, "scenario x")
    assert parse_yaml("a: {b: {c: [1, 2]}}", "ok") == {"a": {"b": {"c": [1, 2]}}}


def test_physical_bounds_of_the_world_are_checked():
    with pytest.raises(ConfigError, match="substeps"):
        load_scenario("paper", robot_substeps=1000)
    with pytest.raises(ConfigError, match=r"geometry.arena.xmin: -1e\+30 is out of range; allowed \[-1000.0, 1000.0\]"):
        load_scenario({"name": "huge", "n_robots": 2, "geometry": {"arena": {"xmin": -1e30, "xmax": 1e30}}})


def test_a_number_of_thousands_of_digits_is_refused_in_one_line():
    with pytest.raises(ConfigError, match=r"scenario x: not valid YAML \(line 2\): a number of 5000 characters; "
                                          r"numbers in config files are limited to 100"):
        parse_yaml("name: big\nn_robots: " + "9" * 5000, "scenario x")
    assert parse_yaml("n: 12\nm: 0x1f\nf: 1.5", "ok") == {"n": 12, "m": 31, "f": 1.5}
