"""The case-file schema: one typed, frozen, documented tree of every key ispher reads.

Units are SI. Every field has a default (or is required) and a description that names
its unit and allowed range; the numeric bounds are pydantic constraints, and the
"Allowed:" text of each description is generated from those same constraints so the
two cannot drift apart. Lists in the YAML file become tuples here so that a ``Case``
is immutable all the way down (and hashable while ``provenance`` is unset).

Field validation is pydantic's; the geometric consistency checks (walls crossing,
fluid outside the tank, probes away from walls, ...) are ``check_semantics`` at the
bottom of this module. The loader (``load.py``) runs both and turns every problem into
one ``CaseError``; constructing ``Case(...)`` directly runs both too and raises
pydantic's ``ValidationError``.
"""
from __future__ import annotations

import math
import textwrap
import types
import typing
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import (
    BaseModel, BeforeValidator, ConfigDict, Field, ValidationInfo, field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError, PydanticUndefined

__all__ = [
    "Case", "Fluid", "Particles", "Tank", "Wall", "FluidBlock", "Geometry", "Boundaries",
    "Physics", "Turbulence", "PPE", "AlphaAuto", "FreeSurface", "Shifting", "Time", "Output", "Guards", "Probe",
    "Waves", "Solitary", "Porous", "PorousZone", "PorousInterface", "Absorbing", "Absorber", "Paddle", "Goring", "PaddleSeries", "PROBE_KEYS", "Structure",
    "structure_points",
    "describe_schema", "wall_polylines", "check_semantics", "format_loc", "Loc",
]

Loc = tuple[Union[str, int], ...]
"""A key path into the case: ``("probes", 0, "position")`` is ``probes[0].position``."""

# Context flag: the loader runs the semantic checks itself (with file/--set sources).
SKIP_SEMANTICS = "ispher_skip_semantics"


# --------------------------------------------------------------------------- types
def _not_bool_number(v: Any) -> Any:
    # pydantic's lax mode reads true/false as 1/0; in a case file that is a mistake.
    if isinstance(v, bool):
        raise PydanticCustomError("bool_not_number", "a boolean is not a number")
    return v


def _not_bool_int(v: Any) -> Any:
    if isinstance(v, bool):
        raise PydanticCustomError("bool_not_int", "a boolean is not an integer")
    return v


def _false_is_none(v: Any) -> Any:
    # YAML 1.1 reads off / no / false as False: for a switch that means "none"
    return "none" if v is False else v


def _false_is_off(v: Any) -> Any:
    # the same, for a switch whose "none" is spelt "off"
    return "off" if v is False else v


Real = Annotated[float, BeforeValidator(_not_bool_number)]
Integer = Annotated[int, BeforeValidator(_not_bool_int)]
# Constraints go before the validator so the JSON schema shows minimum/maximum.
PositiveReal = Annotated[float, Field(gt=0), BeforeValidator(_not_bool_number)]
Vec2 = tuple[Real, Real]
LayerCount = Annotated[int, Field(ge=1, le=10), BeforeValidator(_not_bool_int)]


def _num(x: float) -> str:
    return f"{x:g}"


def _allowed_from(c: dict[str, Any]) -> str | None:
    lo = ("ge", c["ge"]) if "ge" in c else ("gt", c["gt"]) if "gt" in c else None
    hi = ("le", c["le"]) if "le" in c else ("lt", c["lt"]) if "lt" in c else None
    sym = {"ge": ">=", "gt": ">", "le": "<=", "lt": "<"}
    if lo and hi:
        if lo[0] == "ge" and hi[0] == "le":
            return f"{_num(lo[1])}..{_num(hi[1])}"
        return f"{sym[lo[0]]} {_num(lo[1])} and {sym[hi[0]]} {_num(hi[1])}"
    if lo:
        return f"{sym[lo[0]]} {_num(lo[1])}"
    if hi:
        return f"{sym[hi[0]]} {_num(hi[1])}"
    return None


def _field(default: Any = PydanticUndefined, doc: str = "", *, unit: str | None = None,
           allowed: str | None = None, default_factory: Any = None, **constraints: Any) -> Any:
    """A pydantic Field whose description carries the unit and the allowed range.

    ``allowed`` defaults to text generated from the ge/gt/le/lt constraints; unit and
    allowed are also kept in the JSON schema (``unit``, ``allowed``) for error hints.
    """
    allowed = allowed or _allowed_from(constraints)
    text = doc.strip()
    if unit:
        text += f" Unit: {unit}."
    if allowed:
        text += f" Allowed: {allowed}."
    extra = {k: v for k, v in (("unit", unit), ("allowed", allowed)) if v}
    kw: dict[str, Any] = dict(description=text, json_schema_extra=extra or None, **constraints)
    if default_factory is not None:
        return Field(default_factory=default_factory, **kw)
    return Field(default, **kw)


class _Model(BaseModel):
    model_config = ConfigDict(
        extra="forbid", frozen=True, allow_inf_nan=False, coerce_numbers_to_str=True,
    )


# --------------------------------------------------------------------------- sections
class Fluid(_Model):
    """Fluid properties."""

    density: Real = _field(1000.0, "Rest density rho0 of the fluid.", unit="kg/m3", gt=0)
    viscosity: Real = _field(
        1.0e-6, "Kinematic viscosity nu (used when physics.viscosity is 'laminar').",
        unit="m2/s", ge=0)
    gravity: Vec2 = _field((0.0, -9.81), "Gravitational acceleration [gx, gy].", unit="m/s2")

    @property
    def gravity_scale(self) -> float:
        """|g| (m/s2) of the scales sqrt(g H) and sqrt(H/g); 9.81 for a case without gravity."""
        return float(np.linalg.norm(self.gravity)) or 9.81


class Particles(_Model):
    """Particle resolution."""

    spacing: Real = _field(
        ..., "Initial particle spacing D0 (fluid particles start on a square lattice).",
        unit="m", gt=0)
    smoothing_ratio: Real = _field(
        1.3, "Smoothing length over particle spacing, h/D0; the kernel support is 2h.",
        ge=1.0, le=2.0)
    jitter: Real = _field(
        0.0, "Random start offset of every fluid particle, uniform in [-jitter, +jitter] x D0 in "
        "each coordinate (0: the exact lattice). Runs that differ only in particles.jitter_seed "
        "are an ensemble (`ispher ensemble CASE --members 8` sets both), whose mean and spread "
        "measure a chaotic quantity such as an impact peak.", unit="D0", ge=0.0, le=0.25)
    jitter_seed: Integer = _field(
        0, "Seed of the random generator of particles.jitter (numpy's default_rng).", ge=0)


class Tank(_Model):
    """Open-top rectangular tank with its inner lower-left corner at (0, 0)."""

    length: Real = _field(..., "Inner length of the tank; the floor runs from (0, 0) to "
                          "(length, 0).", unit="m", gt=0)
    height: Real = _field(..., "Height of the side walls; the top is open.", unit="m", gt=0)


class Wall(_Model):
    """A named solid boundary given as a polyline."""

    name: str = _field(..., "Name of the wall, unique among walls ('tank' is reserved when "
                       "geometry.tank is given).", min_length=1, allowed="a non-empty name")
    points: tuple[Vec2, ...] = _field(
        ..., "Vertices [[x0, y0], [x1, y1], ...] of the polyline; the fluid lies to the LEFT "
        "of the direction of travel (walk the fluid's boundary counter-clockwise).",
        unit="m", min_length=2, allowed="at least 2 points")


class FluidBlock(_Model):
    """A rectangle filled with fluid particles at the start.

    Parts of a block on the solid side of a wall (e.g. under a sloping beach) are the
    builder's to drop; a block must still lie inside the tank, if there is one.
    """

    name: str = _field("fluid", "Name of the block (for logs).")
    origin: Vec2 = _field(..., "Lower-left corner [x, y] of the block.", unit="m")
    size: tuple[PositiveReal, PositiveReal] = _field(
        ..., "Width and height [w, h] of the block, each at least 2 * particles.spacing.",
        unit="m", allowed="each > 0")


class Structure(_Model):
    """A rectangular block standing on a sloping wall, e.g. the beach house of thesis 4.3.

    Its outline becomes the wall ``name``: weather face (segment 0, facing -x, the side the
    waves come from), roof (segment 1), lee face (segment 2). The weather face's toe is where
    the wall ``on`` first reaches the elevation ``datum + elevation`` (walking along its
    points); the lee face stands ``width`` further in +x, down to that wall.
    """

    name: str = _field(..., "Name of the structure's wall (unique among walls).", min_length=1,
                       allowed="a non-empty name")
    ground: str = _field(..., "Name of the wall (geometry.walls[].name) it stands on (not `on`: YAML reads that as true).", min_length=1,
                     allowed="a wall name")
    elevation: Real = _field(..., "Elevation of the weather-side toe above datum.", unit="m")
    datum: Real = _field(0.0, "Reference elevation of `elevation` (e.g. the still-water level).",
                         unit="m")
    width: PositiveReal = _field(..., "Width of the block in x.", unit="m")
    height: PositiveReal = _field(..., "Height of the weather face above its toe.", unit="m")


class Geometry(_Model):
    """Walls and the initial fluid."""

    tank: Tank | None = _field(
        None, "Shortcut for an open-top tank: the wall 'tank' through (0, height), (0, 0), "
        "(length, 0), (length, height). null for none.")
    walls: tuple[Wall, ...] = _field(
        (), "Further walls as named polylines (obstacles, beaches, structures). Walls may "
        "touch at an end point but must not cross or overlap.")
    structures: tuple[Structure, ...] = _field(
        (), "Blocks standing on walls (placed by elevation, see Structure); each becomes a wall "
        "named after it.")
    fluid_blocks: tuple[FluidBlock, ...] = _field(
        ..., "Rectangles of fluid at t = 0; they must not overlap each other.",
        min_length=1, allowed="at least one block")


class Boundaries(_Model):
    """Wall and dummy particles."""

    wall_spacing_ratio: Real = _field(
        1.0, "Spacing of wall and dummy particles over D0; below 1 is the reduced wall "
        "spacing of thesis 3.6.1.2 that stops penetration. Known error: below 1 the fluid next to "
        "the walls starts up to 2 % over rho0 (docs/method.md, 'Walls'), which gives a violent start.",
        ge=0.25, le=1.0)
    dummy_layers: LayerCount | Literal["auto"] = _field(
        "auto", "Layers of dummy particles behind the wall particle layer; 'auto' uses "
        "enough layers to cover the kernel support 2h.", allowed="1..10 or 'auto'")
    no_slip: bool = _field(True, "No-slip (true) or free-slip (false) walls.")
    contact_distance: Real = _field(
        0.25, "Wall contact: a fluid particle that ends a step closer than this to a wall "
        "line (in D0) is put back at this distance and loses its velocity into the wall; "
        "each such correction is counted (summary.json wall_contacts). 0 switches it off. "
        "Not in the thesis: see docs/method.md.", ge=0.0, le=0.5)
    dummy_pressure: Literal["hydrostatic", "wall"] = _field(
        "hydrostatic", "Pressure a dummy particle carries into the pressure gradient: 'hydrostatic' "
        "(its nearest wall particle's pressure plus the hydrostatic head between them, P_w + rho0 g . "
        "(x_d - x_w); ispher's default) or 'wall' (P_w alone, thesis 3.6.1).")


class Turbulence(_Model):
    """Sub-particle-scale turbulence (thesis 3.7, eq. 3.29-3.33; Gotoh et al. 2001, Lo & Shao 2002)."""

    model: Literal["sps"] = _field(
        "sps", "Turbulence model: 'sps', the Smagorinsky eddy viscosity nu_T = (C_s X)^2 |S| "
        "with the SPS stress 2 nu_T S - (2/3) k I added to the prediction step.")
    cs: Real = _field(0.12, "Smagorinsky constant C_s (0.12 Lo & Shao 2002; the thesis used "
                      "about 0.25 on the dam break, 4.5).", gt=0.0, le=1.0)
    ci: Real = _field(
        0.0, "Constant C_I of the SPS turbulent kinetic energy k = C_I X^2 |S|^2 (0.0066 in "
        "Dalrymple & Rogers 2006); 0 leaves the isotropic part to the pressure.", ge=0.0, le=0.1)
    mixing_length_ratio: Real = _field(
        1.0, "Mixing length X over the particle spacing D0 (the thesis: X = D0).", gt=0.0, le=4.0)
    wall_strain: Literal["no_slip", "none"] = _field(
        "no_slip", "Whether the walls enter the SPS strain rate and stress: 'no_slip' (wall particles "
        "at the wall's velocity, as the thesis) or 'none' (the SPS terms see the fluid only: no "
        "turbulent wall shear; the laminar term keeps the no-slip condition). At D0 = 0.01 m in the "
        "Hu & Kashiwagi dam break, 92 % of the SPS dissipation sits in the first fluid row over the "
        "floor with 'no_slip' and slows the surge (docs/validation.md).")


class Physics(_Model):
    """Which physical terms are switched on."""

    viscosity: Literal["laminar", "none"] = _field(
        "laminar", "Viscous term of the momentum equation: 'laminar' (thesis 2.34, Lo & "
        "Shao 2002 / Morris form, nu = fluid.viscosity) or 'none'.")
    turbulence: Turbulence | None = _field(
        None, "SPS turbulence, e.g. {model: sps, cs: 0.12}; null (the default) for none.")
    pressure_gradient: Literal["renormalised", "symmetric"] = _field(
        "renormalised", "Pressure gradient of the correction step: 'renormalised' (the "
        "difference form with the kernel-gradient correction of Bonet & Lok 1999; ispher's "
        "default: the symmetric form is unstable under a background pressure, docs/method.md) or "
        "'symmetric' (thesis eq. 2.26). free_surface.model 'ghost' needs 'renormalised'.")


class AlphaAuto(_Model):
    """Flow scales from which ``ppe.alpha: auto`` takes alpha (thesis 4.6, fig. 4.28)."""

    height: PositiveReal = _field(
        ..., "Height scale H of the flow: the dam (water column) height, or the wave height.",
        unit="m", allowed="> 0")
    length: PositiveReal = _field(
        ..., "Horizontal length scale L: the run from the dam to the wall, or the length of the "
        "slope over which the wave deforms.", unit="m", allowed="> 0")


ALPHA_GIVEN = "ppe.alpha"


class PPE(_Model):
    """Pressure Poisson equation and its solver."""

    alpha: Annotated[float, Field(ge=0.0, le=1.0), BeforeValidator(_not_bool_number)] | Literal["auto"] = _field(
        0.05, "Weight of the density-invariant source term (thesis eq. 4.1): source = "
        "alpha (rho0 - rho*)/(rho0 dt^2) + (1 - alpha) div(u*)/dt. 'auto': from the flow's "
        "height-to-length ratio ppe.alpha_auto (thesis 4.6); the resolved case then holds the "
        "number and ppe.alpha_source says where it came from.", allowed="0..1 or 'auto'")
    tol: Real = _field(1e-8, "Relative residual at which the PCG iteration stops.",
                       ge=1e-14, le=1e-2)
    max_iter: Integer = _field(500, "Maximum number of PCG iterations per solve.",
                               ge=1, le=100000)
    preconditioner: Literal["ruge_stuben", "smoothed_aggregation", "none"] = _field(
        "ruge_stuben", "Preconditioner of the conjugate-gradient solve: pyamg algebraic "
        "multigrid (Ruge-Stuben or smoothed aggregation) or none.")
    amg_reuse_steps: Integer = _field(
        10, "The multigrid hierarchy is set up afresh every this many time steps and reused "
        "(with the current matrix on its finest level) in between; 1 = a fresh set-up every "
        "step. See docs/performance.md for its measured effect on time and on the probes.",
        ge=1, le=1000)
    smoother: Literal["symmetric", "forward_backward"] = _field(
        "symmetric", "Gauss-Seidel smoothing of the multigrid V-cycle. 'symmetric': pyamg's default, "
        "a forward and a backward sweep before the coarse-grid correction and again after it. "
        "'forward_backward': one forward sweep before and one backward sweep after (hypre's "
        "default for CG): half the sweeps per cycle, still a symmetric preconditioner, a few "
        "more iterations; the solution meets the same ppe.tol. See docs/performance.md for "
        "its measured effect on time.")
    amg_rebuild_ratio: Real = _field(
        2.0, "A reused hierarchy is rebuilt early when a solve needs more than this many "
        "times the iterations of the solve after its set-up.", ge=1.0, le=100.0)
    density_source: Literal["compression", "full"] = _field(
        "compression", "Density term of the source: 'compression' lets only rho* > rho0 "
        "enter it (free-surface deficits do not pull particles together); 'full' is the "
        "term as written in the thesis.")
    density_expansion: Literal["full_support", "never"] = _field(
        "full_support", "With density_source 'compression': where a density deficit counts as "
        "expansion. 'full_support': where the kernel support is complete (near the surface the "
        "divergence estimate stands in); 'never': only rho* > rho0 enters.")
    well_balanced: bool = _field(
        True, "Replace gravity's share of the source terms by the discrete hydrostatic balance, "
        "so that water at rest has no source (not in the thesis; docs/method.md).")
    on_failure: Literal["stop", "warn"] = _field(
        "stop", "What a PPE solve that does not converge does: stop the run (status "
        "'failed') or warn and continue.")
    alpha_auto: AlphaAuto | None = _field(
        None, "Flow scales {height: H, length: L} for alpha: auto (thesis 4.6); null otherwise.")
    alpha_source: str = _field(
        ALPHA_GIVEN, "Where the alpha used came from: 'ppe.alpha' (given) or the thesis 4.6 fit "
        "with its H/L. Written by ispher into the resolved case; a value given is replaced.")

    @model_validator(mode="before")
    @classmethod
    def _resolve_auto_alpha(cls, data: Any) -> Any:
        """``alpha: auto`` -> the number from ``alpha_auto`` (H, L), recorded in ``alpha_source``.

        A resolved case read back (a number, ``alpha_auto`` and an 'auto: ...' source that
        the fit reproduces) keeps its source; any other number is 'ppe.alpha'.
        """
        if not isinstance(data, dict):
            return data
        from .alpha_fit import alpha_from_height_length

        data = dict(data)
        scales = data.get("alpha_auto")
        estimate = None
        if isinstance(scales, dict):
            h, L = scales.get("height"), scales.get("length")
            if all(isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0 for v in (h, L)):
                estimate = alpha_from_height_length(float(h), float(L))
        if data.get("alpha") == "auto":
            if scales is None:
                data["alpha_auto"] = {}  # reported as ppe.alpha_auto.height / .length: required key missing
            if estimate is not None:
                data["alpha"], data["alpha_source"] = estimate.value, estimate.source
            return data
        given = data.get("alpha", 0.05)
        keeps = (estimate is not None and isinstance(given, (int, float)) and not isinstance(given, bool)
                 and abs(given - estimate.value) <= 1e-12 and str(data.get("alpha_source", "")).startswith("auto"))
        data["alpha_source"] = estimate.source if keeps else ALPHA_GIVEN
        return data


class FreeSurface(_Model):
    """Free-surface detection, the pressure condition there, and spray."""

    beta: Real = _field(
        0.95, "Density threshold: a particle with rho* < beta rho0 is on the free surface.",
        ge=0.5, le=0.999)
    div_r: Real = _field(
        1.5, "Position-divergence threshold (Lee et al. 2008): div r below it marks a "
        "free-surface particle.", ge=0.0, le=3.0)
    model: Literal["ghost", "dirichlet"] = _field(
        "ghost", "Pressure condition at the free surface: 'ghost' (P = 0 on the surface line, "
        "ghost particles fill the missing kernel support; needs physics.pressure_gradient "
        "'renormalised'; ispher's default) or 'dirichlet' (P = 0 on the flagged surface "
        "particles, thesis 3.6.2).")
    clamp_passes: Integer = _field(
        0, "With the ghost model: PPE re-solves per step that fix surface particles whose "
        "pressure came out negative at P = 0. 0 keeps negative pressures (the switching "
        "destabilised collapsing air pockets; docs/method.md).", ge=0, le=5)
    spray_support: Real = _field(
        0.5, "Spray: a fluid particle with fewer neighbours within 2h than this fraction of a "
        "full support's (20 at h = 1.3 D0) has P = 0 and flies ballistically. 0 = off.",
        ge=0.0, le=1.0)
    spray_cfl: Real = _field(
        0.5, "Courant number of the spray (ballistic particles): its fastest particle may move "
        "this many D0 per step while the bulk keeps time.cfl; used when larger than time.cfl "
        "(0 = the spray counts as bulk).", ge=0.0, le=2.0)


class Shifting(_Model):
    """Particle shifting (not in the thesis): small displacements down the particle-concentration
    gradient that keep the particle distribution ordered (Xu et al. 2009, Lind et al. 2012,
    Skillen et al. 2013). Why each part is there, and what it costs: docs/method.md and
    docs/stability.md."""

    constant: Real = _field(
        0.01, "Constant-rate shift coefficient: D = constant hs^2 per step (Lind et al. 2012). "
        "0 = off.", ge=0.0, le=0.2)
    near_surface: Annotated[Literal["surface_tangential", "near_tangential", "off"],
                            BeforeValidator(_false_is_off)] = _field(
        "surface_tangential", "The constant-rate shift at the free surface: 'surface_tangential' "
        "(surface particles along the surface only, all others fully), 'near_tangential' (every "
        "particle within 2h of the surface along it; an experiment: it damps a standing wave and "
        "disorders a solitary one, docs/stability.md) or 'off' (none within 2h of the surface).")
    clump: Real = _field(
        0.1, "With ppe.alpha = 0 only (no density term keeps particles apart): the constant-rate "
        "coefficient of a particle closer than clump_distance to a fluid neighbour. 0 = off.",
        ge=0.0, le=0.5)
    clump_distance: Real = _field(0.7, "Distance below which clump applies, in D0.", gt=0.0, le=1.0)
    at_rest: Real = _field(
        0.07, "Extra constant-rate coefficient while the water is at rest, gated by (1 - s^2/u_g^2)^2 "
        "with s the largest fluid speed (with a memory) and u_g = rest_speed sqrt(g H). 0 = off.",
        ge=0.0, le=0.5)
    rest_speed: Real = _field(
        0.005, "Speed above which the water counts as moving (the at_rest gate shuts), over "
        "sqrt(g H), H the tallest fluid block.", ge=0.0, le=0.1)
    rest_memory: Real = _field(
        25.0, "Memory time of the largest speed s of the at_rest gate, over sqrt(H/g), so that "
        "a standing wave keeps the gate shut.", gt=0.0, le=1000.0)
    velocity: Real = _field(
        2.0, "Velocity-scaled shift coefficient A: D = A hs |u| dt (Skillen et al. 2013), or "
        "D = A hs^2 |S| dt with velocity_scale 'strain' (tried at A = 20 and 60). 0 = off.",
        ge=0.0, le=100.0)
    velocity_memory: Real = _field(
        0.0, "Memory time of the speed that scales the velocity-scaled shift (velocity_scale "
        "'speed'), over sqrt(H/g): each particle's largest recent speed s = max(|u|, s exp(-dt/tau)) "
        "instead of its present |u|. 0 = the present speed (Skillen et al. 2013). A memory longer "
        "than half a wave period takes out the shift's beat at twice the wave frequency; in a "
        "sloshing tank that removed about 0.04 /s of numerical growth, and it did not help a "
        "solitary wave (an experiment: docs/stability.md, 'A shift with a memory').", ge=0.0, le=1000.0)
    velocity_scale: Literal["speed", "strain"] = _field(
        "speed", "What scales the velocity-scaled shift: 'speed' (D = A hs |u| dt) or 'strain' "
        "(D = A hs^2 |S| dt, |S| the strain rate: Galilean invariant; an experiment).")
    velocity_near_surface: Annotated[Literal["near_tangential", "surface_tangential", "off"],
                                     BeforeValidator(_false_is_off)] = _field(
        "near_tangential", "The velocity-scaled shift near the free surface: 'near_tangential' "
        "(every particle within 2h of the surface along it), 'surface_tangential' (surface "
        "particles only) or 'off' (none within 2h of the surface).")
    kernel_h: Real = _field(
        0.9, "Smoothing length of the shifting kernel, in D0 (the square lattice is stable for it).",
        ge=0.5, le=2.0)


class Time(_Model):
    """Time span and step control."""

    end: Real = _field(..., "Simulated time at which the run stops.", unit="s", gt=0)
    cfl: Real = _field(
        0.1, "Courant number C in dt <= C D0 / Vmax (thesis 3.17); the main speed-accuracy "
        "lever. Above 1 a particle may move more than D0 in a step: allowed (to 10) so that "
        "stability studies can find where the method fails (docs/stability.md).", gt=0.0, le=10.0)
    dt_max: PositiveReal | Literal["auto"] = _field(
        "auto", "Upper bound of the adaptive time step (thesis 3.20); 'auto' leaves it to "
        "the CFL and viscous limits (thesis 3.17-3.18).",
        unit="s", allowed="> 0 or 'auto'")
    dt_initial: PositiveReal | Literal["auto"] = _field(
        "auto", "First time step, taken before any velocity exists; 'auto' lets the "
        "time-step controller choose it.", unit="s", allowed="> 0 or 'auto'")


class Guards(_Model):
    """Checks that stop a run whose state can no longer be trusted (ispher.guards)."""

    max_speed: PositiveReal | Literal["auto"] = _field(
        "auto", "Fluid speed above which the run stops (guard 'speed_limit'): a blow-up shows in "
        "the velocity first. 'auto' is 10 sqrt(2 g H), H the height of the walls or the "
        "fluid, whichever is larger.", unit="m/s", allowed="> 0 or 'auto'")
    wall_crossing: Literal["stop", "warn"] = _field(
        "stop", "What a fluid particle found behind a wall does: stop the run (guard "
        "'wall_crossing', status 'failed') or warn once and go on, counting the particles "
        "that crossed (summary.json wall_crossings).")
    escaped: Literal["stop", "remove"] = _field(
        "stop", "What a fluid particle that leaves the domain above its floor (a splash thrown over "
        "a wall or above guards.domain_top) does: stop the run (guard 'left_domain') or leave the "
        "flow: it is parked at rest outside the domain, written with kind 4 ('removed') and counted "
        "(summary.json particles_removed). A particle leaving through the floor always stops the run.")
    domain_top: PositiveReal | Literal["auto"] = _field(
        "auto", "Height above which a fluid particle has left the domain (guard 'left_domain'). "
        "'auto' is the top of the walls and fluid plus the scene's height again (an open tank's "
        "splash may rise that far). Raise it where a splash is thrown higher and should fall back "
        "(a particle thrown up at v rises v^2/(2g)); it must lie above every wall and the fluid.",
        unit="m", allowed="> 0 or 'auto'")


class Output(_Model):
    """What is written to the output directory."""

    interval: Real = _field(0.01, "Time between particle snapshots.", unit="s", gt=0)
    format: Literal["xdmf", "vtu", "both", "none"] = _field(
        "xdmf", "Snapshot format: particles.xdmf + .h5, particles.pvd + .vtu, both, or none.")
    probe_every: Integer = _field(1, "Sample the probes every N time steps.", ge=1)


class ReferencePoint(_Model):
    """One measured or published value of a probe, e.g. an experiment's peak."""

    t: Real = _field(..., "Time of the value.", unit="s")
    value: Real = _field(..., "The value, in the probe's unit (Pa for a pressure probe).")
    label: str = _field("reference", "Legend label (points with the same label share a marker).",
                        min_length=1, allowed="a non-empty name")


class ProbeReference(_Model):
    """Reference data drawn with a probe's history by ``ispher plot``."""

    csv: str | None = _field(
        None, "CSV file with a header row naming the columns t (s) and value (the probe's unit), "
        "after optional leading '#' comment lines (source, conversion); "
        "a relative path is relative to the case file. null for none.",
        allowed="an existing file with columns t and value")
    label: str = _field("reference", "Legend label of the csv curve.", min_length=1,
                        allowed="a non-empty name")
    points: tuple[ReferencePoint, ...] = _field(
        (), "Single reference values, e.g. [{t: 0.348, value: 1576.9, label: experiment}].")


PROBE_KEYS = {
    "pressure": ("position", "radius"),
    "gauge": ("x", "datum"),
    "force": ("wall", "segments", "normalise", "depth"),
    "runup": ("wall", "datum"),
    "fluid_pressure": ("position",),
}
"""The keys each probe type reads (besides name and type); any other is an error."""


class Probe(_Model):
    """A sensor; its samples become a column of probes.csv (and its extremes summary.json).

    ``pressure``: wall pressure at a point, interpolated from the two nearest wall
    particles (thesis 4.2). ``gauge``: free-surface elevation at a fixed x (wave gauge,
    thesis 5.3). ``force``: pressure force per unit width on a named wall face,
    ``F = sum_i P_i ds_i`` (thesis 4.3, "F = sum P_i D0"). ``runup``: the highest wet
    point along a named (sloping) wall.
    """

    name: str = _field(..., "Name of the probe, unique; the probes.csv column header.",
                       min_length=1, allowed="a non-empty name without commas, quotes or "
                       "line breaks, not 't'")
    type: Literal["pressure", "gauge", "force", "runup", "fluid_pressure"] = _field(
        "pressure", "What is measured: 'pressure' (Pa) interpolates the pressure of the nearby "
        "wall particles; 'gauge' (m) is the free-surface elevation at x minus datum; "
        "'force' (N/m, or F/(rho g d^2) when normalised) integrates the wall-particle "
        "pressure along a wall face; 'runup' (m) is the elevation of the highest wet point "
        "on a wall minus datum; 'fluid_pressure' (Pa) is the pressure at a point in the fluid, "
        "from the particles in the same medium (porous zone or clear water) as the point.")
    position: Vec2 | None = _field(
        None, "pressure probe: point [x, y] on a wall (within 2 * particles.spacing of a wall "
        "segment); fluid_pressure probe: point [x, y] in the fluid.", unit="m",
        allowed="required for types 'pressure' and 'fluid_pressure'")
    x: Real | None = _field(
        None, "gauge probe: abscissa at which the free-surface elevation is measured.",
        unit="m", allowed="required for type 'gauge'")
    wall: str | None = _field(
        None, "force and runup probes: name of the wall (geometry.walls[].name, or 'tank').",
        allowed="required for types 'force' and 'runup'")
    segments: tuple[Integer, Integer] | None = _field(
        None, "force probe: first and last segment of the wall's polyline that form the face "
        "(0-based, segment k joins points k and k+1); null for the whole wall.",
        allowed="0 <= first <= last < number of segments")
    normalise: Literal["none", "rho_g_d2"] = _field(
        "none", "force probe: 'rho_g_d2' divides the force by rho0 |g| depth^2 (thesis 4.3).")
    depth: PositiveReal | None = _field(
        None, "force probe: the depth d of the normalisation rho_g_d2.", unit="m",
        allowed="> 0, required with normalise: rho_g_d2")
    datum: Real = _field(
        0.0, "gauge and runup probes: elevation subtracted from the measured one (e.g. the "
        "still-water level, so that the gauge reads eta).", unit="m")
    radius: Real = _field(
        0.0, "pressure probe: sensor face radius; 0 interpolates the two wall particles nearest the point "
        "(as the thesis does); a positive radius averages the wall particles within it, "
        "weighted by a cubic spline of that radius, like a transducer of that face.",
        unit="m", ge=0.0, le=1.0)
    reference: ProbeReference | None = _field(
        None, "Reference data (a CSV time series and/or single points) that ispher plot draws "
        "with this probe's history. null for none.")

    @field_validator("name")
    @classmethod
    def _csv_safe(cls, v: str) -> str:
        if any(c in v for c in ",\"'\n\r"):
            raise ValueError("must not contain commas, quotes or line breaks "
                             "(it becomes a probes.csv column header)")
        if v.strip() == "t":
            raise ValueError("'t' is the time column of probes.csv; choose another name")
        return v


# --------------------------------------------------------------------------- waves
class Solitary(_Model):
    """Initial solitary wave (thesis 3.23-3.26; Monaghan & Kos 1999, Shao & Lo 2003).

    Fluid particles are stacked on the still water (the fluid blocks, whose top must be
    the still-water level bed + depth) up to eta(x) = A sech^2(k (x - crest_x)),
    k = sqrt(3 A / (4 d^3)), and given the velocity of the wave.
    """

    amplitude: PositiveReal = _field(..., "Wave height A above the still-water level.",
                                     unit="m", allowed="> 0 and amplitude/depth <= 0.6")
    depth: PositiveReal = _field(..., "Still-water depth d over the flat bed under the wave.",
                                 unit="m", allowed="> 0")
    crest_x: Real = _field(..., "Initial abscissa of the crest.", unit="m")
    bed: Real = _field(0.0, "Elevation of the flat bed under the wave; the still-water level "
                       "is bed + depth.", unit="m")
    direction: Literal["right", "left"] = _field(
        "right", "Direction of travel (+x for 'right').")
    velocity: Literal["thesis", "mass_flux"] = _field(
        "thesis", "Horizontal particle velocity under the wave: 'thesis' u = eta sqrt(g/d) "
        "(thesis eq. 3.26, first-order shallow-water), 'mass_flux' u = c eta / (d + eta) "
        "(depth-averaged velocity of a wave of permanent form, as in Goring 1978). The "
        "vertical velocity follows from continuity, v = -(y - bed) du/dx.")


class Absorbing(_Model):
    """Absorbing (damping) zone at one end of the domain.

    ``form: thesis`` (thesis 3.27-3.28; Larsen & Dancy 1983): every step, fluid velocities
    in the zone are multiplied by f = 1 - exp(-beta (L_d - s)), s the distance into the
    zone from its start line. ``form: sponge`` (Israeli & Orszag 1981 sponge layer): the
    velocity relaxes to 0 at the rate sigma(s) = sigma_max (s/L_d)^power, u <- u
    exp(-sigma dt), the same damping per second whatever dt.
    """

    side: Literal["left", "right"] = _field(
        ..., "Which end: the zone is [x_end - length, x_end] at the right end (x_end the "
        "largest wall x) or [x_start, x_start + length] at the left.")
    length: PositiveReal = _field(..., "Length L_d of the zone.", unit="m")
    beta: PositiveReal = _field(
        2.0, "Decay rate beta of the damping function (thesis 3.28; 2.0 after Xu 2010 and "
        "Li et al. 2012).", unit="1/m")
    period: PositiveReal | None = _field(
        None, "null: multiply by f every time step (thesis 3.27 as written; the damping then "
        "depends on dt). A time T: multiply by f^(dt/T), the thesis's factor once per T "
        "seconds whatever the step (a departure from the thesis). Only with form: thesis.",
        unit="s", allowed="> 0 or null")
    form: Literal["thesis", "sponge"] = _field(
        "thesis", "'thesis': the factor f of eq. 3.28 (keys beta, period). 'sponge': a damping "
        "rate sigma(s) = sigma_max (s/L_d)^power rising from 0 at the zone's start line, "
        "u <- u exp(-sigma(s) dt) (Israeli & Orszag 1981; keys sigma_max, power). A long "
        "wave of speed c keeps exp(-sigma_max L_d / ((power + 1) c)) of its height over the "
        "round trip through the zone.")
    sigma_max: PositiveReal | None = _field(
        None, "Damping rate at the zone's far end (form: sponge; required there).",
        unit="1/s", allowed="> 0 (form: sponge) or null")
    power: Real = _field(
        2.0, "Exponent of the sponge's rate profile sigma_max (s/L_d)^power (form: sponge); "
        "2 or more starts the rate with zero slope at the entry.", ge=1.0, le=10.0)
    components: Literal["both", "horizontal", "vertical"] = _field(
        "both", "Which velocity components are damped: 'both' (the thesis's 'particle "
        "velocity'), 'horizontal' (u_x only, the long wave's mass flux) or 'vertical' "
        "(u_y only).")


class Goring(_Model):
    """Piston motion for a solitary wave (Goring 1978; thesis 3.25)."""

    amplitude: PositiveReal = _field(..., "Target wave height A.", unit="m",
                                     allowed="> 0 and amplitude/depth <= 0.6")
    depth: PositiveReal = _field(..., "Still-water depth d at the paddle.", unit="m")
    start_ratio: Real = _field(
        0.002, "eta/A at the paddle at t = 0 (fixes the phase lag lambda: k lambda = "
        "arccosh(1/sqrt(start_ratio))).", gt=0.0, lt=0.5)


class PaddleSeries(_Model):
    """Piston displacement from a user time series (velocity by differentiating its spline)."""

    file: str = _field(..., "CSV file with two columns t (s), displacement (m), one header "
                       "line allowed; a relative path is relative to the case file.",
                       min_length=1, allowed="a readable CSV file")


class Paddle(_Model):
    """A piston wave maker: a named wall moved rigidly in x (give exactly one of goring, series)."""

    wall: str = _field(..., "Name of the wall (geometry.walls[].name) that moves.",
                       min_length=1, allowed="a wall name")
    goring: Goring | None = _field(None, "Goring's law dX/dt = c eta(X, t)/(d + eta(X, t)).")
    series: PaddleSeries | None = _field(None, "Displacement X(t) from a CSV time series.")


class Absorber(_Model):
    """An active absorbing wall: a named vertical wall moved in x by the surface elevation
    measured in front of it, so that a long wave leaves through it (Schaeffer & Klopman 2000;
    in SPH, Altomare et al. 2017). ``law: linear`` moves it at eta sqrt(g/d); ``law:
    mass_flux`` at the depth-averaged velocity of a permanent wave, c eta/(d + eta) with
    c = sqrt(g (d + eta)) (Goring's paddle law read backwards)."""

    wall: str = _field(..., "Name of the wall (geometry.walls[].name) that moves: one vertical "
                       "segment, the fluid on one side.", min_length=1, allowed="a wall name")
    depth: PositiveReal = _field(..., "Still-water depth d in front of the wall.", unit="m")
    law: Literal["linear", "mass_flux"] = _field(
        "mass_flux", "Wall velocity from the measured elevation eta: 'linear' eta sqrt(g/d) "
        "(linear shallow water), 'mass_flux' eta sqrt(g/(d + eta)) (exact at a solitary "
        "wave's crest).")
    gauge_distance: PositiveReal | None = _field(
        None, "Where eta is read: this far in front of the wall's face, moving with it; null: "
        "2h, the column gauge's reach, so the wall does not truncate it.", unit="m")
    filter_time: Real | None = _field(
        None, "Time constant of the first-order low-pass filter on eta; null: the gauge's "
        "lead gauge_distance / sqrt(g d), which the filter's lag then cancels for the "
        "incoming wave; 0: no filter.", unit="s", ge=0.0)
    stroke: PositiveReal | None = _field(
        None, "Largest displacement either way from the start; there the wall stops (and the "
        "log says so). Never more than the room behind it (to the nearest other wall on its dry "
        "side, less its dummy layers); null: that room.", unit="m")


class Waves(_Model):
    """Wave generation and absorption; only what is given is built and run."""

    solitary: Solitary | None = _field(None, "Initial solitary wave profile; null for none.")
    paddle: Paddle | None = _field(None, "Moving piston wave maker; null for none.")
    absorbing: tuple[Absorbing, ...] = _field((), "Absorbing zones (at most one per side).")
    absorber: Absorber | None = _field(None, "Active absorbing wall (a piston moved by the "
                                       "elevation in front of it); null for none.")


class PorousZone(_Model):
    """A porous region (rubble, gravel) where the momentum equation gains the Darcy and
    Forchheimer drag of thesis eq. 6.4; give either ``d50`` (K_p and C_f then follow from
    McDougal et al. 1993 and Arbhabhirama & Dinoy 1973) or ``permeability`` and ``cf``."""

    name: str = _field(..., "Name of the zone (for logs and the resolved case).", min_length=1)
    polygon: tuple[Vec2, ...] = _field(
        ..., "Corners [[x, y], ...] of the zone's outline, in order (closed automatically).",
        unit="m", min_length=3)
    porosity: Annotated[float, Field(gt=0.0, lt=1.0), BeforeValidator(_not_bool_number)] = _field(
        ..., "Porosity n (void fraction) of the medium.", allowed="> 0 and < 1")
    d50: PositiveReal | None = _field(
        None, "Median grain (stone) diameter; with the porosity it gives K_p and C_f when "
        "those are not given.", unit="m")
    permeability: PositiveReal | None = _field(
        None, "Intrinsic permeability K_p; default from d50 by McDougal et al. (1993).", unit="m2")
    cf: PositiveReal | None = _field(
        None, "Nonlinear (Forchheimer) resistance coefficient C_f; default from d50 by "
        "Arbhabhirama & Dinoy (1973).")
    properties_source: str = _field(
        "given", "Where K_p and C_f came from. Written by ispher into the resolved case; a value "
        "given is replaced.")

    @model_validator(mode="before")
    @classmethod
    def _derive_properties(cls, data: Any) -> Any:
        """Missing K_p / C_f from d50 and n (thesis 6.2.3), recorded in ``properties_source``."""
        if not isinstance(data, dict):
            return data
        from ..porous.properties import arbhabhirama_dinoy_cf, mcdougal_permeability

        data = dict(data)
        n, d50 = data.get("porosity"), data.get("d50")
        numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in (n, d50))
        if not (numbers and d50 > 0 and 0 < n < 1):
            if d50 is None and (data.get("permeability") is None or data.get("cf") is None):
                raise ValueError("give d50 (grain size, m), or both permeability (K_p, m2) and cf (C_f)")
            data["properties_source"] = "given"
            return data
        source = str(data.get("properties_source", ""))
        derived = []
        kp = mcdougal_permeability(float(d50), float(n))
        if data.get("permeability") is None or (source.startswith("d50") and "K_p" in source
                                                and abs(data["permeability"] - kp) <= 1e-9 * kp):
            data["permeability"] = kp
            derived.append("K_p (McDougal et al. 1993)")
        cf = arbhabhirama_dinoy_cf(float(d50), float(n), float(data["permeability"]))
        if data.get("cf") is None or (source.startswith("d50") and "C_f" in source
                                      and abs(data["cf"] - cf) <= 1e-9 * cf):
            data["cf"] = cf
            derived.append("C_f (Arbhabhirama & Dinoy 1973)")
        data["properties_source"] = ("d50 and porosity: " + ", ".join(derived)) if derived else "given"
        return data

    @field_validator("polygon")
    @classmethod
    def _has_area(cls, v):
        pts = np.asarray(v, float)
        area = 0.5 * np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
        if abs(area) <= 0.0:
            raise ValueError("the polygon encloses no area (its corners are collinear or repeated)")
        return v


