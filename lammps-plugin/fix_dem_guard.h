/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   fix dem/guard: stop a granular run whose contacts overlap past a bound
   (a timestep too large for the stiffness, or contacts too soft for the
   load) or whose mechanical energy rises, with a message that says what
   to change.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_DEM_GUARD_H
#define LMP_FIX_DEM_GUARD_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixDemGuard : public Fix {
 public:
  FixDemGuard(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_scalar() override;
  double compute_vector(int) override;

 private:
  double bound;       // largest allowed overlap / smaller radius
  double worst;       // largest at the last check
  double worst_run;   // largest in this run
  double energy_bound;    // allowed rise of the mechanical energy, in m g r_max (0: off)
  double gvec[3];         // gravitational acceleration, all fix gravity
  double emech, emin, erise;    // energy at the last check, lowest in the run, rise (J)
  bigint natoms_last;     // atom count when emin was set
  // elastic energy: Hertz stiffness kn per type pair (row major, ntypes+1
  // wide; empty: the pair style's model is not the law), the walls that
  // report theirs, and how many walls do not
  std::vector<double> pair_kn;
  int ntypes_kn;
  std::vector<class FixWallCell *> cell_walls;
  int walls_uncounted;
  // rigid bodies (fix rigid and its kind): their energy is the body's, not
  // their atoms' (which carry the shell's inertia, not the body's)
  std::vector<class FixRigid *> rigids;
  void find_energy_terms();
  void check();
  void check_energy(double elastic_pairs);
  void overlap_error(double, int, int);
};

}    // namespace LAMMPS_NS

#endif
