"""Equations shared by the vendor-style valve, cylinder and axis FMUs (SI units inside; the FMUs
convert at their interfaces: bar, mA, l/min).

Two-coil proportional valve, critically lapped 4/3, spool y in [-1, 1]:
    y_target = clamp((max(i_a, 0) - max(i_b, 0)) / i_nom, -1, 1)   (a solenoid only pushes)
    tau_spool·ẏ = y_target - y                                       (exact for a held current)
    y >= 0:  q_a =  kv·y·S(p_s - p_a),    q_b = -kv·y·S(p_b - p_t)
    y <  0:  q_a =  kv·y·S(p_a - p_t),    q_b = -kv·y·S(p_s - p_b)
    kv = q_nom / sqrt(dp_nom),  S(dp) = dp / (dp² + dp_reg²)^(1/4)
S is sign(dp)·sqrt(|dp|) away from 0 and has the finite slope 1/sqrt(dp_reg) at dp = 0 (laminar
there), so the flows are smooth in the pressures.

Double-rod cylinder (area A both sides) with a laminar cross-port bleed C_l and a moving load:
    ẋ = v
    m·v̇ = A·(p_a - p_b) - c·v - F_load + F_stop(x, v)
    ṗ_a = β/V_a·(q_a - A·v - C_l·(p_a - p_b)),   V_a = V0 + A·x
    ṗ_b = β/V_b·(q_b + A·v + C_l·(p_a - p_b)),   V_b = V0 + A·(L - x)
F_stop: a spring-damper end stop at x = 0 and x = L that only pushes. Integrated with classical
RK4 on internal steps of at most `h_internal` (the pressures' pole is some 10^4 rad/s).
"""
import math

BAR = 1e5
MILLIAMPERE = 1e-3
LITRE_PER_MINUTE = 1e-3 / 60.0


def signed_sqrt(dp, dp_reg):
    return dp / math.sqrt(math.sqrt(dp * dp + dp_reg * dp_reg))


def spool_target(i_a, i_b, i_nom):
    return min(max((max(i_a, 0.0) - max(i_b, 0.0)) / i_nom, -1.0), 1.0)


def spool_after(y, target, tau, h):
    """The spool after h with the target held (first-order lag, exact); tau <= 0: instant."""
    if tau <= 0.0:
        return target
    return target + (y - target) * math.exp(-h / tau)


def valve_flows(y, p_s, p_t, p_a, p_b, kv, dp_reg):
    """Flows into ports A and B [m3/s] for spool y and pressures [Pa]."""
    if y >= 0.0:
        return kv * y * signed_sqrt(p_s - p_a, dp_reg), -kv * y * signed_sqrt(p_b - p_t, dp_reg)
    return kv * y * signed_sqrt(p_a - p_t, dp_reg), -kv * y * signed_sqrt(p_s - p_b, dp_reg)


class Cylinder:
    """Parameters of the cylinder with load, SI."""

    def __init__(self, area, stroke, v0, beta, c_leak, mass, damping, k_stop, d_stop):
        self.area, self.stroke, self.v0, self.beta = area, stroke, v0, beta
        self.c_leak, self.mass, self.damping = c_leak, mass, damping
        self.k_stop, self.d_stop = k_stop, d_stop

    def stop_force(self, x, v):
        if x < 0.0:
            return max(-self.k_stop * x - self.d_stop * v, 0.0)
        if x > self.stroke:
            return min(-self.k_stop * (x - self.stroke) - self.d_stop * v, 0.0)
        return 0.0

    def rhs(self, s, q_a, q_b, f_load):
        """d/dt of s = (x, v, p_a, p_b) for the flows into A and B [m3/s]."""
        x, v, p_a, p_b = s
        a = self.area
        # A chamber never shrinks below a fifth of its dead volume (deep in an end stop).
        v_a = max(self.v0 + a * x, 0.2 * self.v0)
        v_b = max(self.v0 + a * (self.stroke - x), 0.2 * self.v0)
        q_leak = self.c_leak * (p_a - p_b)
        force = a * (p_a - p_b) - self.damping * v - f_load + self.stop_force(x, v)
        return (v, force / self.mass,
                self.beta / v_a * (q_a - a * v - q_leak),
                self.beta / v_b * (q_b + a * v + q_leak))


def rk4(rhs, s, h, h_internal):
    """s after h under ds/dt = rhs(s), classical RK4 on ceil(h / h_internal) equal steps."""
    n = max(1, math.ceil(h / h_internal - 1e-9))
    dt = h / n
    for _ in range(n):
        k1 = rhs(s)
        k2 = rhs(tuple(a + 0.5 * dt * b for a, b in zip(s, k1)))
        k3 = rhs(tuple(a + 0.5 * dt * b for a, b in zip(s, k2)))
        k4 = rhs(tuple(a + dt * b for a, b in zip(s, k3)))
        s = tuple(a + dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
                  for a, b1, b2, b3, b4 in zip(s, k1, k2, k3, k4))
    return s


def linearization(i_nom, q_nom, dp_nom, p_s, p_t, area, c_leak, mass, damping, k_i, k_theta):
    """(J1, D1) of eq. 32, J1·θ̈ + D1·θ̇ = u, for the valve + cylinder axis (SI arguments; i_nom
    and k_i in the same current unit) driven by u [V] through i = k_i·u and measured as
    θ = k_theta·x.

    Linearised at the centred spool with both chambers at (p_s + p_t)/2: the valve gives
    q_a = -q_b = Kq·y with Kq = kv·sqrt((p_s - p_t)/2) and no pressure gain (critically lapped),
    so with p_L = p_a - p_b and C_h = V/(2β)
        C_h·ṗ_L = Kq·y - A·v - C_l·p_L,     m·v̇ = A·p_L - c·v.
    For C_h -> 0 (the pressures' pole, about C_l/C_h, is far faster than the axis) and
    tau_spool -> 0:  (C_l·m)·v̇ + (C_l·c + A²)·v = Kq·A·y,  and with y = k_i·u/i_nom, v = θ̇/k_theta
        J1 = i_nom·C_l·m / (k_i·k_theta·Kq·A),   D1 = i_nom·(C_l·c + A²) / (k_i·k_theta·Kq·A).
    What this leaves out lengthens the velocity's lag J1/D1 by about tau_spool + C_h/C_l.
    """
    kq = q_nom / math.sqrt(dp_nom) * math.sqrt((p_s - p_t) / 2.0)
    scale = i_nom / (k_i * k_theta * kq * area)
    return scale * c_leak * mass, scale * (c_leak * damping + area * area)
