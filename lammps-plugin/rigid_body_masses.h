/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The mass of the rigid body each owned atom belongs to (0 for an atom of
   no body), read from a rigid fix as pair granular and fix wall/gran read
   it: the effective mass of a contact with a body atom is the body's.
   Used by pair granular/hertz/mindlin and fix wall/cell after reneighboring.
------------------------------------------------------------------------- */

#ifndef HELESHAW_RIGID_BODY_MASSES_H
#define HELESHAW_RIGID_BODY_MASSES_H

namespace LAMMPS_NS {
class Fix;
class LAMMPS;

// fills mass[0..nlocal), growing it (and nmax) to atom->nmax when needed
void rigid_body_masses(LAMMPS *lmp, Fix *fix_rigid, double *&mass, int &nmax, const char *name);
}    // namespace LAMMPS_NS

#endif
