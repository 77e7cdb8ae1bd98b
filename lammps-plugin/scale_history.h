/* ----------------------------------------------------------------------
   Hele-Shaw intruder plugin for LAMMPS, https://www.lammps.org/
   This software is distributed under the GNU General Public License,
   version 2 (LICENSE in the project's top folder).
------------------------------------------------------------------------- */

/* -*- c++ -*- ----------------------------------------------------------
   scale_history s: multiply the tangential (Mindlin) displacement of
   every grain contact, pair and wall, by s.
------------------------------------------------------------------------- */

#ifndef LMP_SCALE_HISTORY_H
#define LMP_SCALE_HISTORY_H

#include "command.h"

namespace LAMMPS_NS {

class ScaleHistory : public Command {
 public:
  ScaleHistory(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
