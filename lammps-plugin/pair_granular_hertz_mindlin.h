/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   pair granular/hertz/mindlin: pair granular specialised to the project's
   one contact model (hertz/material, damping coeff_restitution, tangential
   mindlin with xt = 1, nothing else), with the same pair_coeff syntax,
   history layout, restart data and results to the last bit.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_GRANULAR_HERTZ_MINDLIN_H
#define LMP_PAIR_GRANULAR_HERTZ_MINDLIN_H

#include "hertz_mindlin_law.h"
#include "pair_granular.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class PairGranularHertzMindlin : public PairGranular {
 public:
  PairGranularHertzMindlin(class LAMMPS *);
  ~PairGranularHertzMindlin() override;
  void compute(int, int) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  // scale_history: multiply the Mindlin history of every touching pair by s;
  // the pairs scaled, or -1 if the neighbor list is not set up
  bigint scale_tangential_history(double s);

  // the touching contacts of a block of atoms, an array per quantity (vectorisable)
  struct Lanes {
    static constexpr int NARRAY = 33;
    double *block = nullptr;    // all NARRAY arrays, maxtouched each
    // in: offset, radii, masses, frozen flags, constants, relative velocity,
    // angular velocities; in and out: Mindlin history
    double *dx0, *dx1, *dx2, *radi, *radj, *mi, *mj, *fi, *fj, *kn, *damp, *kt, *mu;
    double *vr0, *vr1, *vr2, *wi0, *wi1, *wi2, *wj0, *wj1, *wj2, *h0, *h1, *h2;
    // out: force on i, -(n x fs), lever arms r - delta/2 of i and j
    double *f0, *f1, *f2, *t0, *t1, *t2, *di, *dj;
  };

 private:
  int sleep_bit;    // atoms of fix sleep's sleeping group (0: no fix sleep)
  class Fix *fix_sleep;    // fix sleep (null: none): its quiet rows are skipped
  // per type pair constants, read from the stock model of that pair
  HertzMindlinLaw::Constants *contact;    // (ntypes+1)^2, row major by itype
  int ncontact;        // its allocated ntypes+1
  int *touched;        // a block's touching neighbours (indices in their atom's list)
  int maxtouched;      // allocated size of touched and of each lane array

  // the atoms of a block: their contacts are lanes start .. start+n-1
  struct Pending {
    int i, start, n;
    const int *jlist;
    double *allhistory;
  };
  std::vector<Pending> pending;
  void scatter(const Pending &, int newton_pair, int nlocal);

  Lanes lanes;

  void grow_lanes(int);
  // the contact model over n lanes: an SSE2 or an AVX2 build of one loop
  void (*kernel)(int n, Lanes &, double dt, bool history_update);

};

}    // namespace LAMMPS_NS

#endif
