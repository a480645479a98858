"""The ROS 2 package imports and refuses cleanly without ROS 2 (its wiring is guarded)."""

import ast
import sys
from pathlib import Path

import pytest

from tests.scripts import load_script

PKG = Path(__file__).resolve().parents[2] / "ros2" / "mrtanav_ros"


def test_node_imports_without_rclpy_and_says_what_it_needs(monkeypatch):
    monkeypatch.setitem(sys.modules, "rclpy", None)  # as on a machine without ROS 2
    node = load_script(PKG / "mrtanav_ros" / "node.py", "mrtanav_ros_node")
    assert node.rclpy is None
    with pytest.raises(SystemExit, match="needs ROS 2"):
        node.main()


def test_package_files_parse_and_declare_the_node():
    for f in (PKG / "setup.py", PKG / "launch" / "team.launch.py", PKG / "mrtanav_ros" / "node.py"):
        ast.parse(f.read_text(encoding="utf-8"))
    xml = (PKG / "package.xml").read_text(encoding="utf-8")
    assert "<build_type>ament_python</build_type>" in xml and "<name>mrtanav_ros</name>" in xml
    assert "policy_node = mrtanav_ros.node:main" in (PKG / "setup.py").read_text(encoding="utf-8")


def test_package_lints_clean():
    import subprocess

    ruff = Path(sys.executable).with_name("ruff")
    proc = subprocess.run([str(ruff), "check", str(PKG)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr
