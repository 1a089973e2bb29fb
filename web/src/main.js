// The apfc report page: reads the run data that `apfc report` embedded in the page and builds the
// summary, the animated arm and the plots. Everything it needs is inside the page (no network).
import { Plots } from "./plots.js";
import { Player } from "./player.js";
import { Arm2D } from "./arm2d.js";
import { Arm3D } from "./arm3d.js";
import { COLORS } from "./colors.js";
import { summaryTable } from "./summary.js";

const el = (tag, attrs = {}, text) => {
  const e = document.createElement(tag);
  Object.assign(e, attrs);
  if (text != null) e.textContent = text;
  return e;
};

// A run's animation as per-frame accessors and point lists.
function unpack(a) {
  const pt = (arr, i) => [arr[3 * i], arr[3 * i + 1], arr[3 * i + 2]];
  const frames = a.t.length;
  const path_d = [], trail = [];
  for (let k = 0; k < frames; ++k) { path_d.push(pt(a.tool_d, k)); trail.push(pt(a.tool, k)); }
  return {
    ...a, path_d, trail,
    frame(k) {
      const joints = [];
      for (let j = 0; j < a.nj; ++j) joints.push(pt(a.pts, k * a.nj + j));
      return {
        joints, tool: pt(a.tool, k), lam: a.lam[k], lamHat: a.lam_hat ? a.lam_hat[k] : null,
        F: pt(a.F, k), Fhat: a.F_hat ? pt(a.F_hat, k) : null,
      };
    },
  };
}

function legend(hasEstimate) {
  const items = [["link", "arm"], ["desired", "desired tool path"], ["trail", "tool path"],
    ["force", "contact force on the tool (from λ)"]];
  if (hasEstimate) items.push(["estimate", "its estimate (from λ̂)"]);
  return `<div class="legend">${items.map(([c, t]) => `<span><i style="background:${COLORS[c]}"></i>${t}</span>`).join("")}</div>`;
}

function start() {
  const data = JSON.parse(document.getElementById("apfc-data").textContent);
  const runs = data.runs;
  document.title = data.title;
  const body = document.body;
  const header = el("header");
  header.append(el("h1", {}, data.title), el("p", {}, data.subtitle));
  body.append(header);
  const main = el("main");
  body.append(main);

  const top = el("div", { className: "top" });
  const armSec = el("section", { id: "arm-section" });
  const infoSec = el("section");
  top.append(armSec, infoSec);
  main.append(top, el("div", { style: "height:14px" }));

  const animated = runs.map((r) => (r.anim ? unpack(r.anim) : null));
  let current = animated.findIndex((a) => a);
  const state = { plots: null, view: null, player: null };
  const api = { runs: runs.map((r) => r.name), errors: [] };
  window.apfcReport = api;

  // the arm
  if (current >= 0 && data.scene) {
    armSec.innerHTML = `<h2>The arm ${data.scene.dim === 3 ? "(3D: drag to orbit, wheel to zoom)" : "(planar)"}</h2>`;
    if (runs.length > 1) {
      const sel = el("select", { id: "run-select" });
      runs.forEach((r, i) => { if (animated[i]) sel.append(el("option", { value: i }, r.name)); });
      sel.value = current;
      const lab = el("label", {}, "controller shown: ");
      lab.append(sel);
      armSec.append(lab);
      sel.addEventListener("change", () => {
        current = +sel.value;
        state.player.setTimes(animated[current].t);
      });
    }
    const box = el("div", { id: "arm" });
    armSec.append(box);
    armSec.insertAdjacentHTML("beforeend", legend(animated.some((a) => a && a.F_hat)));
    const scale = el("div", { className: "hint" }, `force arrows: ${(0.1 / data.scene.force_scale).toPrecision(3)} N per 0.1 m`);
    armSec.append(scale);
    let view;
    try {
      view = data.scene.dim === 3 ? new Arm3D(box, data.scene) : new Arm2D(box, data.scene);
    } catch (e) {
      box.textContent = `This browser cannot draw the 3D view (${e.message}); the plots below still work.`;
    }
    state.view = view;
    const ctl = el("div", { className: "controls" });
    armSec.append(ctl);
    state.player = new Player(ctl, animated[current].t, (k, t) => {
      const a = animated[current];
      if (view) view.draw(a, k, a.frame(k));
      if (state.plots) state.plots.setTime(t);
    });
  } else {
    armSec.innerHTML = `<h2>The arm</h2><p class="hint">${data.no_anim_reason || "no animation"}</p>`;
  }

  // summary and scenario
  infoSec.innerHTML = `<h2>Summary</h2>`;
  const scroll = el("div", { className: "scroll" });
  scroll.append(summaryTable(runs));
  infoSec.append(scroll);
  for (const r of runs) {
    const d = el("details");
    d.append(el("summary", {}, `scenario${runs.length > 1 ? " of " + r.name : ""} (as run, defaults included)`));
    d.append(el("pre", { className: "scenario" }, r.scenario_text));
    infoSec.append(d);
  }

  // plots
  const plotSec = el("section");
  plotSec.innerHTML = `<h2>Time series</h2><p class="hint">Drag to zoom, wheel to zoom about the pointer, shift-drag to pan, double-click to reset. ` +
    `The red line is the animation's time. Plotted: ${data.plot.note}</p>`;
  const grid = el("div", { className: "plots" });
  plotSec.append(grid);
  main.append(plotSec);
  state.plots = new Plots(grid, data.plot, runs.map((r) => r.name), runs[0].summary);
  if (state.player) state.player.seek(0);

  Object.assign(api, {
    play: () => state.player.play(),
    pause: () => state.player.pause(),
    seek: (k) => state.player.seek(k),
    frames: () => (state.player ? state.player.t.length : 0),
    time: () => (state.player ? state.player.tNow : null),
    drawnTool: () => (state.view ? state.view.drawnTool : null),
    cursorTimes: () => state.plots.cursorTimes(),
    charts: () => state.plots.charts.length,
    ready: true,
  });
}

if (document.readyState === "loading") document.addEventListener("DOMContentLoaded", start);
else start();
