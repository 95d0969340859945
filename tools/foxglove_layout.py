"""Generate foxglove/capture.layout.json: a Foxglove layout for capture's MCAP artifacts (optional tool).

Needs the `foxglove-sdk` package (its `foxglove.layouts` writes valid layout JSON): the project's `layout`
extra (`pip install -e '.[layout]'`), or any venv that has it, e.g.

    python -m venv /tmp/fxvenv && /tmp/fxvenv/bin/pip install foxglove-sdk
    /tmp/fxvenv/bin/python tools/foxglove_layout.py            # rewrites foxglove/capture.layout.json

The shipped layout's joint panels are the dual UR5's (6 + 6 joints). For a robot file's robot (its joints by
name and count), run it where capturecli is installed too:

    .venv/bin/python tools/foxglove_layout.py --robot valkyrie -o valkyrie.layout.json

The generated JSON is committed; tests/replay/test_foxglove_layout.py checks that every topic and field it
plots exists in artifacts the stages write.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import foxglove.layouts as fl

OUT = Path(__file__).resolve().parents[1] / "foxglove" / "capture.layout.json"
XYZ = ("x", "y", "z")


def series(value: str, label: str, color: str | None = None, style: str | None = None) -> fl.PlotSeries:
    return fl.PlotSeries(value=value, label=label, color=color, line_style=style, timestamp_method="receiveTime")


def plot(title: str, paths: list[fl.PlotSeries], y_label: str) -> fl.PlotPanel:
    return fl.PlotPanel(title=title, config=fl.PlotConfig(paths=paths, y_axis_label=y_label, show_legend=True,
                                                          legend_display="top", is_synced=True))


def split(direction: str, *items: tuple[float, fl.Content]) -> fl.SplitContainer:
    return fl.SplitContainer(direction=direction, items=[fl.SplitItem(proportion=p, content=c) for p, c in items])


def tabs(*items: tuple[str, fl.Content]) -> fl.TabContainer:
    return fl.TabContainer(tabs=[fl.TabItem(title=t, content=c) for t, c in items])


def scene_3d() -> fl.ThreeDeePanel:
    """3D: every frame on /tf (box, platform, palms, obstacles) and their shapes on /scene, in `world`."""
    return fl.ThreeDeePanel(title="capture (world frame)", config=fl.ThreeDeeConfig(
        fixed_frame="world", follow_tf="world", follow_mode="follow-none",
        scene=fl.BaseRendererSceneSettings(transforms=fl.BaseRendererTransforms(show_label=True, axis_size=0.08)),
        topics={"/scene": fl.BaseRendererSceneUpdateTopicSettings(visible=True)},
        camera_state=fl.ThreeDeeCameraState(distance=2.6, perspective=True, phi=60.0, theta_offset=35.0,
                                            target=(0.0, 0.3, 0.6))))


def force_plots() -> fl.SplitContainer:
    relative = plot("relative force along the master palm normal (frame a; squeeze = -F_r,z)", [
        series("/sim/relative_force.f_rd[2]", "desired F_rd,z (N)", "#222222", "dashed"),
        series("/sim/relative_force.f_r[2]", "actual F_r,z (N)", "#d62728"),
    ], "N")
    palms = plot("palm forces (sensed)", [
        series("/sim/wrenches.left_peak_force_n", "left palm peak |f| (N)", "#1f77b4"),
        series("/sim/wrenches.right_peak_force_n", "right palm peak |f| (N)", "#ff7f0e"),
        series("/sim/wrenches.left_measured[2]", "left palm normal force (N)", "#1f77b4", "dotted"),
        series("/sim/wrenches.right_measured[2]", "right palm normal force (N)", "#ff7f0e", "dotted"),
    ], "N")
    tracking = plot("box tracking error (actual - desired centroid)", [
        series("/sim/errors.box_position_error_norm_m", "|error| (m)", "#2ca02c"),
        *[series(f"/sim/errors.box_position_error_m[{k}]", f"error {c} (m, world)") for k, c in enumerate(XYZ)],
    ], "m")
    phase = fl.StateTransitionsPanel(title="phase (0 pre-contact, 1 approach, 2 squeeze, 3 post-contact)",
                                     config=fl.StateTransitionsConfig(paths=[fl.StateTransitionsSeries(
                                         value="/sim/joints.phase", label="phase")], is_synced=True))
    return split("column", (3, relative), (3, palms), (3, tracking), (1, phase))


UR5_JOINTS = {arm: [f"{arm} joint {j + 1}" for j in range(6)] for arm in ("left", "right")}


def joint_plots(topic: str, field: str, unit: str, joints: dict[str, list[str]]) -> fl.SplitContainer:
    """One panel per arm, a series per joint (q index: the left arm's joints, then the right's)."""
    first = {"left": 0, "right": len(joints["left"])}
    return split("column", *[(1, plot(f"{arm} arm {field} ({topic})", [
        series(f"{topic}.{field}[{first[arm] + j}]", f"{name} ({unit})") for j, name in enumerate(joints[arm])],
        unit)) for arm in ("left", "right")])


def postcontact_plots() -> fl.SplitContainer:
    pos = plot("object position in frame P (post-contact trajectory)", [
        series(f"/post/trajectory.x[{k}]", f"{c} (m)") for k, c in enumerate(XYZ)], "m")
    forces = plot("palm forces on the object (frame O)", [
        series(f"/post/trajectory.wrench_{arm}_object[{k}]", f"{arm} f_{c} (N)",
               style="dashed" if arm == "right" else None)
        for arm in ("left", "right") for k, c in enumerate(XYZ)], "N")
    ramp = plot("desired squeeze in the contact phase",
                [series("/post/squeeze_ramp.squeeze_force_n", "squeeze (N)")], "N")
    return split("column", (1, pos), (1, forces), (1, ramp))


def layout(joints: dict[str, list[str]] = UR5_JOINTS) -> fl.Layout:
    right = tabs(("forces & tracking", force_plots()),
                 ("joints (simulation)", joint_plots("/sim/joints", "q_rad", "rad", joints)),
                 ("joints (plan)", joint_plots("/plan/joints", "q_rad", "rad", joints)),
                 ("post-contact", postcontact_plots()),
                 ("events", fl.RawMessagesPanel(title="events", config=fl.RawMessagesConfig(
                     topic_path="/sim/events", expansion="all"))))
    return fl.Layout(content=split("row", (1.1, scene_3d()), (1, right)))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", help="a robot file or shipped robot name: its joints in the joint panels")
    ap.add_argument("-o", "--output", type=Path, default=None, help=f"layout to write (default {OUT})")
    args = ap.parse_args()
    joints = UR5_JOINTS
    if args.robot:
        from capturecli.robot.stage_model import dual_arm_of_robot_file

        arms = dual_arm_of_robot_file(args.robot)
        joints = {arm: list(arms.joint_names[arm]) for arm in ("left", "right")}
    out = args.output or OUT
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(layout(joints).to_json() + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
