"""Post-contact scenarios that are not shipped but are benchmarked and tested: contact points that do not
face each other (a structural infeasibility: no force or position limit fixes it)."""

from __future__ import annotations

from pathlib import Path

from capturecli.scenario import Scenario, scenario_from_text

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
FACES = {"paper_fig8_f30_s1": ('"-y"', '"+y"'), "paper_va_5kg": ('"-x"', '"+x"')}


def with_contact_points(name: str, left_m: str, right_m: str, mu: float | None = None) -> str:
    """A shipped scenario's YAML with the palms' contact points (frame O) set, and optionally the friction."""
    text = (SCENARIOS / f"{name}.yaml").read_text()
    for arm, face, point in (("left", FACES[name][0], left_m), ("right", FACES[name][1], right_m)):
        old = f"{arm}: {{face: {face}}}"
        if old not in text:
            raise ValueError(f"{name}: no {old!r} to replace")
        text = text.replace(old, f"{arm}: {{face: {face}, point_m: {point}}}")
    if mu is not None:
        text = text.replace("friction: {mu: 0.75,", f"friction: {{mu: {mu},")
    return text


def off_centre_vb_text() -> str:
    """Issue 13's case: V-B (20 kg at 1 m/s, no gravity, palms on the -y/+y faces) with the contacts at
    z = -0.012 and +0.044 m and a design friction of 0.255 (mu 0.51 over the margin 2)."""
    return with_contact_points("paper_fig8_f30_s1", "[0.0, -0.1, -0.012]", "[0.0, 0.1, 0.044]", mu=0.51)


def sideways_va_text() -> str:
    """Constructed: the default lift (gravity on, palms on the -x/+x faces) with the contact points 0.1 m apart
    across the box (y = -0.05 and +0.05 m): the squeeze turns the box about the vertical, and friction, which
    also holds the weight, cannot turn it back however hard the palms press."""
    return with_contact_points("paper_va_5kg", "[-0.125, -0.05, 0.0]", "[0.125, 0.05, 0.0]")


def structural_cases() -> dict[str, Scenario]:
    return {"off-centre V-B": scenario_from_text(off_centre_vb_text()),
            "sideways V-A": scenario_from_text(sideways_va_text())}
