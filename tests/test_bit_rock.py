"""The bit–rock law, regime by regime, against hand-computed numbers (docs/MODEL.md section 2)."""

import math

import pytest

import numpy as np

from drill_env.bit_rock import AXIAL_STICK, BACKWARD, BOUNCE, SLIP_DOWN, SLIP_UP, STICK, BitRockLaw, solve_bit, surface_ahead, sweep_surface


@pytest.fixture(scope="module")
def law(paper):
    return BitRockLaw.from_config(paper)


def test_constants(law):
    a = 0.108
    assert law.K_w == pytest.approx(a * 0.6 * 60e6)
    assert law.K_t == pytest.approx(0.5 * a * a * 60e6)
    assert law.W_fs == pytest.approx(a * 1.2e-3 * 60e6)
    assert law.T_fs == pytest.approx(0.5 * a * a * 1.0 * 0.6 * 1.2e-3 * 60e6)


def test_steady_drilling_formulas(law):
    # docs/MODEL.md section 4: W_0 = 15 kN, 120 rpm -> d_0 = 1.86 mm/rev, T_0 = 902 N m, V_0 = 13.4 m/h
    w = 120 * 2 * math.pi / 60
    assert law.depth_of_cut(15e3) == pytest.approx(1.858e-3, abs=5e-7)
    assert law.torque(15e3) == pytest.approx(902.1, abs=0.1)
    assert law.rop(15e3, w) * 3600 == pytest.approx(13.38, abs=0.01)
    W, T = law.forces(law.depth_of_cut(15e3), law.W_fs)
    assert W == pytest.approx(15e3) and T == pytest.approx(law.torque(15e3))
    assert law.forces(-1e-4, law.W_fs) == (0.0, 0.0)


A_U, A_T = 1e-6, 1e-3  # dt/m [m/s per N], dt/I [rad/s per N m]


def call(law, Vf, Wf, d, stuck=False, backward=False):
    return solve_bit(law.array(), Vf, Wf, A_U, A_T, d, stuck, backward)


def test_slip_downward_mobilises_the_wear_flats(law):
    d = 1e-3
    V, Om, W, T, wf, reg = call(law, 0.05, 12.0, d)
    assert reg == SLIP_DOWN and wf == law.W_fs
    assert W == pytest.approx(law.K_w * d + law.W_fs)
    assert T == pytest.approx(law.K_t * d + law.T_fs)
    assert V == pytest.approx(0.05 - A_U * W) and Om == pytest.approx(12.0 - A_T * T)


def test_slip_upward_loses_wear_flat_contact(law):
    d = 1e-3
    V, Om, W, T, wf, reg = call(law, -0.01, 12.0, d)
    assert reg == SLIP_UP and wf == 0.0
    assert W == pytest.approx(law.K_w * d) and T == pytest.approx(law.K_t * d)
    assert V == pytest.approx(-0.01 - A_U * W) and V < 0


def test_axial_stick_takes_the_filippov_value(law):
    d = 1e-3
    W_c = law.K_w * d
    Vf = A_U * (W_c + 0.4 * law.W_fs)  # the string brings W_c + 0.4 W_fs
    V, Om, W, T, wf, reg = call(law, Vf, 12.0, d)
    assert reg == AXIAL_STICK and V == 0.0
    assert wf == pytest.approx(0.4 * law.W_fs)
    assert W == pytest.approx(W_c + 0.4 * law.W_fs)
    assert T == pytest.approx(law.K_t * d + law.friction_arm * 0.4 * law.W_fs)


