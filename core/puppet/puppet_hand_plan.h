// puppet_hand_plan: the whole skeleton as a mouse puppet when there is no device yet (issue 26 item 4, "pose
// by hand, then design"): a character without clips (or before Reduce) is posed bone by bone, and its poses
// become sample poses for the reduction.
//
// The plan made here is not a device (no kit, never written or validated as a file): it only gives the
// puppet (PuppetSession) its handles and chains, the way a reduced plan does:
//   * every deforming joint that has a child (a bone with a length) is a joint part, pre = its bind local
//     rotation, post = identity, so the part's rotation R is the bone's turn from its bind pose (R = 1 at
//     bind);
//   * a joint part's parent is the part of its nearest ancestor that is one, through a splitter part sitting
//     on that ancestor when it has two or more such children: so chains (puppet_effectors.h) end at the
//     branchings of the skeleton (an arm from the chest to the hand, a wing from its shoulder to its tip),
//     as on a device; the splitters are marked non-phantom with no kit type (splitter_type -1);
//   * the kit is the default Kit with an unrestricted joint (no end stops); samples are empty.
// Joints: Skeleton::deforming (empty = every joint deforms); parents before children (Skeleton's order).
#pragma once

#include <memory>

#include "core/common/result.h"
#include "core/device/plan.h"
#include "core/puppet/puppet_session.h"
#include "core/rig/rig.h"

namespace tangible {

// The plan above for `skeleton`; no parts when no deforming joint has a child.
Plan puppet_hand_plan(const Skeleton& skeleton);

// A puppet over every deforming bone of `rig` (outlives the session), on puppet_hand_plan(rig.skeleton):
// no fill (bones that are not parts keep their bind rotation: the "rigid" interpolator), no joint limits
// and no per-character choice (there are no sample poses to take them from); the same pins, reach, undo
// and keys as a reduced plan's puppet. `plan` receives the plan (the caller keeps it for the handles'
// labels). Errors: a skeleton without a deforming joint that has a child ("nothing to pose").
Result<PuppetSession> make_hand_puppet(const Rig& rig, Plan& plan);

}  // namespace tangible
