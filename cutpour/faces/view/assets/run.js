/* The run page: header, video, checks, tree, timeline, plots, failures and faults. */
"use strict";

const data = pageData();
const report = data.report;
const page = document.getElementById("page");
let video = null;

function seek(time) {
  setCursor(time);
  if (video) video.currentTime = Math.max(0, time);
}

function statusBadge(status, passed) {
  const kind = status === "success" ? "ok" : (status === "failure" || status === "error" ? "bad" : "other");
  return el("span", { class: "badge " + kind, text: status + (passed === undefined ? "" : passed ? ", expect met" : ", expect not met") });
}

function header() {
  const pours = (report.outcome.pours || []).map((p) =>
    `${p.source} \u2192 ${p.target}: ${Math.round(100 * p.in_target)}% poured, ${Math.round(100 * p.spilled)}% spilled`);
  const slices = report.outcome.slices || [];
  page.append(el("h1", {}, [report.scenario + " ", statusBadge(report.status, report.expect.passed)]));
  page.append(el("div", { class: "sub" }, [
    `seed ${report.seed} \u00b7 ${fmt(report.sim_time_s, 1)} s simulated in ${fmt(report.wall_time_s, 1)} s \u00b7 `,
    (report.stopped_by ? `stopped by ${report.stopped_by} \u00b7 ` : "") +
    `${report.ticks} ticks \u00b7 ${report.retries} retries \u00b7 ${slices.length} slices` +
    (pours.length ? " \u00b7 " + pours.join("; ") : "") + ` \u00b7 folder ${data.folder}`]));
}

function checksCard() {
  const checks = report.expect.checks || [];
  const rows = table([
    { label: "check", key: "check" },
    { label: "expected", cell: (c) => fmt(c.expected) },
    { label: "got", cell: (c) => fmt(c.actual) },
    { label: "", cell: (c) => (c.passed ? "met" : "not met"), className: (c) => (c.passed ? "pass" : "fail") },
  ], checks);
  const parts = [checks.length ? rows : el("p", { class: "muted", text: "This scenario has no expect block." })];
  if (report.error) parts.push(el("p", { class: "fail", text: `error in ${report.error.node || "the world"}: ${report.error.exception}: ${report.error.message}` }));
  return card("Expect", parts, { id: "expect" });
}

function videoCard() {
  if (!data.video) {
    return card("Video", el("p", { class: "muted", text: "No video was recorded. bt-run run SCENARIO --record makes one (video.webm beside this page)." }));
  }
  video = el("video", { src: data.video, controls: true, preload: "metadata", id: "video" });
  video.addEventListener("timeupdate", () => setCursor(video.currentTime));
  return card("Video", [video, el("div", { class: "muted", text: "The video's time is simulated time: click the timeline or a plot to go there." })]);
}

function treeCard() {
  if (!data.tree) return card("Tree", el("p", { class: "muted", text: "This run has no tree.json." }));
  const symbols = { sequence: "[-]", fallback: "[o]", parallel: "/_/", decorator: "-^-", leaf: "-->" };
  const draw = (node) => {
    const last = data.nodes[node.node] || { status: "INVALID", message: "", failures: 0 };
    const params = Object.entries(node.params).map(([k, v]) => `${k}=${v}`).join(" ");
    const status = node.condition && last.status === "FAILURE" ? "NO" : last.status;  /* a condition's no chose a branch */
    const box = el("div", { class: `node st-${status}`, "data-node": node.node, title: `${node.node}\n${node.location}\nlast: ${last.status}` }, [
      node.subtree ? el("span", { class: "subtree-name", text: "\u25b8 " + node.subtree }) : null,
      el("span", { class: "kind", text: symbols[node.kind] || "" }),
      el("b", { text: node.label }),
      node.label !== node.type ? el("span", { class: "type", text: ` (${node.type})` }) : null,
      last.failures && !node.condition ? el("span", { class: "count", text: `failed ${last.failures}\u00d7` }) : null,
      params ? el("div", { class: "params", text: params, title: params }) : null,
      last.message ? el("div", { class: "msg", text: last.message }) : null,
    ]);
    if (last.at !== undefined) { box.classList.add("clickable"); box.addEventListener("click", () => seek(last.at)); }
    if (!node.children.length) return el("li", {}, box);
    /* what never ran is folded away: a fallback's untried branches, a retry's unneeded tries */
    const open = last.status !== "INVALID" || last.failures > 0 || last.successes > 0;
    return el("li", {}, el("details", { open }, [el("summary", {}, box), el("ul", {}, node.children.map(draw))]));
  };
  const words = { SUCCESS: "success", FAILURE: "failure", NO: "a condition's no", RUNNING: "running", INVALID: "never ended" };
  const legend = el("div", { class: "legend muted" }, Object.entries(words).map(([s, word]) =>
    el("span", {}, [el("i", { style: `background:${COLOURS[s]}` }), word])));
  const note = el("div", { class: "muted", text: "Each node is coloured by how it last ended; click one to see that moment; what never ran is folded." });
  return card("Tree \u2014 " + data.tree.header, [legend, note, el("div", { class: "scroll tree-scroll" },
    el("ul", { class: "tree", id: "tree" }, draw(data.tree.root)))], { id: "tree-card" });
}

