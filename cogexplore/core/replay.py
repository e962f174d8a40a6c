"""Self-contained HTML decision replays: one file per episode, no network, no server.

The page shows the bird's-eye map (when the run rendered one), the trajectory up to the selected
decision, that decision's candidate points (kind, "new" label) and chosen point, and beside them
the justification, the scene description, the memory window and any interrupt or fallback. A slider
and step buttons move between decisions.
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path
from typing import Any

_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8">
<title>cogexplore replay — {title}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 0; display: flex; height: 100vh; }}
#map {{ flex: 1.3; background: #f4f4f4; }}
#side {{ flex: 1; padding: 12px 16px; overflow-y: auto; border-left: 1px solid #ccc; font-size: 14px; }}
h1 {{ font-size: 17px; margin: 4px 0 8px; }}
.k {{ color: #555; font-weight: 600; margin-top: 10px; }}
.box {{ background: #fafafa; border: 1px solid #ddd; padding: 6px 8px; white-space: pre-wrap; }}
.controls {{ display: flex; gap: 8px; align-items: center; margin: 8px 0; }}
.legend span {{ margin-right: 10px; }}
.fallback {{ color: #b00; }}
</style></head>
<body>
<svg id="map" xmlns="http://www.w3.org/2000/svg"></svg>
<div id="side">
  <h1>{title}</h1>
  <div>{summary}</div>
  <div class="controls">
    <button id="prev">&#9664; prev</button>
    <input id="step" type="range" min="0" max="0" value="0" style="flex:1">
    <button id="next">next &#9654;</button>
  </div>
  <div>decision <b id="shown-step">0</b> of <span id="total">0</span> · t = <span id="time">0</span> s</div>
  <div class="legend"><span style="color:#888">● graph</span><span style="color:#1f6fd1">● frontier</span>
    <span style="color:#d12f1f">● object</span><span>◯ new</span><span style="color:#0a0">◎ chosen</span>
    <span style="color:#e9a000">● robot</span></div>
  <div class="k">Chosen point</div><div class="box" id="chosen"></div>
  <div class="k">Justification</div><div class="box" id="justification"></div>
  <div class="k">Environment (selector's words)</div><div class="box" id="environment"></div>
  <div class="k">Scene description</div><div class="box" id="description"></div>
  <div class="k">Interrupt</div><div class="box" id="interrupt"></div>
  <div class="k">Memory window</div><div class="box" id="memory"></div>
  <div class="k">Fallback</div><div class="box fallback" id="fallback"></div>
</div>
<script>
const DATA = {data};
const svg = document.getElementById("map");
const NS = "http://www.w3.org/2000/svg";
const [x0, x1, y0, y1] = DATA.extent;
svg.setAttribute("viewBox", `${{x0}} ${{-y1}} ${{x1 - x0}} ${{y1 - y0}}`);
const world = document.createElementNS(NS, "g");
world.setAttribute("transform", "scale(1,-1)");
svg.appendChild(world);
if (DATA.image) {{
  const img = document.createElementNS(NS, "image");
  img.setAttribute("href", DATA.image);
  img.setAttribute("x", x0); img.setAttribute("y", -y1);
  img.setAttribute("width", x1 - x0); img.setAttribute("height", y1 - y0);
  img.setAttribute("preserveAspectRatio", "none");
  img.setAttribute("transform", "scale(1,-1)");
  world.appendChild(img);
}}
const layer = document.createElementNS(NS, "g");
world.appendChild(layer);
const span = Math.max(x1 - x0, y1 - y0);
const r = span / 150;
function el(name, attrs) {{
  const e = document.createElementNS(NS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  layer.appendChild(e); return e;
}}
const COLORS = {{graph: "#888", frontier: "#1f6fd1", object: "#d12f1f"}};
function text(id, value) {{ document.getElementById(id).textContent = value || "—"; }}
function show(i) {{
  const d = DATA.decisions[i];
  layer.innerHTML = "";
  const upto = d.trajectory_index == null ? DATA.trajectory.length : d.trajectory_index + 1;
  const next = i + 1 < DATA.decisions.length ? DATA.decisions[i + 1].trajectory_index + 1 : DATA.trajectory.length;
  const pts = (a, b) => DATA.trajectory.slice(a, b).map(p => p[0] + "," + p[1]).join(" ");
  el("polyline", {{points: pts(0, upto), fill: "none", stroke: "#333", "stroke-width": r * 0.6}});
  el("polyline", {{points: pts(Math.max(0, upto - 1), next), fill: "none", stroke: "#0a0",
                   "stroke-width": r * 0.6, "stroke-dasharray": r * 2}});
  for (const c of d.candidates) {{
    el("circle", {{cx: c.xyz[0], cy: c.xyz[1], r: r, fill: COLORS[c.kind] || "#888", opacity: 0.85}});
    if (c.new) el("circle", {{cx: c.xyz[0], cy: c.xyz[1], r: r * 1.8, fill: "none", stroke: "#000", "stroke-width": r * 0.3}});
  }}
  const c = d.chosen;
  el("circle", {{cx: c.xyz[0], cy: c.xyz[1], r: r * 2.4, fill: "none", stroke: "#0a0", "stroke-width": r * 0.7}});
  el("circle", {{cx: d.pose[0], cy: d.pose[1], r: r * 1.4, fill: "#ffb000", stroke: "#000", "stroke-width": r * 0.3}});
  document.getElementById("step").value = i;
  text("shown-step", String(i + 1));
  text("time", String(d.time_s));
  text("chosen", `point ${{c.number}} (${{c.kind}}${{c.new ? ", new" : ""}}${{c.label ? ", " + c.label : ""}}) at ` +
       `(${{c.xyz.map(v => v.toFixed(1)).join(", ")}}), ${{c.distance.toFixed(1)}} m away`);
  text("justification", d.justification);
  text("environment", d.environment);
  text("description", d.description);
  text("interrupt", d.interrupt);
  text("memory", (d.memory || []).map(m => `#${{m.step}} @${{m.time_s}}s: ${{m.summary}}`).join("\\n"));
  text("fallback", d.fallback_reason);
}}
const slider = document.getElementById("step");
slider.max = Math.max(0, DATA.decisions.length - 1);
text("total", String(DATA.decisions.length));
slider.addEventListener("input", () => show(Number(slider.value)));
document.getElementById("prev").addEventListener("click", () => show(Math.max(0, Number(slider.value) - 1)));
document.getElementById("next").addEventListener("click",
  () => show(Math.min(DATA.decisions.length - 1, Number(slider.value) + 1)));
if (DATA.decisions.length) show(0);
</script></body></html>
"""

