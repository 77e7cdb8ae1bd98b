/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   fix rigid/single: LAMMPS's fix rigid with bodystyle single (one body of
   all the group's atoms), its per-atom loops specialised for that one body.
   Same numbers as fix rigid single, to the bit.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(rigid/single,FixRigidSingle);
// clang-format on
#else

#ifndef LMP_FIX_RIGID_SINGLE_H
#define LMP_FIX_RIGID_SINGLE_H

#include "fix_rigid.h"

#include <vector>

namespace LAMMPS_NS {

class FixRigidSingle : public FixRigid {
 public:
  FixRigidSingle(class LAMMPS *, int, char **);

  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void *extract(const char *, int &) override;

 protected:
  void compute_forces_and_torques() override;

 private:
  int fast;              // 1: the loops below apply (else fix rigid's own); extract("fast")
  std::vector<int> members;    // local atoms of the body, in index order
  int members_nlocal;
  bigint members_step;

  bool fast_possible() const;
  void list_members();
  void set_xv_fast();
  void set_v_fast();
};

}    // namespace LAMMPS_NS

#endif
#endif
