// PoseSpaceAuto ("auto", the default): the configuration chosen for this character by leave-one-out on
// the samples it is built from (pose_space_choice.h), then queried as that configuration. Built from
// samples without measuring data (or fewer than 2), it is "rbf" on the values given.
#pragma once

#include "core/pose_space/pose_interpolator.h"
#include "core/pose_space/pose_space_choice.h"

namespace tangible {

class PoseSpaceAuto final : public PoseInterpolator {
 public:
  explicit PoseSpaceAuto(PoseSpaceChoiceOptions options = {}) : options_(std::move(options)) {}
  std::string_view name() const override { return "auto"; }
  // Errors: choose_pose_space's.
  Status build(const PoseSpaceSamples& samples) override;
  // The chosen configuration's query (allocation-free as every method's).
  void query(std::span<const Eigen::Quaterniond> controlled,
             std::span<Eigen::Quaterniond> local_out) const override {
    choice_.interpolator->query(controlled, local_out);
  }
  std::span<const double> last_weights() const override {
    return choice_.interpolator ? choice_.interpolator->last_weights() : std::span<const double>{};
  }
  // What was chosen; nullptr before a successful build.
  const PoseSpaceChoice* choice() const { return choice_.interpolator ? &choice_ : nullptr; }

 private:
  PoseSpaceChoiceOptions options_;
  PoseSpaceChoice choice_;
};

}  // namespace tangible
