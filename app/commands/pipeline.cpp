// `tangible pipeline [RIG] [--out DIR]`: the headless main job on one character (default: the demo dragon):
// reduce -> instructions booklet -> simulated live session recorded and exported (app/headless_pipeline.h).
#include <memory>
#include <string>

#include "app/command.h"
#include "app/headless_pipeline.h"

namespace tangible::app {
namespace {

struct PipelineOptions {
  std::string rig, out = "tangible-out";
};

RegisterCommand register_pipeline{
    {"pipeline", "Reduce, write instructions and record a simulated take, without a window",
     [](CLI::App& cmd) -> Runner {
       auto o = std::make_shared<PipelineOptions>();
       cmd.add_option("rig", o->rig, "Rigged character (default: the demo dragon)");
       cmd.add_option("--out", o->out, "Output folder (default: tangible-out)");
       return [o] { return run_headless_pipeline(o->rig.empty() ? demo_character_path() : o->rig, o->out); };
     }}};

}  // namespace
}  // namespace tangible::app
