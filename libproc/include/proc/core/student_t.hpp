// Student's t quantile for the confidence intervals the generators report.
#pragma once

namespace proc {

/// t(0.975, dof): the two-sided 95 % quantile of Student's t (dof >= 1;
/// tabulated to 30, a Cornish–Fisher expansion above, error < 1e-5).
double studentT975(int dof);

}  // namespace proc