class PorousInterface(_Model):
    """The interface treatment of thesis 6.4: a zone centred on each porous boundary where,
    after the PPE solve, a particle's pressure becomes the kernel average of its
    interface-zone neighbours' pressures."""

    averaging: Annotated[Literal["kernel", "linear", "none"], BeforeValidator(_false_is_none)] = _field(
        "linear", "Pressure average over the interface zone after the PPE (thesis 6.4): 'kernel' is "
        "the thesis's kernel (Shepard) average, 'linear' its first-order form that keeps a "
        "hydrostatic pressure (a departure, see docs/porous.md), 'none' (or false) no average, "
        "to measure its effect.")
    width: PositiveReal = _field(4.0, "Total width of the interface zone, in D0, centred on the "
                                 "porous boundary (thesis: 4 D0, 2 D0 on each side).")
    gradient: Literal["across", "jump"] = _field(
        "across", "Pressure gradient of a particle near an interface: 'across' (every neighbour's "
        "plain pressure: the kink of P there is smeared over 2h) or 'jump' (a neighbour across the "
        "interface counts with its pressure carried over the kink that the bed's drag makes; right "
        "in a Darcy column, worse pressure pairs under a solitary wave over a bed: docs/porous.md).")


class Porous(_Model):
    """Porous structures (thesis chapter 6): one momentum equation for fluid and porous
    regions in the apparent (discharge) velocity; the drag vanishes where n = 1."""

    zones: tuple[PorousZone, ...] = _field(..., "The porous zones (they must not overlap).", min_length=1)
    interface: PorousInterface = _field(default_factory=PorousInterface, doc=PorousInterface.__doc__ or "")
    storage: bool = _field(
        False, "Storage porosity (a departure from the thesis, docs/porous.md \"Storage porosity\"): a "
        "particle in a zone holds only pore water, so it stands for the volume m / (n rho0) of medium, "
        "moves at the pore velocity u / n and the density source is scaled by n; water entering a dry "
        "zone then fills the pores, not the whole volume. Particles that start in a zone carry n times "
        "the clear-water mass. Off (the thesis): a particle stands for its own volume of medium and "
        "moves at the apparent velocity u, exact where the medium stays saturated.")

    @model_validator(mode="after")
    def _no_overlap(self) -> "Porous":
        from ..porous.zones import polygons_overlap

        names = [z.name for z in self.zones]
        dup = sorted({x for x in names if names.count(x) > 1})
        if dup:
            raise ValueError(f"zone names must be unique; repeated: {dup}")
        for i, a in enumerate(self.zones):
            for b in self.zones[i + 1:]:
                if polygons_overlap(np.asarray(a.polygon, float), np.asarray(b.polygon, float)):
                    raise ValueError(f"zones {a.name!r} and {b.name!r} overlap; a point has one porosity")
        return self


