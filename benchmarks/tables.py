"""The benchmark tables of benchmarks/README.md (linked from README.md), rendered from the results JSON.

    python benchmarks/tables.py            # print the tables
    python benchmarks/tables.py --write    # rewrite the marked block of benchmarks/README.md
    python benchmarks/tables.py --check    # exit 1 if it differs from the JSON

Every number in those blocks comes from ``benchmarks/results-*.json`` (written by ``make bench``);
``tests/test_benchmark_tables.py`` runs the check, so a hand edit or a stale table fails the suite.
"""

from __future__ import annotations

import json
from pathlib import Path

from mrtanav.utils.files import generator_main
from mrtanav.utils.markdown import marker, splice
from mrtanav.utils.markdown import table as _table

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
TOOL = "benchmarks/tables.py"
BEGIN, END = marker("benchmarks", TOOL)
NO_GPU = ("No GPU was at hand for these runs: every figure is from the 2-core CPU named in each "
          "table; the CUDA figures are not measured yet.")


def load(name: str) -> dict:
    return json.loads((HERE / f"results-{name}.json").read_text())


def _yes(ok: bool | None) -> str:
    return "n/a" if ok is None else ("**met**" if ok else "**missed**")


def eval_table(d: dict) -> list[str]:
    rows = [[r["policy"], f"{r['median_protocol_s']:.2f}", f"{r['median_outputs_s']:.2f}", f"{r['median_total_s']:.2f}",
             round(sum(r["runs_episodes"]) / len(r["runs_episodes"]))] for r in d["results"]]
    out = [f"Evaluation, {d['sim_hours']:g} simulated h of `{d['scenario']}` over {d['envs']} envs "
           f"(`benchmarks/eval_speed.py`; {d['cpu']}, {d['threads']} threads, torch {d['torch']}; medians of "
           f"{d['repeats']}, policies interleaved):", "",
           *_table(["policy", "protocol s", "outputs s", "total s", "episodes"], "lrrrr", rows)]
    for r in d["results"]:
        if "targets_s" in r:
            t = r["targets_s"]
            p_ok, t_ok = r["median_protocol_s"] <= t["protocol_s"], r["median_total_s"] <= t["total_s"]
            out += ["", f"Targets for `{r['policy']}`: <= {t['protocol_s']:g} s of protocol: {_yes(p_ok)} "
                        f"({r['median_protocol_s']:.2f} s); <= {t['total_s']:g} s in all: {_yes(t_ok)} "
                        f"({r['median_total_s']:.2f} s)."]
    return out


def decision_table(d: dict) -> list[str]:
    rows = [[r["policy"], r["batch"], r["threads"], f"{r['us_per_robot']['actor_only']:.1f}",
             f"{r['us_per_robot']['training_forward']:.1f}", f"{r['speedup']:.2f}x"] for r in d["results"]]
    b1 = [r for r in d["results"] if r["policy"] == "pretrained" and r["batch"] == 1]
    out = [f"One decision, `policy.act(obs)` (`benchmarks/decision_latency.py`; {d['cpu']}, torch {d['torch']}; "
           f"median of {d['repeats']} interleaved rounds), microseconds per robot:", "",
           *_table(["policy", "batch", "threads", "actor-only (now)", "training forward (before)", "speed-up"],
                   "lrrrrr", rows)]
    def faster(u: dict) -> str:
        return "oneDNN" if u["conv1d_onednn"] <= u["matmul_layout"] else "matmul layout"

    lay = "; ".join(f"batch {x['batch']}: oneDNN convolutions {x['us_per_robot']['conv1d_onednn']:.1f} us, "
                    f"matmul layout {x['us_per_robot']['matmul_layout']:.1f} us ({faster(x['us_per_robot'])} faster)"
                    for x in d.get("actor_layouts", []))
    if lay:
        out += ["", f"Actor layouts (`pretrained`, per robot; acting uses the oneDNN convolutions): {lay}."]
    if b1:
        ort = d.get("onnxruntime")
        ort_text = (" ONNX Runtime (the exported graph, one thread, batch 1): " + "; ".join(
            f"`{r['policy']}` {r['us']['onnxruntime']:.1f} us against PyTorch's {r['us']['torch_actor']:.1f} us"
            for r in ort) + ".") if ort else f" ONNX Runtime: not measured ({d['onnxruntime_note']})."
        out += ["", f"Target: one decision at batch 1 on one thread <= {d['target_b1_us']:g} us: "
                    f"{_yes(d['meets_target'])} ({b1[0]['us_per_robot']['actor_only']:.0f} us).{ort_text}"]
    return out


