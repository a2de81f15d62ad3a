/* What the run page and the sweep page share: building elements, colours, a time cursor
   drawn on every chart, sortable tables. */
"use strict";

const COLOURS = { SUCCESS: "#2e9d4f", FAILURE: "#d1382f", STOPPED: "#9a9a9a", RUNNING: "#e0a100", THINKING: "#3b6fd4",
                  INVALID: "#c3c8ce", NO: "#7f9fc4" };
const PALETTE = ["#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22"];

function el(tag, attrs, children) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(attrs || {})) {
    if (value === null || value === undefined || value === false) continue;
    if (key === "text") node.textContent = value;
    else if (key === "class") node.className = value;
    else if (key.startsWith("on")) node.addEventListener(key.slice(2), value);
    else node.setAttribute(key, value);
  }
  for (const child of [].concat(children || [])) {
    if (child === null || child === undefined) continue;
    node.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
  return node;
}

function pageData() { return JSON.parse(document.getElementById("data").textContent); }

function card(title, body, attrs) {
  return el("section", Object.assign({ class: "card" }, attrs || {}), [el("h2", { text: title }), ...[].concat(body)]);
}

function fmt(value, digits) {
  if (value === null || value === undefined) return "";
  if (typeof value === "number") return Number.isInteger(value) ? String(value) : value.toFixed(digits ?? 3);
  if (typeof value === "object") return JSON.stringify(value);
  return String(value);
}

function table(columns, rows, options) {
  /* columns: [{key, label, cell(row) -> Node|string, value(row) -> sortable}] */
  const head = el("tr", {}, columns.map((c, i) => el("th", { class: options && options.sortable ? "sortable" : null,
                                                              "data-col": i, text: c.label })));
  const body = el("tbody");
  const draw = (list) => {
    body.replaceChildren(...list.map((row) => el("tr", { id: options && options.rowId ? options.rowId(row) : null },
      columns.map((c) => {
        const cell = c.cell ? c.cell(row) : fmt(row[c.key]);
        return el("td", { class: c.className ? c.className(row) : null }, cell instanceof Node ? cell : String(cell));
      }))));
  };
  draw(rows);
  const result = el("table", {}, [el("thead", {}, head), body]);
  if (options && options.sortable) {
    let sorted = { col: -1, dir: 1 };
    head.querySelectorAll("th").forEach((th) => th.addEventListener("click", () => {
      const col = Number(th.dataset.col);
      sorted = { col, dir: sorted.col === col ? -sorted.dir : 1 };
      const key = columns[col].value || ((row) => row[columns[col].key]);
      const list = rows.slice().sort((a, b) => {
        const x = key(a), y = key(b);
        if (x === y) return 0;
        if (x === null || x === undefined) return 1;
        if (y === null || y === undefined) return -1;
        return (x < y ? -1 : 1) * sorted.dir;
      });
      head.querySelectorAll("th").forEach((h) => h.classList.remove("sorted-asc", "sorted-desc"));
      th.classList.add(sorted.dir > 0 ? "sorted-asc" : "sorted-desc");
      draw(list);
    }));
  }
  return result;
}

/* A vertical line at the time the video shows, on every chart whose x axis is time. */
const cursor = { time: null, charts: [] };
const cursorPlugin = {
  id: "timeCursor",
  defaults: { enabled: false },
  afterDatasetsDraw(chart, args, options) {
    if (cursor.time === null || !options.enabled) return;
    const x = chart.scales.x.getPixelForValue(cursor.time);
    const area = chart.chartArea;
    if (x < area.left || x > area.right) return;
    const ctx = chart.ctx;
    ctx.save();
    ctx.strokeStyle = "#1d232b";
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.moveTo(x, area.top);
    ctx.lineTo(x, area.bottom);
    ctx.stroke();
    ctx.restore();
  },
};
Chart.register(cursorPlugin);

function setCursor(time) {
  cursor.time = time;
  for (const chart of cursor.charts) chart.draw();
}

function timeChart(canvas, config) {
  /* a chart over simulated time: clicking it seeks the video */
  config.options = Object.assign({ responsive: true, maintainAspectRatio: false, animation: false },
                                 config.options || {});
  config.options.plugins = Object.assign({}, config.options.plugins || {}, { timeCursor: { enabled: true } });
  const chart = new Chart(canvas, config);
  cursor.charts.push(chart);
  return chart;
}
