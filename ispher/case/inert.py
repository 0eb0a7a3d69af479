"""Case options that a case sets but that have no effect in it: one warning each.

Many keys only matter together with another one: the clump shift only at ``ppe.alpha = 0``,
the density source's options only where the density term has a weight, the hierarchy's reuse
only with a multigrid preconditioner. A value given for such a key while the key it depends on
switches it off changes nothing in the run (the step never reads it), so a sweep over it would
run the same case many times. ``inert_options`` names each of them, with the reason.

A key is reported only when its value differs from the schema's default, so a resolved
``case.yaml`` (every key written out) read back gives the same warnings as the file it came from.
These are warnings, not errors: a sweep may vary a key that is inert in some of its members.

Every rule here states what ``ispher.step.ISPHStep`` and ``ispher.ppe.solver.PPESolver`` do;
``tests/test_inert_options.py`` runs each rule's case with and without the key and asserts the
same state bit for bit (and that the key does change the state where the rule does not hold).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .schema import ALPHA_GIVEN, Case

__all__ = ["InertOption", "inert_options"]


@dataclass(frozen=True)
class InertOption:
    """A key whose given value has no effect, and why."""

    key: str
    value: Any
    reason: str

    def __str__(self) -> str:
        value = ("true" if self.value else "false") if isinstance(self.value, bool) else repr(self.value)
        return f"{self.key} = {value} has no effect: {self.reason}"


def _shift_rates_off(c: Case) -> str | None:
    if c.shifting.constant == 0.0 and c.shifting.at_rest == 0.0:
        return "the constant-rate shift is off (shifting.constant = 0 and shifting.at_rest = 0)"
    return None


def _clump_off(c: Case) -> str | None:
    if c.ppe.alpha != 0.0:
        return "the clump shift acts only at ppe.alpha = 0"
    if c.shifting.clump == 0.0:
        return "shifting.clump = 0 (the clump shift is off)"
    return _shift_rates_off(c)


def _density_term_off(c: Case) -> str | None:
    if c.ppe.alpha == 0.0:
        return "ppe.alpha = 0: the density term has no weight in the source"
    return None


def _expansion_unused(c: Case) -> str | None:
    if c.ppe.density_source == "full":
        return "ppe.density_source = 'full' counts every density deficit"
    return _density_term_off(c)


def _no_multigrid(c: Case) -> str | None:
    if c.ppe.preconditioner == "none":
        return "ppe.preconditioner = 'none' builds no multigrid hierarchy"
    return None


def _no_reuse(c: Case) -> str | None:
    if c.ppe.amg_reuse_steps <= 1:
        return "ppe.amg_reuse_steps = 1 sets the hierarchy up afresh every step"
    return _no_multigrid(c)


def _not_ghost(c: Case) -> str | None:
    if c.free_surface.model != "ghost":
        return f"the re-solves belong to the ghost model; free_surface.model = {c.free_surface.model!r}"
    return None


def _no_spray(c: Case) -> str | None:
    if c.free_surface.spray_support == 0.0:
        return "free_surface.spray_support = 0: no particle is spray"
    return None


def _rest_shift_off(c: Case) -> str | None:
    if c.shifting.at_rest == 0.0:
        return "shifting.at_rest = 0 (the rest shift and its gate are off)"
    return None


def _velocity_shift_off(c: Case) -> str | None:
    if c.shifting.velocity == 0.0:
        return "shifting.velocity = 0 (the velocity-scaled shift is off)"
    return None


def _no_speed_scale(c: Case) -> str | None:
    if c.shifting.velocity == 0.0:
        return _velocity_shift_off(c)
    if c.shifting.velocity_scale != "speed":
        return "shifting.velocity_scale = 'strain' (the velocity-scaled shift reads the strain rate, not the speed)"
    return None


def _all_shifts_off(c: Case) -> str | None:
    if _shift_rates_off(c) and _velocity_shift_off(c):
        return "every shift is off (shifting.constant, at_rest and velocity are 0)"
    return None


def _no_laminar_term(c: Case) -> str | None:
    if c.physics.viscosity == "none" and c.porous is None:  # the Darcy drag of a porous zone reads it too
        return "physics.viscosity = 'none' applies no laminar viscosity (nor its time-step limit), and no " \
               "porous zone's drag reads it"
    return None


def _inviscid(c: Case) -> str | None:
    if c.physics.viscosity == "none" or c.fluid.viscosity == 0.0:
        return "there is no laminar viscosity (physics.viscosity = 'none' or fluid.viscosity = 0), the only " \
               "term that reads it"
    return None


def _alpha_given(c: Case) -> str | None:
    if c.ppe.alpha_auto is not None and c.ppe.alpha_source == ALPHA_GIVEN:
        return f"ppe.alpha is given as a number ({c.ppe.alpha:g}); alpha_auto is read only with ppe.alpha: auto"
    return None


#: (section, key, the reason it has no effect in this case, or None when it has one)
RULES: tuple[tuple[str, str, Callable[[Case], str | None]], ...] = (
    ("ppe", "density_source", _density_term_off),
    ("ppe", "density_expansion", _expansion_unused),
    ("ppe", "amg_reuse_steps", _no_multigrid),
    ("ppe", "smoother", _no_multigrid),
    ("ppe", "amg_rebuild_ratio", _no_reuse),
    ("ppe", "alpha_auto", _alpha_given),
    ("free_surface", "clamp_passes", _not_ghost),
    ("free_surface", "spray_cfl", _no_spray),
    ("shifting", "near_surface", _shift_rates_off),
    ("shifting", "clump", _clump_off),
    ("shifting", "clump_distance", _clump_off),
    ("shifting", "rest_speed", _rest_shift_off),
    ("shifting", "rest_memory", _rest_shift_off),
    ("shifting", "velocity_scale", _velocity_shift_off),
    ("shifting", "velocity_near_surface", _velocity_shift_off),
    ("shifting", "velocity_memory", _no_speed_scale),
    ("shifting", "kernel_h", _all_shifts_off),
    ("boundaries", "no_slip", _inviscid),
    ("fluid", "viscosity", _no_laminar_term),
)


def inert_options(case: Case) -> list[InertOption]:
    """The keys of ``case`` set away from their default that have no effect in it (see the module)."""
    out = []
    for section_name, key, reason_of in RULES:
        section = getattr(case, section_name)
        value = getattr(section, key)
        default = type(section).model_fields[key].default
        if value == default:
            continue
        reason = reason_of(case)
        if reason is not None:
            out.append(InertOption(f"{section_name}.{key}", value, reason))
    return out
