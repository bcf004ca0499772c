#!/usr/bin/python3
"""Helpers of bench/lammps_compare.sh: the same frozen configuration for magpile and LAMMPS, and
the comparison of their per-particle forces.

  prepare  settle.h5 frozen.h5 pile.data R qqr2e   zero the velocities of /final (frozen.h5) and write
                                                   it as a LAMMPS data file (atom_style hybrid sphere dipole)
  compare  forces.h5 lammps.dump label             per-particle force agreement (mobile grains)
  pairs    frozen.h5 cutoff_m                      pairs with centre distance < cutoff (exact count)
  settled  settle.json / timing run.json N cpu0 cpuN   one-line summaries for the script

3D (bench/lammps_compare_3d.sh, bench/lammps/in.magpile3d):
  prepare3d settle.h5 frozen.h5 pile.data R qqr2e    as prepare, for a 3D heap (z, vz, omega_x/y zeroed too)
  kick3d    frozen.h5 moving.h5 moving.data R qqr2e sigma seed
                                                   the frozen heap with seeded random velocities
                                                   (Gaussian, sigma m/s per component) on the mobile grains
  lmpvars3d frozen.h5 [key=value ...]              the -var arguments of in.magpile3d, from the file's
                                                   magpile parameters (with these overridden)
  models3d  frozen.h5 [key=value ...]              how the two codes' damping and friction coefficients
                                                   compare over the heap's actual contacts
  compare3d forces.h5 lammps.dump label [tol [report]]  per-particle 3D force agreement; exit 1 above
                                                   tol unless `report`
  pairs3d   frozen.h5 cutoff_m                     3D pairs with centre distance < cutoff

Moments. magpile's induced moments are m_i = M V_i along the field b, with M chosen so that two
mean grains (d = grain.diameter) touching along b attract with F_v = R m g, F_v = 6 (mu0/4pi) m^2/d^4
(core/magnetism.hpp). LAMMPS's `lj/cut/dipole/cut` in units si has E = qqr2e [p_i.p_j/r^3 -
3 (p_i.r)(p_j.r)/r^5], the same law with mu0/4pi m_i m_j -> qqr2e p_i p_j. So each LAMMPS dipole is
p_i = p_ref (d_i/d_mean)^3 b with F_v = 6 qqr2e p_ref^2 / d_mean^4 = R m g: the derivation of
peers/lammps/in.dipole, extended to polydisperse induced moments. qqr2e must be the constant LAMMPS
actually uses (the script measures it); in.dipole's 8.987551792e9 differs from it by ~5e-6.
"""
import sys

import h5py
import numpy as np

RHO, G = 7500.0, 9.81


def params(f):
    """A magpile parameter value from /parameters attributes (stored as text or number)."""
    def get(key):
        v = f["/parameters"].attrs[key]
        if isinstance(v, bytes):
            v = v.decode()
        return v
    return get


def moments(d, d_mean, rho, g, R, qqr2e):
    """(p_ref, p_i): LAMMPS dipole moments (C m) of magpile's induced moments at cohesion R."""
    m_mean = rho * np.pi * d_mean ** 3 / 6.0
    p_ref = np.sqrt(R * m_mean * g * d_mean ** 4 / (6.0 * qqr2e)) if R > 0 else 0.0
    return p_ref, p_ref * (d / d_mean) ** 3


