// `tangible pipeline [RIG] [--out DIR]`: the headless main job on one character (default: the demo dragon):
// reduce -> instructions booklet -> simulated live session recorded and exported (app/headless_pipeline.h).
#include <memory>
#include <string>

#include "app/command.h"
#include "app/headless_pipeline.h"
#include "app/rig_with_poses.h"

namespace tangible::app {
namespace {

struct PipelineOptions {
  std::string rig, out, poses;
};

RegisterCommand register_pipeline{
    {"pipeline", "Reduce, write instructions and record a simulated take, without a window",
     [](CLI::App& cmd) -> Runner {
       auto o = std::make_shared<PipelineOptions>();
       cmd.add_option("rig", o->rig, "Rigged character (default: the demo dragon)");
       cmd.add_option("--poses", o->poses, kPosesOptionHelp);
       cmd.add_option(
           "--out", o->out,
           "Output folder (default: beside RIG as <name>-tangible-out, or $XDG_DATA_HOME/tangible/<name> "
           "for the bundled characters)");
       return [o] {
         const std::string rig = o->rig.empty() ? demo_character_path() : o->rig;
         return run_headless_pipeline(rig, o->out.empty() ? default_pipeline_out_dir(rig) : o->out, o->poses);
       };
     }}};

}  // namespace
}  // namespace tangible::app