def sim_table(d: dict) -> list[str]:
    by = {(r["num_envs"], r["config"]): r for r in d["results"]}
    envs = sorted({r["num_envs"] for r in d["results"]})
    rows = []
    for b in envs:
        dft, cmp_ = by.get((b, "default")), by.get((b, "compile=True"))
        rows.append([b, ("compiled" if dft["compile"] else "eager") if dft else "-",
                     f"{dft['robot_steps_per_s']:,}" if dft else "-",
                     f"{cmp_['robot_steps_per_s']:,}" if cmp_ else "-",
                     f"{dft['robot_steps_per_s'] / cmp_['robot_steps_per_s']:.2f}" if dft and cmp_ else "-",
                     f"{dft['ns_per_robot_beam']:.1f}" if dft else "-"])
    st = d.get("startup")
    note = [] if not st else ["", f"Start-up of a default {st['num_envs']}-env simulator (fresh process, to the end of "
                                  f"its first step): {st['cold_cache_s']:.1f} s the first time on a machine "
                                  f"(empty TorchInductor cache), {st['warm_cache_s']:.1f} s afterwards."]
    return [f"Simulator, random actions on `{d['scenario']}` ({d['robots_per_env']} robots per env; "
            f"`benchmarks/sim_throughput.py`; {d['cpu']}, {d['threads']} threads, torch {d['torch']}; median of "
            f"{d['repeats']}):", "",
            *_table(["envs", "default runs", "default robot-steps/s", "compile=True robot-steps/s",
                     "default / compiled", "default ns / robot-beam"], "rlrrrr", rows), *note]


def vmas_table(d: dict) -> list[str]:
    return [f"Against VMAS {d['vmas_version']} on the same arena (`benchmarks/vmas_compare.py`; {d['envs']} envs x "
            f"{d['robots_per_env']} robots, {d['beams']}-beam lidar, 4 walls; {d['cpu']}, {d['threads']} threads; "
            f"medians of {d['repeats']} interleaved runs):", "",
            *_table(["simulator", "robot-steps/s"], "lr",
                    [["mrtanav, default configuration", f"{d['ours']['median']:,}"],
                     [f"VMAS {d['vmas_version']}", f"{d['vmas']['median']:,}"]]),
            "", f"Ratio {d['ratio']:.1f}x (median of per-pair ratios {d['ratio_pairs_median']:.1f}x); target >= "
                f"{d['target']:g}x: {_yes(d['meets_target'])}."]


def train_table(d: dict) -> list[str]:
    rows = [[r["config"], f"{r['num_envs']} envs, {r['epochs']} epochs, minibatch {r['minibatch_size']}",
             f"{r['robot_steps_per_iteration']:,}", f"{r['samples_per_s']:,.0f}", f"{100 * r['update_share']:.0f}%",
             f"{r['update_gflops']:.1f}", f"{100 * r['update_vs_matmul']:.0f}%"] for r in d["results"]]
    ok = all(r["update_vs_matmul"] >= d["target_update_vs_matmul"] for r in d["results"])
    return [f"Training (`benchmarks/train_throughput.py`; {d['cpu']}, {d['threads']} threads, torch {d['torch']}; "
            f"medians of 3 iterations after a warm-up; fp32 matmul in the same run: {d['matmul_fp32_gflops']:.1f} "
            "GFLOP/s):", "",
            *_table(["config", "settings", "robot-steps / iteration", "samples/s", "update share", "update GFLOP/s",
                     "update / matmul"], "llrrrrr", rows),
            "", f"Target: the PPO update at >= {100 * d['target_update_vs_matmul']:.0f}% of the matmul figure: "
                f"{_yes(ok)}."]


