"""The bit–rock law, regime by regime, against hand-computed numbers (docs/MODEL.md section 2)."""

import math
from pathlib import Path

import pytest

import numpy as np

from drill_env.bit_rock import (AXIAL_STICK, BACKWARD, BOUNCE, LIFTING, SLIP_DOWN, SLIP_UP, STICK, BitRockLaw, backward_detected,
                                solve_bit, surface_ahead, sweep_surface)
from drill_env.config import ConfigError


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
    # below -T_fs it turns backwards: no cutting, friction reversed. Pushed down harder than W_fs the
    # bit is held axially (V = 0, W = W_r: it does not sink), the wear flats bear W_fs, T = -T_fs
    Vf, Wf = A_U * 2.5 * law.W_fs, -A_T * 1.5 * law.T_fs
    V, Om, W, T, wf, reg = call(law, Vf, Wf, d, stuck=True)
    assert reg == BACKWARD and V == 0.0
    assert wf == law.W_fs and W == pytest.approx(2.5 * law.W_fs)
    assert T == pytest.approx(-law.T_fs)
    assert Om == pytest.approx(Wf + A_T * law.T_fs) and Om < 0
    # the string lifts the bit (W_r < 0): it rises, no contact, nothing opposes the rotation
    V, Om, W, T, wf, reg = call(law, -0.01, Wf, d, stuck=True)
    assert reg == BACKWARD and W == 0.0 and T == 0.0 and Om == Wf and V == -0.01
    # pushed down with less than W_fs: held, the wear flats bear all of it, T = -½ a γ μ W_r
    Vf = A_U * 0.3 * law.W_fs
    V, Om, W, T, wf, reg = call(law, Vf, Wf, d, stuck=True)
    assert reg == BACKWARD and V == 0.0 and wf == pytest.approx(0.3 * law.W_fs) and W == pytest.approx(0.3 * law.W_fs)
    assert T == pytest.approx(-law.friction_arm * 0.3 * law.W_fs)


def test_a_backward_turning_bit_pushed_down_never_moves_down(law):
    """A bit that does not cut does not sink: backward, V = 0 whatever the push (V < 0 when lifted)."""
    rng = np.random.default_rng(3)
    for _ in range(500):
        Vf = abs(rng.normal(0, 0.05))  # pushed down, from nothing to 50 W_fs
        Wf = -A_T * law.T_fs * (1.0 + abs(rng.normal(0, 3)))
        for stuck, backward in ((True, False), (False, True), (False, False)):
            V, Om, W, T, wf, reg = call(law, Vf, Wf, abs(rng.normal(0, 1e-3)), stuck=stuck, backward=backward)
            if reg == BACKWARD:
                assert V == 0.0 and W == pytest.approx(Vf / A_U) and T >= -law.T_fs * (1 + 1e-12)


def test_a_stuck_bit_pulled_up_rises_and_holds_torque_on_its_cutting_faces_only(law):
    d = 1e-3
    T_c = law.K_t * d
    Vf = -0.01  # the string pulls the bit up: W_r < 0
    # inside [0, T_c]: at rest torsionally, rising with W = 0
    V, Om, W, T, wf, reg = call(law, Vf, A_T * 0.5 * T_c, d, stuck=True)
    assert reg == LIFTING and V == Vf and Om == 0.0 and W == 0.0 and wf == 0.0 and T == pytest.approx(0.5 * T_c)
    # above T_c (but inside the held band [-T_fs, T_c + T_fs]): the cutting faces alone cannot hold it,
    # it turns forward, cutting (W = W_c, T = T_c)
    V, Om, W, T, wf, reg = call(law, Vf, A_T * (T_c + 0.5 * law.T_fs), d, stuck=True)
    assert reg == SLIP_UP and Om > 0 and W == pytest.approx(law.K_w * d) and T == pytest.approx(T_c)
    # any negative torque turns it backwards, rising freely (no wear-flat load, no friction)
    V, Om, W, T, wf, reg = call(law, Vf, -A_T * 0.1 * law.T_fs, d, stuck=True)
    assert reg == BACKWARD and Om < 0 and W == 0.0 and T == 0.0 and V == Vf
    # a forward-slipping bit the string lifts comes to rest: lifted, not held
    V, Om, W, T, wf, reg = call(law, Vf, A_T * 0.5 * T_c, d)
    assert reg == LIFTING and Om == 0.0 and W == 0.0
    # a backward-turning lifted bit that comes to rest
    V, Om, W, T, wf, reg = call(law, Vf, A_T * 0.5 * T_c, d, backward=True)
    assert reg == LIFTING and Om == 0.0 and W == 0.0
    # the instant the string pushes again it is held (V = 0, W = W_r >= 0)
    V, Om, W, T, wf, reg = call(law, A_U * 100.0, A_T * 0.5 * T_c, d, stuck=True)
    assert reg == STICK and V == 0.0 and W == pytest.approx(100.0)


