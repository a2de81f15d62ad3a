"""Pouring beyond the scenarios' expect blocks: the containers' shapes, the tilt's plan, a
pour that misses, the source's own tilt-approach pose, when the tilt stops holding, and tipping
further while beads are left."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from cutpour.faces.cli import main
from cutpour.files.knowledge import Container, Neck
from cutpour.running.scenario_run import RunOptions, run_scenario
from cutpour.files.scenario import builtin_scenarios_dir, load_scenario
from cutpour.world.containers import container_pieces
from cutpour.world.scene import World
from cutpour.planning.pour_feel import GRAVITY_M_S2, PourFeel, WristScale
from cutpour.planning.pour_shape import emptying_angle_deg, flow_angle_deg
from cutpour.planning.pour_geometry import RIM_MARGIN_M, lip_pose, side_direction, tilt_waypoints
from shared_runs import by_scenario, scenario_run

BOTTLE = Container(radius=0.036, height=0.13, wall=0.003, neck=Neck(radius=0.014, height=0.051, shoulder=0.04))


def test_a_bottles_neck_is_open_and_its_shoulder_slopes_to_it() -> None:
    pieces = container_pieces(BOTTLE)
    corners = np.vstack([c for c, _ in pieces])
    top = BOTTLE.height / 2 + BOTTLE.neck.height / 2 - BOTTLE.neck.height  # where the body meets the neck
    # nothing of the bottle inside the neck's bore, all the way down into the body
    bore = BOTTLE.neck.radius - BOTTLE.wall
    for piece, _ in pieces:
        radial = np.hypot(piece[:, 0], piece[:, 1])
        assert radial.max() >= bore * math.cos(math.pi / 8) - 1e-9 or piece[:, 2].max() < top - 0.04
    # the shoulder's inner surface rises towards the neck: 22 mm narrower over its 40 mm
    shoulder = [c for c, _ in pieces[1 + 16:1 + 32]]
    for piece in shoulder:
        low, high = piece[piece[:, 2] < piece[:, 2].mean()], piece[piece[:, 2] > piece[:, 2].mean()]
        assert np.hypot(*high[:, :2].T).min() < np.hypot(*low[:, :2].T).min() - 0.02
    assert corners[:, 2].max() == np.float64(BOTTLE.height / 2 + BOTTLE.neck.height / 2)


def _world(name: str) -> World:
    loaded = load_scenario(name)
    return World.build(loaded.scenario, loaded.kitchen, loaded.knowledge)


def test_a_bottle_over_the_cup_turns_level_comes_down_then_pours_and_a_cup_just_tilts() -> None:
    world = _world("pour_island")
    try:
        target = world.objects["cup2"]
        rim = world.object_pose("cup2").translation[2] + target.half[2]
        for source, expected in (("bottle", ["tilt 90 deg", "lower to pour", "tilt 119 deg"]),
                                 ("cup1", ["tilt 102 deg"])):
            thing = world.objects[source]
            contents = thing.knowledge.contents
            angle = math.radians(flow_angle_deg(thing.knowledge, contents.particles, contents.radius))
            direction = side_direction(world, "right", world.object_pose("cup2"))
            upright = lip_pose(world, thing, target, direction, world.object_pose(source).rotation)
            turns = tilt_waypoints(world, thing, target, direction, angle, upright, world.object_pose(source).rotation)
            assert [what for what, _, _ in turns] == expected
            lip = turns[-1][1].translation
            # poured with the lip over the opening: a bottle's well inside, a wide cup's moved in
            # from beyond the rim (upright, RIM_MARGIN_M out: the two bodies keep the safety
            # margin) to 8 mm inside it
            reach = np.hypot(*(lip - world.object_pose("cup2").translation)[:2])
            if source == "bottle":
                assert reach < target.half[0] - 0.01
            else:
                start = np.hypot(*(upright.translation - world.object_pose("cup2").translation)[:2])
                assert abs(start - target.half[0] - RIM_MARGIN_M) < 1e-6 and abs(reach - target.half[0] + 0.008) < 1e-6
            # poured from Z = height / 5 above the rim, the thesis' offset, whatever the way there
            assert abs(lip[2] - rim - 2 * thing.half[2] / 5) < 1e-6
            if source == "bottle":  # upright, its bottom clears the rim
                assert upright.translation[2] - 2 * thing.half[2] > rim
    finally:
        world.close()


def test_a_pour_that_misses_fails_with_what_it_got(tmp_path: Path) -> None:
    """A cup whose own tilt-approach pose puts its lip 12 cm short of the target: the beads
    land on the worktop, check_pour says so, and the report counts them as spilled."""
    objects = tmp_path / "objects"
    objects.mkdir()
    cup = yaml.safe_load((Path(__file__).parents[1] / "objects" / "cup.yaml").read_text())
    cup["type"] = "short_cup"
    cup["poses"] = {"tilt_approach": {"xyz": [-0.12, 0.0, 0.02]}}
    (objects / "short_cup.yaml").write_text(yaml.safe_dump(cup))
    text = (builtin_scenarios_dir() / "pour_front.yaml").read_text().replace("type: cup, on: island, at: [-0.85",
                                                                            "type: short_cup, on: island, at: [-0.85")
    assert "short_cup" in text
    scenario = tmp_path / "miss.yaml"
    scenario.write_text(text.replace("kitchen: kitchen", f"kitchen: kitchen\nobject_dirs: [{objects}]"))
    report, _, _ = run_scenario(str(scenario), RunOptions(out=tmp_path / "out"))
    assert report.status == "failure" and not report.expect["passed"]
    (pour,) = report.outcome["pours"]
    assert pour["in_target"] == 0.0 and pour["spilled"] > 0.5
    failure = next(f for f in report.failures if f["node"] == "check_pour")
    assert re.fullmatch(r"0 of 60 beads in the cup2 \(0%\), asked 60 \(100%, 57 to 63 will do\); \d+ left in the "
                        r"cup1, \d+ elsewhere", failure["reason"]), failure
    assert failure["recovered_by"] is None


def test_a_tilt_approach_pose_with_a_rotation_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cup = yaml.safe_load((Path(__file__).parents[1] / "objects" / "cup.yaml").read_text())
    cup["poses"] = {"tilt_approach": {"xyz": [-0.05, 0.0, 0.02], "rpy_deg": [0, 10, 0]}}
    path = tmp_path / "cup.yaml"
    path.write_text(yaml.safe_dump(cup))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "the tilt_approach pose is a position" in err and f"{path}:" in err


BEAD_N = 0.002 * GRAVITY_M_S2  # a 2 g bead's weight
CUP_KG = 0.12


class _Flow:
    """A scripted wrist: the beads a source holds over time (a function of seconds), read as the
    sensor reads them (N), with Gaussian noise of ``noise_n`` and a clock the test advances a
    tick at a time."""

    def __init__(self, beads, noise_n: float = 0.0, seed: int = 0) -> None:
        self.beads, self.noise_n, self.now = beads, noise_n, 0.0
        self.rng = np.random.default_rng(seed)

    def read(self) -> float:
        return (CUP_KG + 0.002 * self.beads(self.now)) * GRAVITY_M_S2 + self.rng.normal(0.0, self.noise_n)

    def scale(self) -> WristScale:
        return WristScale(self.read, lambda: self.now, CUP_KG, 0.002)


def _weighed(flow: _Flow, scale: WristScale, seconds: float = 0.3) -> None:
    for tick in range(round(seconds * 30) + 1):
        flow.now = tick / 30
        scale.sample()


def _first_tick(flow: _Flow, scale: WristScale, ticks: range, holds) -> float | None:
    """The first time (s), a tick at a time over ``ticks``, that ``holds()`` says yes after the
    reading of that tick; None if it never does."""
    for tick in ticks:
        flow.now = tick / 30
        scale.sample()
        if holds():
            return flow.now
    return None


def test_the_wrist_counts_the_beads_a_source_holds_and_feels_them_flow() -> None:
    flow = _Flow(lambda t: 60.0 if t < 1.0 else max(0.0, 60.0 - 20.0 * (t - 1.0)))
    scale = flow.scale()
    _weighed(flow, scale)
    feel = PourFeel(scale, None, settle_s=1.0)
    assert feel.weigh(0.0) == pytest.approx(60.0, abs=0.01)
    felt_at = _first_tick(flow, scale, range(10, 60), feel.flowing)
    # one bead gone, read at once (a sensor that reads to a sixth of a bead needs no averaging)
    assert felt_at == pytest.approx(1.0 + 1.0 / 20.0, abs=1.5 / 30)
    assert feel.poured() == pytest.approx(20.0 * (felt_at - 1.0), abs=0.3)


def test_a_flow_that_stops_early_is_called_stopped_after_the_settle_time_with_beads_left() -> None:
    """Beads flow for a second, then none do with 40 left: the hold is called stopped once a
    settle time has passed without a change, and the source does not feel empty (the tilt then
    tips further)."""
    flow = _Flow(lambda t: 60.0 - 20.0 * min(max(t - 0.3, 0.0), 1.0))
    scale = flow.scale()
    _weighed(flow, scale)
    feel = PourFeel(scale, None, settle_s=0.5)
    feel.weigh(0.0)
    feel.hold()
    stopped_at = _first_tick(flow, scale, range(10, 120), feel.stopped)
    last_bead_s, settle_s = 1.3, 0.5
    # not while beads still go, and within a settle time (and a few ticks) of the last one
    assert stopped_at is not None and last_bead_s + settle_s / 2 < stopped_at < last_bead_s + settle_s + 0.1, stopped_at
    assert not feel.empty() and feel.poured() == pytest.approx(20.0, abs=0.3)


def test_a_pour_of_an_amount_ends_before_it_with_what_is_still_coming() -> None:
    """30 asked of 60, flowing at 30 beads a second: enough is called when what has gone and
    what the flow brings in the tail time make 30, not after."""
    flow = _Flow(lambda t: 60.0 - 30.0 * max(t - 0.3, 0.0))
    scale = flow.scale()
    _weighed(flow, scale)
    feel = PourFeel(scale, 30.0, settle_s=1.0)
    feel.weigh(0.0)
    called = _first_tick(flow, scale, range(10, 120), lambda: feel.enough(0.1))
    gone = 30.0 * (called - 0.3)
    assert 30.0 - 3.0 - 1.0 <= gone < 30.0, gone  # three beads still to come at 30/s in 0.1 s


def test_beads_that_leave_two_at_a_time_are_not_taken_for_a_fast_flow() -> None:
    """A trickle of 15 beads a second, as beads leave: two at once every four ticks. Each step
    is 60 beads a second for a tick, and what that would bring in the tail time is six beads:
    the flow is what left over FLOW_WINDOW_S, so enough is called within a bead and a half
    (the tail's) of the 30 asked, not six short."""
    from cutpour.planning.pour_feel import FLOW_WINDOW_S, STOP_MARGIN_BEADS

    flow = _Flow(lambda t: 60.0 - 2.0 * math.floor(max(t - 0.3, 0.0) * 30 / 4))
    scale = flow.scale()
    _weighed(flow, scale)
    feel = PourFeel(scale, 30.0, settle_s=1.0)
    feel.weigh(0.0)
    tail_s = 0.1
    called = _first_tick(flow, scale, range(10, 200), lambda: feel.enough(tail_s))
    assert called is not None
    gone = 60.0 - flow.beads(called)
    assert FLOW_WINDOW_S >= 4 / 30  # the window spans more than the steps' spacing
    assert 30.0 - 15.0 * tail_s - 2.0 - STOP_MARGIN_BEADS <= gone < 30.0, gone


@pytest.mark.parametrize("flows, stops", [
    ([8.0, 3.0, 1.0, 2.0], True),   # one to go; one more flow would bring two, one over or worse
    ([6.0, 3.0, 1.0, 2.0], False),  # three to go: further off than one more flow would be
    ([14.0], False),                # the heap's own first burst says nothing of the next
    ([3.0, 0.0], False),            # a flow felt that brought nothing (a bead rocking over the rim) is none
])
def test_a_tilt_stops_short_when_one_more_flow_would_overshoot_by_more(flows: list, stops: bool) -> None:
    """Beads leave in bursts that the tilt cannot cut short once begun: with 15 asked and what
    ``flows`` brought gone, it stops rather than tip further when that is no further off than
    what the pour's last flows (after its first) would bring (pour_island case 135 of seed 7 had
    stopped 12 short, a flow of nothing taken for the next one's worth)."""
    beads = {"now": 60.0}
    flow = _Flow(lambda t: beads["now"])
    scale = flow.scale()
    _weighed(flow, scale)
    feel = PourFeel(scale, 15.0, settle_s=1.0)
    feel.weigh(0.0)
    tick = 10
    for brought in flows:  # each flow from its mark to its end, as the tilt marks and ends them
        feel.mark()
        beads["now"] -= brought
        for _ in range(10):  # the flow, and the readings until it has ended
            flow.now, tick = tick / 30, tick + 1
            scale.sample()
        feel.flow_ended()
    assert feel.flows == pytest.approx([f for f in flows if f > 0], abs=0.05)
    assert feel.close_enough() == stops


@pytest.mark.parametrize("seed", range(20))
def test_noisy_readings_neither_start_a_flow_nor_end_a_pour_too_soon(seed: int) -> None:
    """A sensor noisy by a bead's weight (the noise fault's 0.02 N) on a source that holds still:
    no reading over three seconds is taken for a flow; then, flowing at 20 beads a second with
    15 asked, enough is not called so soon that, with what the tail time brings, fewer than 12
    will have gone (the tolerance's three beads short)."""
    flow = _Flow(lambda t: 60.0, noise_n=0.02, seed=seed)
    scale = flow.scale()
    _weighed(flow, scale, seconds=1.0)  # still, and tipped short of the flow
    feel = PourFeel(scale, 15.0, settle_s=1.0)
    assert feel.weigh(0.0) == pytest.approx(60.0, abs=1.0)
    assert scale.noise > 0.5  # measured while it was weighed: the filter averages
    assert _first_tick(flow, scale, range(31, 120), lambda: feel.flowing() or feel.enough(0.1)) is None
    flow.beads = lambda t: 60.0 - 20.0 * max(t - 4.0, 0.0)
    called = _first_tick(flow, scale, range(120, 300), lambda: feel.enough(0.1))
    # what will have gone once the two beads of the tail time come: within the tolerance's 3
    assert 20.0 * (called - 4.0) + 20.0 * 0.1 >= 15.0 - 3.0


def _tilt_and_first_out(states: dict, source: str) -> tuple[np.ndarray, int]:
    """The source's tilt from upright over the run (deg, from its pose's quaternion x, y, z, w)
    and the tick at which its first bead left it."""
    xyzw = states[f"{source}.pose"][:, 3:7]
    tilt = np.degrees(np.arccos(np.clip(1 - 2 * (xyzw[:, 0] ** 2 + xyzw[:, 1] ** 2), -1, 1)))
    beads = states[f"{source}.beads"]
    return tilt, int(np.flatnonzero(beads < beads[0])[0])


@pytest.mark.parametrize("name", by_scenario("pour_sink_apart"))
def test_a_pour_by_feel_creeps_to_where_the_beads_flow_and_empties_the_cup(name: str) -> None:
    """pour_sink_apart's cup1, no angle written: the tilt turns fast to 15 degrees short of where
    the shape says its beads flow (102), creeps on until the wrist feels them go, holds while
    they do and ends when the cup feels empty; tilt_back turns it upright from there."""
    report, trace, _, out = scenario_run(name)
    assert report.expect["passed"], (report.expect, report.failures)
    tilt, first_out = _tilt_and_first_out(np.load(out / "states.npz"), "cup1")
    assert 95.0 < tilt[first_out] < 110.0, tilt[first_out]  # where it felt them, near the shape's 102
    assert tilt.max() < 130.0 + 1.0  # never past the most its shape allows
    assert tilt[-1] < 5.0  # upright again, put down
    (pour,) = report.outcome["pours"]
    assert pour["in_target"] >= 0.95 and pour["asked"] == 1.0
    tilted = next(e for e in trace if e["node"].endswith("/tilt") and e["status"] == "SUCCESS")
    assert re.fullmatch(r"60 of 60 beads out by feel, tipped to \d+ deg", tilted["message"]), tilted["message"]


@pytest.mark.parametrize("name", by_scenario("pour_island"))
def test_a_flow_that_stops_with_beads_left_is_tipped_further(name: str) -> None:
    """pour_island's bottle: its beads jam in the neck (under six beads across) when the flow has
    begun; the tilt feels the flow stop with beads left, tips further while they are, up to
    upside down, and all of them reach cup2."""
    report, _, _, out = scenario_run(name)
    assert report.expect["passed"], (report.expect, report.failures)
    tilt, first_out = _tilt_and_first_out(np.load(out / "states.npz"), "bottle")
    assert tilt.max() > tilt[first_out] + 15.0, (tilt.max(), tilt[first_out])  # tipped on after the flow began
    bottle = next(p for p in report.outcome["pours"] if p["source"] == "bottle")
    assert bottle["in_target"] >= 0.95


@pytest.mark.parametrize("name", by_scenario("pour_sink_apart"))
def test_a_source_carried_to_the_pour_is_driven_over_the_other_cup(name: str) -> None:
    """pour_sink_apart takes cup1 at one place and pours at another, 0.4 m along the worktop:
    `carry` lifts cup1 before the base drives, so that, at every moment the base moves with it
    in the gripper, its bottom is over cup2's top by the carry's clearance (held at the height
    it was lifted to, 8 cm, it is at cup2's height: in sweep cases the base could then not stop
    where it pours, the cup it carried within 15 mm of the other)."""
    from cutpour.nodes.navigation import CARRY_CLEARANCE_M

    report, _, _, out = scenario_run(name)
    assert report.expect["passed"], (report.expect, report.failures)
    states = np.load(out / "states.npz")
    base = states["base"]
    driving = np.r_[False, np.linalg.norm(np.diff(base[:, :2], axis=0), axis=1) > 1e-6]
    names = list(states["object_names"])
    carrying = driving & (states["held"] == names.index("cup1")).any(axis=1)
    assert carrying.sum() > 20  # the base drove with it
    bottom = states["cup1.pose"][:, 2] - states["cup1.extents"][:, 2] / 2
    top = states["cup2.pose"][:, 2] + states["cup2.extents"][:, 2] / 2
    assert (bottom[carrying] - top[carrying]).min() > CARRY_CLEARANCE_M - 0.005


class _Holding:
    """A world in which the left gripper holds cup1 with ``beads`` in it."""

    def __init__(self, beads: int) -> None:
        from types import SimpleNamespace

        self.beads = beads
        self.cup = SimpleNamespace(knowledge=SimpleNamespace(shape=SimpleNamespace(container=object())))

    def holding(self, arm: str) -> str | None:
        return "cup1" if arm == "left" else None

    def perceive(self, name: str):  # noqa: ANN201
        return self.cup

    def beads_seen(self, name: str) -> int:
        return self.beads


@pytest.mark.parametrize("beads, pours, refused", [(30, False, True), (0, False, False), (30, True, False)])
def test_a_motion_may_not_tip_a_held_cup_with_beads_in_it(beads: int, pours: bool, refused: bool) -> None:
    """A joint move between two upright poses can swing the gripper through anything: one that
    turns a cup with beads in it 69 degrees is refused, saying so (a path_to then looks for a
    straight way instead); an empty cup may be turned, and a pour's tilt tips it on purpose."""
    import pinocchio as pin

    from cutpour.kinematics import RobotModel
    from cutpour.kinematics.robot import PR2_GRIPPER_FRAMES
    from cutpour.planning.arm import CARRY_TILT_MAX_DEG, Carrying
    from cutpour.planning.state import HeldThing, Memory, PlanningState

    robot = RobotModel.pr2()
    start = robot.parked(robot.neutral())
    gripper = robot.frame_pose(start, PR2_GRIPPER_FRAMES["left"])
    memory = Memory(grasps={"left": HeldThing("cup1", pin.SE3(gripper.rotation.T, np.zeros(3)))})  # upright now
    carrying = Carrying(PlanningState(robot, _Holding(beads), memory), pours=pours)
    end = start.copy()
    end[robot.joint_index("l_wrist_flex_joint")] += 1.2  # rad: 69 degrees
    path = np.linspace(start, end, 30)
    problem = carrying.tipping(path)
    assert (problem is not None) == refused, problem
    if refused:
        assert re.fullmatch(rf"it would tip the cup1 69 deg with 30 beads in it \(at most {CARRY_TILT_MAX_DEG:.0f} "
                            r"deg while carried\)", problem), problem
    assert carrying.tipping(np.linspace(start, start, 5)) is None  # held still, upright


@pytest.mark.parametrize("beads, pours, slowed", [(30, False, True), (0, False, False), (30, True, False)])
def test_a_cup_with_beads_in_it_is_carried_no_faster_than_a_person_carries_one(beads: int, pours: bool,
                                                                                slowed: bool) -> None:
    """A joint move at the arm's pace swings the held cup at over a metre a second, and a turn
    about at that speed throws its beads out (seed 21 of a pour sweep, case 55): with beads in
    it, the move is timed so that the cup goes no faster than CARRY_SPEED_MAX_M_S, through the
    same waypoints; an empty cup, or a pour's tilt, keeps its timing."""
    import pinocchio as pin

    from cutpour.kinematics import RobotModel
    from cutpour.kinematics.robot import PR2_GRIPPER_FRAMES
    from cutpour.kinematics.trajectory import joint_motion
    from cutpour.planning.arm import CARRY_SPEED_MAX_M_S, Carrying
    from cutpour.planning.state import HeldThing, Memory, PlanningState

    robot = RobotModel.pr2()
    start = robot.parked(robot.neutral())
    in_gripper = pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.05]))
    memory = Memory(grasps={"left": HeldThing("cup1", in_gripper)})
    carrying = Carrying(PlanningState(robot, _Holding(beads), memory), pours=pours)
    end = start.copy()
    end[robot.joint_index("l_shoulder_pan_joint")] += 0.8
    end[robot.joint_index("l_elbow_flex_joint")] += 0.5
    fast = joint_motion(robot, start, end, velocity_scale=0.8)

    def speeds(trajectory) -> np.ndarray:
        cup = np.array([(robot.frame_pose(q, PR2_GRIPPER_FRAMES["left"]) * in_gripper).translation
                        for q in trajectory.positions])
        return np.linalg.norm(np.diff(cup, axis=0), axis=1) / np.diff(trajectory.times)

    assert speeds(fast).max() > 2 * CARRY_SPEED_MAX_M_S  # the move as planned
    timed = carrying.gently(fast)
    assert np.array_equal(timed.positions, fast.positions)
    if slowed:
        assert speeds(timed).max() <= CARRY_SPEED_MAX_M_S + 1e-9
        assert timed.duration > fast.duration
    else:
        assert timed is fast


