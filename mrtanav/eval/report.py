"""A self-contained HTML report: results with CIs, descriptions, figures and an animated replay.

Everything is inline (figures as base64 PNG, replay data as JSON, a few lines of JavaScript on
a canvas), so the page opens offline. The script marks ``<body data-replay="ready">`` once the
replay started, which the end-to-end test checks.
"""

from __future__ import annotations

import base64
import html
import json
import re
from pathlib import Path

import numpy as np
from matplotlib.colors import to_hex

from mrtanav.env.episode import COLLISION, OUTCOME_NAMES, SUCCESS, TIMEOUT
from mrtanav.eval.fig_common import robot_color
from mrtanav.eval.log import EpisodeLog
from mrtanav.eval.metrics import METRICS
from mrtanav.eval.plots import ROBOT_COLORS
from mrtanav.utils.files import write_text

_SCRIPT = """
const data = JSON.parse(document.getElementById('replay-data').textContent);
const cv = document.getElementById('replay'), ctx = cv.getContext('2d');
const W = data.world, A = W.arena, th = A.wall_thickness || 0;
const x0 = A.xmin - th - 0.1, y0 = A.ymin - th - 0.1;
const S = Math.min(cv.width / (A.xmax - A.xmin + 2 * th + 0.2), cv.height / (A.ymax - A.ymin + 2 * th + 0.2));
const X = x => (x - x0) * S, Y = y => cv.height - (y - y0) * S;
let ep = 0, k = 0, playing = true;
const sel = document.getElementById('replay-episode'), btn = document.getElementById('replay-play');
const slider = document.getElementById('replay-time');
data.episodes.forEach((e, i) => { const o = document.createElement('option'); o.value = String(i);
  o.textContent = 'episode ' + e.id + ' (' + e.outcome + ', ' + (e.len * data.dt).toFixed(1) + ' s)';
  sel.appendChild(o); });
function choose(i, step) {
  ep = i; k = Math.min(step || 0, data.episodes[i].len); sel.value = String(i);
  slider.max = String(data.episodes[i].len); draw(); }
function pause(p) { playing = !p; btn.textContent = playing ? 'pause' : 'play'; }
sel.onchange = () => choose(+sel.value, 0);
btn.onclick = () => pause(playing);
document.getElementById('replay-step').onclick = () => {
  pause(true); k = Math.min(k + 1, data.episodes[ep].len); draw(); };
document.getElementById('replay-back').onclick = () => { pause(true); k = Math.max(k - 1, 0); draw(); };
slider.oninput = () => { pause(true); k = +slider.value; draw(); };
function disc(c, fill) { ctx.beginPath(); ctx.arc(X(c[0]), Y(c[1]), c[2] * S, 0, 7);
  ctx.fillStyle = fill; ctx.fill(); ctx.strokeStyle = '#666'; ctx.lineWidth = 1; ctx.stroke(); }
function draw() {
  const e = data.episodes[ep];
  ctx.clearRect(0, 0, cv.width, cv.height);
  ctx.strokeStyle = '#555'; ctx.lineWidth = 3;
  ctx.strokeRect(X(A.xmin - th), Y(A.ymax + th), (A.xmax - A.xmin + 2 * th) * S, (A.ymax - A.ymin + 2 * th) * S);
  W.boxes.concat(e.boxes || []).forEach(b => { ctx.fillStyle = '#bbb';
    ctx.fillRect(X(b[0] - b[2]), Y(b[1] + b[3]), 2 * b[2] * S, 2 * b[3] * S); });
  W.circles.concat(e.obstacles || []).forEach(c => disc(c, '#bbb'));
  W.movers.forEach(m => disc((m.mode === 'bounce' ? m.position : m.waypoints[0]).concat([m.radius]), 'rgba(0,0,0,0)'));
  e.goals.forEach((g, i) => { ctx.beginPath(); ctx.arc(X(g[0]), Y(g[1]), W.goal_radius * S, 0, 7);
    ctx.strokeStyle = '#000'; ctx.lineWidth = 1; ctx.stroke();
    ctx.fillStyle = '#000'; ctx.fillText(String(i), X(g[0]) - 3, Y(g[1]) + 4); });
  e.paths.forEach((p, i) => {
    ctx.strokeStyle = data.colors[i % data.colors.length]; ctx.lineWidth = 2; ctx.beginPath();
    for (let t = 0; t <= Math.min(k, p.length - 1); t++) {
      const q = p[t]; t ? ctx.lineTo(X(q[0]), Y(q[1])) : ctx.moveTo(X(q[0]), Y(q[1])); }
    ctx.stroke();
    const q = p[Math.min(k, p.length - 1)];
    ctx.beginPath(); ctx.arc(X(q[0]), Y(q[1]), (W.body_radius || 0.15) * S, 0, 7);
    ctx.fillStyle = data.colors[i % data.colors.length]; ctx.fill();
    ctx.beginPath(); ctx.moveTo(X(q[0]), Y(q[1]));
    ctx.lineTo(X(q[0] + 0.2 * Math.cos(q[2])), Y(q[1] + 0.2 * Math.sin(q[2])));
    ctx.strokeStyle = '#fff'; ctx.stroke();
  });
  document.getElementById('replay-caption').textContent =
    'episode ' + e.id + ' (' + e.outcome + '), t = ' + (Math.min(k, e.len) * data.dt).toFixed(1) + ' s';
  slider.value = String(Math.min(k, e.len));
}
function tick() {
  if (!playing) return;
  k += 1;
  if (k > data.episodes[ep].len + 10) { choose((ep + 1) % data.episodes.length, 0); return; }
  draw();
}
// a link can open an episode at a step, paused: report.html#episode=2&step=15
const h = new URLSearchParams(location.hash.slice(1));
if (data.episodes.length) {
  const i = Math.min(Math.max(parseInt(h.get('episode') || '0', 10) || 0, 0), data.episodes.length - 1);
  choose(i, Math.max(parseInt(h.get('step') || '0', 10) || 0, 0));
  if (h.has('step')) pause(true);
  setInterval(tick, 60);
}
document.body.dataset.replay = 'ready';
"""


