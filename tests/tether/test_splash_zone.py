"""Splash zone: wave kinematics on the tether's nodes (numpy reference and numba kernel).

A node held at the surface in a regular wave against the Morison force by hand (1e-9);
dry nodes carry only their weight in air and their own mass; the kinematics against
``waves.kinematics.airy_kinematics`` (Z-up) through the frame conversion; the compiled
kernel against the reference on random states through the surface (1e-12) and over an
RK4 integration; zero-amplitude waves on a submerged line equal no waves bit for bit.
"""

import numpy as np
import pytest

from seamanip.tether import kernels as kn
from seamanip.tether.lumped_mass import (
    EndBody,
    LineProperties,
    TetherInputs,
    TetherModel,
    end_loads,
    node_forces,
    node_state,
    pack_state,
    rhs,
)
from seamanip.tether.splash_zone import (
    SampledWaves,
    WaveField,
    sample_nodes_kernel,
    wave_kinematics_ned,
)
from seamanip.waves.dispersion import wavenumber
from seamanip.waves.kinematics import airy_kinematics
from seamanip.waves.sea import synthesise
from seamanip.waves.spectra import Jonswap

RHO = 1025.0
G = 9.81


def _one_node_line(line):
    # 2 segments, slack (rest length 1.5x the span: no tension), middle node at the origin
    model = TetherModel(line=line, n_segments=2, length=3.0)
    top, bot = np.array([-0.6, -0.8, 0.0]), np.array([0.6, 0.8, 0.0])
    r = np.array([top, [0.0, 0.0, 0.0], bot])
    return model, pack_state(model, r), top, bot