def test_torsional_stick_holds_until_threshold_then_slips(law):
    d = 1e-3
    threshold = law.K_t * d + law.T_fs
    hold = call(law, 0.0, A_T * 0.999 * threshold, d, stuck=True)
    assert hold[5] == STICK and hold[0] == 0.0 and hold[1] == 0.0
    assert hold[3] == pytest.approx(0.999 * threshold)  # reaction torque reported
    slip = call(law, 0.0, A_T * 1.01 * threshold, d, stuck=True)
    assert slip[5] != STICK and slip[1] > 0
    # a bit coming to rest enters stick instead of turning backwards
    rest = call(law, 0.0, A_T * 0.5 * threshold, d, stuck=False)
    assert rest[5] == STICK and rest[1] == 0.0


def test_stuck_bit_turns_backwards_below_minus_T_fs_with_friction_opposing(law):
    d = 1e-3
    # inside the friction band [-T_fs, T_c + T_fs] the bit stays stuck, the reaction is the torque
    held = call(law, 0.0, -A_T * 0.9 * law.T_fs, d, stuck=True)
    assert held[5] == STICK and held[1] == 0.0 and held[3] == pytest.approx(-0.9 * law.T_fs)
    edge = call(law, 0.0, -A_T * law.T_fs, d, stuck=True)
    assert edge[5] == STICK
    # below -T_fs it turns backwards: no cutting, friction reversed and fully mobilised while the
    # string pushes the bit down (V > 0): T = -T_fs, W = W_fs, Ω = Ω_f + dt/I T_fs
    Vf, Wf = 0.02, -A_T * 1.5 * law.T_fs
    V, Om, W, T, wf, reg = call(law, Vf, Wf, d, stuck=True)
    assert reg == BACKWARD
    assert wf == law.W_fs and W == law.W_fs
    assert T == pytest.approx(-law.T_fs)
    assert Om == pytest.approx(Wf + A_T * law.T_fs) and Om < 0
    assert V == pytest.approx(Vf - A_U * law.W_fs)
    # the string lifts the bit (V < 0): the wear flats unload, nothing opposes the rotation
    V, Om, W, T, wf, reg = call(law, -0.01, Wf, d, stuck=True)
    assert reg == BACKWARD and W == 0.0 and T == 0.0 and Om == Wf and V == -0.01
    # axially held in between: W_f takes the Filippov value, T = -½ a γ μ W_f
    Vf = A_U * 0.3 * law.W_fs
    V, Om, W, T, wf, reg = call(law, Vf, Wf, d, stuck=True)
    assert reg == BACKWARD and V == 0.0 and wf == pytest.approx(0.3 * law.W_fs)
    assert T == pytest.approx(-law.friction_arm * 0.3 * law.W_fs)


def test_backward_turning_bit_sticks_again_inside_the_band_or_keeps_turning(law):
    d = 1e-3
    # still driven below -T_fs: keeps turning backwards
    go = call(law, 0.01, -A_T * 2.0 * law.T_fs, d, backward=True)
    assert go[5] == BACKWARD and go[1] < 0 and go[3] == pytest.approx(-law.T_fs)
    # the friction stops it within the step: stick, with the reaction inside the band
    stop = call(law, 0.01, -A_T * 0.5 * law.T_fs, d, backward=True)
    assert stop[5] == STICK and stop[1] == 0.0 and stop[3] == pytest.approx(-0.5 * law.T_fs)
    # the string torque has reversed beyond T_c + T_fs: it turns forward at once (cutting again)
    fwd = call(law, 0.01, A_T * 2.0 * (law.K_t * d + law.T_fs), d, backward=True)
    assert fwd[5] in (SLIP_DOWN, SLIP_UP, AXIAL_STICK) and fwd[1] > 0
    # a forward-slipping bit brought to rest by a strongly negative torque turns backwards
    back = call(law, 0.01, -A_T * 3.0 * law.T_fs, d)
    assert back[5] == BACKWARD and back[1] < 0


