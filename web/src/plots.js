// Time-series plots with uPlot: one chart per column group, a shared hover cursor, drag to zoom,
// wheel to zoom about the pointer, shift-drag (or middle-drag) to pan, double-click to reset; the
// animation's time is drawn as a vertical line in every chart.
import uPlot from "uplot";

const PALETTE = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2",
  "#17becf", "#7f7f7f", "#bcbd22"];
const DASHES = [[], [6, 3], [2, 2], [8, 3, 2, 3]];

// Wheel zoom and drag pan on the x axis.
function wheelPan(onRange) {
  return {
    hooks: {
      ready: (u) => {
        const over = u.over;
        over.addEventListener("wheel", (e) => {
          e.preventDefault();
          const { min, max } = u.scales.x;
          const x = u.posToVal(e.offsetX, "x");
          const k = e.deltaY < 0 ? 0.8 : 1.25;
          onRange(x - (x - min) * k, x + (max - x) * k);
        }, { passive: false });
        over.addEventListener("mousedown", (e) => {
          if (!(e.shiftKey || e.button === 1)) return;
          e.preventDefault();
          e.stopPropagation();
          const x0 = e.clientX, { min, max } = u.scales.x;
          const perPx = (max - min) / u.bbox.width * devicePixelRatio;
          const move = (ev) => onRange(min - (ev.clientX - x0) * perPx, max - (ev.clientX - x0) * perPx);
          const up = () => { window.removeEventListener("mousemove", move); window.removeEventListener("mouseup", up); };
          window.addEventListener("mousemove", move);
          window.addEventListener("mouseup", up);
        }, true);
      },
    },
  };
}

// The animation's time as a vertical line.
function timeLine(getTime) {
  return {
    hooks: {
      draw: (u) => {
        const t = getTime();
        if (t == null) return;
        const x = Math.round(u.valToPos(t, "x", true));
        if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) return;
        const c = u.ctx;
        c.save();
        c.setLineDash([]);
        c.strokeStyle = "#e03131";
        c.lineWidth = 1.5 * devicePixelRatio;
        c.beginPath();
        c.moveTo(x, u.bbox.top);
        c.lineTo(x, u.bbox.top + u.bbox.height);
        c.stroke();
        c.restore();
      },
    },
  };
}

// A contact task's phases (summary.json "phases", issue 12) as shaded bands behind the series, and
// the detector's contact and release (summary "events") as vertical lines.
const PHASE_FILL = {
  move: "rgba(0,0,0,0.05)", excite: "rgba(240,180,60,0.15)", hold: "rgba(0,0,0,0.03)",
  approach: "rgba(60,140,230,0.12)", ramp: "rgba(230,80,80,0.12)", press: "rgba(230,60,60,0.2)",
  release: "rgba(160,90,220,0.15)", retract: "rgba(60,180,60,0.12)",
};
function phaseBands(summary) {
  const phases = ((summary && summary.phases) || []).filter((p) => p.start != null);
  const ev = (summary && summary.events) || {};
  const marks = [["contact_detected_at", "#2f9e44"], ["release_detected_at", "#862e9c"], ["contact_lost_at", "#e03131"]];
  return {
    hooks: {
      drawClear: (u) => {
        if (!phases.length) return;
        const c = u.ctx, top = u.bbox.top, h = u.bbox.height;
        c.save();
        for (const p of phases) {
          const a = u.valToPos(p.start, "x", true), b = u.valToPos(p.end, "x", true);
          c.fillStyle = PHASE_FILL[p.kind] || "rgba(0,0,0,0.04)";
          c.fillRect(a, top, b - a, h);
        }
        for (const [key, color] of marks) {
          if (ev[key] == null) continue;
          const x = Math.round(u.valToPos(ev[key], "x", true));
          c.strokeStyle = color;
          c.lineWidth = devicePixelRatio;
          c.beginPath();
          c.moveTo(x, top);
          c.lineTo(x, top + h);
          c.stroke();
        }
        c.restore();
      },
    },
  };
}

