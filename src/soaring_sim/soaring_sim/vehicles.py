"""The registry of vehicles: what the ``vehicle`` setting may name, and how each is built.

The core knows the ``Vehicle`` protocol and its own point mass (soaring_sim.core.vehicle); this
module, above the core and the plug-ins, maps a name to a builder: ``point_mass`` to the core's
``PointMassVehicle`` and ``jsbsim:<aircraft>`` to soaring_sim.jsbsim's ``JSBSimVehicle`` (JSBSim
loads only when one is built). A third vehicle is one more ``VehicleKind`` in ``KINDS``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from soaring_sim.core.config import ClimbConfig
from soaring_sim.core.loop import Controller, Trajectory, fly_vehicle
from soaring_sim.core.species import species_name
from soaring_sim.core.vehicle import PointMassVehicle, Vehicle
from soaring_sim.jsbsim.names import JSBSIM_PREFIX, JSBSIM_VEHICLES


def _jsbsim(config: ClimbConfig, model: str) -> Vehicle:
    from soaring_sim.jsbsim.vehicle import JSBSimVehicle  # JSBSim loads only when flown

    return JSBSimVehicle(config, aircraft=model)


def _check_jsbsim(model: str) -> None:
    from soaring_sim.jsbsim.aircraft import aircraft_xml

    aircraft_xml(model)


@dataclass(frozen=True, kw_only=True)
class VehicleKind:
    """A family of vehicles: the names it answers to, its builder and its cheap check."""

    names: tuple[str, ...]
    """The names it answers to (``--vehicle``'s choices)."""
    build: Callable[[ClimbConfig, str], Vehicle]
    """The vehicle of a config, given the name after ``prefix`` (the whole name without one)."""
    check: Callable[[str], None] = lambda model: None
    """Refuse, with one line, what cannot be built here, without building it."""
    prefix: str = ''
    own_airframe: bool = False
    """Whether the vehicle is its own airframe (a JSBSim aircraft: minisgs, or a bird of the
    paper), so that a climb's ``species`` must name that airframe, not another."""

    def model_of(self, name: str) -> str | None:
        """What ``build`` takes for ``name``, or None when ``name`` is not of this kind."""
        if name not in self.names:
            return None
        return name.removeprefix(self.prefix)


KINDS = (
    VehicleKind(names=(PointMassVehicle.name,), build=lambda config, _: PointMassVehicle(config)),
    VehicleKind(names=JSBSIM_VEHICLES, build=_jsbsim, check=_check_jsbsim,
                prefix=JSBSIM_PREFIX, own_airframe=True),
)
VEHICLES = tuple(name for kind in KINDS for name in kind.names)
"""The vehicles a climb can name (``--vehicle``); the first is the default."""


def _kind_of(name: str) -> tuple[VehicleKind, str]:
    """The kind that builds vehicle ``name`` and what its builder takes; ValueError naming the
    known ones (as a setting's choices are refused)."""
    for kind in KINDS:
        model = kind.model_of(name)
        if model is not None:
            return kind, model
    raise ValueError(f'unknown vehicle {name!r} (known: {", ".join(VEHICLES)})')


def _vehicle_of(config: ClimbConfig) -> tuple[VehicleKind, str]:
    """``_kind_of`` the config's vehicle once its kind's check has passed, refusing (ValueError,
    one line) a species that contradicts a vehicle that is its own airframe: what flies is what
    is named."""
    kind, model = _kind_of(config.vehicle)
    kind.check(model)
    if kind.own_airframe and species_name(config.species) != species_name(model):
        raise ValueError(f'species {config.species} contradicts vehicle {config.vehicle}, which '
                         f'flies its own airframe ({model}): leave species out or give '
                         f'species={model}')
    return kind, model


def make_vehicle(config: ClimbConfig) -> Vehicle:
    """The vehicle ``config.vehicle`` names, at the climb's initial state (ValueError with one
    line when it cannot be built, e.g. JSBSim missing, or contradicts the species)."""
    kind, model = _vehicle_of(config)
    return kind.build(config, model)


def check_vehicle(config: ClimbConfig) -> None:
    """Refuse, with one line, a vehicle that cannot be built here (unknown name, JSBSim
    missing, no such aircraft) or that contradicts the species, without building it."""
    _vehicle_of(config)


def fly_climb(config: ClimbConfig) -> Trajectory:
    """Fly one climb of the configured vehicle in this process with the same cores as the
    graph."""
    return fly_vehicle(make_vehicle(config), Controller(config))
