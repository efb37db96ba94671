"""Mass properties of paper 001's arm as scenario parameters (both ship kinds).

``[arm.link1]`` / ``[arm.link2]`` (azimuth / elevation link: ``mass_kg``, ``com_m`` in the
link's DH frame, ``inertia_kg_m2`` about the centre of mass; each key replaces the
variant's Table 6 value) and a point-mass payload on the elevation link (``payload_kg``
at ``payload_position_m`` in its DH frame ``{2}``); see
:func:`seamanip.systems.paper001_arm.chain`.
"""

from __future__ import annotations

from seamanip.scenarios.base import ScenarioModel
from seamanip.scenarios.schema import (
    InertiaMatrix3,
    NonNegativeFloat,
    PositiveFloat,
    Vector3,
    param,
)

__all__ = ["ArmMassProperties", "LinkSpec"]


class LinkSpec(ScenarioModel):
    """One link's mass properties (omitted keys: the variant's Table 6 values)."""

    mass_kg: PositiveFloat | None = param(None, unit="kg", description="link mass")
    com_m: Vector3 | None = param(None, unit="m", description="centre of mass in the link's "
                                  "DH frame (Table 6's r_i)")
    inertia_kg_m2: InertiaMatrix3 | None = param(
        None, unit="kg m2", description="inertia tensor about the centre of mass, link axes "
        "(3x3, or its diagonal)")


class ArmMassProperties(ScenarioModel):
    """The arm's link masses, centres of mass, inertias and payload."""

    link1: LinkSpec = param(LinkSpec(), description="azimuth link (Table 6: 150 kg)")
    link2: LinkSpec = param(LinkSpec(), description="elevation link (Table 6: 128 kg, "
                            "r_x2 = 0.64 m)")
    payload_kg: NonNegativeFloat = param(0.0, unit="kg",
                                         description="point-mass payload on the elevation link")
    payload_position_m: Vector3 = param(
        (0.0, 0.0, 0.0), unit="m", description="payload position in the elevation link's DH "
        "frame {2} (x_2 along the arm)")

    def library(self) -> tuple[tuple, object]:
        """The library's ``(links, payload)`` for :func:`seamanip.systems.paper001_arm.chain`.

        Returns
        -------
        (tuple of LinkMass or None, Payload or None)
        """
        from seamanip.systems.paper001_arm import LinkMass, Payload

        links = tuple(
            None if (s.mass_kg is None and s.com_m is None and s.inertia_kg_m2 is None)
            else LinkMass(s.mass_kg, s.com_m, s.inertia_kg_m2)
            for s in (self.link1, self.link2))
        payload = (Payload(self.payload_kg, self.payload_position_m) if self.payload_kg > 0
                   else None)
        return links, payload