function timelineCard() {
  const rows = data.rows;
  const canvas = el("canvas", { id: "timeline" });
  const box = el("div", { class: "timeline-box", style: `height:${Math.max(120, 26 * rows.length + 70)}px` }, canvas);
  const section = card("Timeline (simulated s): one row per leaf, coloured by how each run of it ended; the thin bars inside, when it stood still thinking", [box], { id: "timeline-card" });
  const labels = rows.map((r) => r.label);
  const names = { SUCCESS: "success", FAILURE: "failure", STOPPED: "stopped", RUNNING: "running", NO: "a condition's no" };
  const datasets = ["SUCCESS", "FAILURE", "NO", "STOPPED", "RUNNING"].map((status) => ({
    type: "bar", label: names[status], backgroundColor: COLOURS[status], grouped: false, barPercentage: 0.75,
    categoryPercentage: 1.0, minBarLength: 3,
    data: rows.flatMap((r, i) => r.spans.filter((s) => s.status === status).map((s) => ({ y: labels[i], x: [s.start, s.end], message: s.message }))),
  }));
  // over each leaf's span, when it stood still thinking (its planner's steps), apart from moving
  datasets.push({
    type: "bar", label: "thinking", backgroundColor: COLOURS.THINKING, grouped: false, barPercentage: 0.35, order: -1,
    categoryPercentage: 1.0, minBarLength: 3,
    data: rows.flatMap((r, i) => (r.thinking || []).map((s) => ({ y: labels[i], x: [s.start, s.end], message: `${s.steps} planning steps` }))),
  });
  const failures = report.failures || [];
  const rowOf = (path) => rows.findIndex((r) => r.node === path);
  datasets.push({
    type: "scatter", label: "failure (\u25c6 recovered, \u2716 not)", pointRadius: 6, pointHoverRadius: 8,
    backgroundColor: failures.map((f) => (f.recovered_by || f.absorbed_by ? "#e0a100" : "#d1382f")),
    borderColor: "#1d232b", pointStyle: failures.map((f) => (f.recovered_by || f.absorbed_by ? "rectRot" : "crossRot")),
    data: failures.filter((f) => rowOf(f.path) >= 0).map((f) => ({ x: f.sim_time_s, y: labels[rowOf(f.path)], failure: f })),
  });
  setTimeout(() => timeChart(canvas, {
    data: { labels, datasets },
    options: {
      indexAxis: "y",
      scales: { x: { type: "linear", min: 0, max: Math.max(report.sim_time_s, 0.1), title: { display: true, text: "simulated time (s)" } },
                y: { type: "category", ticks: { autoSkip: false } } },
      onClick: (event, elements, chart) => seek(chart.scales.x.getValueForPixel(event.x)),
      plugins: { tooltip: { callbacks: { label: (item) => {
        const raw = item.raw;
        if (raw.failure) {
          const f = raw.failure;
          return `failed at ${fmt(f.sim_time_s, 2)} s: ${f.reason}` + (f.recovered_by ? ` (recovered by ${f.recovered_by})` : f.absorbed_by ? ` (absorbed by ${f.absorbed_by})` : " (not recovered)");
        }
        return `${item.dataset.label} ${fmt(raw.x[0], 2)}\u2013${fmt(raw.x[1], 2)} s` + (raw.message ? `: ${raw.message}` : "");
      } } } },
    },
  }), 0);
  return section;
}

function plot(id, title, datasets, yTitle, extra) {
  const canvas = el("canvas", { id, class: "plot" });
  setTimeout(() => timeChart(canvas, {
    type: "line",
    data: { datasets },
    options: Object.assign({
      parsing: false, normalized: true, spanGaps: false,
      elements: { point: { radius: 0 }, line: { borderWidth: 2, tension: 0 } },
      scales: { x: { type: "linear", min: 0, max: Math.max(report.sim_time_s, 0.1), title: { display: true, text: "simulated time (s)" } },
                y: { title: { display: true, text: yTitle } } },
      interaction: { mode: "nearest", axis: "x", intersect: false },
      onClick: (event, elements, chart) => seek(chart.scales.x.getValueForPixel(event.x)),
      plugins: { title: { display: true, text: title } },
    }, extra || {}),
  }), 0);
  return el("div", { class: "plot-box" }, canvas);
}

