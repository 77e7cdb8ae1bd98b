/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

#include "rigid_body_masses.h"

#include "atom.h"
#include "fix.h"
#include "memory.h"

namespace LAMMPS_NS {

void rigid_body_masses(LAMMPS *lmp, Fix *fix_rigid, double *&mass, int &nmax, const char *name)
{
  int tmp;
  auto body = static_cast<int *>(fix_rigid->extract("body", tmp));
  auto mass_body = static_cast<double *>(fix_rigid->extract("masstotal", tmp));
  if (lmp->atom->nmax > nmax) {
    lmp->memory->destroy(mass);
    nmax = lmp->atom->nmax;
    lmp->memory->create(mass, nmax, name);
  }
  for (int i = 0; i < lmp->atom->nlocal; i++) mass[i] = (body[i] >= 0) ? mass_body[body[i]] : 0.0;
}

}    // namespace LAMMPS_NS