@pytest.mark.parametrize("name", by_scenario("pour_target_far_in"))
def test_a_target_too_far_in_is_put_nearer_the_edge_before_the_pour(name: str) -> None:
    """In pour_target_far_in cup2 is 0.42 m into the island and 0.48 m from its far side, further
    in than a tilt reaches from anywhere along it: the robot first takes cup2 and puts it
    down upright 0.2 m in from the near edge (before it takes cup1, with nothing in it), then
    pours into it there."""
    from cutpour.planning.spots import NEARER_IN_M

    report, _, _, out = scenario_run(name)
    assert report.expect["passed"], (report.expect, report.failures)
    states = np.load(out / "states.npz")
    names = list(states["object_names"])
    held = states["held"]
    cup1_held = np.flatnonzero((held == names.index("cup1")).any(axis=1))
    cup2_held = np.flatnonzero((held == names.index("cup2")).any(axis=1))
    assert len(cup2_held) > 0 and cup2_held.max() < cup1_held.min()  # moved first, then the pour
    near_edge = -0.68
    start, end = states["cup2.pose"][0, :3], states["cup2.pose"][-1, :3]
    assert abs((near_edge - end[0]) - NEARER_IN_M) < 0.02  # put down where the resolver chose
    assert np.linalg.norm(end[:2] - start[:2]) > 0.15
    x, y = states["cup2.pose"][-1, 3:5]  # its quaternion's x and y: the axis from the vertical
    tilt_deg = math.degrees(math.acos(min(1.0, 1 - 2 * (x ** 2 + y ** 2))))
    assert tilt_deg < 3.0, tilt_deg  # put down upright
    (pour,) = report.outcome["pours"]
    assert pour["in_target"] >= 0.9


