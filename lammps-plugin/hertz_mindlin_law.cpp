/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The decks' contact law (hertz_mindlin_law.h): which models it is, and
   their constants
------------------------------------------------------------------------- */

#include "hertz_mindlin_law.h"

#include "error.h"
#include "gran_sub_mod.h"
#include "gran_sub_mod_damping.h"
#include "gran_sub_mod_normal.h"
#include "gran_sub_mod_tangential.h"
#include "granular_model.h"

using namespace LAMMPS_NS;
using namespace Granular_NS;

/* ---------------------------------------------------------------------- */

std::string HertzMindlinLaw::unsupported(GranularModel *m)
{
  if (m->normal_model->name != "hertz/material")
    return "normal model " + m->normal_model->name + " (only hertz/material)";
  if (m->damping_model->name != "coeff_restitution")
    return "damping model " + m->damping_model->name +
        " (only coeff_restitution; viscoelastic is pair granular's default when none is given)";
  if (m->tangential_model->name != "mindlin")
    return "tangential model " + m->tangential_model->name + " (only mindlin)";
  if (m->tangential_model->coeffs[1] != 1.0)
    return "tangential mindlin damping ratio xt = " + std::to_string(m->tangential_model->coeffs[1]) +
        " (only 1.0)";
  // GranularModel::init() has made every unset sub-model "none"
  const GranSubMod *rolling = m->sub_models[ROLLING], *twisting = m->sub_models[TWISTING];
  const GranSubMod *heat = m->sub_models[HEAT];
  if (rolling && rolling->name != "none") return "rolling model " + rolling->name + " (no rolling resistance)";
  if (twisting && twisting->name != "none")
    return "twisting model " + twisting->name + " (no twisting resistance)";
  if (heat && heat->name != "none") return "heat model " + heat->name + " (no heat conduction)";
  if (m->limit_damping) return "limit_damping (not supported)";
  return "";
}

/* ----------------------------------------------------------------------
   The normal stiffness and the damping prefactor are protected members
   (the former depends on whether the model was mixed), so they are read
   through the sub-models' public force functions at unit arguments, which
   return them exactly: k*1*1 and damp*sqrt(1*1/1)*-(-1). The Mindlin
   stiffness is derived from public coefficients as coeffs_to_local() does,
   with mix_stiffnessG() for two particles and mix_stiffnessG_wall() for a
   wall.
------------------------------------------------------------------------- */

HertzMindlinLaw::Constants HertzMindlinLaw::constants(GranularModel *m, Partner partner, Error *error)
{
  Constants c;
  m->contact_radius = 1.0;
  m->delta = 1.0;
  c.kn = m->normal_model->calculate_forces();

  m->meff = 1.0;
  m->Fnormal = 1.0;
  m->vnnr = -1.0;
  c.damp = m->damping_model->calculate_forces();
  if (c.damp != m->damping_model->get_damp_prefactor())
    error->all(FLERR, "Hertz-Mindlin law: the damping prefactor probe disagrees with the model's");

  c.kt = m->tangential_model->coeffs[0];
  if (c.kt == -1) {
    const double Emod = m->normal_model->get_emod();
    const double poiss = m->normal_model->get_poiss();
    if (partner == WALL) {
      const double factor = 4.0 * (2 - poiss) * (1 + poiss);
      c.kt = 8.0 * (Emod / factor);
    } else {
      const double factor1 = 2 * (2 - poiss) * (1 + poiss) / Emod;
      c.kt = 8.0 * (1 / (factor1 + factor1));
    }
  }
  c.mu = m->tangential_model->coeffs[2];
  return c;
}