function xy(t, values) {
  return values.map((v, i) => ({ x: t[i], y: v }));
}

function plotsCard() {
  const s = data.series;
  if (!s) return card("Plots", el("p", { class: "muted", text: "This run kept no states.npz." }));
  const boxes = [];
  const names = Object.keys(s.beads);
  if (names.length) {
    const sets = names.map((n, i) => ({ label: n, data: xy(s.t, s.beads[n]), borderColor: PALETTE[i % PALETTE.length] }));
    sets.push({ label: "in no container (in the air or spilled)", data: xy(s.t, s.elsewhere), borderColor: "#d1382f", borderDash: [5, 3] });
    boxes.push(plot("plot-beads", "Beads in each container", sets, "beads"));
  }
  const slices = report.outcome.slices || [];
  if (slices.length) {
    const counts = [{ x: 0, y: 0 }].concat(slices.map((c, i) => ({ x: c.sim_time_s, y: i + 1 })), [{ x: report.sim_time_s, y: slices.length }]);
    boxes.push(plot("plot-slices", "Slices cut, and each one's thickness", [
      { label: "slices cut", data: counts, borderColor: "#1f77b4", stepped: true, yAxisID: "y" },
      { label: "thickness (mm)", type: "scatter", data: slices.map((c) => ({ x: c.sim_time_s, y: 1000 * c.thickness_m, object: c.object })),
        backgroundColor: "#ff7f0e", pointRadius: 5, yAxisID: "y2" },
    ], "slices", { scales: {
      x: { type: "linear", min: 0, max: report.sim_time_s, title: { display: true, text: "simulated time (s)" } },
      y: { title: { display: true, text: "slices" }, beginAtZero: true, ticks: { precision: 0 } },
      y2: { position: "right", title: { display: true, text: "thickness (mm)" }, grid: { drawOnChartArea: false }, beginAtZero: true } } }));
  }
  if (s.grippers) {
    boxes.push(plot("plot-grippers", "Gripper heights above the floor", [
      { label: "right gripper", data: xy(s.t, s.grippers.right), borderColor: "#1f77b4" },
      { label: "left gripper", data: xy(s.t, s.grippers.left), borderColor: "#2ca02c" },
    ], "height (m)"));
  }
  boxes.push(plot("plot-clearance", "Least clearance to what the motion may not touch (capped at 50 mm)", [
    { label: "clearance (mm)", data: xy(s.t, s.clearance_mm), borderColor: "#9467bd", fill: { target: { value: 0 }, above: "rgba(148,103,189,0.12)" } },
  ], "mm", { scales: {
    x: { type: "linear", min: 0, max: Math.max(report.sim_time_s, 0.1), title: { display: true, text: "simulated time (s)" } },
    y: { min: 0, title: { display: true, text: "mm" } } } }));
  return card("Plots", el("div", { class: "plots", id: "plots" }, boxes), { id: "plots-card" });
}

function failuresCard() {
  const failures = report.failures || [];
  const body = failures.length ? el("div", { class: "scroll" }, table([
    { label: "s", cell: (f) => fmt(f.sim_time_s, 2) },
    { label: "node", key: "node" },
    { label: "reason", key: "reason" },
    { label: "then", cell: (f) => (f.recovered_by ? `recovered by ${f.recovered_by}` : f.absorbed_by ? `absorbed by ${f.absorbed_by}` : "not recovered"),
      className: (f) => (f.recovered_by || f.absorbed_by ? "pass" : "fail") },
  ], failures)) : el("p", { class: "muted", text: "Nothing failed." });
  return card(`Failures (${failures.length})`, body, { id: "failures" });
}

function faultsCard() {
  const faults = report.faults || [];
  const body = faults.length ? table([
    { label: "fault", cell: (f) => f.kind + (f.object ? ` (${f.object})` : "") + (f.arm ? ` (${f.arm} arm)` : "") },
    { label: "struck", cell: (f) => (f.sim_time_s !== undefined ? `at ${fmt(f.sim_time_s, 2)} s` : "never") },
    { label: "what it did", key: "what" },
  ], faults) : el("p", { class: "muted", text: "No faults in this scenario." });
  return card(`Faults (${faults.length})`, body, { id: "faults" });
}

header();
page.append(el("div", { class: "grid" }, [videoCard(), el("div", {}, [checksCard(), faultsCard()])]));
page.append(treeCard());
page.append(timelineCard());
page.append(plotsCard());
page.append(failuresCard());
