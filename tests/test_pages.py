"""The pages: every run writes view.html from its own files, a sweep writes its own; both open
offline in a real Chromium with no console errors and show what the run did (the tree's nodes,
a timeline row per leaf that ran, the plots, the checks), and clicking the timeline seeks the
video. Without Chromium the browser tests skip and say why; .ci/run installs it."""

from __future__ import annotations

import io
import json
import os
import re
import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from cutpour.faces.cli import main
from cutpour.faces.view import run_data, write_run_page, write_sweep_page
from cutpour.faces.view.page import page_html
from cutpour.faces.view.run_page import leaf_spans

import browser
from shared_runs import by_scenario, scenario_run, small_sweep

NO_BROWSER = browser.missing()
if NO_BROWSER and os.environ.get("CUTPOUR_REQUIRE_BROWSER"):  # CI: .ci/run installs it, so it must be there
    raise RuntimeError(f"CUTPOUR_REQUIRE_BROWSER is set, but {NO_BROWSER}")
needs_browser = pytest.mark.skipif(NO_BROWSER is not None, reason=f"no browser test: {NO_BROWSER}")


@pytest.fixture(scope="module")
def chromium():
    with browser.chromium() as driver:
        yield driver


def _open(driver, page: Path) -> None:
    driver.get_log("browser")  # what the last page logged is not this one's
    driver.get(page.resolve().as_uri())
    deadline = time.time() + 10
    while time.time() < deadline and not driver.execute_script(
            "return document.querySelectorAll('canvas').length > 0 && "
            "[...document.querySelectorAll('canvas')].every(c => c.width > 0)"):
        time.sleep(0.05)
    time.sleep(0.2)  # the charts are drawn on the next frame


def _not_blank(driver) -> float:
    from PIL import Image

    shot = np.asarray(Image.open(io.BytesIO(driver.get_screenshot_as_png())).convert("L"), dtype=float)
    return float(shot.std())


def _walk(node: dict):
    yield node
    for child in node["children"]:
        yield from _walk(child)


# -- without a browser: what the page is made of ------------------------------------------


def test_a_condition_asked_on_every_tick_is_one_span_and_a_halted_leaf_is_stopped() -> None:
    tick = 1 / 30
    trace = [{"node": "t/holding", "sim_time_s": i * tick, "status": "SUCCESS", "message": "held"} for i in range(5)]
    trace += [{"node": "t/slice", "sim_time_s": 0.0, "status": "RUNNING", "message": ""},
              {"node": "t/slice", "sim_time_s": 0.5, "status": "INVALID", "message": "halted"},
              {"node": "t/slice", "sim_time_s": 0.6, "status": "RUNNING", "message": ""},
              {"node": "t/slice", "sim_time_s": 0.9, "status": "FAILURE", "message": "slipped"},
              {"node": "t/slice", "sim_time_s": 1.0, "status": "RUNNING", "message": ""}]
    assert leaf_spans(trace, "t/holding", 2.0) == [
        {"start": 0.0, "end": round(5 * tick, 4), "status": "SUCCESS", "message": "held"}]
    assert [(s["status"], s["start"], s["end"]) for s in leaf_spans(trace, "t/slice", 2.0)] == [
        ("STOPPED", 0.0, 0.5), ("FAILURE", 0.6, round(0.9 + tick, 4)), ("RUNNING", 1.0, 2.0)]


def test_the_page_carries_everything_inline_and_no_message_can_break_out_of_its_data() -> None:
    text = page_html("t", "run.js", {"report": {"message": "</script><script>alert(1)</script>", "x": float("nan")}})
    assert re.search(r"""(src|href)\s*=\s*["']?(https?:|//)""", text) is None  # nothing from the network
    assert "<script src" not in text and "<link" not in text
    payload = re.search(r'<script type="application/json" id="data">(.*?)</script>', text, re.S).group(1)
    assert json.loads(payload) == {"report": {"message": "</script><script>alert(1)</script>", "x": None}}
    assert text.count("</script>") == text.count("<script")  # the message's tags stayed inside the data
    assert "Chart.js v4" in text  # the plotting library, bundled