class Case(_Model):
    """A complete ispher case: every setting of one run. SI units throughout."""

    name: str = _field("case", "Name of the case, used in logs.")
    description: str = _field("", "Free text describing the case.")
    fluid: Fluid = _field(default_factory=Fluid, doc=Fluid.__doc__ or "")
    particles: Particles = _field(..., Particles.__doc__ or "")
    geometry: Geometry = _field(..., Geometry.__doc__ or "")
    boundaries: Boundaries = _field(default_factory=Boundaries, doc=Boundaries.__doc__ or "")
    physics: Physics = _field(default_factory=Physics, doc=Physics.__doc__ or "")
    ppe: PPE = _field(default_factory=PPE, doc=PPE.__doc__ or "")
    shifting: Shifting = _field(default_factory=Shifting, doc=Shifting.__doc__ or "")
    free_surface: FreeSurface = _field(default_factory=FreeSurface,
                                       doc=FreeSurface.__doc__ or "")
    time: Time = _field(..., Time.__doc__ or "")
    output: Output = _field(default_factory=Output, doc=Output.__doc__ or "")
    guards: Guards = _field(default_factory=Guards, doc=Guards.__doc__ or "")
    probes: tuple[Probe, ...] = _field((), "Sensors sampled during the run.")
    porous: Porous | None = _field(None, "Porous structures (thesis chapter 6); null for none "
                                   "(then they cost nothing).")
    waves: Waves | None = _field(None, "Wave makers and absorbing zones; null for none. "
                                 + (Waves.__doc__ or ""))
    provenance: dict[str, Any] | None = _field(
        None, "Written by ispher into the resolved case file of a run (version, git hash, "
        "command line); not read by the solver, so a resolved case can be re-run as is.")

    @model_validator(mode="after")
    def _semantics(self, info: ValidationInfo) -> "Case":
        if info.context and info.context.get(SKIP_SEMANTICS):
            return self
        problems = check_semantics(geometry=self.geometry, particles=self.particles,
                                   probes=self.probes, time=self.time, waves=self.waves,
                                   physics=self.physics, free_surface=self.free_surface)
        if problems:
            raise ValueError("; ".join(f"{format_loc(loc)}: {msg}" for loc, msg in problems))
        return self


