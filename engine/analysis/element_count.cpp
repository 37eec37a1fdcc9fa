#include "engine/analysis/element_count.hpp"

#include <algorithm>
#include <cmath>

#include "engine/common/errors.hpp"

namespace scole {

int elements_for_frequency(const Member& m, double L, double omega) {
  const BeamSection& s = m.section;
  const double w2 = omega * omega, mu = s.mass_per_length;
  double need = 1;
  if (s.EI > 0) need = std::max(need, L * std::pow(w2 * mu / s.EI, 0.25) / kBendingKh);
  if (s.EA > 0) need = std::max(need, L * omega * std::sqrt(mu / s.EA) / kBarKh);
  if (s.GJ > 0 && s.Ixx_over_m > 0) need = std::max(need, L * omega * std::sqrt(mu * s.Ixx_over_m / s.GJ) / kBarKh);
  if (!std::isfinite(need) || need > kMaxElementsPerMember) return kMaxElementsPerMember;
  return static_cast<int>(std::ceil(need - 1e-9));
}

Structure with_start_elements(const Structure& s) {
  Structure out = s;
  for (Member& m : out.members)
    if (m.elements == kAutoElements) m.elements = kStartElements;
  return out;
}

namespace {

// Free DOFs of a mesh of `s` (what the eigensolver sees, before condensation).
int dof_count(const Structure& s, const SystemOptions& so) {
  const FloatingSystem fs(s, so);
  return fs.dofs();
}

// Scales the automatic members' counts down so the total stays within kMaxElements.
bool fit_total(std::vector<int>& n, const std::vector<char>& autom, const Structure& s) {
  long fixed = 0, free = 0;
  for (size_t i = 0; i < n.size(); ++i) (autom[i] ? free : fixed) += n[i];
  if (fixed + free <= kMaxElements || free == 0) return true;
  const double room = std::max<double>(0, kMaxElements - fixed);
  const double f = room / static_cast<double>(free);
  for (size_t i = 0; i < n.size(); ++i)
    if (autom[i]) n[i] = std::max(1, static_cast<int>(std::floor(n[i] * f)));
  (void)s;
  return false;
}

}  // namespace

ConvergedModes modes_with_converged_mesh(const Structure& s, const SystemOptions& so, const ModalOptions& opt,
                                         const ProgressFn& progress) {
  ConvergedModes out;
  out.structure = s;
  std::vector<char> autom(s.members.size(), 0);
  std::vector<int> n(s.members.size(), 0);
  int n_auto = 0;
  for (size_t i = 0; i < s.members.size(); ++i) {
    autom[i] = s.members[i].elements == kAutoElements;
    n[i] = autom[i] ? kStartElements : s.members[i].elements;
    n_auto += autom[i];
  }
  out.choice.automatic = n_auto > 0;
  auto apply = [&] {
    for (size_t i = 0; i < n.size(); ++i) out.structure.members[i].elements = n[i];
  };
  bool within_limits = fit_total(n, autom, s);
  apply();
  if (n_auto > 0) {
    // Enough degrees of freedom for the modes asked for (the eigensolver needs a few spare).
    for (int guard = 0; guard < 12 && dof_count(out.structure, so) < opt.eigen.count + 6; ++guard) {
      bool grew = false;
      for (size_t i = 0; i < n.size(); ++i)
        if (autom[i] && n[i] < kMaxElementsPerMember) {
          n[i] = std::min(kMaxElementsPerMember, 2 * n[i]);
          grew = true;
        }
      within_limits = fit_total(n, autom, s) && within_limits;
      apply();
      if (!grew) break;
    }
  }
  const auto sub_progress = [&](int solve) -> ProgressFn {
    if (!progress || n_auto == 0) return progress;
    return [&progress, solve](double f, std::string_view stage) {
      return progress(std::min(0.95, (solve + f) / (kMaxRefinements + 1.0)), stage);
    };
  };
  for (int solve = 0;; ++solve) {
    out.system = std::make_unique<FloatingSystem>(out.structure, so);
    out.result = modal_analysis(*out.system, opt, sub_progress(solve));
    ++out.choice.solves;
    if (n_auto == 0) break;
    const double lam = out.result.eigenvalues.size() ? std::max(0.0, out.result.eigenvalues.maxCoeff()) : 0.0;
    const double omega = std::sqrt(lam);
    bool finer = false;
    std::vector<int> next = n;
    for (size_t i = 0; i < n.size(); ++i) {
      if (!autom[i]) continue;
      const Member& m = s.members[i];
      const int need = elements_for_frequency(m, (s.nodes[m.to] - s.nodes[m.from]).norm(), omega);
      if (need > n[i]) {
        next[i] = need;
        finer = true;
      }
    }
    if (!finer) break;
    std::vector<int> capped = next;
    const bool fits = fit_total(capped, autom, s);
    if (capped == n || solve + 1 >= kMaxRefinements) {  // the limits allow no finer mesh
      out.choice.converged = false;
      break;
    }
    within_limits = fits && within_limits;
    n = capped;
    apply();
  }
  if (!within_limits) out.choice.converged = false;
  out.choice.per_member = n;
  out.choice.total = 0;
  for (int k : n) out.choice.total += k;
  const double lam = out.result.eigenvalues.size() ? std::max(0.0, out.result.eigenvalues.maxCoeff()) : 0.0;
  out.choice.criterion_frequency_hz = std::sqrt(lam) / (2 * kPi);
  return out;
}

}  // namespace scole