@pytest.mark.parametrize("name", by_scenario("bread_island", "pour_island", "cut_slip"))
def test_every_run_writes_its_page_from_its_own_files(name: str) -> None:
    report, trace, loaded, out = scenario_run(name)
    assert (out / "view.html").is_file() and (out / "tree.json").is_file()
    data = run_data(out)
    leaves = {n["node"] for n in _walk(data["tree"]["root"]) if not n["children"]}
    ran = {e["node"] for e in trace} & leaves
    assert {r["node"] for r in data["rows"]} == ran  # a row for each leaf that ran, no other
    assert len({r["label"] for r in data["rows"]}) == len(data["rows"])  # told apart by name
    with np.load(out / "states.npz") as states:
        assert len(data["series"]["t"]) == len(states["t"])  # short runs are not thinned
        assert states["grippers"].shape == (len(states["t"]), 2, 3)
        assert 0.5 < float(np.nanmin(states["grippers"][:, :, 2])) < 1.6  # gripper heights, in the world
    conditions = {n["node"] for n in _walk(data["tree"]["root"]) if n["condition"]}
    answers = [s["status"] for r in data["rows"] if r["node"] in conditions for s in r["spans"]]
    assert "FAILURE" not in answers  # a condition's no chose a branch: it is no failure
    if name == "pour_island":  # its tree asks whether the source is already held: no
        assert "NO" in answers
    # thinking apart from moving: each leaf's thinking inside its own spans, its steps the report's
    thinking = {r["node"]: r["thinking"] for r in data["rows"] if r["thinking"]}
    assert thinking and sum(t["steps"] for spans in thinking.values() for t in spans) == report.thinking["steps"]
    for node, spans in thinking.items():
        row = next(r for r in data["rows"] if r["node"] == node)
        assert all(any(s["start"] - 1e-6 <= t["start"] <= s["end"] for s in row["spans"]) for t in spans)
    if name == "cut_slip":  # the slip is on the timeline where the trace says, recovered
        slips = [f for f in report.failures if f["type"] == "slice_down"]
        assert slips and slips[0]["recovered_by"] == "retry"
        row = next(r for r in data["rows"] if r["node"] == slips[0]["path"])
        assert any(s["status"] == "FAILURE" and s["start"] <= slips[0]["sim_time_s"] < s["end"] for s in row["spans"])


@pytest.mark.parametrize("name", by_scenario("bread_island"))
def test_bt_run_view_redraws_a_run_and_refuses_what_is_not_one(name: str, tmp_path: Path, capsys) -> None:
    *_, out = scenario_run(name)
    copy = tmp_path / "run"
    shutil.copytree(out, copy)
    (copy / "view.html").unlink()
    assert main(["view", str(copy)]) == 0
    assert (copy / "view.html").is_file() and str(copy / "view.html") in capsys.readouterr().out
    (copy / "trace.jsonl").unlink()
    assert main(["view", str(copy)]) == 2
    assert "needs trace.jsonl" in capsys.readouterr().err
    assert main(["view", str(tmp_path)]) == 2
    assert "not a run's folder" in capsys.readouterr().err


# -- in Chromium ------------------------------------------------------------------------------


@needs_browser
@pytest.mark.parametrize("name", by_scenario("bread_island", "pour_island", "cut_slip"))
def test_a_run_page_shows_the_tree_the_timeline_and_the_plots_in_chromium(name: str, chromium) -> None:
    report, trace, loaded, out = scenario_run(name)
    _open(chromium, out / "view.html")
    assert browser.console_errors(chromium) == []
    tree = json.loads((out / "tree.json").read_text())
    nodes = chromium.execute_script("return [...document.querySelectorAll('#tree .node')].map(n => n.dataset.node)")
    assert nodes == [n["node"] for n in _walk(tree["root"])]
    statuses = chromium.execute_script(
        "return Object.fromEntries([...document.querySelectorAll('#tree .node')].map(n => [n.dataset.node, n.className]))")
    assert "st-SUCCESS" in statuses[tree["root"]["node"]]  # the root ended in success, and says so
    assert not any("st-FAILURE" in statuses[n["node"]] for n in _walk(tree["root"]) if n["condition"])
    rows = chromium.execute_script("const c = Chart.getChart('timeline'); return c.data.labels.length")
    assert rows == len(run_data(out)["rows"]) > 5
    plots = chromium.execute_script(
        "return [...document.querySelectorAll('canvas.plot')].map(c => [c.id, Chart.getChart(c).data.datasets.length])")
    ids = {p[0] for p in plots}
    assert {"plot-grippers", "plot-clearance"} <= ids and all(n > 0 for _, n in plots)
    assert ("plot-slices" in ids) == bool(report.outcome["slices"]) and ("plot-beads" in ids) == name.startswith("pour")
    checks = chromium.execute_script("return document.querySelectorAll('#expect tbody tr').length")
    assert checks == len(report.expect["checks"])
    if report.failures:
        assert "recovered by retry" in chromium.find_element("id", "failures").text
    if report.faults:
        assert report.faults[0]["what"] in chromium.find_element("id", "faults").text
    assert _not_blank(chromium) > 20