# --------------------------------------------------------------------------- describe
def format_loc(loc: Loc) -> str:
    """``("probes", 0, "position")`` -> ``"probes[0].position"``."""
    out = ""
    for item in loc:
        if isinstance(item, int):
            out += f"[{item}]"
        else:
            out += f".{item}" if out else str(item)
    return out or "(top level)"


def _strip_annotated(tp: Any) -> Any:
    while typing.get_origin(tp) is Annotated:
        tp = typing.get_args(tp)[0]
    return tp


def _is_model(tp: Any) -> bool:
    return isinstance(tp, type) and issubclass(tp, BaseModel)


def _union_args(tp: Any) -> tuple[Any, ...] | None:
    if typing.get_origin(tp) in (Union, types.UnionType):
        return typing.get_args(tp)
    return None


def _model_in(tp: Any) -> type[BaseModel] | None:
    """The model class of ``Model`` or ``Model | None``, else None."""
    tp = _strip_annotated(tp)
    if _is_model(tp):
        return tp
    args = _union_args(tp)
    if args:
        models = [a for a in args if _is_model(_strip_annotated(a))]
        if len(models) == 1 and all(a is type(None) or a in models for a in args):
            return _strip_annotated(models[0])
    return None


def _list_item(tp: Any) -> Any | None:
    """Item type of ``tuple[X, ...]`` / ``list[X]``, else None."""
    tp = _strip_annotated(tp)
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if origin is list and args:
        return args[0]
    if origin is tuple and len(args) == 2 and args[1] is Ellipsis:
        return args[0]
    return None


