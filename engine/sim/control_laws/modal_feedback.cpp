#include "engine/sim/control_laws/modal_feedback.hpp"

#include <algorithm>
#include <optional>
#include <vector>

namespace scole {

namespace {

class ModalFeedback final : public ManeuverContribution {
 public:
  ModalFeedback(std::string name, std::vector<std::vector<ModalGains>> levels, const FeedbackSpec& f, bool records_weight)
      : name_(std::move(name)), levels_(std::move(levels)), schedule_(f.schedule), R_(f.R),
        controlled_(f.controlled_modes), records_weight_(records_weight) {}

  std::string name() const override { return name_; }
  void add_break_times(double, std::vector<double>& times) const override {
    if (schedule_)  // level L holds from t_start + (L - 1) sample_dt
      for (int level = 1; level < static_cast<int>(levels_.size()); ++level)
        times.push_back(schedule_->t_start + (level - 1) * schedule_->sample_dt);
  }
  bool commands_modal_actuators() const override { return true; }
  void add_commands(const ManeuverPoint& p, Eigen::VectorXd& modal, Eigen::VectorXd&) override {
    const std::vector<ModalGains>& g = levels_[schedule_ ? schedule_->level_at(p.t) : 0];
    const auto u = p.u(), v = p.v();
    const Eigen::VectorXd& udd = p.acceleration;
    for (int r = 0; r < controlled_; ++r) modal(r) -= g[r].g1 * u(r) + g[r].g2 * v(r) + g[r].g3 * udd(r);
  }
  void record(double t, ManeuverHistory& h) const override {
    if (records_weight_) h.R.push_back(schedule_ ? schedule_->R_at(t) : R_);
  }
  void finish(ManeuverHistory& h) const override {
    for (const ModalGains& g : levels_.back()) h.gains.push_back({g.g1, g.g2, g.g3});
  }

 private:
  std::string name_;
  std::vector<std::vector<ModalGains>> levels_;  // per schedule level, per controlled mode
  std::optional<GainSchedule> schedule_;
  double R_;
  int controlled_;
  bool records_weight_;
};

}  // namespace

std::unique_ptr<ManeuverContribution> make_modal_feedback(std::string name, const QuasimodalModel& plant,
                                                          const ManeuverSimulationSpec& s, const ModalGainDesign& design,
                                                          bool records_weight) {
  const FeedbackSpec& f = s.feedback;
  // Only the levels reached before the end of the simulation are designed.
  const int levels = f.schedule ? std::min(f.schedule->levels(), f.schedule->level_at(s.duration) + 1) : 1;
  std::vector<std::vector<ModalGains>> gains(levels);
  for (int level = 0; level < levels; ++level) {
    const double R = f.schedule ? f.schedule->R_of_level(level) : f.R;
    for (int r = 0; r < f.controlled_modes; ++r) gains[level].push_back(design(r, plant.eigenvalues()(r), R));
  }
  return std::make_unique<ModalFeedback>(std::move(name), std::move(gains), f, records_weight);
}

}  // namespace scole
