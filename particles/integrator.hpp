// Velocity Verlet (kick-drift-kick) on the DEM's grains (thesis §2.5.1), split into the halves a
// step interleaves with the container events and the force call, and the outer kicks of impulse
// r-RESPA (Tuckerman, Berne & Martyna 1992) for the far dipole forces. Fixed grains (stuck to the
// base) do not move. Second order, time-reversible and symplectic for the conservative forces;
// velocity-dependent forces (damping, friction, wall drag) see the half-step velocities, as in LAMMPS.
#pragma once
#include "particles/grains.hpp"

namespace magpile::dem {

// v += h F / m, w += h tau / I, then x += dt v, phi += dt w (3D: all three axes).
void half_kick_and_drift(Grains& g, double h, double dt);
// v += h F / m, w += h tau / I; true if a mobile grain's position or velocity is no longer finite.
bool half_kick(Grains& g, double h);
// r-RESPA outer kick: v += h F_far / m with the stored far forces (Grains::ffx, ffy, ffz).
void far_kick(Grains& g, double h);

}  // namespace magpile::dem