def type_name(tp: Any) -> str:
    """Readable name of an annotation, in YAML terms."""
    tp = _strip_annotated(tp)
    if tp is type(None):
        return "null"
    if typing.get_origin(tp) is Literal:
        return " | ".join(repr(a) for a in typing.get_args(tp))
    args = _union_args(tp)
    if args:
        return " | ".join(type_name(a) for a in args)
    item = _list_item(tp)
    if item is not None:
        return f"list of {type_name(item)}"
    origin = typing.get_origin(tp)
    if origin is tuple:
        return "[" + ", ".join(type_name(a) for a in typing.get_args(tp)) + "]"
    if origin is dict:
        return "mapping"
    if _is_model(tp):
        return tp.__name__.lower()
    return getattr(tp, "__name__", str(tp))


def _default_text(finfo: Any) -> str:
    if finfo.is_required():
        return "required"
    if finfo.default_factory is not None:
        return ""
    d = finfo.default
    if d is None:
        return "null"
    if isinstance(d, bool):
        return "true" if d else "false"
    if isinstance(d, tuple):
        return "[" + ", ".join(repr(x) for x in d) + "]"
    return repr(d)


def _walk(model: type[BaseModel], prefix: str):
    """Yield (dotted key, FieldInfo, annotation, is_section) for every key of the schema."""
    for name, finfo in model.model_fields.items():
        key = f"{prefix}{name}"
        sub = _model_in(finfo.annotation)
        item = _list_item(finfo.annotation)
        item_model = _model_in(item) if item is not None else None
        yield key, finfo, finfo.annotation, sub is not None or item_model is not None
        if sub is not None:
            yield from _walk(sub, key + ".")
        elif item_model is not None:
            yield from _walk(item_model, key + "[].")