_DECISION_KEYS = ("step", "time_s", "pose", "candidates", "chosen", "justification", "environment",
                  "description", "interrupt", "memory", "fallback_reason", "trajectory_index")


def _extent(trajectory: list[list[float]], decisions: list[dict[str, Any]], margin: float = 2.0) -> list[float]:
    xs = [p[0] for p in trajectory] + [c["xyz"][0] for d in decisions for c in d["candidates"]]
    ys = [p[1] for p in trajectory] + [c["xyz"][1] for d in decisions for c in d["candidates"]]
    if not xs:
        return [0.0, 10.0, 0.0, 10.0]
    return [min(xs) - margin, max(xs) + margin, min(ys) - margin, max(ys) + margin]


def render_replay(result: dict[str, Any], decisions: list[dict[str, Any]], map_png: Path | None = None,
                  map_extent: list[float] | None = None) -> str:
    """The replay page for one episode as an HTML string; ``map_png`` is a bare map spanning
    ``map_extent`` ([xmin, xmax, ymin, ymax]) edge to edge."""
    image = None
    extent = _extent(result.get("trajectory") or [], decisions)
    if map_png is not None and map_png.is_file() and map_extent:
        image = "data:image/png;base64," + base64.b64encode(map_png.read_bytes()).decode()
        extent = list(map_extent)
    data = {
        "extent": extent,
        "image": image,
        "trajectory": [p[:2] for p in result.get("trajectory") or []],
        "decisions": [{k: d.get(k) for k in _DECISION_KEYS} for d in decisions],
    }
    status = "success" if result.get("success") else f"failed: {result.get('failure_cause')}"
    title = f"{result.get('task')} · {result.get('selector')} · seed {result.get('seed')}"
    summary = (f"{status} · path {result.get('path_length_m', 0):.1f} m (direct {result.get('direct_path_m', 0):.1f} m)"
               f" · {result.get('sim_time_s', 0):.0f} s · {result.get('decisions')} decisions")
    # "</" must not appear inside the inline script.
    payload = json.dumps(data, separators=(",", ":")).replace("</", "<\\/")
    return _PAGE.format(title=html.escape(title), summary=html.escape(summary), data=payload)


def load_decisions(run_dir: Path) -> list[dict[str, Any]]:
    path = Path(run_dir) / "decisions.jsonl"
    out = []
    if path.is_file():
        for line in path.read_text().splitlines():
            line = line.strip()
            if line:
                try:
                    out.append(json.loads(line))
                except ValueError:
                    break  # a run killed mid-write leaves a partial last line
    return out


def write_replay(result: dict[str, Any], out_path: Path) -> Path | None:
    run_dir = Path(result.get("run_dir") or ".")
    decisions = load_decisions(run_dir)
    if not decisions:
        return None
    meta_file = run_dir / "map.json"
    meta = json.loads(meta_file.read_text()) if meta_file.is_file() else {}
    image = run_dir / meta.get("image", "map.png")
    out_path.parent.mkdir(parents=True, exist_ok=True)
    out_path.write_text(render_replay(result, decisions, image, meta.get("extent")))
    return out_path


def write_replays(records: list[dict[str, Any]], out_dir: Path) -> list[Path]:
    written = []
    for rec in records:
        name = f"{rec.get('task')}_{rec.get('selector')}_seed{rec.get('seed')}_{rec.get('key', '')}.html"
        path = write_replay(rec, Path(out_dir) / name)
        if path is not None:
            written.append(path)
    return written
