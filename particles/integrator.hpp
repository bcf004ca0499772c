// Velocity Verlet (kick-drift-kick) on the DEM's grains (thesis §2.5.1), split into the halves a
// step interleaves with the container events and the force call, and the outer kicks of impulse
// r-RESPA (Tuckerman, Berne & Martyna 1992) for the far dipole forces. Fixed grains (stuck to the
// base) do not move. Second order, time-reversible and symplectic for the conservative forces;
// velocity-dependent forces (damping, friction, wall drag) see the half-step velocities, as in LAMMPS.
#pragma once
#include <cmath>

#include "particles/grains.hpp"

namespace magpile::dem {

// What the drift saw, for the container's events (Simulation::container_events), so that they need not scan
// the grains again: whether a mobile grain's bottom reached the floor (y - r <= 0) and whether a grain lies
// past x = edge. known = false: not looked at (the threaded drift of a large pile).
struct DriftCrossings {
  bool known = false, at_floor = false, past_edge = false;
};
// v += h F / m, w += h tau / I, then x += dt v, phi += dt w (3D: all three axes).
DriftCrossings half_kick_and_drift(Grains& g, double h, double dt, double edge = HUGE_VAL);
// v += h F / m, w += h tau / I; true if a mobile grain's position or velocity is no longer finite.
bool half_kick(Grains& g, double h);
// r-RESPA outer kick: v += h F_far / m with the stored far forces (Grains::ffx, ffy, ffz).
void far_kick(Grains& g, double h);

}  // namespace magpile::dem
