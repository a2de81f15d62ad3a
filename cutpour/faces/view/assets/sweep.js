/* The sweep page: the rate with its interval, failures grouped by reason, a map of where every
   case's objects stood coloured by outcome, and the table of cases. */
"use strict";

const data = pageData();
const summary = data.summary;
const cases = data.cases;
const page = document.getElementById("page");
const OUTCOME = { met: "#2e9d4f", "not met": "#d1382f", error: "#7a7a7a" };
const SHAPES = ["circle", "triangle", "rect", "rectRot", "star", "crossRot"];

function outcome(c) { return c.status === "error" ? "error" : c.expect_met ? "met" : "not met"; }
function caseLink(c) {
  return c.page ? el("a", { href: c.page, text: `case ${c.id}` }) : el("a", { href: `#case-${c.id}`, text: `case ${c.id}` });
}
function pct(x) { return (100 * x).toFixed(1) + "%"; }

function header() {
  const met = summary.met ?? cases.filter((c) => c.expect_met).length;
  const count = summary.cases ?? cases.length;
  const interval = summary.success_interval_95;
  const passed = summary.expect ? summary.expect.passed : undefined;
  page.append(el("h1", {}, [`sweep ${data.name} `, el("span", { class: "badge " + (passed === false ? "bad" : met === count ? "ok" : "other"),
    text: `${met}/${count} met` })]));
  page.append(el("div", { class: "sub", id: "rate" }, [
    summary.success_rate !== undefined ? `success rate ${pct(summary.success_rate)}` : "",
    interval ? ` (95% interval ${pct(interval[0])}\u2013${pct(interval[1])})` : "",
    summary.errors ? ` \u00b7 ${summary.errors} errors` : "",
    summary.seed !== undefined ? ` \u00b7 seed ${summary.seed}` : "",
    summary.backend ? ` \u00b7 ${summary.backend}` : "",
    summary.wall_time_s !== undefined ? ` \u00b7 ${fmt(summary.wall_time_s, 0)} s wall` : "",
    cases.some((c) => c.page) ? "" : " \u00b7 the cases kept no traces (bt-run sweep --keep gives each its own page)"]));
}

function failuresCard() {
  const groups = summary.failures || [];
  const body = groups.length ? el("div", { class: "scroll" }, table([
    { label: "cases", cell: (g) => String(g.ids.length) },
    { label: "reason (numbers as N)", key: "reason" },
    { label: "which", cell: (g) => el("span", {}, g.ids.flatMap((id, i) => {
      const c = cases.find((k) => k.id === id);
      return [i ? ", " : "", c ? caseLink(c) : String(id)];
    })) },
  ], groups)) : el("p", { class: "muted", text: "Every case met its expect." });
  return card("Failures, grouped by reason", body, { id: "failures" });
}

function bounds() {
  /* what the map shows: every placed object and base, and the surfaces under them, with a margin */
  const xs = [], ys = [];
  for (const c of cases) {
    for (const p of Object.values(c.placed.objects)) { xs.push(p[0]); ys.push(p[1]); }
    if (c.placed.base) { xs.push(c.placed.base[0]); ys.push(c.placed.base[1]); }
  }
  const surfaces = Object.values((data.kitchen || {}).surfaces || {});
  for (const s of surfaces) {
    const inside = xs.some((x, i) => Math.abs(x - s.center[0]) <= s.size[0] / 2 + 0.05 && Math.abs(ys[i] - s.center[1]) <= s.size[1] / 2 + 0.05);
    if (inside) { xs.push(s.center[0] - s.size[0] / 2, s.center[0] + s.size[0] / 2); ys.push(s.center[1] - s.size[1] / 2, s.center[1] + s.size[1] / 2); }
  }
  if (!xs.length) return { x: [-1, 1], y: [-1, 1] };
  const margin = 0.2;
  let x = [Math.min(...xs) - margin, Math.max(...xs) + margin], y = [Math.min(...ys) - margin, Math.max(...ys) + margin];
  const span = Math.max(x[1] - x[0], y[1] - y[0]);  /* square, so that a metre is a metre both ways */
  const cx = (x[0] + x[1]) / 2, cy = (y[0] + y[1]) / 2;
  return { x: [cx - span / 2, cx + span / 2], y: [cy - span / 2, cy + span / 2] };
}

const kitchenPlugin = {
  id: "kitchen",
  beforeDatasetsDraw(chart, args, options) {
    const kitchen = options.kitchen;
    if (!kitchen) return;
    const { ctx, scales: { x, y } } = chart;
    const rect = (center, size, fill, stroke) => {
      const left = x.getPixelForValue(center[0] - size[0] / 2), right = x.getPixelForValue(center[0] + size[0] / 2);
      const top = y.getPixelForValue(center[1] + size[1] / 2), bottom = y.getPixelForValue(center[1] - size[1] / 2);
      ctx.fillStyle = fill; ctx.strokeStyle = stroke;
      ctx.fillRect(left, top, right - left, bottom - top); ctx.strokeRect(left, top, right - left, bottom - top);
    };
    ctx.save();
    ctx.beginPath(); ctx.rect(chart.chartArea.left, chart.chartArea.top, chart.chartArea.width, chart.chartArea.height); ctx.clip();
    for (const [name, s] of Object.entries(kitchen.surfaces || {})) {
      rect(s.center, s.size, "rgba(214,204,180,0.55)", "#a89f88");
      ctx.fillStyle = "#6d6655"; ctx.font = "12px sans-serif";
      ctx.fillText(name, x.getPixelForValue(s.center[0] - s.size[0] / 2) + 4, y.getPixelForValue(s.center[1] + s.size[1] / 2) + 14);
    }
    if (kitchen.sink) rect(kitchen.sink.center, kitchen.sink.size, "rgba(140,170,200,0.5)", "#6d8aa8");
    for (const w of kitchen.walls || []) rect(w.center, w.size, "rgba(90,90,90,0.6)", "#555");
    ctx.restore();
  },
};