def test_weight_on_bit_is_never_tensile_and_torque_never_below_minus_T_fs(law, paper):
    """Unilateral contact in every regime: W >= 0; and a lifted bit's torque only from its cutting faces."""
    rng = np.random.default_rng(1)
    hindered = BitRockLaw.from_config(paper.replace(**{"bit.backward_rotation": "hindered"}))
    seen = set()
    for lw in (law, hindered):
        arr = lw.array()
        for _ in range(4000):
            Vf, Wf = rng.normal(0, 0.05), rng.normal(0, 5 * A_T * law.T_fs)
            d = rng.normal(0.5e-3, 1e-3)
            r = solve_bit(arr, Vf, Wf, A_U, A_T, d, bool(rng.random() < 0.5), bool(rng.random() < 0.3))
            seen.add(r[5])
            assert r[2] >= 0.0
            if r[5] == LIFTING:
                assert r[2] == 0.0 and r[0] == Vf < 0 and (lw is hindered or 0.0 <= r[3] <= law.K_t * d * (1 + 1e-12))
            if lw is law:
                assert r[3] >= -law.T_fs * (1 + 1e-12)
    assert seen == {SLIP_DOWN, SLIP_UP, AXIAL_STICK, STICK, LIFTING, BACKWARD, BOUNCE}


def test_hindered_backward_rotation_holds_the_bit_and_flags_the_paper_detection(paper):
    hindered = BitRockLaw.from_config(paper.replace(**{"bit.backward_rotation": "hindered"}))
    allowed = BitRockLaw.from_config(paper)
    arr = hindered.array()
    d, Wf = 1e-3, -A_T * 3.0 * hindered.T_fs
    for Vf, regime in ((A_U * 2.0 * hindered.W_fs, STICK), (-0.01, LIFTING)):
        for stuck in (True, False):
            r = solve_bit(arr, Vf, Wf, A_U, A_T, d, stuck, False)
            assert r[5] == regime and r[1] == 0.0 and r[3] == pytest.approx(-3.0 * hindered.T_fs)
            assert backward_detected(arr, r[5], r[3])
            # the allowed law turns the same bit backwards
            assert solve_bit(allowed.array(), Vf, Wf, A_U, A_T, d, stuck, False)[5] == BACKWARD
            assert not backward_detected(allowed.array(), regime, r[3])
    # a bit that lands turning backwards (after a flight) is stopped at once, held or lifted
    for Vf, regime in ((A_U * 2.0 * hindered.W_fs, STICK), (-0.01, LIFTING)):
        r = solve_bit(arr, Vf, -A_T * 0.5 * hindered.T_fs, A_U, A_T, d, False, True)
        assert r[5] == regime and r[1] == 0.0
    # inside the band nothing is detected; a lifted bit is flagged below 0, a held one below -T_fs
    assert not backward_detected(arr, STICK, -0.5 * hindered.T_fs)
    assert backward_detected(arr, LIFTING, -1e-9) and not backward_detected(arr, LIFTING, 0.0)
    assert not backward_detected(arr, SLIP_DOWN, -1e9)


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
    k, pend, total = 0.0, 0.0, 0.0
    for step in range(1, 3 * n_pts + 1):
        k, pend, raised = sweep_surface(surf, dphi, k, pend, (step - 1) * dphi, step * dphi, step - 1.0, float(step))
        total += raised
    assert k == 3 * n_pts and pend == 3 * n_pts
    assert total == surf.sum()  # what the cuts report raising is what the grid gained (the hole-depth sum)
    phi = k * dphi + 0.25 * dphi
    assert surface_ahead(surf, dphi, blade, phi) == pytest.approx((2 * n_pts) + 0.25)
    # a bit above the surface cuts nothing
    before = surf.copy()
    k2, pend2, raised2 = sweep_surface(surf, dphi, k, pend, k * dphi, (k + 3) * dphi, 0.0, 0.0)
    assert np.array_equal(surf[[int(k + j) % n_pts for j in (1, 2)]], before[[int(k + j) % n_pts for j in (1, 2)]])
    assert surf[int(k) % n_pts] == pend  # the pending cut at k became final when the blade left its cell
    # backwards it cuts nothing either; leaving a cell backwards makes its pending cut final
    surf[:] = 0.0
    k3, pend3, raised3 = sweep_surface(surf, dphi, 10.0, 5.0, 10.5 * dphi, 7.5 * dphi, 9.0, 9.0)
    assert k3 == 7.0 and pend3 == -np.inf and raised3 == 5.0
    assert surf[10 % n_pts] == 5.0 and surf[9 % n_pts] == 0.0 and surf[8 % n_pts] == 0.0


def test_negative_depth_of_cut_is_bouncing(law):
    V, Om, W, T, wf, reg = call(law, -0.02, 12.0, -1e-6)
    assert reg == BOUNCE and W == 0.0 and T == 0.0 and V == -0.02 and Om == 12.0


def test_the_removed_backward_axial_key_is_refused_with_what_replaced_it(paper, tmp_path):
    import yaml

    from drill_env.config import load_config, make_config

    pattern = r"bit\.backward_axial = 'held' was removed.*unilateral.*bit\.backward_rotation \(allowed \| hindered\)"
    with pytest.raises(ConfigError, match=pattern):
        paper.replace(**{"bit.backward_axial": "held"})
    with pytest.raises(ConfigError, match=pattern):
        make_config(bit={"backward_axial": "held"})
    data = yaml.safe_load((Path(__file__).parents[1] / "configs" / "paper.yaml").read_text())
    data["bit"]["backward_axial"] = "held"
    (tmp_path / "old.yaml").write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError, match=pattern):
        load_config(tmp_path / "old.yaml")
    with pytest.raises(ValueError, match="backward_rotation"):
        BitRockLaw(0.1, 4, 1e-3, 1.0, 60e6, 0.6, 60e6, 0.6, backward_rotation="stuck")
    with pytest.raises(ConfigError, match="backward_rotation"):
        paper.replace(**{"bit.backward_rotation": "sometimes"})