// Tick labels that stay distinct for tiny or huge values (a residual of 1e-14).
function tickLabels(splits) {
  const m = Math.max(...splits.map((v) => Math.abs(v)));
  if (m !== 0 && (m < 1e-3 || m >= 1e5)) return splits.map((v) => (v === 0 ? "0" : v.toExponential(1)));
  return splits.map((v) => +v.toPrecision(6));
}

export class Plots {
  constructor(container, plot, runNames, summary) {
    this.charts = [];
    this.time = null;
    this.x = plot.x;
    this.full = [plot.x[0], plot.x[plot.x.length - 1]];
    const sync = uPlot.sync("apfc");
    const setRange = (a, b) => this.setRange(a, b);
    for (const g of plot.groups) {
      const box = document.createElement("div");
      box.className = "plot";
      box.innerHTML = `<h3></h3>`;
      box.querySelector("h3").textContent = g.title + " ";
      const unit = document.createElement("span");
      unit.className = "unit";
      unit.textContent = g.unit ? `[${g.unit}]` : "";
      box.querySelector("h3").appendChild(unit);
      container.appendChild(box);
      const series = [{ label: "t [s]", value: (u, v) => (v == null ? "-" : v.toFixed(3)) }];
      const data = [plot.x];
      g.series.forEach((s, i) => {
        // one run: a colour per component, dashed for set-points; several: a colour per run
        const many = runNames.length > 1;
        series.push({
          label: s.label,
          stroke: PALETTE[(many ? s.run : s.component) % PALETTE.length],
          dash: many ? DASHES[s.component % DASHES.length] : s.dash ? [6, 3] : undefined,
          width: s.width || 1,
          points: { show: false },
          spanGaps: false,
          value: (u, v) => (v == null ? "-" : Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : v.toFixed(4)),
        });
        data.push(s.data);
      });
      const width = Math.max(300, box.clientWidth - 16);
      const u = new uPlot({
        width, height: 230,
        series,
        scales: {
          x: { time: false },
          // a constant series (a zero residual) gets a range around its value
          y: { range: (uu, lo, hi) => (lo === hi || lo == null ? [(lo || 0) - 1, (hi || 0) + 1] : uPlot.rangeNum(lo, hi, 0.1, true)) },
        },
        axes: [{ label: "time t [s]", size: 38 }, { size: 62, values: (uu, splits) => tickLabels(splits) }],
        cursor: { y: false, sync: { key: sync.key, setSeries: false }, drag: { x: true, y: false, setScale: true } },
        legend: { live: true },
        plugins: [wheelPan(setRange), timeLine(() => this.time), phaseBands(summary)],
        hooks: {
          setScale: [(uu, key) => { if (key === "x" && !this.syncing) this.setRange(uu.scales.x.min, uu.scales.x.max, uu); }],
        },
      }, data, box);
      u.over.addEventListener("dblclick", () => this.setRange(this.full[0], this.full[1]));
      sync.sub(u);
      this.charts.push(u);
    }
    window.addEventListener("resize", () => {
      for (const u of this.charts) u.setSize({ width: Math.max(300, u.root.parentNode.clientWidth - 16), height: 230 });
    });
  }

  // Every chart to the x range [a, b] (clamped to the data).
  setRange(a, b, from) {
    const span = Math.max(b - a, 1e-6);
    a = Math.max(this.full[0], a);
    b = Math.min(this.full[1], a + span);
    this.syncing = true;
    for (const u of this.charts) if (u !== from) u.setScale("x", { min: a, max: b });
    this.syncing = false;
  }

  // The animation's time: the red line, and the charts' cursor moved to it.
  setTime(t) {
    this.time = t;
    for (const u of this.charts) {
      u.redraw(false, false);
      const left = u.valToPos(t, "x");
      if (left >= 0 && left <= u.bbox.width / devicePixelRatio) u.setCursor({ left, top: 10 }, false);
    }
  }

  cursorTimes() {
    return this.charts.map((u) => (u.cursor.left >= 0 ? u.posToVal(u.cursor.left, "x") : null));
  }
}
