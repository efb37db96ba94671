"""Registry of scenario kinds: ``kind`` name -> module implementing ``Config`` and ``run``."""

from __future__ import annotations

import importlib
from types import ModuleType

#: kind name -> module path. Each kind adds its line here.
KINDS: dict[str, str] = {
    "oscillator": "seamanip.scenarios.kinds.oscillator",
    "rov_vehicle": "seamanip.scenarios.kinds.rov_vehicle",
    "rov_tether_payout": "seamanip.scenarios.kinds.rov_tether",
    "ship_arm_depths": "seamanip.scenarios.kinds.ship_arm_depths",
    "rov_camera": "seamanip.scenarios.kinds.rov_camera",
    "rov_camera_stabilised": "seamanip.scenarios.kinds.rov_camera_stabilised",
    "ship_arm_aiming": "seamanip.scenarios.kinds.ship_arm_aiming",
    "assembly": "seamanip.scenarios.kinds.assembly",
    "ship_rov": "seamanip.scenarios.kinds.ship_rov",
}


def kind_module(kind: str) -> ModuleType:
    """Import and return the module of scenario ``kind``.

    A kind module may also define ``plot(dataset) -> dict[str, Figure]``; ``seamanip plot``
    and ``seamanip run`` use it to (re)draw figures from ``results.nc``.

    Parameters
    ----------
    kind : str
        A name in ``KINDS``.

    Returns
    -------
    module

    Raises
    ------
    KeyError
        If the kind is not registered.
    """
    if kind not in KINDS:
        raise KeyError(kind)
    return importlib.import_module(KINDS[kind])
