// Student's t quantile (see student_t.hpp).
#include "proc/core/student_t.hpp"

#include "proc/core/error.hpp"

namespace proc {

double studentT975(int dof) {
  static const double kTable[] = {12.7062, 4.30265, 3.18245, 2.77645, 2.57058, 2.44691, 2.36462, 2.30600,
                                  2.26216, 2.22814, 2.20099, 2.17881, 2.16037, 2.14479, 2.13145, 2.11991,
                                  2.10982, 2.10092, 2.09302, 2.08596, 2.07961, 2.07387, 2.06866, 2.06390,
                                  2.05954, 2.05553, 2.05183, 2.04841, 2.04523, 2.04227};
  if (dof < 1) throwInput("Student's t needs at least one degree of freedom");
  if (dof <= 30) return kTable[dof - 1];
  // Cornish–Fisher expansion about the normal quantile (error < 1e-5 above 30).
  const double z = 1.959963984540054, v = dof, z3 = z * z * z, z5 = z3 * z * z, z7 = z5 * z * z;
  return z + (z3 + z) / (4 * v) + (5 * z5 + 16 * z3 + 3 * z) / (96 * v * v) +
         (3 * z7 + 19 * z5 + 17 * z3 - 15 * z) / (384 * v * v * v);
}

}  // namespace proc
