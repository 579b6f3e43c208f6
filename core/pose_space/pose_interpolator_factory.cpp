#include "core/pose_space/pose_interpolator_factory.h"

#include "core/pose_space/pose_space_delaunay.h"
#include "core/pose_space/pose_space_idw.h"
#include "core/pose_space/pose_space_rbf.h"
#include "core/pose_space/pose_space_rigid.h"

namespace tangible {

std::unique_ptr<PoseInterpolator> make_pose_interpolator(std::string_view method) {
  if (method == "rigid") return std::make_unique<PoseSpaceRigid>();
  if (method == "delaunay") return std::make_unique<PoseSpaceDelaunay>();
  if (method == "rbf") return std::make_unique<PoseSpaceRbf>();
  if (method == "rbf-cubic")
    return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kCubic}, "rbf-cubic");
  if (method == "rbf-gaussian")
    return std::make_unique<PoseSpaceRbf>(RbfOptions{RbfKernel::kGaussian}, "rbf-gaussian");
  if (method == "idw") return std::make_unique<PoseSpaceIdw>();
  return nullptr;
}

std::vector<std::string> pose_interpolator_methods() {
  return {"rigid", "delaunay", "rbf", "rbf-cubic", "rbf-gaussian", "idw"};
}

std::string_view default_pose_interpolator() { return "rbf"; }

}  // namespace tangible
