"""The interactive viewer: ``python -m contarm view OUT_DIR [--fps F]``.

Writes ``OUT_DIR/<scene>.html``, one self-contained file (plotly.js and the data inside it,
no server, no network): the arm in 3D (drag to orbit, scroll to zoom; equal axis scales),
a time slider and play/pause, and the run's time series beside it (the scene's panels) with
a cursor at the slider's time. Opening ``<file>.html#t=1.5`` starts at t = 1.5 s (the
slider is set through its own input handler). The page records every script error (and
console.error) into ``<pre id="errors">`` and sets ``data-status="ready"`` on ``<body>``
when drawn, for the headless-browser test (tests/test_viz_viewer.py).
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any, Sequence

import numpy as np
from numpy.typing import NDArray

from .animate import SECTION_COLORS, frame_times
from .rundata import Run, RunDataError, load_run

FloatArray = NDArray[np.float64]
MAX_FRAMES = 400
MAX_SERIES_POINTS = 1500


def plotly_js() -> str:
    """plotly.js (minified), from the plotly package (a dependency of contarm[viz])."""
    try:
        from plotly.offline import get_plotlyjs
    except ImportError as exc:
        raise RunDataError("the viewer needs the plotly package (pip install plotly; "
                           "scripts/setup.sh installs it)") from exc
    return str(get_plotlyjs())


def _lines(blocks: list[FloatArray]) -> list[list[float | None]]:
    """Polylines (each (P, 3)) as x, y, z lists with None between them (plotly's breaks)."""
    out: list[list[float | None]] = [[], [], []]
    for b in blocks:
        for c in range(3):
            out[c].extend(round(float(v), 6) for v in b[:, c])
            out[c].append(None)
    return out


def viewer_data(run: Run, fps: float = 25.0, n_points: int = 15) -> dict[str, Any]:
    """Everything the page draws, as JSON-ready lists."""
    times = frame_times(float(run.time[0]), float(run.time[-1]), 1.0, fps)
    if len(times) > MAX_FRAMES:
        times = np.linspace(float(run.time[0]), float(run.time[-1]), MAX_FRAMES)
    idx = run.indices_at(times)
    shape = run.shape_at(idx, n_points)
    ref = run.reference_shape_at(idx, n_points)
    n = shape.n_sections
    frames = []
    for k in range(len(idx)):
        f: dict[str, Any] = {
            "sections": [_lines([shape.backbone[k, j]]) for j in range(n)],
            "actuators": _lines([shape.actuators[k, j, i] for j in range(n) for i in range(3)]),
            "plates": _lines([shape.plate_rims[k, m] for m in range(n + 1)]),
        }
        if ref is not None:
            f["reference"] = _lines([ref.backbone[k, j] for j in range(n)])
        frames.append(f)
    tip = shape.tip
    lo, hi = shape.bounds()
    if ref is not None:
        rlo, rhi = ref.bounds()
        lo, hi = np.minimum(lo, rlo), np.maximum(hi, rhi)
    target = run.tip_target()
    c, h = (lo + hi) / 2, max(float((hi - lo).max()) / 2, 1e-3) * 1.1
    step = max(1, len(run.time) // MAX_SERIES_POINTS)
    series = []
    for panel in run.plots or _default_panels(run):
        labels = dict(zip(panel["variables"], panel.get("labels") or []))
        refs = panel.get("references", [])
        vs = [v for v in panel["variables"] + refs if v in run.columns]
        if vs:
            series.append({"title": panel.get("title", ""), "ylabel": panel.get("ylabel", ""),
                           "lines": [{"name": labels.get(v, v) + (" (reference)" if v in refs
                                                                  else ""),
                                      "y": [round(float(y), 7) for y in run.columns[v][::step]],
                                      "dash": v in refs} for v in vs]})
    return {"scene": run.scene, "title": run.title or run.scene, "n": n,
            "colors": list(SECTION_COLORS[:n]) if n <= 8 else list(SECTION_COLORS) * n,
            "t": [round(float(t), 6) for t in run.time[idx]],
            "dt": 1.0 / fps, "frames": frames,
            "tip": {"x": tip[:, 0].round(6).tolist(), "y": tip[:, 1].round(6).tolist(),
                    "z": tip[:, 2].round(6).tolist()},
            "target": None if target is None else target[idx].round(6).tolist(),
            "range": [[float(c[i] - h), float(c[i] + h)] for i in range(3)],
            "series_t": [round(float(t), 6) for t in run.time[::step]], "series": series}


def _default_panels(run: Run) -> list[dict[str, Any]]:
    """Panels for a run without the scene's: tip position, bending angles, lengths."""
    n = run.n_sections
    phis = ["arm.phi"] if n == 1 else [f"arm.phi[{j}]" for j in range(1, n + 1)]
    return [{"title": "tip position", "ylabel": "m", "variables": run.p_tip_names},
            {"title": "bending angle", "ylabel": "rad", "variables": phis},
            {"title": "actuator extension", "ylabel": "m", "variables": run.l_names}]


PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<script>
window.__viewerErrors = [];
(function () {{
  function note(msg) {{
    window.__viewerErrors.push(String(msg));
    var pre = document.getElementById("errors");
    if (pre) pre.textContent = window.__viewerErrors.join("\\n");
  }}
  window.addEventListener("error", function (e) {{ note("error: " + e.message); }});
  window.addEventListener("unhandledrejection", function (e) {{ note("rejection: " + e.reason); }});
  var ce = console.error;
  console.error = function () {{ note("console.error: " + Array.prototype.join.call(arguments, " "));
                                 ce.apply(console, arguments); }};
}})();
</script>
<script>{plotly}</script>
<style>
 body {{ font-family: sans-serif; margin: 8px; }}
 #bar {{ display: flex; align-items: center; gap: 12px; height: 36px; }}
 #slider {{ width: 520px; }}
 #main {{ display: flex; }}
 #arm {{ width: 620px; height: 600px; }}
 #series {{ width: 600px; height: 600px; }}
 #errors {{ color: #b00; }}
</style></head>
<body data-status="loading">
<h3 style="margin:4px 0">{title}</h3>
<div id="bar"><button id="play">play</button>
<input id="slider" type="range" min="0" max="0" step="1" value="0">
<span id="stamp">t = 0 s</span></div>
<div id="main"><div id="arm"></div><div id="series"></div></div>
<pre id="errors"></pre>
<script id="data" type="application/json">{data}</script>
<script>
(function () {{
  var D = JSON.parse(document.getElementById("data").textContent);
  var n = D.n, arm = document.getElementById("arm"), series = document.getElementById("series");
  var slider = document.getElementById("slider"), stamp = document.getElementById("stamp");
  var play = document.getElementById("play");
  function line(name, xyz, color, width, dash) {{
    return {{type: "scatter3d", mode: "lines", name: name, x: xyz[0], y: xyz[1], z: xyz[2],
             line: {{color: color, width: width, dash: dash || "solid"}}, hoverinfo: "none"}};
  }}
  function traces(k) {{
    var f = D.frames[k], out = [];
    for (var j = 0; j < n; j++) out.push(line("section " + (j + 1), f.sections[j], D.colors[j], 9));
    out.push(line("actuators", f.actuators, "#555", 2));
    out.push(line("plates", f.plates, "#000", 4));
    out.push({{type: "scatter3d", mode: "lines", name: "tip trail", hoverinfo: "none",
              x: D.tip.x.slice(0, k + 1), y: D.tip.y.slice(0, k + 1), z: D.tip.z.slice(0, k + 1),
              line: {{color: "#888", width: 3}}}});
    if (f.reference) out.push(line("reference", f.reference, "#999", 4, "dash"));
    if (D.target) out.push({{type: "scatter3d", mode: "markers", name: "tip target",
      x: [D.target[k][0]], y: [D.target[k][1]], z: [D.target[k][2]],
      marker: {{size: 5, color: "#000", symbol: "x"}}}});
    return out;
  }}
  var ax = function (name, r) {{ return {{title: {{text: name + " [m]"}}, range: r, autorange: false}}; }};
  var layout3d = {{margin: {{l: 0, r: 0, t: 0, b: 0}}, uirevision: "keep", showlegend: true,
    legend: {{x: 0, y: 1}},
    scene: {{aspectmode: "cube", xaxis: ax("x", D.range[0]), yaxis: ax("y", D.range[1]),
             zaxis: ax("z", D.range[2]),
             camera: {{eye: {{x: 0.6, y: -1.9, z: 0.5}}}}}}}};
  Plotly.newPlot(arm, traces(0), layout3d, {{displaylogo: false, responsive: false}});
  var m = D.series.length, st = [], lay = {{margin: {{l: 60, r: 10, t: 30, b: 40}},
    showlegend: true, legend: {{font: {{size: 9}}}}, shapes: []}};
  D.series.forEach(function (p, i) {{
    var a = i === 0 ? "" : String(i + 1), top = 1 - i / m, bot = 1 - (i + 1) / m + 0.06;
    lay["yaxis" + a] = {{domain: [bot, top - 0.02], title: {{text: p.ylabel, font: {{size: 10}}}}}};
    lay["xaxis" + a] = {{anchor: "y" + a, matches: i === 0 ? undefined : "x",
                        showticklabels: i === m - 1}};
    p.lines.forEach(function (l) {{
      st.push({{type: "scatter", mode: "lines", name: l.name, x: D.series_t, y: l.y,
               xaxis: "x" + a, yaxis: "y" + a, line: {{dash: l.dash ? "dash" : "solid", width: 1.5}}}});
    }});
    lay.shapes.push({{type: "line", xref: "x" + a, yref: "y" + a + " domain", x0: 0, x1: 0,
                     y0: 0, y1: 1, line: {{color: "red", width: 1.5}}}});
  }});
  lay["xaxis" + (m > 1 ? String(m) : "")].title = {{text: "time [s]"}};
  Plotly.newPlot(series, st, lay, {{displaylogo: false}});
  slider.max = String(D.t.length - 1);
  function show(k) {{
    Plotly.react(arm, traces(k), layout3d);
    var u = {{}};
    for (var i = 0; i < m; i++) {{ u["shapes[" + i + "].x0"] = D.t[k]; u["shapes[" + i + "].x1"] = D.t[k]; }}
    if (m) Plotly.relayout(series, u);
    stamp.textContent = "t = " + D.t[k].toFixed(3) + " s";
    document.body.dataset.frame = String(k);
  }}
  slider.addEventListener("input", function () {{ show(parseInt(slider.value, 10)); }});
  var timer = null;
  play.addEventListener("click", function () {{
    if (timer) {{ clearInterval(timer); timer = null; play.textContent = "play"; return; }}
    if (+slider.value >= D.t.length - 1) slider.value = "0";
    play.textContent = "pause";
    timer = setInterval(function () {{
      var k = parseInt(slider.value, 10) + 1;
      if (k >= D.t.length) {{ clearInterval(timer); timer = null; play.textContent = "play"; return; }}
      slider.value = String(k); slider.dispatchEvent(new Event("input"));
    }}, 1000 * D.dt);
  }});
  var h = /[#&]t=([0-9.eE+-]+)/.exec(location.hash);
  if (h) {{
    var t = parseFloat(h[1]), best = 0;
    for (var k = 0; k < D.t.length; k++) if (Math.abs(D.t[k] - t) < Math.abs(D.t[best] - t)) best = k;
    slider.value = String(best);
  }}
  slider.dispatchEvent(new Event("input"));
  var r = arm.getBoundingClientRect();
  document.body.dataset.armRect = [r.left, r.top, r.width, r.height].map(Math.round).join(",");
  document.body.dataset.status = "ready";
}})();
</script>
</body></html>
"""


def write_viewer(run: Run, path: Path, fps: float = 25.0) -> Path:
    data = json.dumps(viewer_data(run, fps), separators=(",", ":")).replace("</", "<\\/")
    js = plotly_js().replace("</script", "<\\/script")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(PAGE.format(title=run.title or run.scene, plotly=js, data=data))
    return path


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m contarm view", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", type=Path, help="a run's directory (out/<scene>/)")
    ap.add_argument("--fps", type=float, default=25.0,
                    help=f"frames per simulated second (25; at most {MAX_FRAMES} frames)")
    ap.add_argument("--out", type=Path, default=None, help="the HTML file "
                    "(default: OUT_DIR/<scene>.html)")
    args = ap.parse_args(argv)
    try:
        run = load_run(args.run)
        path = write_viewer(run, args.out or args.run / f"{run.scene}.html", args.fps)
    except (RunDataError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(f"written: {path} (open it in a browser; no server needed)")
    return 0