def describe_schema() -> str:
    """Every key of the case file (dotted), its type, default and description."""
    lines = ["ispher case file: every key, its type, default and meaning (SI units).",
             "Lists are YAML sequences; 'walls[].name' is the name of each wall.", ""]
    for key, finfo, ann, is_section in _walk(Case, ""):
        default = _default_text(finfo)
        tname = type_name(ann)
        head = f"{key}: {tname}"
        if default == "required":
            head += " (required)"
        elif default:
            head += f" = {default}"
        if is_section and _model_in(ann) is not None:
            head = f"{key}: section" + (" (required)" if default == "required" else
                                        " or null = null" if default == "null" else "")
        if is_section:
            lines.append("")
        lines.append(head)
        for part in textwrap.wrap(finfo.description or "", width=84, break_on_hyphens=False):
            lines.append("    " + part)
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------- geometry
def _tank_points(tank: Tank) -> np.ndarray:
    L, H = tank.length, tank.height
    return np.array([[0.0, H], [0.0, 0.0], [L, 0.0], [L, H]], dtype=float)


def _crossing_x(points: np.ndarray, y: float) -> float | None:
    """x where the polyline's first non-vertical segment reaching elevation y does, or None."""
    for a, b in zip(points[:-1], points[1:]):
        lo, hi = min(a[1], b[1]), max(a[1], b[1])
        if lo <= y <= hi and b[1] != a[1] and b[0] != a[0]:
            return float(a[0] + (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]))
    return None


def _ground_y(points: np.ndarray, x: float) -> float | None:
    """Elevation of the polyline's first non-vertical segment above abscissa x, or None."""
    for a, b in zip(points[:-1], points[1:]):
        if b[0] != a[0] and min(a[0], b[0]) <= x <= max(a[0], b[0]):
            return float(a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]))
    return None


def structure_points(s: Structure, ground: np.ndarray) -> np.ndarray | str:
    """The outline of structure ``s`` on the polyline ``ground``, or a message why there is none."""
    y0 = s.datum + s.elevation
    x0 = _crossing_x(ground, y0)
    if x0 is None:
        return (f"wall {s.ground!r} never reaches the elevation datum + elevation = {_num(y0)} m "
                f"(its points span y = {_num(ground[:, 1].min())} .. {_num(ground[:, 1].max())} m)")
    x1 = x0 + s.width
    y1 = _ground_y(ground, x1)
    if y1 is None:
        return f"the lee face at x = {_num(x1)} m is beyond wall {s.ground!r}"
    top = y0 + s.height
    if y1 >= top:
        return f"the ground at the lee face (y = {_num(y1)} m) is above the roof (y = {_num(top)} m)"
    return np.array([[x0, y0], [x0, top], [x1, top], [x1, y1]], dtype=float)


def wall_polylines(case: Case | Geometry) -> list[tuple[str, np.ndarray]]:
    """Named wall polylines (each an (n, 2) float array), the tank first if there is one,
    then geometry.walls, then the outlines of geometry.structures.

    The tank is ``("tank", [[0, H], [0, 0], [L, 0], [L, H]])``. Fluid lies to the left
    of each polyline's direction of travel, i.e. on the side of the normal (-dy, dx).
    """
    geo = case.geometry if isinstance(case, Case) else case
    out: list[tuple[str, np.ndarray]] = []
    if geo.tank is not None:
        out.append(("tank", _tank_points(geo.tank)))
    out += [(w.name, np.asarray(w.points, dtype=float)) for w in geo.walls]
    ground = dict(out)
    for s in geo.structures:
        pts = structure_points(s, ground[s.ground]) if s.ground in ground else None
        if isinstance(pts, np.ndarray):
            out.append((s.name, pts))
    return out


