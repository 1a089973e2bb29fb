// The summary as a table: status, key metrics and run statistics; one column per run.
const ROWS = [
  ["status", (s) => s.status],
  ["controller", (s) => s.scenario && s.scenario.controller && s.scenario.controller.type],
  ["joints n / constraints r / parameters l", (s) => s.model && `${s.model.n} / ${s.model.r} / ${s.model.l}`],
];

function fmt(v) {
  if (v == null) return "–";
  if (typeof v === "number") return Math.abs(v) >= 1e4 || (Math.abs(v) < 1e-3 && v !== 0) ? v.toExponential(3) : (+v.toPrecision(5)).toString();
  if (Array.isArray(v)) return v.length > 8 ? `[${v.slice(0, 8).map(fmt).join(", ")}, … ${v.length} values]` : `[${v.map(fmt).join(", ")}]`;
  if (typeof v === "object") return JSON.stringify(v);
  return String(v);
}

export function summaryTable(runs) {
  const t = document.createElement("table");
  t.className = "summary";
  const head = document.createElement("tr");
  head.innerHTML = `<th></th>` + runs.map(() => `<th></th>`).join("");
  runs.forEach((r, i) => { head.children[i + 1].textContent = r.name; });
  t.append(head);
  const add = (label, values, cls) => {
    const tr = document.createElement("tr");
    const th = document.createElement("td");
    th.textContent = label;
    tr.append(th);
    for (const v of values) {
      const td = document.createElement("td");
      td.className = typeof v === "number" ? "num" : "";
      td.textContent = fmt(v);
      if (cls && v !== "ok") td.classList.add(cls);
      tr.append(td);
    }
    t.append(tr);
  };
  for (const [label, f] of ROWS) add(label, runs.map((r) => f(r.summary)), label === "status" ? "status-bad" : "");
  const keys = [];
  for (const r of runs) for (const k of Object.keys((r.summary.metrics) || {})) if (!keys.includes(k)) keys.push(k);
  for (const k of keys) add(k, runs.map((r) => (r.summary.metrics || {})[k]));
  for (const sec of ["cartesian", "run", "mujoco"]) {
    const ks = [];
    for (const r of runs) for (const k of Object.keys(r.summary[sec] || {})) if (!ks.includes(k)) ks.push(k);
    for (const k of ks) add(`${sec}.${k}`, runs.map((r) => (r.summary[sec] || {})[k]));
  }
  return t;
}