def prepare(settle, frozen, data, R, qqr2e):
    R, qqr2e = float(R), float(qqr2e)
    with h5py.File(settle, "r") as src, h5py.File(frozen, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        src.copy("/parameters", dst)
        src.copy("/final", dst)
        for k in ("vx", "vy", "omega"):
            dst["/final/" + k][...] = 0.0
        fin = dst["/final"]
        x, y, d = fin["x"][()], fin["y"][()], fin["diameter"][()]
        fixed, ids = fin["fixed"][()].astype(int), fin["id"][()].astype(int)
        get = params(src)
        d_mean, rho, g = float(get("grain.diameter")), float(get("grain.density")), float(get("gravity.g"))
    assert abs(rho - RHO) < 1e-9 and abs(g - G) < 1e-12, (rho, g)
    p_ref, p = moments(d, d_mean, rho, g, R, qqr2e)
    lo_x, hi_x = min(-0.002, x.min() - 0.002), x.max() + 0.02
    lo_y, hi_y = min(-0.002, y.min() - 0.002), y.max() + 0.02
    with open(data, "w") as o:
        o.write(f"magpile frozen configuration from {settle} (R = {R}, p_ref = {p_ref:.17e} C m)\n\n")
        o.write(f"{len(x)} atoms\n2 atom types\n\n")
        o.write(f"{lo_x:.17e} {hi_x:.17e} xlo xhi\n{lo_y:.17e} {hi_y:.17e} ylo yhi\n-5e-4 5e-4 zlo zhi\n\n")
        # hybrid sphere dipole: id type x y z | diameter density | q mux muy muz
        o.write("Atoms # hybrid\n\n")
        for k in range(len(x)):
            o.write(f"{ids[k] + 1} {2 if fixed[k] else 1} {x[k]:.17e} {y[k]:.17e} 0.0 {d[k]:.17e} {rho:.17e} "
                    f"0.0 0.0 {p[k]:.17e} 0.0\n")
    print(f"wrote {data}: {len(x)} grains, {int(fixed.sum())} fixed, p_ref = {p_ref:.6e} C m (R = {R})")


def read_dump(path):
    with open(path) as f:
        lines = f.readlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    a = np.loadtxt(lines[k + 1:])
    return {c: a[:, i] for i, c in enumerate(cols)}


def compare(forces, dump, label):
    with h5py.File(forces, "r") as f:
        fin = f["/final"]
        ids = fin["id"][()].astype(int) + 1
        fx, fy = fin["fx"][()], fin["fy"][()]
        x, d, fixed = fin["x"][()], fin["diameter"][()], fin["fixed"][()].astype(bool)
    L = read_dump(dump)
    order = np.argsort(L["id"])
    lid = L["id"][order].astype(int)
    idx = np.searchsorted(lid, ids)
    assert np.array_equal(lid[idx], ids), "grain ids differ between magpile and LAMMPS"
    lfx, lfy, lm = L["fx"][order][idx], L["fy"][order][idx], L["mass"][order][idx]
    mob = ~fixed
    m = RHO * np.pi * d ** 3 / 6.0
    dF = np.hypot(lfx - fx, lfy - fy)[mob]
    F = np.hypot(fx, fy)[mob]
    rel = dF / F
    rel_g = dF / np.maximum(F, m[mob] * G)
    wall = (x - 0.5 * d < 0)[mob]
    k = int(np.argmax(rel))
    print(f"[{label}] mobile grains {mob.sum()}: max |dF|/|F| = {rel.max():.3e} (grain id {ids[mob][k] - 1}, "
          f"|F| = {F[k] / (m[mob][k] * G):.3e} m g), median {np.median(rel):.3e}; "
          f"max |dF|/max(|F|, m g) = {rel_g.max():.3e}; grains on the left wall {int(wall.sum())}, "
          f"their max |dF|/|F| = {rel[wall].max() if wall.any() else float('nan'):.3e}; "
          f"mass max rel diff {np.max(np.abs(lm - m) / m):.1e}")
    return rel.max()


def pairs(frozen, cutoff):
    cutoff = float(cutoff)
    with h5py.File(frozen, "r") as f:
        x, y = f["/final/x"][()], f["/final/y"][()]
    n, c2, count = len(x), cutoff * cutoff, 0
    for s in range(0, n, 512):
        dx = x[s:s + 512, None] - x[None, :]
        dy = y[s:s + 512, None] - y[None, :]
        r2 = dx * dx + dy * dy
        j = np.arange(n)[None, :]
        i = np.arange(s, min(s + 512, n))[:, None]
        count += int(np.count_nonzero((r2 < c2) & (j > i)))
    print(count)


def settled(path):
    """One line about a `magpile dem settle --json` summary."""
    import json
    j = json.load(open(path))
    a = j['alpha_final_deg']  # null when no surface bin qualifies (a tiny heap)
    print(f"settled: {j['grains']} grains ({j['removed']} left the box), {j['steps']} steps, "
          f"alpha {'-' if a is None else f'{a:.1f}'} deg, kinetic energy {j['kinetic_energy_J']:.2e} J")


def timing(path, steps, cpu0, cpu_n):
    """'wall_ms cpu_ms builds' of a `magpile dem forces --steps N --json` run, its CPU seconds
    cpu_n and those of a 1-step run cpu0 (so the start-up cost drops out)."""
    import json
    j, n = json.load(open(path)), int(steps)
    print(f"{j['ms_per_step']:.5f} {1e3 * (float(cpu_n) - float(cpu0)) / (n - 1):.5f} "
          f"{j['contact_list_builds']}/{j.get('magnet_list_builds', 0)}")


# ---- 3D (bench/lammps_compare_3d.sh) --------------------------------------------------------------

def _copy_final(src_path, dst_path):
    """Copy the root attributes, /parameters and /final of a magpile file; returns the h5py file."""
    src, dst = h5py.File(src_path, "r"), h5py.File(dst_path, "w")
    for k, v in src.attrs.items():
        dst.attrs[k] = v
    src.copy("/parameters", dst)
    src.copy("/final", dst)
    src.close()
    return dst


def _params_with(f, overrides):
    """The magpile parameter getter of file f, with 'key=value' overrides (as `--set` gives them)."""
    get, extra = params(f), dict(o.split("=", 1) for o in overrides)
    return lambda key: extra[key] if key in extra else get(key)


def write_data3d(h5, data, R, qqr2e):
    """The /final grains of a 3D magpile file as a LAMMPS data file (hybrid sphere dipole, moments
    along y), with a Velocities section (vx vy vz wx wy wz)."""
    R, qqr2e = float(R), float(qqr2e)
    with h5py.File(h5, "r") as f:
        fin, get = f["/final"], params(f)
        c = {k: fin[k][()] for k in ("x", "y", "z", "vx", "vy", "vz", "omega_x", "omega_y", "omega", "diameter")}
        fixed, ids = fin["fixed"][()].astype(int), fin["id"][()].astype(int)
        d_mean, rho, g = float(get("grain.diameter")), float(get("grain.density")), float(get("gravity.g"))
        W, field = float(get("container.width")), np.asarray(get("magnet.field_direction"), dtype=float)
    assert abs(rho - RHO) < 1e-9 and abs(g - G) < 1e-12, (rho, g)
    # The data file carries the moments along y; magpile normalises the field direction.
    assert field[0] == 0 and field[2] == 0 and field[1] > 0, f"magnet.field_direction {field} is not +y"
    p_ref, p = moments(c["diameter"], d_mean, rho, g, R, qqr2e)
    x, y, z = c["x"], c["y"], c["z"]
    lo_x, hi_x = min(-0.002, x.min() - 0.002), x.max() + 0.02
    lo_y, hi_y = min(-0.002, y.min() - 0.002), y.max() + 0.02
    with open(data, "w") as o:
        o.write(f"magpile 3D configuration from {h5} (R = {R}, p_ref = {p_ref:.17e} C m)\n\n")
        o.write(f"{len(x)} atoms\n2 atom types\n\n")
        o.write(f"{lo_x:.17e} {hi_x:.17e} xlo xhi\n{lo_y:.17e} {hi_y:.17e} ylo yhi\n"
                f"{-0.002:.17e} {W + 0.002:.17e} zlo zhi\n\n")
        o.write("Atoms # hybrid\n\n")
        for k in range(len(x)):
            o.write(f"{ids[k] + 1} {2 if fixed[k] else 1} {x[k]:.17e} {y[k]:.17e} {z[k]:.17e} "
                    f"{c['diameter'][k]:.17e} {rho:.17e} 0.0 0.0 {p[k]:.17e} 0.0\n")
        o.write("\nVelocities\n\n")
        for k in range(len(x)):
            o.write(f"{ids[k] + 1} {c['vx'][k]:.17e} {c['vy'][k]:.17e} {c['vz'][k]:.17e} "
                    f"{c['omega_x'][k]:.17e} {c['omega_y'][k]:.17e} {c['omega'][k]:.17e}\n")
    print(f"wrote {data}: {len(x)} grains, {int(fixed.sum())} fixed, W = {W:.4g} m, p_ref = {p_ref:.6e} C m (R = {R})")


def prepare3d(settle, frozen, data, R, qqr2e):
    with _copy_final(settle, frozen) as dst:
        assert "z" in dst["/final"], f"{settle} holds a 2D configuration"
        for k in ("vx", "vy", "vz", "omega", "omega_x", "omega_y"):
            dst["/final/" + k][...] = 0.0
    write_data3d(frozen, data, R, qqr2e)


def kick3d(frozen, moving, data, R, qqr2e, sigma, seed):
    """Random translational velocities on the mobile grains (fixed grains stay at rest, spins zero):
    the normal damping and the friction law then act in one force evaluation."""
    with _copy_final(frozen, moving) as dst:
        fin = dst["/final"]
        mob = fin["fixed"][()] == 0
        rng = np.random.default_rng(int(seed))
        for k in ("vx", "vy", "vz"):
            v = np.zeros(len(mob))
            v[mob] = rng.normal(0.0, float(sigma), int(mob.sum()))
            fin[k][...] = v
    write_data3d(moving, data, R, qqr2e)


TSUJI = (1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218)  # LAMMPS's alpha(cor), pair_granular.cpp


def tsuji_alpha(cor):
    return sum(c * cor ** k for k, c in enumerate(TSUJI))


def tsuji_cor(alpha):
    """The `damping tsuji` argument whose alpha(cor) is `alpha` (alpha decreases from 1.27 at cor = 0
    to 3e-4 at cor = 1, monotonic on [0.5, 1], where every e >= 0.7 of magpile lands)."""
    lo, hi = 0.5, 1.0
    assert tsuji_alpha(hi) < alpha < tsuji_alpha(lo), alpha
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if tsuji_alpha(mid) > alpha:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def models3d_values(get):
    """LAMMPS coefficients of magpile's Table 2.2 laws (contact_laws.hpp) from its parameters."""
    laws = tuple(str(get(k)) for k in ("contact.normal", "contact.damping", "contact.tangential"))
    if laws != ("linear", "linear", "viscous"):
        sys.exit(f"in.magpile3d matches the Table 2.2 laws (linear, linear, viscous), not {laws}")
    k, e, lam, dt = (float(get(s)) for s in ("contact.k", "contact.e", "contact.lambda", "time.dt"))
    implicit = str(get("contact.viscous_implicit")).lower() in ("1", "true")
    d, rho = float(get("grain.diameter")), float(get("grain.density"))
    le = np.log(e)
    zeta = -le / np.sqrt(np.pi ** 2 + le ** 2) if e < 1 else 0.0  # magpile's calibrate_damping, exact for linear
    alpha = 2.0 * zeta
    m = rho * np.pi * d ** 3 / 6.0

    def lam_eff(inv_m_sum):  # viscous_lambda_eff
        return lam / (1.0 + lam * dt * 3.5 * inv_m_sum) if implicit else lam
    xt = lam_eff(2.0 / m) / (alpha * np.sqrt(0.5 * m * k))
    xtw = lam_eff(1.0 / m) / (alpha * np.sqrt(m * k))
    return dict(kn=k, cor=tsuji_cor(alpha), alpha=alpha, zeta=zeta, xt=xt, xtw=xtw, lam_eff=lam_eff,
                mu=float(get("friction.mu")), muw=float(get("walls.mu")), W=float(get("container.width")),
                dt=dt, g=float(get("gravity.g")), cut=float(get("magnet.cutoff")) * d, m=m)


def lmpvars3d(frozen, *overrides):
    with h5py.File(frozen, "r") as f:
        v = models3d_values(_params_with(f, overrides))
    print(" ".join(f"-var {k} {v[k]:.17g}" for k in ("kn", "cor", "xt", "xtw", "mu", "muw", "W", "dt", "g", "cut")))


def models3d(frozen, *overrides):
    """The per-contact viscous friction coefficient of both codes over the heap's touching pairs:
    LAMMPS x eta_n = x alpha sqrt(m* k) against magpile's lambda_eff(m*)."""
    with h5py.File(frozen, "r") as f:
        v = models3d_values(_params_with(f, overrides))
        fin = f["/final"]
        x, y, z, d = (fin[s][()] for s in ("x", "y", "z", "diameter"))
        fixed = fin["fixed"][()].astype(bool)
    m = RHO * np.pi * d ** 3 / 6.0
    ratios = []
    for s in range(0, len(x), 256):
        i = np.arange(s, min(s + 256, len(x)))[:, None]
        j = np.arange(len(x))[None, :]
        r2 = (x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 + (z[i] - z[j]) ** 2
        touch = (r2 < (0.5 * (d[i] + d[j])) ** 2) & (j > i) & ~(fixed[i] & fixed[j])
        ii, jj = np.broadcast_to(i, touch.shape)[touch], np.broadcast_to(j, touch.shape)[touch]
        inv = np.where(fixed[ii], 0.0, 1.0 / m[ii]) + np.where(fixed[jj], 0.0, 1.0 / m[jj])
        x_of = np.where(fixed[ii] | fixed[jj], v["xtw"], v["xt"])
        ratios.append(x_of * v["alpha"] * np.sqrt(v["kn"] / inv) / v["lam_eff"](inv))
    q = np.concatenate(ratios)
    print(f"models: hooke kn = {v['kn']:.6g} N/m; damping zeta = {v['zeta']:.9f}, tsuji cor = {v['cor']:.12f} "
          f"(alpha = 2 zeta = {v['alpha']:.9f}, alpha(cor) = {tsuji_alpha(v['cor']):.9f}); "
          f"linear_nohistory x_gamma,t = {v['xt']:.6f} (pairs), {v['xtw']:.6f} (walls, fixed partners); "
          f"viscous coefficient LAMMPS/magpile over {len(q)} contacts: {q.min():.4f} .. {q.max():.4f} "
          f"(median {np.median(q):.4f})")


def compare3d(forces, dump, label, tol="1e-6", mode="check"):
    """Passes when max |dF| / max(|F|, m g) <= tol over the mobile grains. |dF|/|F| alone is printed
    too, but it is no test for a grain in static balance: with the linear spring a resting contact
    overlaps by delta ~ m g / k ~ 2e-9 m = 3e-6 d, so the rounding of r in delta = r_i + r_j - r
    (~1e-16 r) becomes ~1e-10 of each contact force, and a grain whose contacts cancel to
    |F| << m g shows that absolute error as a large relative one. mode "report": print how many
    grains are within tol, always exit 0."""
    with h5py.File(forces, "r") as f:
        fin = f["/final"]
        ids = fin["id"][()].astype(int) + 1
        F = np.stack([fin[s][()] for s in ("fx", "fy", "fz")], axis=1)
        x, z, d, fixed = fin["x"][()], fin["z"][()], fin["diameter"][()], fin["fixed"][()].astype(bool)
        W = float(params(f)("container.width"))
    L = read_dump(dump)
    order = np.argsort(L["id"])
    lid = L["id"][order].astype(int)
    idx = np.searchsorted(lid, ids)
    assert np.array_equal(lid[idx], ids), "grain ids differ between magpile and LAMMPS"
    LF = np.stack([L[s][order][idx] for s in ("fx", "fy", "fz")], axis=1)
    lm = L["mass"][order][idx]
    mob = ~fixed
    m = RHO * np.pi * d ** 3 / 6.0
    dF = np.linalg.norm(LF - F, axis=1)[mob]
    Fm = np.linalg.norm(F, axis=1)[mob]
    rel = dF / Fm
    rel_g = dF / np.maximum(Fm, m[mob] * G)
    r = 0.5 * d
    wall = ((x < r) | (z < r) | (z > W - r))[mob]
    k = int(np.argmax(rel))
    ok = rel_g.max() <= float(tol)
    print(f"[{label}] mobile grains {mob.sum()}: max |dF|/|F| = {rel.max():.3e} (grain id {ids[mob][k] - 1}, "
          f"|F| = {Fm[k] / (m[mob][k] * G):.3e} m g), median {np.median(rel):.3e}; "
          f"max |dF|/max(|F|, m g) = {rel_g.max():.3e}; grains on a wall {int(wall.sum())}, "
          f"their max |dF|/max(|F|, m g) = {rel_g[wall].max() if wall.any() else float('nan'):.3e}; "
          f"mass max rel diff {np.max(np.abs(lm - m) / m):.1e}; "
          + (f"reported, not checked: {int(np.count_nonzero(rel_g <= float(tol)))} of {mob.sum()} grains within "
             f"{float(tol):.0e}" if mode == "report" else
             f"{'PASS' if ok else 'FAIL'} (max |dF|/max(|F|, m g) against tol {float(tol):.0e})"))
    sys.exit(0 if ok or mode == "report" else 1)


def pairs3d(frozen, cutoff):
    cutoff = float(cutoff)
    with h5py.File(frozen, "r") as f:
        x, y, z = (f["/final/" + s][()] for s in ("x", "y", "z"))
    n, c2, count = len(x), cutoff * cutoff, 0
    for s in range(0, n, 256):
        i = np.arange(s, min(s + 256, n))[:, None]
        r2 = (x[i] - x[None, :]) ** 2 + (y[i] - y[None, :]) ** 2 + (z[i] - z[None, :]) ** 2
        count += int(np.count_nonzero((r2 < c2) & (np.arange(n)[None, :] > i)))
    print(count)


if __name__ == "__main__":
    cmd, args = sys.argv[1], sys.argv[2:]
    {"prepare": prepare, "compare": compare, "pairs": pairs, "settled": settled, "timing": timing,
     "prepare3d": prepare3d, "kick3d": kick3d, "lmpvars3d": lmpvars3d, "models3d": models3d,
     "compare3d": compare3d, "pairs3d": pairs3d}[cmd](*args)