def ppo_table(d: dict) -> list[str]:
    rows = [[r["microbatch_size"] if r["microbatch_size"] != d["config_microbatch_size"]
             else f"{r['microbatch_size']} (config)", f"{r['epoch_s']:.3f}", f"{r['gflops']:.1f}"]
            for r in d["microbatch_sweep"]]
    top = ", ".join(f"`{o['op'].removeprefix('aten::')}` {100 * o['share']:.0f}%" for o in d["top_ops"][:4])
    return [f"Inside one epoch of the `{d['config']}` update (`benchmarks/ppo_profile.py`; {d['samples']:,} samples, "
            f"{d['threads']} threads): matrix products take {100 * d['matmul_share']:.0f}% of the time "
            f"(top operations: {top}); the micro-batch size moves it little:", "",
            *_table(["micro-batch", "epoch s", "GFLOP/s"], "rrr", rows)]


def scale_table(d: dict) -> list[str]:
    sim, env = d["simulator"]["rows"], d["environment"]["rows"]
    rows = [[s["N"], s["envs"], f"{s['robot_steps_per_s']:,}", f"{s['us_per_robot_step']:.2f}",
             f"{e['robot_steps_per_s']:,}", f"{e['us_per_robot_step']:.2f}"] for s, e in zip(sim, env)]
    return [f"Cost per robot as the team grows (`benchmarks/scale_throughput.py`; `scale-N` arenas, {d['cpu']}, "
            f"{d['threads']} threads; medians of {d['repeats']} interleaved runs; default configuration):", "",
            *_table(["N", "envs", "simulator robot-steps/s", "us / robot-step", "environment robot-steps/s",
                     "us / robot-step"], "rrrrrr", rows),
            "", f"Simulator (kinematics, contacts, lidar): N = 32 costs {d['simulator']['cost_ratio_32_vs_2']:.1f}x "
                f"per robot what N = 2 costs; target <= {d['target_simulator_ratio']:g}x: {_yes(d['meets_target'])}. "
                f"The environment adds the paper's observation, whose o_o holds (N - 1) q 2 G numbers per robot: "
                f"{d['environment']['cost_ratio_32_vs_2']:.1f}x."]


def threads_table(d: dict) -> list[str]:
    m = str(d["many"])
    rows = [[r["load"], f"{r['eval_protocol_s']['1']:.2f}", f"{r['eval_protocol_s'][m]:.2f}",
             f"{r['eval_slowdown_many_vs_1']:.2f}x", f"{r['train_samples_per_s']['1']:.0f}",
             f"{r['train_samples_per_s'][m]:.0f}", f"{r['train_speedup_many_vs_1']:.2f}x"] for r in d["rows"]]
    def verdict(r: dict) -> str:
        e, t = r["eval_slowdown_many_vs_1"], r["train_speedup_many_vs_1"]
        ev = f"evaluation {e:.2f}x slower" if e >= 1 else f"evaluation {1 / e:.2f}x faster"
        tr = f"training {1 / t:.2f}x slower" if t <= 1 else f"training {t:.2f}x faster"
        return f"{r['load']}: {m} threads make {ev} and {tr} than 1"

    return [f"Threads: 1 against {m} (all cores), idle and with one busy process per core beside it "
            f"(`benchmarks/threads.py`; {d['cpu']}, torch {d['torch']}; medians of {d['repeats']}, interleaved; "
            f"evaluation {d['sim_hours']:g} simulated h over {d['envs']} envs, training `fast` for "
            f"{d['iterations']} iterations):", "",
            *_table(["machine", "eval s, 1 thread", f"eval s, {m} threads", "eval slowdown",
                     "train samples/s, 1 thread", f"train samples/s, {m} threads", "train speed-up"],
                    "lrrrrrr", rows), "", "; ".join(verdict(r) for r in d["rows"]) +
            ". The default stays 1 thread (docs/threads.md: why, and when to pass `--threads`)."]