function mapCard() {
  const names = [...new Set(cases.flatMap((c) => Object.keys(c.placed.objects)))];
  const datasets = names.map((name, i) => ({
    label: name, pointStyle: SHAPES[i % SHAPES.length], pointHoverRadius: 10,
    pointRadius: (ctx) => (ctx.raw && ctx.raw.c.expect_met ? 6 : 8),
    /* the cases that failed are drawn last, over the ones that did not */
    data: cases.filter((c) => c.placed.objects[name]).sort((a, b) => b.expect_met - a.expect_met)
      .map((c) => ({ x: c.placed.objects[name][0], y: c.placed.objects[name][1], c })),
    backgroundColor: (ctx) => (ctx.raw ? OUTCOME[outcome(ctx.raw.c)] + "cc" : "#999"),
    borderColor: "#1d232b", borderWidth: 0.5,
  }));
  if (cases.some((c) => c.placed.base)) {
    datasets.push({ label: "robot base", pointStyle: "cross", pointRadius: 7, borderWidth: 2,
      data: cases.filter((c) => c.placed.base).map((c) => ({ x: c.placed.base[0], y: c.placed.base[1], c })),
      borderColor: (ctx) => (ctx.raw ? OUTCOME[outcome(ctx.raw.c)] : "#999") });
  }
  /* a failed case's objects joined by a thin line, so that one can tell which knife went with which loaf */
  for (const c of cases.filter((k) => !k.expect_met && Object.keys(k.placed.objects).length > 1)) {
    datasets.push({ label: `case ${c.id}`, type: "line", showLine: true, pointRadius: 0, borderWidth: 1.5, order: -1,
      borderColor: OUTCOME[outcome(c)], borderDash: [4, 3], fill: false, joins: true,
      data: Object.values(c.placed.objects).map((p) => ({ x: p[0], y: p[1], c })) });
  }
  const box = bounds();
  const canvas = el("canvas", { id: "map" });
  setTimeout(() => new Chart(canvas, {
    type: "scatter", data: { datasets }, plugins: [kitchenPlugin],
    options: {
      animation: false, responsive: true, maintainAspectRatio: true, aspectRatio: 1.15,
      scales: { x: { type: "linear", min: box.x[0], max: box.x[1], title: { display: true, text: "x (m)" } },
                y: { type: "linear", min: box.y[0], max: box.y[1], title: { display: true, text: "y (m)" } } },
      onClick: (event, elements) => {
        if (!elements.length) return;
        const c = elements[0].element.$context.raw.c;
        if (c.page) window.location.href = c.page; else document.getElementById(`case-${c.id}`).scrollIntoView();
      },
      plugins: {
        kitchen: { kitchen: data.kitchen },
        legend: { labels: { filter: (item, chart) => !chart.datasets[item.datasetIndex].joins } },
        tooltip: { callbacks: { label: (item) => {
          const c = item.raw.c;
          return `case ${c.id} (${item.dataset.label}): ${outcome(c)}` + (c.reason ? ` \u2014 ${c.reason.slice(0, 120)}` : "");
        } } },
      },
    },
  }), 0);
  const legend = el("div", { class: "legend muted" }, Object.entries(OUTCOME).map(([k, v]) => el("span", {}, [el("i", { style: `background:${v}` }), k])));
  return card("Where each case's objects stood (seen from above), coloured by its outcome", [legend, el("div", { style: "max-width:760px" }, canvas)], { id: "map-card" });
}

function casesCard() {
  const varied = [...new Set(cases.flatMap((c) => Object.keys(c.values)))];
  const columns = [
    { label: "case", cell: caseLink, value: (c) => c.id },
    { label: "outcome", cell: outcome, value: outcome, className: (c) => (c.expect_met ? "pass" : "fail") },
    ...varied.map((key) => ({ label: key, cell: (c) => fmt(c.values[key], 3), value: (c) => JSON.stringify(c.values[key]) })),
    { label: "poured", cell: (c) => (c.poured === null || c.poured === undefined ? "" : pct(c.poured)), value: (c) => c.poured },
    { label: "spilled", cell: (c) => (c.spilled === null || c.spilled === undefined ? "" : pct(c.spilled)), value: (c) => c.spilled },
    { label: "slices", key: "slices" },
    { label: "retries", key: "retries" },
    { label: "sim s", cell: (c) => fmt(c.sim_time_s, 1), value: (c) => c.sim_time_s },
    { label: "wall s", cell: (c) => fmt(c.wall_time_s, 1), value: (c) => c.wall_time_s },
    { label: "reason", cell: (c) => c.reason || "", value: (c) => c.reason || "" },
  ];
  return card(`Cases (${cases.length}): click a heading to sort`, el("div", { class: "scroll" },
    table(columns, cases, { sortable: true, rowId: (c) => `case-${c.id}` })), { id: "cases" });
}

function byValueCard() {
  const rows = summary.by_value || [];
  if (!rows.length) return null;
  return card("Success rate by drawn value", el("div", { class: "scroll" }, table([
    { label: "value", key: "value" },
    { label: "cases", key: "cases" },
    { label: "met", cell: (r) => pct(r.success_rate), className: (r) => (r.success_rate < 1 ? "fail" : "pass"), value: (r) => r.success_rate },
  ], rows, { sortable: true })), { id: "by-value" });
}

header();
page.append(el("div", { class: "grid" }, [mapCard(), el("div", {}, [failuresCard(), byValueCard()])]));
page.append(casesCard());