def _cross2(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def _segment_contact(p1, p2, q1, q2, tol):
    """How segments p1-p2 and q1-q2 meet: None, or (kind, point, t, u).

    kind is 'cross' (interiors cross), 'touch' (they meet at an end point of at least
    one of them) or 'overlap' (collinear with a common stretch longer than tol);
    t, u in [0, 1] locate the point along p and q.
    """
    d, e = p2 - p1, q2 - q1
    ld, le = math.hypot(*d), math.hypot(*e)
    if ld <= tol or le <= tol:
        return None
    r = q1 - p1
    denom = _cross2(d, e)
    if abs(denom) <= 1e-12 * ld * le:
        if abs(_cross2(d, r)) / ld > tol:
            return None
        s0, s1 = float(np.dot(r, d)) / ld, float(np.dot(q2 - p1, d)) / ld
        lo, hi = max(0.0, min(s0, s1)), min(ld, max(s0, s1))
        if hi - lo > tol:
            mid = p1 + d * (0.5 * (lo + hi) / ld)
            return "overlap", mid, 0.5 * (lo + hi) / ld, 0.5
        if hi - lo >= -tol:
            x = p1 + d * (lo / ld)
            u = float(np.dot(x - q1, e)) / le**2
            return "touch", x, lo / ld, min(max(u, 0.0), 1.0)
        return None
    t = _cross2(r, e) / denom
    u = _cross2(r, d) / denom
    if t < -tol / ld or t > 1 + tol / ld or u < -tol / le or u > 1 + tol / le:
        return None
    t, u = min(max(t, 0.0), 1.0), min(max(u, 0.0), 1.0)
    at_p_end = t * ld <= tol or (1 - t) * ld <= tol
    at_q_end = u * le <= tol or (1 - u) * le <= tol
    return ("touch" if at_p_end or at_q_end else "cross"), p1 + t * d, t, u


def _passes_through(P: np.ndarray, i: int, t: float, q1, q2, u: float, tol: float) -> bool:
    """Does polyline P, touching segment q1-q2 with its interior vertex, go across it?"""
    ld = math.hypot(*(P[i + 1] - P[i]))
    le = math.hypot(*(q2 - q1))
    k = i if t * ld <= tol else i + 1 if (1 - t) * ld <= tol else None
    if k is None or not 0 < k < len(P) - 1:
        return False
    if u * le <= tol or (1 - u) * le <= tol:
        return False  # vertex on vertex: allowed (joined walls)
    e = (q2 - q1) / le
    s_prev, s_next = _cross2(e, P[k - 1] - q1), _cross2(e, P[k + 1] - q1)
    return (s_prev > tol and s_next < -tol) or (s_prev < -tol and s_next > tol)


def _walls_contact(P: np.ndarray, Q: np.ndarray, tol: float):
    for i in range(len(P) - 1):
        for j in range(len(Q) - 1):
            c = _segment_contact(P[i], P[i + 1], Q[j], Q[j + 1], tol)
            if c is None:
                continue
            kind, x, t, u = c
            if kind == "touch":
                if not (_passes_through(P, i, t, Q[j], Q[j + 1], u, tol)
                        or _passes_through(Q, j, u, P[i], P[i + 1], t, tol)):
                    continue
                kind = "cross"
            return kind, x
    return None


def _self_contact(P: np.ndarray, tol: float):
    m = len(P) - 1
    closed = len(P) >= 4 and math.hypot(*(P[0] - P[-1])) <= tol
    for i in range(m):
        for j in range(i + 1, m):
            c = _segment_contact(P[i], P[i + 1], P[j], P[j + 1], tol)
            if c is None:
                continue
            kind, x = c[0], c[1]
            neighbours = j == i + 1 or (closed and i == 0 and j == m - 1)
            if neighbours and kind != "overlap":
                continue
            return kind, x, i, j
    return None


def _pt(x: np.ndarray) -> str:
    return f"({_num(float(x[0]))}, {_num(float(x[1]))})"


def _nearest_wall(p: np.ndarray, polys: list[np.ndarray]) -> tuple[float, int]:
    """(distance from p to the nearest wall segment, index of that wall)."""
    best = (math.inf, -1)
    for w, P in enumerate(polys):
        a, d = P[:-1], P[1:] - P[:-1]
        l2 = np.einsum("ij,ij->i", d, d)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.clip(np.einsum("ij,ij->i", p - a, d) / l2, 0.0, 1.0)
        t = np.where(l2 > 0, t, 0.0)
        dist = float(np.min(np.hypot(*(p - (a + t[:, None] * d)).T)))
        if dist < best[0]:
            best = (dist, w)
    return best


_RAY_DIRS = np.array([[math.cos(a), math.sin(a)]
                      for a in 0.1234 + 2 * math.pi * np.arange(16) / 16])


def _solid_side_hit(p: np.ndarray, polys: list[np.ndarray]) -> int | None:
    """Index of a wall that p sees from its solid (right) side, or None.

    Rays are cast in 16 directions; for each, the first wall segment hit tells which
    side of that wall p is on. One solid-side hit makes p solid: a point inside an
    obstacle standing on the tank floor sees the floor from the fluid side but the
    obstacle from the solid side, and is solid.
    """
    for r in _RAY_DIRS:
        best_s, best = math.inf, None
        for w, P in enumerate(polys):
            a, d = P[:-1], P[1:] - P[:-1]
            denom = r[0] * d[:, 1] - r[1] * d[:, 0]
            ap = a - p
            with np.errstate(divide="ignore", invalid="ignore"):
                s_ray = (ap[:, 0] * d[:, 1] - ap[:, 1] * d[:, 0]) / denom
                t_seg = (ap[:, 0] * r[1] - ap[:, 1] * r[0]) / denom
            ok = (np.abs(denom) > 1e-300) & (s_ray > 0) & (t_seg >= 0) & (t_seg <= 1)
            if not ok.any():
                continue
            k = int(np.argmin(np.where(ok, s_ray, np.inf)))
            if s_ray[k] < best_s:
                best_s, best = float(s_ray[k]), (w, _cross2(d[k], p - a[k]))
        if best is not None and best[1] < 0:  # p is right of the segment it sees first
            return best[0]
    return None


_Walls = list[tuple[Loc, str, np.ndarray]]


def _wall_problems(geometry: Geometry, walls: _Walls, tol: float) -> list[tuple[Loc, str]]:
    out: list[tuple[Loc, str]] = []
    if not walls:
        out.append((("geometry",), "no walls: give geometry.tank or at least one entry in "
                    "geometry.walls"))
    seen: dict[str, int] = {}
    for i, w in enumerate(geometry.walls):
        loc = ("geometry", "walls", i, "name")
        if geometry.tank is not None and w.name == "tank":
            out.append((loc, "= 'tank': the name 'tank' is reserved for geometry.tank; "
                        "choose another name"))
        elif w.name in seen:
            out.append((loc, f"= {w.name!r}: duplicate wall name (also "
                        f"geometry.walls[{seen[w.name]}].name); wall names must be unique"))
        else:
            seen[w.name] = i
    for loc, name, P in walls:
        for k in range(1, len(P)):
            if math.hypot(*(P[k] - P[k - 1])) <= tol:
                out.append((loc + ("points", k), f"wall {name!r}: point {k} repeats point "
                            f"{k - 1} {_pt(P[k])} (zero-length segment)"))
        c = _self_contact(P, tol)
        if c is not None:
            kind, x, i, j = c
            what = "overlaps itself" if kind == "overlap" else "crosses itself"
            out.append((loc + ("points",), f"wall {name!r} {what} at {_pt(x)} (segments {i} "
                        f"and {j}); a wall must be a simple polyline"))
    for b in range(len(walls)):
        for a in range(b):
            c = _walls_contact(walls[a][2], walls[b][2], tol)
            if c is not None:
                what = "overlaps" if c[0] == "overlap" else "crosses"
                out.append((walls[b][0] + ("points",),
                            f"wall {walls[b][1]!r} {what} wall {walls[a][1]!r} "
                            f"({format_loc(walls[a][0])}) at {_pt(c[1])}; walls may only "
                            "touch at an end point"))
    return out


def _block_problems(geometry: Geometry, walls: _Walls, spacing: float | None,
                    tol: float) -> list[tuple[Loc, str]]:
    out: list[tuple[Loc, str]] = []
    blocks, tank = geometry.fluid_blocks, geometry.tank
    polys = [p for _, _, p in walls]
    for i, blk in enumerate(blocks):
        loc: Loc = ("geometry", "fluid_blocks", i)
        (x0, y0), (w, h) = blk.origin, blk.size
        x1, y1 = x0 + w, y0 + h
        rect = f"[{_num(x0)}, {_num(x1)}] x [{_num(y0)}, {_num(y1)}]"
        if spacing is not None and (w < 2 * spacing - tol or h < 2 * spacing - tol):
            side = "width" if w < 2 * spacing - tol else "height"
            out.append((loc + ("size",), f"= [{_num(w)}, {_num(h)}]: block {blk.name!r} is "
                        f"smaller than 2 * particles.spacing = {_num(2 * spacing)} m in "
                        f"{side}; each side must be at least 2 * spacing"))
        if tank is not None and (x0 < -tol or y0 < -tol or x1 > tank.length + tol
                                 or y1 > tank.height + tol):
            out.append((loc, f"block {blk.name!r} {rect} is not inside the tank "
                        f"[0, {_num(tank.length)}] x [0, {_num(tank.height)}] "
                        "(geometry.tank.length x height)"))
            continue
        if polys:
            # A block partly on the solid side (e.g. under a sloping beach) is fine: the
            # builder drops those particles. Entirely on the solid side is a mistake.
            samples = [np.array([x0 + fx * w, y0 + fy * h])
                       for fx in (0.25, 0.5, 0.75) for fy in (0.25, 0.5, 0.75)]
            hits = [_solid_side_hit(p, polys) for p in samples]
            if all(hit is not None for hit in hits):
                out.append((loc, f"block {blk.name!r} {rect} lies on the solid side of wall "
                            f"{walls[hits[4]][1]!r} (the fluid must be to the left of each "
                            "wall's direction of travel)"))
    for j in range(len(blocks)):
        for i in range(j):
            (ax, ay), (aw, ah) = blocks[i].origin, blocks[i].size
            (bx, by), (bw, bh) = blocks[j].origin, blocks[j].size
            ox = min(ax + aw, bx + bw) - max(ax, bx)
            oy = min(ay + ah, by + bh) - max(ay, by)
            if ox > tol and oy > tol:
                out.append((("geometry", "fluid_blocks", j),
                            f"block {blocks[j].name!r} overlaps geometry.fluid_blocks[{i}] "
                            f"({blocks[i].name!r}) on an area of {_num(ox)} m x {_num(oy)} m; "
                            "fluid blocks may touch but not overlap"))
    return out


def _probe_problems(probes: tuple[Probe, ...], walls: _Walls | None,
                    spacing: float | None) -> list[tuple[Loc, str]]:
    out: list[tuple[Loc, str]] = []
    seen: dict[str, int] = {}
    by_name = {name: (loc, P) for loc, name, P in walls} if walls else {}
    for i, pr in enumerate(probes):
        if pr.name in seen:
            out.append((("probes", i, "name"), f"= {pr.name!r}: duplicate probe name (also "
                        f"probes[{seen[pr.name]}].name); probe names must be unique (they "
                        "are the probes.csv columns)"))
        else:
            seen[pr.name] = i
        keys = PROBE_KEYS[pr.type]
        defaults = {"normalise": "none", "datum": 0.0, "radius": 0.0}
        for key in ("position", "radius", "x", "wall", "segments", "normalise", "depth", "datum"):
            value = getattr(pr, key)
            if key not in keys and value is not None and value != defaults.get(key):
                out.append((("probes", i, key), f"= {value!r}: not read by a {pr.type!r} probe "
                            f"(it reads: {', '.join(keys)})"))
        required = {"pressure": ("position",), "gauge": ("x",), "force": ("wall",),
                    "runup": ("wall",), "fluid_pressure": ("position",)}[pr.type]
        for key in required:
            if getattr(pr, key) is None:
                out.append((("probes", i, key), f"required key missing for a {pr.type!r} probe "
                            f"{pr.name!r}"))
        if pr.type == "force" and pr.normalise == "rho_g_d2" and pr.depth is None:
            out.append((("probes", i, "depth"), "required key missing: normalise: rho_g_d2 "
                        "divides by rho0 |g| depth^2 (m)"))
        if pr.wall is not None and walls is not None:
            if pr.wall not in by_name:
                out.append((("probes", i, "wall"), f"= {pr.wall!r}: no such wall (walls: "
                            f"{', '.join(repr(n) for n in by_name) or 'none'})"))
            elif pr.segments is not None:
                nseg = len(by_name[pr.wall][1]) - 1
                a, b = pr.segments
                if not 0 <= a <= b < nseg:
                    out.append((("probes", i, "segments"), f"= [{a}, {b}]: wall {pr.wall!r} has "
                                f"{nseg} segments; need 0 <= first <= last <= {nseg - 1}"))
        if pr.type == "gauge" and pr.x is not None and walls:
            xs = np.concatenate([P[:, 0] for _, _, P in walls])
            if not xs.min() <= pr.x <= xs.max():
                out.append((("probes", i, "x"), f"= {pr.x!r}: gauge {pr.name!r} lies outside the "
                            f"walls' x range [{_num(xs.min())}, {_num(xs.max())}] m"))
        if pr.type == "pressure" and pr.position is not None and walls and spacing is not None:
            dist, w = _nearest_wall(np.asarray(pr.position, dtype=float),
                                    [p for _, _, p in walls])
            if dist > 2 * spacing:
                x, y = pr.position
                out.append((("probes", i, "position"),
                            f"= [{_num(x)}, {_num(y)}]: probe {pr.name!r} is {dist:.4g} m from "
                            f"the nearest wall ({walls[w][1]!r}); a pressure probe reads wall "
                            "pressure and must lie within 2 * particles.spacing = "
                            f"{_num(2 * spacing)} m of a wall segment"))
    return out


#: largest A/d accepted: the first-order solitary theory (and Goring's law) is poor beyond
#: it and a solitary wave breaks near A/d = 0.78 (McCowan 1894)
MAX_AMPLITUDE_RATIO = 0.6


def _wave_problems(waves: Waves, geometry: Geometry | None, walls: _Walls | None,
                   spacing: float | None) -> list[tuple[Loc, str]]:
    out: list[tuple[Loc, str]] = []
    sol = waves.solitary
    if sol is not None:
        ratio = sol.amplitude / sol.depth
        if ratio > MAX_AMPLITUDE_RATIO:
            out.append((("waves", "solitary", "amplitude"), f"= {sol.amplitude!r}: amplitude/depth "
                        f"= {ratio:.3g} > {MAX_AMPLITUDE_RATIO} (first-order solitary theory; "
                        "waves break near 0.78)"))
        if geometry is not None and spacing is not None:
            level = sol.bed + sol.depth
            tops = [b.origin[1] + b.size[1] for b in geometry.fluid_blocks]
            if not any(abs(t - level) <= 0.5 * spacing for t in tops):
                out.append((("waves", "solitary", "depth"), f"= {sol.depth!r}: the still-water "
                            f"level bed + depth = {_num(level)} m is not the top of any fluid "
                            f"block (tops: {', '.join(_num(t) for t in tops)} m); the wave is "
                            "stacked on the still water"))
    pad = waves.paddle
    if pad is not None:
        loc: Loc = ("waves", "paddle")
        if (pad.goring is None) == (pad.series is None):
            out.append((loc, "give exactly one of goring (Goring's law) or series (a CSV time "
                        "series)"))
        if pad.goring is not None and pad.goring.amplitude / pad.goring.depth > MAX_AMPLITUDE_RATIO:
            out.append((loc + ("goring", "amplitude"), f"= {pad.goring.amplitude!r}: amplitude/"
                        f"depth = {pad.goring.amplitude / pad.goring.depth:.3g} > "
                        f"{MAX_AMPLITUDE_RATIO}"))
        if geometry is not None:
            names = [w.name for w in geometry.walls]
            if pad.wall not in names:
                out.append((loc + ("wall",), f"= {pad.wall!r}: no such wall in geometry.walls "
                            f"({', '.join(repr(n) for n in names) or 'none'}; the tank cannot move)"))
    absorber = waves.absorber
    if absorber is not None and geometry is not None:
        loc = ("waves", "absorber", "wall")
        walls = {w.name: w for w in geometry.walls}
        if absorber.wall not in walls:
            out.append((loc, f"= {absorber.wall!r}: no such wall in geometry.walls "
                        f"({', '.join(repr(n) for n in walls) or 'none'}; the tank cannot move)"))
        elif pad is not None and pad.wall == absorber.wall:
            out.append((loc, f"= {absorber.wall!r}: that wall is already the paddle (waves.paddle.wall)"))
        else:
            pts = walls[absorber.wall].points
            if len(pts) != 2 or pts[0][0] != pts[1][0]:
                out.append((loc, f"= {absorber.wall!r}: its points {[list(p) for p in pts]} are not one "
                            "vertical segment [[x, y0], [x, y1]]; the absorber moves in x as a vertical piston"))
    sides: dict[str, int] = {}
    # the other form's keys are errors only when given a value of their own: a resolved case
    # (dump_case) writes every key, defaults included, and must read back
    for i, zone in enumerate(waves.absorbing):
        loc = ("waves", "absorbing", i)
        if zone.side in sides:
            out.append((loc + ("side",), f"= {zone.side!r}: a second zone on that side (also "
                        f"waves.absorbing[{sides[zone.side]}]); give one zone per side"))
        sides.setdefault(zone.side, i)
        if zone.form == "sponge":
            if zone.sigma_max is None:
                out.append((loc + ("sigma_max",), "= None: form 'sponge' needs the damping rate "
                            "sigma_max (1/s) at the zone's far end, e.g. 5.0"))
            if zone.period is not None:
                out.append((loc + ("period",), f"= {zone.period!r}: period belongs to form "
                            "'thesis' (f^(dt/T)); form 'sponge' is already a rate (sigma_max)"))
            if "beta" in zone.model_fields_set and zone.beta != Absorbing.model_fields["beta"].default:
                out.append((loc + ("beta",), f"= {zone.beta!r}: beta belongs to form 'thesis' "
                            "(eq. 3.28); form 'sponge' takes sigma_max and power"))
        else:
            if zone.sigma_max is not None:
                out.append((loc + ("sigma_max",), f"= {zone.sigma_max!r}: sigma_max belongs to "
                            "form 'sponge'; set form: sponge or drop it"))
            if "power" in zone.model_fields_set and zone.power != Absorbing.model_fields["power"].default:
                out.append((loc + ("power",), f"= {zone.power!r}: power belongs to form "
                            "'sponge'; set form: sponge or drop it"))
        if walls:
            xs = np.concatenate([P[:, 0] for _, _, P in walls])
            if zone.length >= xs.max() - xs.min():
                out.append((loc + ("length",), f"= {zone.length!r}: longer than the domain "
                            f"({_num(xs.max() - xs.min())} m between the walls' ends)"))
    return out


def check_semantics(*, geometry: Geometry | None = None, particles: Particles | None = None,
                    probes: tuple[Probe, ...] | None = None,
                    time: Time | None = None,
                    waves: Waves | None = None,
                    physics: Physics | None = None,
                    free_surface: FreeSurface | None = None) -> list[tuple[Loc, str]]:
    """Consistency checks across fields, as (key path, message) pairs.

    Walls: at least one; unique names; no zero-length segments or self-crossings; no
    two walls crossing or overlapping (touching at an end point is fine). Fluid blocks:
    at least 2 * spacing per side, inside the tank, not entirely on the solid side of
    a wall, not overlapping each other. Probes: unique names, within 2 * spacing of a
    wall. Time: dt_initial <= dt_max. The ghost free-surface model needs the renormalised
    pressure gradient. Any argument may be None (its section failed
    field validation): the checks needing it are skipped and the others still run, so
    one message can list everything.
    """
    out: list[tuple[Loc, str]] = []
    spacing = particles.spacing if particles is not None else None
    walls: _Walls | None = None
    if geometry is not None:
        walls = [(("geometry", "tank"), "tank", _tank_points(geometry.tank))] \
            if geometry.tank is not None else []
        walls += [(("geometry", "walls", i), w.name, np.asarray(w.points, dtype=float))
                  for i, w in enumerate(geometry.walls)]
        ground = {name: P for _, name, P in walls}
        for i, st in enumerate(geometry.structures):
            loc = ("geometry", "structures", i)
            if st.ground not in ground:
                out.append((loc + ("ground",), f"= {st.ground!r}: no such wall ({', '.join(map(repr, ground))})"))
                continue
            pts = structure_points(st, ground[st.ground])
            if isinstance(pts, str):
                out.append((loc + ("elevation",), f"= {st.elevation!r}: {pts}"))
            elif st.name in ground:
                out.append((loc + ("name",), f"= {st.name!r}: a wall of that name exists already"))
            else:
                walls.append((loc, st.name, pts))
        extent = [p for _, _, p in walls] + [np.array([b.origin, np.add(b.origin, b.size)])
                                             for b in geometry.fluid_blocks]
        scale = max((float(np.max(np.abs(p))) for p in extent), default=1.0)
        tol = 1e-9 * max(scale, 1e-6)  # geometry typed in decimal: allow round-off only
        out += _wall_problems(geometry, walls, tol)
        out += _block_problems(geometry, walls, spacing, tol)
    if probes is not None:
        out += _probe_problems(probes, walls, spacing)
    if waves is not None:
        out += _wave_problems(waves, geometry, walls, spacing)
    if time is not None and isinstance(time.dt_max, float) and isinstance(time.dt_initial, float):
        if time.dt_initial > time.dt_max:
            out.append((("time", "dt_initial"), f"= {time.dt_initial!r}: must be <= "
                        f"time.dt_max = {time.dt_max!r} s"))
    if physics is not None and free_surface is not None and free_surface.model == "ghost" \
            and physics.pressure_gradient != "renormalised":
        out.append((("free_surface", "model"), f"= 'ghost' needs physics.pressure_gradient = 'renormalised' "
                    f"(the ghost moments enter the corrected gradient), not {physics.pressure_gradient!r}; "
                    "with 'symmetric' use free_surface.model = 'dirichlet'"))
    return out