FAST_TARGETS = {"fast-any-n": 10_000, "fast-any-n-mix": 8_000}  # issue 35: training robot-steps/s


def fast_train_table(d: dict) -> list[str]:
    """Issue 35: old and new recipes' training throughput, interleaved in one run."""
    rows = [[f"`{r['config']}`", r["method"], f"{r['num_envs']} envs (N = {', '.join(map(str, r['robots_per_env']))})"
             f", {r['epochs']} epochs, minibatch {r['minibatch_size']}", f"{r['robot_steps_per_iteration']:,}",
             "-" if r["flops_per_sample"] is None else f"{r['flops_per_sample'] / 1e6:.2f}",
             f"{r['samples_per_s']:,.0f}", f"{100 * r['update_share']:.0f}%", f"{r['ratio_to_first']:.2f}x"]
            for r in d["results"]]
    first = d["results"][0]["config"]
    verdicts = [f"`{r['config']}` >= {FAST_TARGETS[r['config']]:,}: "
                f"{_yes(r['samples_per_s'] >= FAST_TARGETS[r['config']])} ({r['samples_per_s']:,.0f})"
                for r in d["results"] if r["config"] in FAST_TARGETS]
    return [f"Training the fast any-N network against the earlier recipes (`benchmarks/train_throughput.py "
            f"--interleave`; {d['cpu']}, {d['threads']} threads, torch {d['torch']}; one warm-up iteration each, then "
            f"{d['results'][0]['iterations_timed']} rounds of one iteration per config; medians; the ratio is the "
            f"median of per-round ratios to `{first}`; MFLOP per sample of the update, forward + backward):", "",
            *_table(["config", "network", "settings", "robot-steps / iteration", "MFLOP / sample",
                     "robot-steps/s", "update share", f"vs `{first}`"], "lllrrrrr", rows),
            "", "Targets (robot-steps/s): " + "; ".join(verdicts) + "."]


def fast_latency_line(d: dict) -> list[str]:
    m, t, ok = d["median_us"], d["targets_us"], d["meets_targets"]
    rows = [["PyTorch, eager (`FastPolicy.act`)", f"{m['fast_pytorch']:.1f}", f"<= {t['pytorch']}",
             _yes(ok["pytorch"])],
            ["PyTorch, compiled ahead of time (`export --format pt2`, AOTInductor)",
             f"{m['fast_pytorch_compiled']:.1f}", f"<= {t['pytorch']}", _yes(ok["pytorch_compiled"])],
            ["ONNX Runtime, `session.run` on numpy inputs", f"{m['fast_onnxruntime']:.1f}", f"<= {t['onnxruntime']}",
             _yes(ok["onnxruntime"])],
            ["ONNX Runtime, inputs and outputs bound once (`run_with_iobinding`)",
             f"{m['fast_onnxruntime_iobinding']:.1f}", f"<= {t['onnxruntime']}", _yes(ok["onnxruntime_iobinding"])]]
    nodes = d.get("graph_nodes")
    if nodes:
        rows[-2][0] += f" ({nodes['fast_onnxruntime']} graph nodes)"
        rows.append([f"ONNX Runtime, bound once, the graph traced from the PyTorch actor's layout "
                     f"({nodes['fast_onnxruntime_lean_layout']} graph nodes)",
                     f"{m['fast_onnxruntime_lean_layout_iobinding']:.1f}", "-", "-"])
    rows.append(["the paper network's actor-only `pretrained` decision (eager PyTorch)",
                 f"{m['pretrained_pytorch']:.1f}", "-", "-"])
    return [f"One decision of the fast any-N network (`benchmarks/fast_latency.py`; batch 1, one thread, raw "
            f"observation to argmax classes; {d['cpu']}, torch {d['torch']}; median of {d['rounds']} interleaved "
            f"rounds; compiling the package took {d['compile_s']:.0f} s):", "",
            *_table(["path", "us per decision", "target", "met"], "lrrl", rows)]