def test_torque_on_bit_never_below_minus_T_fs(law):
    rng = np.random.default_rng(0)
    lo = np.inf
    for _ in range(2000):
        Vf, Wf = rng.normal(0, 0.05), rng.normal(0, 5 * A_T * law.T_fs)
        r = call(law, Vf, Wf, abs(rng.normal(0, 1e-3)), stuck=bool(rng.random() < 0.5), backward=bool(rng.random() < 0.5))
        lo = min(lo, r[3])
        assert r[3] >= -law.T_fs * (1 + 1e-12)
    assert lo == pytest.approx(-law.T_fs)  # the bound is reached


def test_rock_surface_is_cut_forward_only_and_read_one_blade_back():
    n_pts, blade = 8, 2 * math.pi / 4
    dphi = blade / n_pts
    surf = np.zeros(n_pts)
    # steady forward drilling: the blade at grid point k cuts k*dphi to depth k (mm); the look-up
    # one blade spacing later sees those depths (the blade's own pending cut is not yet read)
    k, pend = 0.0, 0.0
    for step in range(1, 3 * n_pts + 1):
        k, pend = sweep_surface(surf, dphi, k, pend, (step - 1) * dphi, step * dphi, step - 1.0, float(step))
    assert k == 3 * n_pts and pend == 3 * n_pts
    phi = k * dphi + 0.25 * dphi
    assert surface_ahead(surf, dphi, blade, phi) == pytest.approx((2 * n_pts) + 0.25)
    # a bit above the surface cuts nothing
    before = surf.copy()
    k2, pend2 = sweep_surface(surf, dphi, k, pend, k * dphi, (k + 3) * dphi, 0.0, 0.0)
    assert np.array_equal(surf[[int(k + j) % n_pts for j in (1, 2)]], before[[int(k + j) % n_pts for j in (1, 2)]])
    assert surf[int(k) % n_pts] == pend  # the pending cut at k became final when the blade left its cell
    # backwards it cuts nothing either; leaving a cell backwards makes its pending cut final
    surf[:] = 0.0
    k3, pend3 = sweep_surface(surf, dphi, 10.0, 5.0, 10.5 * dphi, 7.5 * dphi, 9.0, 9.0)
    assert k3 == 7.0 and pend3 == -np.inf
    assert surf[10 % n_pts] == 5.0 and surf[9 % n_pts] == 0.0 and surf[8 % n_pts] == 0.0


def test_negative_depth_of_cut_is_bouncing(law):
    V, Om, W, T, wf, reg = call(law, -0.02, 12.0, -1e-6)
    assert reg == BOUNCE and W == 0.0 and T == 0.0 and V == -0.02 and Om == 12.0


def test_held_backward_axial_law_keeps_a_bit_pushed_down_from_sinking(paper):
    held = BitRockLaw.from_config(paper.replace(**{"bit.backward_axial": "held"}))
    filippov = BitRockLaw.from_config(paper)
    d, Wf = 1e-3, -A_T * 1.5 * filippov.T_fs
    Vf = A_U * 3.0 * filippov.W_fs  # the string pushes with 3 W_fs
    sink = solve_bit(filippov.array(), Vf, Wf, A_U, A_T, d, True, False)
    hold = solve_bit(held.array(), Vf, Wf, A_U, A_T, d, True, False)
    assert sink[5] == hold[5] == BACKWARD
    assert sink[0] > 0 and sink[2] == pytest.approx(filippov.W_fs)  # docs/MODEL.md: it sinks against W_fs
    assert hold[0] == 0.0 and hold[2] == pytest.approx(3.0 * filippov.W_fs)  # the rock holds it
    assert hold[3] == pytest.approx(-filippov.T_fs) and hold[1] == pytest.approx(sink[1])
    # pulled up, both laws let it go (no contact force)
    up = solve_bit(held.array(), -0.01, Wf, A_U, A_T, d, True, False)
    assert up[5] == BACKWARD and up[0] == -0.01 and up[2] == 0.0
    with pytest.raises(ValueError, match="backward_axial"):
        BitRockLaw(0.1, 4, 1e-3, 1.0, 60e6, 0.6, 60e6, 0.6, backward_axial="stuck")
