/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   fix wall/cell: the flat granular walls of a box-shaped cell (up to six
   planes normal to x, y, z) in one fix, with the contact forces of fix
   wall/gran granular (same GranularModel code) but one pass over the
   atoms, an early exit for atoms that touch no plane, and history touched
   only for atoms in contact or leaving contact.
------------------------------------------------------------------------- */

#ifndef LMP_FIX_WALL_CELL_H
#define LMP_FIX_WALL_CELL_H

#include "fix.h"
#include "hertz_mindlin_law.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

namespace Granular_NS {
  class GranularModel;
}

class FixWallCell : public Fix {
 public:
  // slots of the per-atom array: plane k = 2 dim + side (side 0 lo, 1 hi)
  // owns columns 4k .. 4k+3 (contact flag, fx, fy, fz)
  static constexpr int NSLOT = 6;
  static constexpr int NCOL = 4;

  FixWallCell(class LAMMPS *, int, char **);
  ~FixWallCell() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void reset_dt() override;
  void *extract(const char *, int &) override;

  // is plane (dim, side) defined, and where; for compute intruder/wall
  bool has_plane(int dim, int side) const { return slot_plane[2 * dim + side] >= 0; }
  double plane_position(int dim, int side) const;
  // scale_history: multiply the tangential history of every wall contact by s; the contacts scaled
  bigint scale_tangential_history(double s);
  // fix dem/guard: whether the walls' model is the law (else no energy is
  // known), and the elastic normal energy of this rank's atoms of a group in
  // contact with the planes
  bool has_elastic_energy() const { return is_law != 0; }
  double elastic_energy(int groupbit) const;

 private:
  Granular_NS::GranularModel *model;

  int nplanes;              // planes defined, in slot order xlo xhi ylo yhi zlo zhi
  int pdim[NSLOT];          // normal of plane p: 0, 1, 2
  int pslot[NSLOT];         // slot of plane p (its columns in the per-atom array)
  double ppos[NSLOT];       // coordinate of plane p
  int slot_plane[NSLOT];    // plane index of a slot, -1 if not defined

  int use_history;     // the model keeps tangential (etc.) history
  int size_history;    // values per contact (plus 1 touch flag for beyond-contact models)

  double **history;    // per atom: nplanes blocks of size_history
  int *touching;       // per atom: bit p set while the atom touches plane p

  class Fix *fix_rigid;    // rigid body fix, if any: contacts use the body's mass
  double *mass_rigid;      // body mass of owned atoms (0: not in a body)
  int nmax;                // allocated size of mass_rigid

  // fast path: the decks' model (hertz/material + coeff_restitution +
  // mindlin xt = 1, nothing else) inlined; see post_force_fast()
  int fast;                  // 1: post_force() runs post_force_fast()
  int force_generic;         // HELESHAW_WALL_GENERIC set when the fix was defined
  HertzMindlinLaw::Constants law;    // the law's constants for a wall contact (if is_law)
  int is_law;                        // the model is HertzMindlinLaw (either path)
  int sleepbit;    // atoms of fix sleep's sleeping group (0: no fix sleep)
  void choose_path();
  void post_force_fast();

  // the fast path's atoms within radius + skin of a plane at the last
  // neighbor list build (post_force_fast)
  std::vector<int> near;
  int near_nlocal = -1;
  bool near_exact = false;    // neighbor settings allow the list (set in init())

  void release(int, int);
};

}    // namespace LAMMPS_NS

#endif