def fast_designs_table(d: dict) -> list[str]:
    """Issue 35: every design tried, quality after a fixed budget on the validation setting."""
    def q(r: dict) -> list[str]:
        b = r["at_budget"]
        if b is None:
            return ["-"] * 4
        return [f"{100 * b['success_rate']:.1f}%", f"{b['collision_pct']:.2f}%", f"{b['timeout_pct']:.2f}%",
                f"{b['tai']:.3f}"]

    def minutes(v: float | None) -> str:
        return "not reached" if v is None else f"{v:.2f}"

    rows = [[r["run"], r["design"], f"{r['mflop_per_sample']:.2f}", f"{r['train_robot_steps_per_s']:,}", *q(r),
             minutes(r["min_to_paper_level"]), minutes(r["min_to_targets"])] for r in d["designs"]]
    base = [r for r in d["designs"] if r["run"].startswith("n2-s")]
    fast_p = sum(r["min_to_paper_level"] is not None and r["min_to_paper_level"] <= 2 for r in base)
    fast_t = sum(r["min_to_targets"] is not None and r["min_to_targets"] <= 5 for r in base)
    seed0 = next((r for r in base if r["seed"] == 0), None)
    p0 = seed0 is not None and seed0["min_to_paper_level"] is not None and seed0["min_to_paper_level"] <= 2
    return [f"Designs tried for the fast any-N network (`benchmarks/fast_designs.py`; N = 2, `fast-any-n`'s PPO "
            f"unless named; quality: the quick evaluation at {d['designs'][0]['budget_robot_steps']:,} robot-steps "
            f"on {d['designs'][0]['validation']} (validation); minutes of training, quick evaluations excluded; "
            "robot-steps/s of the run itself, one thread, on a shared machine):", "",
            *_table(["run", "design", "MFLOP / sample", "robot-steps/s (run)", "success", "collisions", "time-outs",
                     "TAI", "min to paper's level", "min to all targets"], "llrrrrrrrr", rows),
            "", f"Targets: the paper's level in <= 2 min (seed 0): {_yes(p0)}; every target in <= 5 min on >= 4 of 5 "
                f"seeds: {_yes(fast_t >= 4 and len(base) >= 5)} ({fast_t} of {len(base)} seeds; the paper's level in "
                f"<= 2 min: {fast_p} of {len(base)})."]


def expert_table(d: dict) -> list[str]:
    """Issue 33: the expert's real-time factor and planning time per step."""
    rows = [[r["scenario"], r["envs"], r["robots"], f"{r['real_time_factor']:.0f}x",
             f"{r['cpu_real_time_factor']:.0f}x", f"{r['plan_ms_per_step']:.1f}", f"{r['plan_us_per_robot']:.0f}",
             _yes(r["real_time_factor"] >= d["target_real_time_factor"])] for r in d["rows"]]
    return [f"The privileged planner `expert` (`benchmarks/expert_speed.py`; {d['threads']} thread, torch "
            f"{d['torch']}; medians of {d['rows'][0].get('repeats', 3)} rounds of {d['rows'][0]['steps']} control "
            "periods; real time: simulated seconds of all worlds per second, the environment step included):", "",
            *_table(["scenario", "worlds", "robots", "real time (wall)", "real time (CPU)", "planning ms / step",
                     "planning us / robot", f">= {d['target_real_time_factor']:.0f}x"], "lrrrrrrl", rows)]


