/* -*- c++ -*- ----------------------------------------------------------
   fix dem/guard: stop a granular run whose contacts overlap past a bound
   (a timestep too large for the stiffness, or contacts too soft for the
   load), with a message that says what to change.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_DEM_GUARD_H
#define LMP_FIX_DEM_GUARD_H

#include "fix.h"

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
  void check();
};

}    // namespace LAMMPS_NS

#endif
