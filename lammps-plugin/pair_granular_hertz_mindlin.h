/* -*- c++ -*- ----------------------------------------------------------
   pair granular/hertz/mindlin: pair granular specialised to the project's
   one contact model (hertz/material, damping coeff_restitution, tangential
   mindlin with xt = 1, nothing else), with the same pair_coeff syntax,
   history layout, restart data and results to the last bit.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_GRANULAR_HERTZ_MINDLIN_H
#define LMP_PAIR_GRANULAR_HERTZ_MINDLIN_H

#include "pair_granular.h"

#include <string>

namespace LAMMPS_NS {

class PairGranularHertzMindlin : public PairGranular {
 public:
  PairGranularHertzMindlin(class LAMMPS *);
  ~PairGranularHertzMindlin() override;
  void compute(int, int) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;

 private:
  // per type pair constants, read from the stock model of that pair
  struct Contact {
    double kn;       // Hertz stiffness: Fn = kn a delta, a = sqrt(delta Reff)
    double damp;     // coeff_restitution prefactor: Fdamp = -damp sqrt(meff Fn / delta) vn
    double kt;       // Mindlin stiffness: Ft = -kt a xi
    double mu;       // Coulomb friction
  };
  Contact *contact;    // (ntypes+1)^2, row major by itype
  int ncontact;        // its allocated ntypes+1
  int *touched;        // one atom's touching neighbours (indices in its list)
  int maxtouched;

  std::string unsupported(Granular_NS::GranularModel *) const;
  Contact constants_of(Granular_NS::GranularModel *) const;
};

}    // namespace LAMMPS_NS

#endif
