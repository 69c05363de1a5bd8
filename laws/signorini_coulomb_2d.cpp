// PLACEHOLDER — being implemented; must not land as is.
#include "laws/signorini_coulomb_2d.hpp"

#include <stdexcept>

namespace delassus {

LocalSolveResult SignoriniCoulomb2D::do_solve_local(const double*, const double*, double,
                                                      double*) const {
  throw std::logic_error("not yet implemented");
}
void SignoriniCoulomb2D::do_natural_map_residual(const double*, const double*, double,
                                                   double*) const {
  throw std::logic_error("not yet implemented");
}
void SignoriniCoulomb2D::do_alart_curnier(const double*, const double*, double, const double*,
                                            double*, double*, double*) const {
  throw std::logic_error("not yet implemented");
}
std::optional<LcpForm> SignoriniCoulomb2D::do_lcp_form(double) const { throw std::logic_error("not yet implemented"); }
}  // namespace delassus