@pytest.mark.parametrize("name", by_scenario("pour_torso_raised"))
def test_a_pour_that_empties_only_with_the_torso_up_raises_it_first(name: str) -> None:
    """In pour_torso_raised no pour at the torso's 0.2 m can tip cup1 far enough to empty it
    (every arm and place tried reaches the tilt, not the tip past it): the resolver plans the
    pour with the torso at its top, the tree raises it before taking the cup, no faster than
    its speed limit, and the whole cup is poured."""
    from cutpour.kinematics import PR2_TORSO, RobotModel

    report, trace, _, out = scenario_run(name)
    assert report.expect["passed"], (report.expect, report.failures)
    resolved = next(e for e in trace if e["node"].endswith("any_arm_or_side") and e["status"] == "SUCCESS")
    assert "the torso raised to 0.31 m" in resolved["message"]
    states = np.load(out / "states.npz")
    torso = states["q"][:, list(states["joint_names"]).index(PR2_TORSO)]
    assert torso[0] == pytest.approx(0.2) and torso[-1] == pytest.approx(0.31, abs=1e-4)
    names = list(states["object_names"])
    taken = np.flatnonzero((states["held"] == names.index("cup1")).any(axis=1)).min()
    assert torso[taken] == pytest.approx(0.31, abs=1e-4)  # raised before the cup is taken
    speed = np.abs(np.diff(torso)) / np.maximum(np.diff(states["t"]), 1e-9)
    robot = RobotModel.pr2()
    limit = robot.model.velocityLimit[robot.model.joints[robot.model.getJointId(PR2_TORSO)].idx_v]
    assert speed.max() <= limit * 1.01
    (pour,) = report.outcome["pours"]
    assert pour["in_target"] >= 0.9