def _fmt(value: float, scale: float) -> str:
    return "n/a" if value is None or not np.isfinite(value) else f"{value * scale:.3g}"


def results_table(results: dict) -> str:
    rows = []
    for name, metric in METRICS.items():
        if name not in results:
            continue
        lo, hi = results.get(f"{name}_ci95", [float("nan")] * 2)
        unit = f" [{metric.unit}]" if metric.unit else ""
        rows.append(f"<tr><td title='{html.escape(metric.doc)}'>{html.escape(metric.label)}{unit}</td>"
                    f"<td>{_fmt(results[name], metric.scale)}</td>"
                    f"<td>[{_fmt(lo, metric.scale)}, {_fmt(hi, metric.scale)}]</td></tr>")
    return ("<table><tr><th>metric</th><th>value</th><th>95% CI</th></tr>" + "".join(rows) + "</table>")


def _replay_episodes(log: EpisodeLog, n: int) -> list[dict]:
    picks: list[int] = []
    for code in (SUCCESS, COLLISION, TIMEOUT):
        picks += [int(e) for e in np.flatnonzero(log.outcome == code)[: max(1, n // 3)]]
    out = []
    for e in sorted(set(picks))[:n]:
        path = log.paths[e]
        obstacles = [] if log.obstacles is None else [c for c in np.round(log.obstacles[e], 3).tolist() if c[2] > 0]
        boxes = [] if log.obstacle_boxes is None else [b for b in np.round(log.obstacle_boxes[e], 3).tolist()
                                                       if b[2] > 0]
        out.append({"id": e, "outcome": OUTCOME_NAMES[int(log.outcome[e])], "len": int(log.length[e]),
                    "goals": np.round(log.goals[e], 3).tolist(), "obstacles": obstacles, "boxes": boxes,
                    "paths": [np.round(path[:, i], 3).tolist() for i in range(log.n_robots)]})
    return out


def _paper_table(results: dict) -> str:
    """Table 3's rows: ours next to the paper's published ones (paper-test only)."""
    from mrtanav.eval.paper_table import PAPER_TABLE3, table_columns

    cols = table_columns()
    head = "".join(f"<th>{html.escape(label)}</th>" for _, label, _ in cols)
    rows = []
    for name, r in [(str(results.get("method")) + " (this run)", results), *PAPER_TABLE3.items()]:
        cells = "".join(f"<td>{_fmt(r.get(k), scale) if k != 'episodes' else int(r.get(k, 0))}</td>"
                        for k, _, scale in cols)
        rows.append(f"<tr><th>{html.escape(name)}</th>{cells}</tr>")
    return f"<table><tr><th>method</th>{head}</tr>{''.join(rows)}</table>"


def _provenance(results: dict) -> str:
    p = results.get("provenance") or {}
    commit = p.get("git_commit") or "unknown (not a git checkout)"
    return (f"mrtanav {html.escape(str(p.get('mrtanav', '?')))}, commit <code>{html.escape(commit)}</code>, "
            f"torch {html.escape(str(p.get('torch', '?')))}, Python {html.escape(str(p.get('python', '?')))}, "
            f"{html.escape(str(p.get('machine', '?')))}, {html.escape(str(p.get('threads', '?')))} threads")


def _figures_html(figures: dict[str, Path], empty: dict[str, str] | None) -> str:
    """The table of figures left out (if any), then every figure inline as a base64 PNG."""
    imgs = []
    for title, fig in figures.items():
        b64 = base64.b64encode(Path(fig).read_bytes()).decode()
        imgs.append(f"<figure><img alt='{html.escape(title)}' src='data:image/png;base64,{b64}'>"
                    f"<figcaption>{html.escape(title)}</figcaption></figure>")
    none = "".join(f"<tr><td>{html.escape(t)}</td><td>none: {html.escape(why)}</td></tr>"
                   for t, why in (empty or {}).items())
    none_table = f"<table><tr><th>figure</th><th>not drawn</th></tr>{none}</table>" if none else ""
    return f"{none_table}\n{''.join(imgs)}"


def _replay_data(log: EpisodeLog, replay_episodes: int) -> str:
    """The replay's JSON: step, robot colours, the world and the first ``replay_episodes`` episodes."""
    colors = [to_hex(robot_color(i)) for i in range(max(len(ROBOT_COLORS), log.n_robots))]  # as in the figures
    world = {"boxes": [], "circles": [], "movers": [], "goal_radius": 0.2, **log.world}
    return json.dumps({"dt": log.dt, "colors": colors, "world": world,
                       "episodes": _replay_episodes(log, replay_episodes)})


def _sections(results: dict, folder: Path) -> tuple[str, str, str]:
    """The paper's Table 3 (on paper-test), the resolved scenario, and links to the run's files in ``folder``."""
    import yaml

    paper = ""
    if results.get("scenario") == "paper-test":
        paper = ("<h2>Table 3: this run next to the paper's</h2><p>The paper's rows are its published Table 3 "
                 "(2 simulated h); n/a where it reports no such figure.</p>" + _paper_table(results))
    config = results.get("scenario_config")
    config_html = ("<details><summary>resolved scenario (every value this run used)</summary><pre>"
                   + html.escape(yaml.safe_dump(config, sort_keys=False)) + "</pre></details>") if config else ""
    files = " · ".join(f"<a href='{f}'>{f}</a>" for f in ("results.json", "episodes.csv", "world.json",
                                                          "trajectories.npz") if (folder / f).exists())
    return paper, config_html, files


def _page(results: dict, desc: str, config_html: str, files: str, paper: str, figures_html: str, data: str) -> str:
    """The whole HTML page from its parts."""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>mrtanav evaluation: {html.escape(str(results.get('method')))}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 1100px; color: #222; }}
table {{ border-collapse: collapse; margin: 1em 0; }}
td, th {{ border: 1px solid #ccc; padding: 4px 10px; text-align: left; }}
figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; }} figcaption {{ color: #555; font-size: 90%; }}
canvas {{ border: 1px solid #ccc; background: #fafafa; }} .small {{ color: #555; font-size: 90%; }}
</style></head>
<body data-replay="pending">
<h1>Evaluation: {html.escape(str(results.get('method')))} on {html.escape(str(results.get('scenario')))}</h1>
<p>{int(results.get('episodes', 0))} episodes, {float(results.get('sim_seconds', 0)) / 3600:.2f} simulated hours,
{int(results.get('num_envs', 0))} parallel environments, seed {results.get('seed')}.
{'<b>Interrupted: partial results.</b>' if results.get('interrupted') else ''}</p>
<p class="small">{_provenance(results)}</p>
<p class="small">Files: {files}</p>
<h2>Setting</h2><table>{desc}</table>
{config_html}
<h2>Results (Table 3 metrics, 95% bootstrap CIs over goal sequences)</h2>
{results_table(results)}
{paper}
<h2>Replay</h2>
<div><select id="replay-episode" aria-label="episode"></select>
<button id="replay-back" type="button">&#9664; step</button>
<button id="replay-play" type="button">pause</button>
<button id="replay-step" type="button">step &#9654;</button>
<input id="replay-time" type="range" min="0" max="0" value="0" aria-label="time step"></div>
<canvas id="replay" width="420" height="420"></canvas><div id="replay-caption"></div>
<h2>Figures</h2>
{figures_html}
<script type="application/json" id="replay-data">{data}</script>
<script>{_SCRIPT}</script>
</body></html>
"""


def write_report(path: str | Path, results: dict, log: EpisodeLog, figures: dict[str, Path],
                 description: dict[str, str], replay_episodes: int = 6, empty: dict[str, str] | None = None) -> Path:
    """Write ``report.html`` (atomically) and return its path. ``empty`` names the figures left out
    because they would show nothing (figure -> why), listed as "none" instead of a blank chart."""
    path = Path(path)
    figures_html = _figures_html(figures, empty)
    desc = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in description.items())
    data = _replay_data(log, replay_episodes)
    paper, config_html, files = _sections(results, path.parent)
    write_text(path, _page(results, desc, config_html, files, paper, figures_html, data))
    return path


def _inline(text: str) -> str:
    """One line of our generated markdown as HTML: escaped, with `code` and **bold**."""
    out = html.escape(text, quote=False)
    out = re.sub(r"`([^`]*)`", r"<code>\1</code>", out)
    return re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", out)


def markdown_html(md: str) -> str:
    """The markdown that comparisons write (``table.md``, ``family.md``: ``#`` headings, pipe
    tables, ``*`` lists, paragraphs) as HTML."""
    out: list[str] = []
    rows: list[list[str]] = []
    items: list[str] = []

    def flush() -> None:
        if rows:
            head, *body = rows
            out.append("<div class='wide'><table><tr>" + "".join(f"<th>{_inline(c)}</th>" for c in head) + "</tr>"
                       + "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in body)
                       + "</table></div>")  # a wide table scrolls, the page does not
            rows.clear()
        if items:
            out.append("<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in items) + "</ul>")
            items.clear()

    for line in md.splitlines():
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if not all(c and set(c) <= set("-:") for c in cells):  # not the header rule
                rows.append(cells)
            continue
        if line.startswith("* "):
            items.append(line[2:])
            continue
        flush()
        if line.startswith("#"):
            level = min(6, len(line) - len(line.lstrip("#")) + 1)  # one below the page's title
            out.append(f"<h{level}>{_inline(line.lstrip('#').strip())}</h{level}>")
        elif line.strip():
            out.append(f"<p>{_inline(line)}</p>")
    flush()
    return "\n".join(out)


def write_comparison_report(path: str | Path, title: str, markdown: str, figures: dict[str, Path],
                            links: dict[str, str] | None = None) -> Path:
    """Write a comparison's ``report.html`` (atomically) and return its path: ``title``, links to
    its files (``links``: label -> relative address, those that exist), its table (``markdown``,
    the text of ``table.md`` or ``family.md``) and every figure inline."""
    path = Path(path)
    files = " · ".join(f"<a href='{html.escape(href)}'>{html.escape(label)}</a>"
                       for label, href in (links or {}).items() if (path.parent / href).exists())
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>mrtanav comparison: {html.escape(title)}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 1400px; color: #222; }}
table {{ border-collapse: collapse; margin: 1em 0; font-size: 90%; }}
td, th {{ border: 1px solid #ccc; padding: 3px 8px; text-align: left; }}
figure {{ margin: 1.5em 0; }} img {{ max-width: 100%; }} figcaption {{ color: #555; font-size: 90%; }}
.small {{ color: #555; font-size: 90%; }} .wide {{ overflow-x: auto; }}
</style></head>
<body>
<h1>Comparison: {html.escape(title)}</h1>
<p class="small">Files: {files}</p>
{markdown_html(markdown)}
<h2>Figures</h2>
{_figures_html(figures, None)}
</body></html>
"""
    write_text(path, page)
    return path