@needs_browser
@pytest.mark.parametrize("name", by_scenario("weisswurst_island"))
def test_clicking_the_timeline_seeks_the_video(name: str, chromium, tmp_path: Path) -> None:
    from cutpour.files.scenario import load_scenario
    from cutpour.world.camera import Recorder, Renderer
    from cutpour.world.scene import World

    *_, out = scenario_run(name)
    run = tmp_path / "run"
    shutil.copytree(out, run)
    loaded = load_scenario(name)
    renderer = Renderer()
    world = World.build(loaded.scenario, loaded.kitchen, loaded.knowledge, show_robot=True,
                        before_bodies=renderer.attach)
    try:  # a second and a half of video: enough to seek in
        recorder = Recorder(world, run / "video.webm", renderer)
        for tick in range(45):
            recorder.tick(tick / 30)
            world.step(1 / 30)
        recorder.close()
    finally:
        world.close()
    write_run_page(run)
    _open(chromium, run / "view.html")
    deadline = time.time() + 10
    while time.time() < deadline and not chromium.execute_script("return document.getElementById('video').readyState >= 1"):
        time.sleep(0.05)
    assert chromium.execute_script("return document.getElementById('video').duration") == pytest.approx(1.5, abs=0.15)
    box = chromium.find_element("id", "timeline")
    from selenium.webdriver.common.action_chains import ActionChains

    # The charts are laid out once the video's size is known, and Chart.js animates its first
    # layout: a click aimed from a layout read before that settles can land on the axis
    # labels (time 0). So wait until the chart area stays put, and judge the seek by where the
    # click really landed, as the page's own handler reads it.
    area_js = "const a = Chart.getChart('timeline').chartArea; return [a.left, a.top, a.width, a.height];"
    area, deadline = None, time.time() + 10
    while time.time() < deadline:
        now = chromium.execute_script(area_js)
        if now == area and not chromium.execute_script(
                "return !!(Chart.animator && Chart.animator.running(Chart.getChart('timeline')))"):
            break
        area = now
        time.sleep(0.2)
    chromium.execute_script("document.getElementById('timeline').addEventListener('click', (e) => { window.clickedX = e.offsetX; });")
    # a click a little in from the left of the plot area: a moment in the first second and a half
    offset = area[0] + 0.08 * area[2] - box.size["width"] / 2, area[1] + 5 - box.size["height"] / 2
    ActionChains(chromium).move_to_element_with_offset(box, *offset).click().perform()
    clicked = chromium.execute_script("return window.clickedX")
    left, width = chromium.execute_script(area_js)[::2]
    assert left < clicked < left + width  # on the plot area, not its labels
    wanted = chromium.execute_script(f"return Chart.getChart('timeline').scales.x.getValueForPixel({clicked})")
    assert wanted > 0.2  # a moment the video has to seek to
    assert chromium.execute_script("return document.getElementById('video').currentTime") == pytest.approx(wanted, abs=0.1)
    assert browser.console_errors(chromium) == []


@needs_browser
@pytest.mark.xdist_group("sweeps")
def test_a_sweep_page_shows_the_rate_the_cases_and_the_map_in_chromium(chromium) -> None:
    summary, folder = small_sweep()
    assert (folder / "view.html").is_file()
    _open(chromium, folder / "view.html")
    assert browser.console_errors(chromium) == []
    met, cases = summary.data["met"], summary.data["cases"]
    assert f"{met}/{cases} met" in chromium.find_element("tag name", "h1").text
    low, high = summary.data["success_interval_95"]
    assert f"{100 * low:.1f}%" in chromium.find_element("id", "rate").text
    links = chromium.execute_script("return [...document.querySelectorAll('#cases tbody a')].map(a => a.getAttribute('href'))")
    assert links == [f"cases/{i:05d}/view.html" for i in range(cases)]  # kept cases: each its own page
    assert all((folder / link).is_file() for link in links)
    points = chromium.execute_script(
        "return Chart.getChart('map').data.datasets.map(d => [d.label, d.data.length])")
    assert ["weisswurst", cases] in points and ["knife", cases] in points  # every case's objects, drawn
    first = chromium.execute_script("return document.querySelector('#cases tbody tr').id")
    chromium.execute_script("document.querySelector('#cases th:nth-child(1)').click()")
    chromium.execute_script("document.querySelector('#cases th:nth-child(1)').click()")  # descending
    assert chromium.execute_script("return document.querySelector('#cases tbody tr').id") == f"case-{cases - 1}" != first
    assert _not_blank(chromium) > 20
    _open(chromium, folder / links[0])  # a case's page, from the sweep's
    assert browser.console_errors(chromium) == []
    assert chromium.execute_script("return document.querySelectorAll('#tree .node').length") > 5


@pytest.mark.xdist_group("sweeps")
def test_bt_run_view_redraws_a_sweep(tmp_path: Path) -> None:
    _, folder = small_sweep()
    copy = tmp_path / "sweep"
    shutil.copytree(folder, copy)
    (copy / "view.html").unlink()
    assert main(["view", str(copy)]) == 0 and (copy / "view.html").is_file()
    data = json.loads(re.search(r'id="data">(.*?)</script>', (copy / "view.html").read_text(), re.S).group(1))
    assert data["kitchen"]["surfaces"]["island"]["height"] == 0.9  # the map's kitchen, from the cases' scenario
    assert all(set(c["placed"]["objects"]) == {"weisswurst", "knife"} for c in data["cases"])
    assert write_sweep_page(copy) == copy / "view.html"
