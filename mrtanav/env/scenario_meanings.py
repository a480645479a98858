"""Data of ``docs/scenarios.md``: the meaning of every scenario key declared without ``spec(doc=...)``,
and the commented template of a new scenario (:mod:`mrtanav.env.scenario_doc` renders both).

A key that has a ``doc`` in its ``spec(...)`` is documented there and must not be listed here
(``tests/env/test_scenario_doc.py`` checks that every key has exactly one meaning).
"""

from __future__ import annotations

MEANINGS: dict[str, str] = {
    "name": "the scenario's name in results, logs and figures",
    "description": "one line shown by `mrtanav list`",
    "n_robots": "N robots (`random-N` sets it from the name)",
    "geometry.arena.xmin": "m: the fence's inner face on the left (free floor starts here)",
    "geometry.arena.xmax": "m: the fence's inner face on the right",
    "geometry.arena.ymin": "m: the fence's inner face at the bottom",
    "geometry.arena.ymax": "m: the fence's inner face at the top",
    "geometry.boxes": "static axis-aligned boxes, each `[cx, cy, half_x, half_y]` in m (centre and HALF sizes: "
                      "`[0, 0, 0.2, 1.5]` is 0.4 m x 3.0 m)",
    "geometry.circles": "static cylinders, each `[cx, cy, r]` in m",
    "geometry.movers[].radius": "m: the moving cylinder's radius",
    "geometry.movers[].mode": "`bounce`: constant velocity, reflected by the fence; `waypoints`: a closed loop",
    "geometry.movers[].position": "m: the start position `[x, y]` (mode `bounce`)",
    "geometry.movers[].velocity": "m/s: the velocity `[vx, vy]` (mode `bounce`)",
    "geometry.movers[].waypoints": "m: the loop `[[x, y], ...]` (mode `waypoints`, at least 2; starts at the first)",
    "geometry.movers[].speed": "m/s: the speed along the loop (mode `waypoints`)",
    "robot.v_scale": "m/s of a normalised linear command of 1",
    "robot.w_scale": "rad/s of a normalised angular command of 1",
    "robot.v_max": "m/s: every linear command is clipped to +-v_max",
    "robot.w_max": "rad/s: every angular command is clipped to +-w_max",
    "robot.body_radius": "m: the disc used for physical contact (keep it below the collision thresholds)",
    "lidar.beams": "readings per scan, counter-clockwise from the heading",
    "lidar.range_min": "m: shorter returns read range_min",
    "lidar.range_max": "m: no return reads range_max",
    "lidar.noise_std": "m: Gaussian noise of each reading",
    "lidar.robot_scan_radius": "m: other robots appear in the scan as a disc of this radius",
    "lidar.robot_scan_offset": "m: ... centred this far behind their reference point",
    "task.R": "m: the robot radius of the collision rules (Eq. 8-9)",
    "task.goal_radius": "m: a robot is on a goal when closer than this to it",
    "task.wall_factor": "a wall or obstacle collision when the centre is within wall_factor * R of a surface (Eq. 8)",
    "task.robot_factor": "a robot-robot collision when two centres are <= robot_factor * R apart (Eq. 9)",
    "task.T_max": "s: the episode's time limit (a time-out after it)",
    "reward.r_terminal": "reward on reaching a goal; its negative on a collision and at the time-out",
    "reward.w_g": "weight of the progress term r_d (Eq. 6-7)",
    "reward.w_oth1": "slope of the occupied-goal term r_o = w_oth1 log10(d_oth) + w_oth2 (Eq. 11-12)",
    "reward.w_oth2": "offset of r_o (Eq. 12)",
    "reward.w_t": "weight of the time term r_t = w_t t / T_max (Eq. 13)",
    "reward.D": "m: distance scale of r_d and r_o",
    "reward.r_d_clip": "bound of the progress term (+-); null = no clip",
    "reward.r_o_normalized": "r_o on distances / D (authors' code); false: on metres (as printed)",
    "reward.d_oth_min": "floor of the distance inside log10 of r_o",
    "observation.q": "frames stacked in one observation",
    "observation.dist_norm": "m: goal distances are divided by it",
    "observation.heading_norm": "rad: goal headings are divided by it",
    "observation.lidar_norm": "m: lidar readings are divided by it",
    "starts.mode": "`fixed`: `poses`; `random`: redrawn every episode",
    "starts.poses": "mode `fixed`: one `[x, y, yaw]` per robot (m, m, rad)",
    "starts.min_separation": "m: mode `random`: least distance between two starts",
    "starts.wall_clearance": ("m: mode `random`: least distance from a start to the fence and the static boxes "
                               "and circles"),
    "goals.mode": "`table`: candidates and combos; `fixed`: positions; `random`: anywhere free",
    "goals.candidates": "mode `table`: one list of `[x, y]` per goal (G lists)",
    "goals.combos": "mode `table`: index lists (one index per goal into its candidate list), drawn uniformly",
    "goals.positions": "mode `fixed`: one `[x, y]` per goal",
    "goals.E_g": "new goals after this many episodes (or when every robot reached a unique goal)",
    "goals.min_separation": "m: mode `random`: least distance between two goals",
    "goals.min_start_distance": "m: mode `random`: least distance from a goal to every start",
    "goals.wall_clearance": ("m: mode `random`: least distance from a goal to the fence and the static boxes "
                               "and circles"),
    "obstacles.radius_min": "m: smallest radius of a random cylinder",
    "obstacles.radius_max": "m: largest radius of a random cylinder",
    "obstacles.max_tries": "draws before giving up on a reachable layout (an error)",
}

TEMPLATE = """
# my-room.yaml: 3 robots in a 4 m x 3 m room with a table, a pillar and 2 random crates.
# Use it as `--scenario my-room.yaml`; check it with `mrtanav scenario show my-room.yaml` and
# `mrtanav scenario draw my-room.yaml --out my-room.png --layouts 4`. Keys left out keep their
# defaults (the tables below): the Waffle Pi robot, the LDS-01 lidar, the paper's reward.
name: my-room
description: "3 robots, 4 m x 3 m room, a table, a pillar, 2 random crates, random starts and goals"
n_robots: 3
geometry:
  # inner faces of the fence, in m (the free floor is [xmin, xmax] x [ymin, ymax])
  arena: {xmin: -2.0, xmax: 2.0, ymin: -1.5, ymax: 1.5, wall_thickness: 0.15}
  # boxes: [cx, cy, half_x, half_y] (centre and HALF sizes): this table is 0.8 m x 0.4 m
  boxes: [[0.8, 0.6, 0.4, 0.2]]
  # circles: [cx, cy, r]
  circles: [[-1.0, -0.5, 0.15]]
task: {T_max: 120.0}            # s per episode
starts: {mode: random, min_separation: 0.45, wall_clearance: 0.3}
goals: {mode: random, min_separation: 0.4, min_start_distance: 0.4, wall_clearance: 0.3, E_g: 1}
# 2 random boxes per layout, redrawn with the goals; keep only layouts where all can reach all
obstacles: {boxes: 2, box_half_min: 0.1, box_half_max: 0.2, clearance: 0.35, reachable: true}
"""