def shield_table(d: dict) -> list[str]:
    """Issue 34: the action shield's check per robot decision."""
    rows = [[r["scenario"], r["robots"], f"{r['us_per_robot']:.1f}", f"{r['cpu_us_per_robot']:.1f}",
             r["table_states"], f"{r['table_mib']:.2f}", f"{r['admissible_fraction']:.2f}"] for r in d["rows"]]
    load_avg = ", ".join(f"{x:.1f}" for x in d.get("load_average", []))
    return [f"The action shield's check (`benchmarks/shield_speed.py`; {d['threads']} thread, torch {d['torch']}; "
            f"the robots of several worlds batched; load average {load_avg}):", "",
            *_table(["scenario", "robots", "us / robot (wall)", "us / robot (CPU)", "table states", "table MiB",
                     "admissible share"], "lrrrrrr", rows),
            "", f"Target <= {d['target_us_per_robot']:.0f} us per robot: wall clock {_yes(d['met_wall'])}, "
                f"CPU time {_yes(d['met_cpu'])}."]


def decision_scale_table(d: dict) -> list[str]:
    """Issue 36: the distilled student's decision cost per robot against team size, each way of deciding."""
    variants = d.get("variants") or {"robot": d["rows"]}
    names = list(variants)
    cols = [(f"{v}: us / robot", f"{v}: vs the smallest N") for v in names]
    rows = [[r["n_robots"], r["robots_per_call"]] + [x for v in names for x in
                                                      (f"{variants[v][i]['us_per_robot']:.1f}",
                                                       f"{variants[v][i]['ratio_to_smallest']:.2f}x")]
            for i, r in enumerate(variants[names[0]])]
    net = d["network"]
    met = d.get("met_by_variant", {names[0]: d["met"]})
    share = f", the assignment share ({net['assign']}, view {net['assign_view']})" if "assign" in net else ""
    return [f"The distilled student's decision against team size (`benchmarks/decision_scale.py`; "
            f"{d.get('policy', 'an untrained student')}; {d['threads']} thread, torch {d['torch']}"
            + (f", load average {', '.join(map(str, d['load_average']))}" if "load_average" in d else "")
            + "; goal tokens "
            f"{net['width']}, trunk {net['hidden']}, the {net['k_goals']} nearest goals ({net['goal_rank']}) and "
            f"{net['k_robots']} nearest robots{share}; the same robots per call at every N; `robot`: each robot "
            "decides from its own observation, as on a robot; `world`: the evaluation's share computed once per "
            "world; `robot-local`: the share over the local view only, the same weights):", "",
            *_table(["N", "robots per call", *[c for pair in cols for c in pair]], "rr" + "rr" * len(names), rows),
            "", f"Target {d['target']}, each robot deciding alone: {_yes(d['met'])}"
            + "".join(f"; `{v}`: {_yes(m)}" for v, m in met.items() if v != names[0]) + "."]


def render() -> str:
    parts = [eval_table(load("eval_speed")), decision_table(load("decision_latency")),
             sim_table(load("sim_throughput")), scale_table(load("scale_throughput")), vmas_table(load("vmas_compare")),
             train_table(load("train_throughput")), ppo_table(load("ppo_profile")), threads_table(load("threads")),
             fast_train_table(load("train_fast")), fast_latency_line(load("fast_latency")),
             fast_designs_table(load("fast_designs")), expert_table(load("expert_speed")),
             shield_table(load("shield_speed")), decision_scale_table(load("decision_scale")), [NO_GPU]]
    return "\n\n".join("\n".join(p) for p in parts)


def _splice(text: str, block: str, path: Path) -> str:
    return splice(text, "benchmarks", block, TOOL, path)


def targets() -> list[Path]:
    return [HERE / "README.md"]  # the top README links there (its tables moved out of it, issue 37)


def main() -> None:
    generator_main(__doc__, lambda: {p: _splice(p.read_text(encoding="utf-8"), render(), p) for p in targets()}, render,
                   "benchmarks/tables.py", ROOT)


if __name__ == "__main__":
    main()
