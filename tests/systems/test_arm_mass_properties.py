"""Paper 001's arm with a user's link masses, centres of mass, inertias and a payload."""

from __future__ import annotations

import numpy as np
import pytest

from seamanip.multibody.model import make_link, with_point_mass
from seamanip.systems import paper001_arm as pa
from seamanip.systems import ship_arm_study as sas


def _about_origin(m, c, Ic):
    c = np.asarray(c, float)
    return np.asarray(Ic) + m * (c @ c * np.eye(3) - np.outer(c, c))


def test_point_mass_adds_mass_first_and_second_moments():
    link = make_link(3.0, (0.2, -0.1, 0.05), ixx=0.4, iyy=0.5, izz=0.3, ixy=0.01)
    p = np.array([0.7, 0.1, -0.2])
    out = with_point_mass(link, 2.0, p)
    assert out.mass == 5.0
    np.testing.assert_allclose(out.mass * out.com, 3.0 * link.com + 2.0 * p, rtol=1e-14)
    # second moments about the link origin add: body + point (p p^T form)
    np.testing.assert_allclose(
        _about_origin(out.mass, out.com, out.inertia),
        _about_origin(3.0, link.com, link.inertia) + 2.0 * (p @ p * np.eye(3) - np.outer(p, p)),
        rtol=1e-12, atol=1e-14)
    assert with_point_mass(link, 0.0, p) is link
    with pytest.raises(ValueError):
        with_point_mass(link, -1.0, p)


def test_link_overrides_replace_table6_values():
    user = pa.LinkMass(mass_kg=140.0, com_m=(0.7, 0.0, 0.0),
                       inertia_kg_m2=((0.2, 0, 0), (0, 15.0, 0), (0, 0, 15.0)))
    ch = pa.chain("paper", links=(None, user))
    assert ch.links[0].mass == pa.TABLE6["m_1"]
    assert ch.links[1].mass == 140.0 and ch.links[1].com[0] == 0.7
    assert ch.links[1].inertia[1, 1] == 15.0
    with pytest.raises(ValueError, match="2 entries"):
        pa.chain("paper", links=(None,))


def test_payload_raises_the_elevation_gravity_torque_by_its_moment():
    """Gravity torque of the elevation joint: (m2 r_x2 + m_p L) g cos(theta2) (Table 4)."""
    L, mp = 1.5, 20.0
    base = sas.StudyConfig(cases=(), trajectory_duration_s=3.0)
    loaded = sas.StudyConfig(cases=(), trajectory_duration_s=3.0,
                             arm_payload=pa.Payload(mp, (L, 0.0, 0.0)))
    r0, r1 = sas.undisturbed_case(base), sas.undisturbed_case(loaded)
    j = sas.GROUP_NAMES.index("gravity")
    g0, g1 = r0.groups[:, 1, j], r1.groups[:, 1, j]
    m2, rx2 = pa.TABLE6["m_2"], pa.TABLE6["r_x2"]
    np.testing.assert_allclose(g1, g0 * (m2 * rx2 + mp * L) / (m2 * rx2), rtol=1e-10)
    # the azimuth joint carries no gravity torque either way (vertical axis)
    np.testing.assert_allclose(r1.groups[:, 0, j], 0.0, atol=1e-9)


def test_scenario_arm_keys_reach_the_model(tmp_path):
    from seamanip.scenarios.load import load_scenario

    f = tmp_path / "a.toml"
    f.write_text('kind = "ship_arm_depths"\n[arm]\npayload_kg = 25.0\n'
                 'payload_position_m = [1.2, 0.0, 0.0]\n'
                 '[arm.link2]\nmass_kg = 130.0\ninertia_kg_m2 = [0.2, 15.0, 15.0]\n')
    cfg = load_scenario(f).config
    study = cfg.study()
    assert study.arm_payload.mass_kg == 25.0
    assert study.arm_links[0] is None and study.arm_links[1].mass_kg == 130.0
    g = tmp_path / "b.toml"
    g.write_text('kind = "ship_arm_aiming"\n[arm]\npayload_kg = 5.0\n'
                 '[arm.link1]\ncom_m = [0.0, 0.1, 0.0]\n')
    assert load_scenario(g).config.arm.library()[1].mass_kg == 5.0
    bad = tmp_path / "c.toml"
    bad.write_text('kind = "ship_arm_depths"\n[arm.link2]\ninertia_kg_m2 = [100.0, 1.0, 1.0]\n')
    from seamanip.scenarios.load import ScenarioError

    with pytest.raises(ScenarioError, match=r"arm\.link2\.inertia_kg_m2"):
        load_scenario(bad)