def test_a_cup_no_arm_motion_lifts_is_lifted_with_the_torso(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """An arm that took a cup at the end of its reach may be raised as high as it goes (the
    shoulder lift at its limit: pour_island case 134 of seed 7, "lift the cup1 4 cm to carry
    it: ... out of reach" on every line and joint move): `carry` then raises the torso by
    what the lift needs, the arm as it is. Here every arm motion of the carry is refused, as
    there."""
    from cutpour.kinematics import PR2_TORSO
    from cutpour.nodes.motion import NodeFailure, Segment
    from cutpour.nodes.navigation import CARRY_CLEARANCE_M, Carry

    def refused(self, arm, frame, goal, what, *args, **options):  # noqa: ANN001, ANN202
        def plan(positions: np.ndarray) -> None:
            raise NodeFailure(f"{what}: waypoint 1/4 of the motion is out of reach")

        return Segment(what, plan)

    monkeypatch.setattr(Carry, "line_to", refused)
    monkeypatch.setattr(Carry, "move_to", refused)
    (tmp_path / "take_and_carry.yaml").write_text("""
name: take_and_carry
params:
  object: {required: true, type: object}
root:
  sequence:
    children:
      - subtree: {tree: pick_up, with: {object: $object, arm: right}}
      - carry: {arm: right}
""")
    scenario = tmp_path / "case.yaml"
    scenario.write_text("""
name: carried_with_the_torso
kitchen: kitchen
robot: {base: {xy: [-1.937, 1.0584], yaw_deg: 0}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-1.45, 0.85]}
  cup2: {type: cup, on: island, at: [-1.42, 1.15], contents: {particles: 0, radius: 0.003}}
task: {tree: take_and_carry.yaml, with: {object: cup1}}
expect: {status: success}
""")
    report, trace, _ = run_scenario(str(scenario), RunOptions(out=tmp_path / "out"))
    assert report.expect["passed"], (report.expect, report.failures)
    (carried,) = [e["message"] for e in trace if e["node"] == "take_and_carry/carry" and e["status"] == "SUCCESS"]
    assert re.fullmatch(r"lifted the cup1 \d+ cm with the torso", carried), carried
    states = np.load(tmp_path / "out" / "states.npz")
    torso = states["q"][:, list(states["joint_names"]).index(PR2_TORSO)]
    bottom = states["cup1.pose"][:, 2] - states["cup1.extents"][:, 2] / 2
    top = states["cup2.pose"][:, 2] + states["cup2.extents"][:, 2] / 2
    rise = torso[-1] - torso[0]
    assert rise > 0.01, rise
    # the cup rose with the torso (from where the pick-up left it), to its clearance over the
    # other cup
    start = np.flatnonzero(torso > torso[0] + 1e-6).min() - 1
    assert bottom[-1] - bottom[start] == pytest.approx(rise, abs=2e-3)
    assert bottom[-1] - top[-1] == pytest.approx(CARRY_CLEARANCE_M, abs=2e-3)


def test_a_pour_planned_again_with_the_source_in_hand_raises_the_torso_if_only_that_empties_it() -> None:
    """cup2 at the sink area's far edge is moved nearer, and a pour from its left is found to
    empty cup1 with the grasp planned; with cup1 in the hand as it was really taken, no side
    can tip it far enough at the torso's 0.2 m (the tip to empty it 4 mm out of reach): the
    pour planned over cup2 raises the torso and empties it, where it had poured 55% (pour_sink
    case 142 of seed 7). resolve_pour asked again from the states the run's robot was in as it
    planned the pour with cup2 nearer, and as it planned again over cup2 (tests/states/)."""
    from planning_states import resolved

    before = resolved("planned_with_the_target_nearer")  # planned before the take: no need
    assert (before["torso"], before["pour"].side) == (0.2, "left")
    again = resolved("replanned_with_the_torso_raised")
    assert again["torso"] == 0.31 and again["held"] is True


def test_a_source_is_tilted_back_to_where_its_tilt_began() -> None:
    """cup1 poured into cup2 from the arm's end of reach: the pose upright worked out again
    from the hand after the tip was 0.2 mm beyond where the tilt had begun, and no arm
    configuration reached it ("tilt back: unreachable with the right arm (... 0.3 mm and 0.02
    deg remain after 400 iterations and 28 restarts)"), 98% poured. `tilt_back` now goes back to
    the arm's joints where the tilt began (pour_sink case 62 of seed 2): planned again from the
    state the run's robot was in as tilt_back began (tests/states/)."""
    from planning_states import motions

    went, _ = motions("tilted_back_to_where_it_began")
    assert went == [("tilt back", "Line")]


def test_a_source_that_keeps_the_base_from_its_place_is_poured_from_another() -> None:
    """cup1 taken at the island's far end and carried to pour into cup2, 0.12 m from the edge:
    held high over it as it is carried, the arm would come within 15 mm of cup2 at the place
    planned with the arms parked ("the base cannot stand at [-0.32, 1.04]"). Another place is
    found with the arms as they hold it, and the base drives there (pour_island case 54 of
    seed 1): asked of the base planner and of resolve_pour from the states the run's robot was
    in as to_the_pour and where_to_pour_it began (tests/states/)."""
    from planning_states import base_path_to, resolved, restored

    from cutpour.kinematics import MotionError

    _, first, _ = restored("pour_place_blocked")
    with pytest.raises(MotionError, match=r"the base cannot stand at \[-0\.32, 1\.04\] .* within 15 mm of the cup2"):
        base_path_to("pour_place_blocked", first["pose"])
    again = resolved("pour_planned_again")
    stand = again["stand"]
    assert stand != first["pose"] and again["held"] is True and again["pour_arm"] == "left"
    assert len(base_path_to("pour_planned_again", stand)) >= 2


def test_where_a_container_begins_to_pour_and_how_far_it_tips_come_from_its_shape() -> None:
    """No angle written: a cup's 60 beads reach its lip at 82 deg, as a liquid as much as they
    take up would, and flow 20 deg later (REPOSE_DEG); fuller, sooner; a wide low bowl sooner
    than the cup; nothing stays below the lip of a cup past 90 deg, and a bottle, whose neck is
    under six beads across, is tipped as far as upside down. Knowledge overrides both."""
    from cutpour.files.knowledge import Container, ObjectKnowledge, PourKnowledge, Shape
    from cutpour.planning.pour_shape import REPOSE_DEG, held_below_lip

    def knowledge(container: Container, pour: PourKnowledge | None = None) -> ObjectKnowledge:
        return ObjectKnowledge(type="x", shape=Shape(container=container), mass=0.1, affordances=["pour_from"],
                               pour=pour)

    cup = Container(radius=0.041, height=0.089, wall=0.004)
    assert held_below_lip(cup, 0.0) > held_below_lip(cup, 45.0) > held_below_lip(cup, 85.0) > 0.0
    assert held_below_lip(cup, 91.0) == 0.0
    flow = flow_angle_deg(knowledge(cup), 60, 0.003)
    assert flow == pytest.approx(82.0 + REPOSE_DEG, abs=1.0)
    assert flow_angle_deg(knowledge(cup), 600, 0.003) < flow - 20.0  # ten times as many: much sooner
    bowl = Container(radius=0.043, height=0.055, wall=0.004)
    assert flow_angle_deg(knowledge(bowl), 60, 0.003) < flow
    assert 100.0 < emptying_angle_deg(knowledge(cup), 0.003) < 140.0
    bottle = Container(radius=0.036, height=0.13, wall=0.003, neck={"radius": 0.014, "height": 0.051, "shoulder": 0.04})
    assert emptying_angle_deg(knowledge(bottle), 0.003) == 180.0
    assert emptying_angle_deg(knowledge(bottle), 0.001) < 180.0  # fine sand runs out of the same neck
    given = knowledge(cup, PourKnowledge(angle_deg=95.0, max_angle_deg=150.0))
    assert flow_angle_deg(given, 60, 0.003) == 95.0 and emptying_angle_deg(given, 0.003) == 150.0


def test_the_report_reads_what_was_asked_from_the_plan_the_tilt_ran() -> None:
    """cup1 tilted into cup2 for half of it, then (planned again) into cup3 for a quarter, its
    beads mostly in cup2: the pour into cup2 was asked for half, not the last tilt's quarter; a
    pour whose target no tilt planned reads the last tilt of its source, and none, all of it."""
    from cutpour.running.report import with_asked

    trace = [{"node": "pour/tilt", "data": {"source": "cup1", "target": "cup2", "asked": 0.5}},
             {"node": "pour/tilt", "data": {"source": "cup1", "target": "cup3", "asked": {"particles": 10}}}]
    pour = {"source": "cup1", "target": "cup2", "particles": 40, "in_target": 0.45}
    assert with_asked([pour], trace)[0]["asked"] == 0.5 and with_asked([pour], trace)[0]["error"] == -0.05
    assert with_asked([{**pour, "target": "bowl"}], trace)[0]["asked"] == 0.25  # 10 of its 40 beads
    assert with_asked([{**pour, "source": "cup4"}], trace)[0]["asked"] == 1.0