@pytest.mark.parametrize("depth", [30.0, np.inf])
def test_node_at_surface_equals_morison_by_hand(depth):
    line = LineProperties(diameter=0.03, mass_per_length=1.2, EA=1e6, Cd_n=1.2, Cd_t=0.01,
                          Ca_n=1.0, Ca_t=0.1)
    model, y, top, bot = _one_node_line(line)
    a, w, phi = 1.5, 0.9, 0.3
    chi = np.deg2rad(25.0)  # propagation 25 deg east of north
    field = WaveField.regular(a, w, direction_ned=chi, depth=depth, phase=phi)
    k = float(wavenumber(np.array([w]), depth, G)[0])
    t = 0.4  # theta = w t + phi = 0.66: crest side, eta = a cos(theta) > 0: wet
    th = w * t + phi
    assert a * np.cos(th) > 0
    inp = TetherInputs(top_pos=top, bottom_pos=bot, waves=field, time=t)
    nf = node_forces(model, y, inp)
    # by hand: Airy at z = 0 (coth(kh) -> 1 in deep water), NED vertical down
    coth = 1.0 if np.isinf(depth) else 1.0 / np.tanh(k * depth)
    uh = a * w * coth * np.cos(th)
    u = np.array([uh * np.cos(chi), uh * np.sin(chi), a * w * np.sin(th)])
    ah = -a * w**2 * coth * np.sin(th)
    acc = np.array([ah * np.cos(chi), ah * np.sin(chi), a * w**2 * np.cos(th)])
    q = (bot - top) / np.linalg.norm(bot - top)  # node tangent
    ln = 1.5  # node length: two halves of the 1.5-m rest segments
    A = np.pi * 0.03**2 / 4
    un = u - (u @ q) * q
    uq = u @ q
    drag = 0.5 * RHO * 1.2 * 0.03 * ln * np.linalg.norm(un) * un \
        + 0.5 * RHO * 0.01 * np.pi * 0.03 * ln * abs(uq) * uq * q
    an = acc - (acc @ q) * q
    aq = (acc @ q) * q
    inertia = RHO * A * ln * ((1 + 1.0) * an + (1 + 0.1) * aq)
    weight = np.array([0.0, 0.0, (1.2 - RHO * A) * G * ln])
    F_hand = drag + inertia + weight
    assert np.all(nf.tension == 0.0)
    np.testing.assert_allclose(nf.drag[1], drag, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(nf.fluid_inertia[1], inertia, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(nf.force[1], F_hand, rtol=1e-9, atol=1e-9 * np.abs(F_hand).max())
    # node acceleration with added mass (normal Ca_n, tangential Ca_t), reference and kernel
    M = (1.2 * ln + RHO * A * ln * 1.0) * (np.eye(3) - np.outer(q, q)) \
        + (1.2 * ln + RHO * A * ln * 0.1) * np.outer(q, q)
    acc_node = np.linalg.solve(M, F_hand)
    for f in (rhs, kn.rhs_fast):
        np.testing.assert_allclose(f(model, y, inp)[3:], acc_node, rtol=1e-9,
                                   atol=1e-9 * np.abs(acc_node).max())


def test_dry_node_in_a_trough_feels_only_gravity():
    line = LineProperties(diameter=0.03, mass_per_length=1.2, EA=1e6)
    model, y, top, bot = _one_node_line(line)
    field = WaveField.regular(1.0, 0.9, depth=np.inf, phase=np.pi)  # trough at t = 0
    inp = TetherInputs(top_pos=top, bottom_pos=bot, current=(0.5, 0.2, 0.0), waves=field)
    nf = node_forces(model, y, inp)
    assert not nf.wet[1]
    np.testing.assert_array_equal(nf.drag[1], 0.0)  # no drag, not even from the current
    np.testing.assert_array_equal(nf.fluid_inertia[1], 0.0)
    assert nf.force[1] == pytest.approx([0.0, 0.0, 1.2 * 1.5 * G], rel=1e-15)
    assert nf.add_n[1] == 0.0 and nf.add_t[1] == 0.0
    for f in (rhs, kn.rhs_fast):
        assert f(model, y, inp)[3:] == pytest.approx([0.0, 0.0, G], rel=1e-14)
    el, ek = end_loads(model, y, inp), kn.end_loads_fast(model, y, inp)
    # the end nodes at z = 0 in a trough are dry too: mass matrices without added mass
    assert el.top_mass == pytest.approx(1.2 * 0.75 * np.eye(3), rel=1e-14)
    assert ek.top_mass == pytest.approx(el.top_mass, rel=1e-13)


def test_kinematics_equal_airy_kinematics_in_zup():
    sea = synthesise(Jonswap(hs=3.0, tp=9.0), 40, 0.3, 2.5, heading=np.deg2rad(130),
                     depth=60.0, seed=4)
    field = WaveField.from_sea(sea)
    rng = np.random.default_rng(0)
    r = np.column_stack([rng.uniform(-50, 50, 30), rng.uniform(-50, 50, 30),
                         rng.uniform(3.5, 60.0, 30)])  # NED, below any trough
    for t in (0.0, 7.3):
        eta, wet, u, a = wave_kinematics_ned(field, t, r)
        zup = r * np.array([1.0, -1.0, -1.0])
        ref = airy_kinematics(sea, [t], zup)
        assert np.all(wet)
        np.testing.assert_allclose(eta, ref.eta[0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(u, ref.velocity[0] * [1, -1, -1], rtol=1e-11, atol=1e-12)
        np.testing.assert_allclose(a, ref.acceleration[0] * [1, -1, -1], rtol=1e-11,
                                   atol=1e-12)


def _surface_case(seed):
    """A random line from above the surface (a crane tip) down through the splash zone."""
    rng = np.random.default_rng(seed)
    N = int(rng.integers(4, 20))
    L = float(rng.uniform(10.0, 40.0))
    line = LineProperties(diameter=float(rng.uniform(0.01, 0.05)),
                          mass_per_length=float(rng.uniform(0.2, 2)),
                          EA=float(10 ** rng.uniform(4.5, 6)), damping_ratio=0.5,
                          EI=float(rng.choice([0.0, 5.0])), Cd_n=1.2, Cd_t=0.01,
                          Ca_n=float(rng.uniform(0.5, 1.2)), Ca_t=float(rng.uniform(0, 0.3)))
    free = seed % 3 == 2
    model = TetherModel(line=line, n_segments=N, length=L, seabed_depth=None,
                        end_body=EndBody(mass=20.0, volume=0.01, CdA=0.3, Ca=0.6)
                        if free else None)
    top = np.array([0.0, 0.0, -float(rng.uniform(2.0, 8.0))])  # above the water
    d = rng.normal(size=3)
    d[2] = abs(d[2]) + 1.5
    d /= np.linalg.norm(d)
    bot = top + d * 0.95 * L
    s = np.linspace(0, 1, N + 1)[:, None]
    r = top + s * (bot - top) + rng.normal(scale=0.3, size=(N + 1, 3))
    r[0] = top
    if not free:
        r[-1] = bot
    v = rng.normal(scale=0.5, size=(N + 1, 3))
    sea = synthesise(Jonswap(hs=float(rng.uniform(2, 5)), tp=8.0), 25, 0.3, 2.5,
                     heading=float(rng.uniform(0, 2 * np.pi)),
                     depth=float(rng.choice([40.0, np.inf])), seed=seed)
    inp = TetherInputs(top_pos=top, top_vel=rng.normal(size=3), bottom_pos=bot,
                       bottom_vel=rng.normal(size=3), current=rng.normal(scale=0.3, size=3),
                       waves=WaveField.from_sea(sea), time=float(rng.uniform(0, 100)))
    return model, pack_state(model, r, v), inp


def test_kernel_equals_reference_with_waves_on_random_states():
    n_wet = n_dry = 0
    for seed in range(30):
        model, y, inp = _surface_case(seed)
        nf = node_forces(model, y, inp)
        n_wet += int(nf.wet.sum())
        n_dry += int((~nf.wet).sum())
        ref = rhs(model, y, inp)
        got = kn.rhs_fast(model, y, inp)
        assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref)), seed
        el, ek = end_loads(model, y, inp), kn.end_loads_fast(model, y, inp)
        for a_, b_ in ((el.top_force, ek.top_force), (el.bottom_force, ek.bottom_force),
                       (el.top_mass, ek.top_mass), (el.bottom_mass, ek.bottom_mass)):
            np.testing.assert_allclose(b_, a_, rtol=1e-12,
                                       atol=1e-12 * (np.max(np.abs(a_)) + 1e-300))
    assert n_wet > 100 and n_dry > 20  # both kinds of node were exercised


def test_rk4_integration_with_waves_equals_reference():
    model, y0, inp = _surface_case(5)
    top, bot = np.asarray(inp.top_pos), np.asarray(inp.bottom_pos)
    vt, vb = np.asarray(inp.top_vel), np.asarray(inp.bottom_vel)
    h, n, t0 = 2e-4, 400, float(inp.time)

    def f(s, y):
        return rhs(model, y, TetherInputs(top_pos=top + vt * s, top_vel=vt,
                                          bottom_pos=bot + vb * s, bottom_vel=vb,
                                          current=inp.current, waves=inp.waves,
                                          time=t0 + s))

    y = y0.copy()
    for i in range(n):
        s = i * h
        k1 = f(s, y)
        k2 = f(s + h / 2, y + h / 2 * k1)
        k3 = f(s + h / 2, y + h / 2 * k2)
        k4 = f(s + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    run = kn.integrate_rk4_fixed(model, y0, n, h, top=[top, vt], bottom=[bot, vb],
                                 current=inp.current, waves=inp.waves, t0=t0)
    assert np.max(np.abs(run.y - y)) <= 1e-10 * np.max(np.abs(y))
    # without waves the compiled run differs (the waves act)
    still = kn.integrate_rk4_fixed(model, y0, n, h, top=[top, vt], bottom=[bot, vb],
                                   current=inp.current)
    assert np.max(np.abs(still.y - y)) > 1e-6


def test_zero_waves_on_a_submerged_line_equal_still_water_bit_for_bit():
    # every node below the surface, zero amplitude: the wave path adds exact zeros
    model, y, inp = _surface_case(7)
    r = y[:3 * model.n_free].reshape(-1, 3).copy()
    r[:, 2] += 20.0
    y = pack_state(model, r, y[3 * model.n_free:].reshape(-1, 3))
    top = np.asarray(inp.top_pos) + [0, 0, 20.0]
    bot = np.asarray(inp.bottom_pos) + [0, 0, 20.0]
    calm = WaveField(np.zeros(3), np.array([0.5, 0.8, 1.1]), np.array([0.03, 0.07, 0.12]),
                     np.zeros(3), np.tile([1.0, 0.0], (3, 1)))
    a = TetherInputs(top_pos=top, bottom_pos=bot, current=inp.current)
    b = TetherInputs(top_pos=top, bottom_pos=bot, current=inp.current, waves=calm, time=3.0)
    assert np.all(node_forces(model, y, b).wet)
    for f in (rhs, kn.rhs_fast):
        assert np.array_equal(f(model, y, a), f(model, y, b))


def _sampled(model, y, inp, H):
    r0, v0 = node_state(model, y, inp)
    return SampledWaves.sample(inp.waves, float(inp.time), H, r0, v0), r0, v0


def test_sampled_waves_at_the_step_ends_equal_the_field():
    model, y, inp = _surface_case(4)
    H = 0.01
    sw, r0, v0 = _sampled(model, y, inp, H)
    for f, rr in ((0.0, r0), (1.0, r0 + H * v0)):
        eta, wet, u, a = wave_kinematics_ned(inp.waves, float(inp.time) + f * H, rr)
        eta_s, wet_s, u_s, a_s = wave_kinematics_ned(sw, float(inp.time) + f * H, rr)
        np.testing.assert_allclose(eta_s, eta, rtol=0, atol=1e-13)
        assert np.array_equal(wet_s, wet)
        np.testing.assert_allclose(u_s, u, rtol=0, atol=1e-13)
        np.testing.assert_allclose(a_s, a, rtol=0, atol=1e-13)
    # the compiled sampling equals the numpy one
    K = np.empty((2, r0.shape[0], 7))
    W = inp.waves.packed()
    sample_nodes_kernel(W, float(inp.waves.depth), float(inp.time), H, r0, v0, K)
    np.testing.assert_allclose(K, sw.samples, rtol=1e-13, atol=1e-13)


def test_sampled_waves_kernel_equals_reference_and_stays_close_to_the_field():
    """Sampled (start/end of a 10 ms step, linear between) vs every-stage evaluation."""
    worst = 0.0
    n_dry = 0
    for seed in range(12):
        model, y, inp = _surface_case(seed)
        H = 0.01
        sw, _, _ = _sampled(model, y, inp, H)
        for f in (0.0, 0.37, 0.5, 1.0):
            t = float(inp.time) + f * H
            exact = TetherInputs(inp.top_pos, inp.top_vel, inp.bottom_pos, inp.bottom_vel,
                                 inp.current, waves=inp.waves, time=t)
            samp = TetherInputs(inp.top_pos, inp.top_vel, inp.bottom_pos, inp.bottom_vel,
                                inp.current, waves=sw, time=t)
            ref = rhs(model, y, samp)
            got = kn.rhs_fast(model, y, samp)
            assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref)), (seed, f)
            el, ek = end_loads(model, y, samp), kn.end_loads_fast(model, y, samp)
            np.testing.assert_allclose(ek.top_force, el.top_force, rtol=1e-12, atol=1e-9)
            np.testing.assert_allclose(ek.bottom_mass, el.bottom_mass, rtol=1e-12, atol=1e-9)
            # the same state: only the interpolation in time differs from the field
            nf_e, nf_s = node_forces(model, y, exact), node_forces(model, y, samp)
            n_dry += int((~nf_s.wet).sum())
            if np.array_equal(nf_e.wet, nf_s.wet):
                d = rhs(model, y, exact)
                worst = max(worst, float(np.max(np.abs(ref - d)) / np.max(np.abs(d))))
    assert n_dry > 10
    assert worst < 1e-3, worst


def test_rk4_integration_with_sampled_waves_equals_reference():
    model, y0, inp = _surface_case(5)
    top, bot = np.asarray(inp.top_pos), np.asarray(inp.bottom_pos)
    vt, vb = np.asarray(inp.top_vel), np.asarray(inp.bottom_vel)
    h, n, t0 = 2e-4, 50, float(inp.time)
    sw, _, _ = _sampled(model, y0, inp, n * h)

    def f(s, y):
        return rhs(model, y, TetherInputs(top_pos=top + vt * s, top_vel=vt,
                                          bottom_pos=bot + vb * s, bottom_vel=vb,
                                          current=inp.current, waves=sw, time=t0 + s))

    y = y0.copy()
    for i in range(n):
        s = i * h
        k1 = f(s, y)
        k2 = f(s + h / 2, y + h / 2 * k1)
        k3 = f(s + h / 2, y + h / 2 * k2)
        k4 = f(s + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    run = kn.integrate_rk4_fixed(model, y0, n, h, top=[top, vt], bottom=[bot, vb],
                                 current=inp.current, waves=sw, t0=t0)
    assert np.max(np.abs(run.y - y)) <= 1e-10 * np.max(np.abs(y))
    # against the field at every stage: second order in the step, a small part of what
    # the waves do over it (a random, strongly agitated state: 2e-3 at 10 ms)
    kw = dict(top=[top, vt], bottom=[bot, vb], current=inp.current, t0=t0)
    exact = kn.integrate_rk4_fixed(model, y0, n, h, waves=inp.waves, **kw).y
    still = kn.integrate_rk4_fixed(model, y0, n, h, **kw).y
    ratio = []
    for k in (n, n // 2):
        swk, _, _ = _sampled(model, y0, inp, k * h)
        a = kn.integrate_rk4_fixed(model, y0, k, h, waves=swk, **kw).y
        b = kn.integrate_rk4_fixed(model, y0, k, h, waves=inp.waves, **kw).y
        c = kn.integrate_rk4_fixed(model, y0, k, h, **kw).y
        ratio.append(np.max(np.abs(a - b)) / np.max(np.abs(b - c)))
    assert np.max(np.abs(exact - still)) > 0.05
    assert ratio[0] < 5e-3 and ratio[1] < ratio[0] / 2.5, ratio


def test_bad_sampled_waves():
    with pytest.raises(ValueError, match=r"allowed \(2, P, 7\)"):
        SampledWaves(0.0, 0.01, np.zeros((3, 4, 7)))
    with pytest.raises(ValueError, match="allowed > 0"):
        SampledWaves(0.0, 0.0, np.zeros((2, 4, 7)))


def test_bad_wave_field():
    with pytest.raises(ValueError, match="unit vectors"):
        WaveField(np.ones(1), np.ones(1), np.ones(1), np.zeros(1), np.array([[1.0, 1.0]]))
    with pytest.raises(ValueError, match="one length"):
        WaveField(np.ones(2), np.ones(1), np.ones(1), np.zeros(1), np.array([[1.0, 0.0]]))
    with pytest.raises(ValueError, match="depth"):
        WaveField.regular(1.0, 0.5, depth=-3.0)
