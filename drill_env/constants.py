"""The derived physical constants of a configuration, in one place (docs/MODEL.md section 4).

:class:`DerivedConstants` (``derived_constants(cfg)``) is the one object the finite-element
assembly (the lumped model), the steady state, the top drive's default gains, the environment and
the controllers' tuning read: cross-sections, polar moments, stiffnesses and inertias of the pipe
and the BHA, the pipe's torsional impedance ``ζ_p = J_p √(G ρ)``, the wear-flat threshold
``W_fs = a ℓ σ`` and torque ``T_fs = ½ a² γ μ ℓ σ``, the RGD scales and the string weight.

The scalar formulas that the configuration's validation and the bit–rock law need before (or
without) a whole configuration are the functions below; :class:`DerivedConstants` uses the same
ones, so every number has one definition.

The first section of the string is the drill pipe, the last the BHA.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any
from collections.abc import Iterator

if TYPE_CHECKING:  # types only: the configuration imports this module
    from .config import DrillConfig

__all__ = [
    "DerivedConstants",
    "derived_constants",
    "wear_flat_threshold",
    "wear_flat_torque",
    "friction_arm",
    "pipe_impedance",
]


def wear_flat_threshold(radius: float, wear_flat_length: float, sigma: float) -> float:
    """``W_fs = a ℓ σ`` [N]: the weight-on-bit the wear flats bear before the bit cuts."""
    return radius * wear_flat_length * sigma


def friction_arm(radius: float, gamma: float, mu: float) -> float:
    """``T_f / W_f = ½ a γ μ`` [m]: wear-flat friction torque per unit wear-flat normal force."""
    return 0.5 * radius * gamma * mu


def wear_flat_torque(radius: float, wear_flat_length: float, gamma: float, mu: float, sigma: float) -> float:
    """``T_fs = ½ a² γ μ ℓ σ`` [N m]: the fully mobilised wear-flat friction torque.

    The bit–rock law packs it for the kernel as ``friction_arm × W_fs``
    (:class:`drill_env.bit_rock.BitRockLaw`), the same number to within one rounding; the steady
    state uses this form. The two evaluation orders are kept as they always were so that
    trajectories stay bit-identical."""
    return 0.5 * radius**2 * gamma * mu * wear_flat_length * sigma


def pipe_impedance(polar_moment: float, G: float, rho: float) -> float:
    """Characteristic torsional impedance ``ζ = J √(G ρ)`` [N m s/rad] of a section."""
    return polar_moment * math.sqrt(G * rho)


@dataclasses.dataclass(frozen=True)
class DerivedConstants:
    """Derived numbers of one configuration (SI units).

    Item access with the names of docs/MODEL.md (``c["W_fs"]``, ``c["lambda"]``,
    ``c["impedance_pipe"]``) and :meth:`as_dict` give a dictionary view by those names.
    """

    A_p: float  # drill-pipe cross-section [m^2]
    A_b: float  # BHA cross-section [m^2]
    J_p: float  # drill-pipe polar moment [m^4]
    J_b: float  # BHA polar moment [m^4]
    C_p: float  # drill-pipe torsional stiffness G J_p / L_p [N m/rad]
    C_b: float  # BHA torsional stiffness G J_b / L_b [N m/rad]
    I_b: float  # BHA polar inertia ρ J_b L_b [kg m^2]
    I_p: float  # drill-pipe polar inertia ρ J_p L_p [kg m^2]
    M_b: float  # BHA mass ρ A_b L_b [kg]
    M_p: float  # drill-pipe mass ρ A_p L_p [kg]
    t_star: float  # RGD time scale 2π √((3 I_b + I_p)/(3 C_p)) [s]: period of the lumped first torsional mode
    psi: float  # ζ ε a I_b / (M_b C_p) [-]
    psi_u: float  # ζ ε a L / (E A_b) [-]
    psi_phi: float  # C_p L / (G J_b) [-]
    W_fs: float  # wear-flat threshold a ℓ σ [N]
    T_fs: float  # wear-flat torque ½ a² γ μ ℓ σ [N m]
    beta: float  # μ γ ζ [-]
    d_star: float  # depth-of-cut scale 2 C_p / (ε a²) [m]
    W_star: float  # weight scale ζ ε a d_* [N]
    lam: float  # W_fs / W_* [-] (docs/MODEL.md's λ)
    n: float  # number of blades
    zeta_p: float  # drill-pipe torsional impedance J_p √(G ρ) [N m s/rad]
    c_torsion: float  # torsional wave speed √(G/ρ) [m/s]
    wave_time: float  # one-way torsional travel time of the string L / √(G/ρ) [s]
    string_weight: float  # buoyed weight of the whole string [N]

    _ALIASES = {"lambda": "lam", "impedance_pipe": "zeta_p"}
    # the keys of the dictionary view (the names of docs/MODEL.md section 4)
    _KEYS = ("A_p", "A_b", "J_p", "J_b", "C_p", "C_b", "I_b", "I_p", "M_b", "M_p", "t_star", "psi", "psi_u", "psi_phi",
             "W_fs", "T_fs", "beta", "d_star", "W_star", "lambda", "n", "impedance_pipe")

    @property
    def f1_lumped(self) -> float:
        """First torsional frequency of the lumped (RGD) pendulum, ``1/t_*`` [Hz], rig fixed."""
        return 1.0 / self.t_star

    def __getitem__(self, key: str) -> float:
        try:
            return getattr(self, self._ALIASES.get(key, key))
        except AttributeError:
            raise KeyError(key) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._KEYS)

    def keys(self) -> tuple[str, ...]:
        return self._KEYS

    def as_dict(self) -> dict[str, float]:
        """The constants by their docs/MODEL.md names."""
        return {k: self[k] for k in self._KEYS}

    @classmethod
    def from_config(cls, cfg: DrillConfig) -> DerivedConstants:
        m = cfg.material
        pipe, bha = cfg.string.sections[0], cfg.string.sections[-1]
        a, ell, n = cfg.bit.radius, cfg.bit.wear_flat_length, cfg.bit.blades
        r = cfg.rock
        L = cfg.string.length
        Ap, Ab, Jp, Jb = pipe.area, bha.area, pipe.polar_moment, bha.polar_moment
        Cp = m.G * Jp / pipe.length
        Ib = m.rho * Jb * bha.length
        Ip = m.rho * Jp * pipe.length
        Mb = m.rho * Ab * bha.length
        d_star = 2 * Cp / (r.epsilon * a**2)
        W_star = r.zeta * r.epsilon * a * d_star
        W_fs = wear_flat_threshold(a, ell, r.sigma)
        c_t = math.sqrt(m.G / m.rho)
        return cls(
            A_p=Ap,
            A_b=Ab,
            J_p=Jp,
            J_b=Jb,
            C_p=Cp,
            C_b=m.G * Jb / bha.length,
            I_b=Ib,
            I_p=Ip,
            M_b=Mb,
            M_p=m.rho * Ap * pipe.length,
            t_star=2 * math.pi * math.sqrt((3 * Ib + Ip) / (3 * Cp)),
            psi=r.zeta * r.epsilon * a * Ib / (Mb * Cp),
            psi_u=r.zeta * r.epsilon * a * L / (m.E * Ab),
            psi_phi=Cp * L / (m.G * Jb),
            W_fs=W_fs,
            T_fs=wear_flat_torque(a, ell, cfg.bit.gamma, r.mu, r.sigma),
            beta=r.mu * cfg.bit.gamma * r.zeta,
            d_star=d_star,
            W_star=W_star,
            lam=W_fs / W_star,
            n=float(n),
            zeta_p=pipe_impedance(Jp, m.G, m.rho),
            c_torsion=c_t,
            wave_time=L / c_t,
            string_weight=cfg.string_weight,
        )

    def replace(self, **kw: Any) -> DerivedConstants:
        return dataclasses.replace(self, **kw)


def derived_constants(cfg: DrillConfig) -> DerivedConstants:
    """The :class:`DerivedConstants` of a configuration."""
    return DerivedConstants.from_config(cfg)
