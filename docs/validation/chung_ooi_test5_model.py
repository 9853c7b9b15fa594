#!/usr/bin/python3
"""Chung & Ooi (2011) test 5 for steel as a one-sphere model, outside Augur
(docs/validation/contact_models.md, "Chung & Ooi test 5 below Psi1 = 6").

A sphere (R = 10 um, E = 208 GPa, nu = 0.3, 7850 kg/m3) hits a rigid plane at
v_n = 5 m/s with a tangential velocity Psi1 mu v_n (mu = 0.3, e = 1): Hertz
normal force, Mindlin no-slip tangential spring S_t = k 8 G* a with a Coulomb
cap mu F_n, semi-implicit Euler with 20 000 steps per contact.  Printed: the
normalised spin R w'/(mu v_n) for the total-displacement spring (F_t = -S_t xi,
Augur's and LIGGGHTS's) and the incremental one (dF_t = -S_t v_t dt), and for
the total spring with S_t scaled by k.
Usage: /usr/bin/python3 docs/validation/chung_ooi_test5_model.py
"""
import numpy as np

E, nu, rho, R, mu, vn = 208e9, 0.3, 7850, 1e-5, 0.3, 5.0
E_star = E / (1 - nu**2)                 # against a rigid plane
G_star = E / (2 * (2 - nu) * (1 + nu))   # 1/G* = (2 - nu)/G
m = rho * 4 / 3 * np.pi * R**3
I = 0.4 * m * R * R


def spin(psi1, total=True, k=1.0, steps=20000):
    d_max = (15 * m * vn**2 / (16 * E_star * np.sqrt(R))) ** 0.4
    dt = 2.94 * d_max / vn / steps
    z, vz, vx, w, xi, ft = 0.0, -vn, psi1 * mu * vn, 0.0, 0.0, 0.0
    while not (z >= 0 and vz > 0):
        d = -z
        fn = ft_ = 0.0
        if d > 0:
            fn = 4 / 3 * E_star * np.sqrt(R) * d**1.5
            st = k * 8 * G_star * np.sqrt(R * d)
            vcp = vx - w * (R - d)       # the contact point's sliding velocity
            if total:
                xi += vcp * dt
                ft_ = -st * xi
                if abs(ft_) > mu * fn:
                    ft_ = np.sign(ft_) * mu * fn
                    xi = -ft_ / st
            else:
                ft_ = ft - st * vcp * dt
                if abs(ft_) > mu * fn:
                    ft_ = np.sign(ft_) * mu * fn
                ft = ft_
        vz += fn / m * dt
        vx += ft_ / m * dt
        w -= ft_ * (R - d) / I * dt
        z += vz * dt
    return R * w / (mu * vn)


psis = [0.5, 1, 2, 3, 4, 5, 6, 8]
print("Psi1:                 ", "  ".join(f"{p:6.2f}" for p in psis))
print("total spring          ", "  ".join(f"{spin(p):6.3f}" for p in psis))
print("incremental spring    ", "  ".join(f"{spin(p, total=False):6.3f}" for p in psis))
for k in (0.5, 0.25):
    print(f"total, S_t x {k:<4}      ", "  ".join(f"{spin(p, k=k):6.3f}" for p in psis))
print("rigid body            ", "  ".join(f"{min(5 / 7 * p, 5):6.3f}" for p in psis))
