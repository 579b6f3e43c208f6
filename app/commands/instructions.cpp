// `tangible instructions PLAN -o DIR [--rig RIG]`: writes the assembly instructions of a plan (one PNG per
// step, an overview and the index.html booklet) into DIR. The rig is the one the plan names unless --rig
// is given; without a readable rig the booklet still comes out, without character or bone names.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "app/command.h"
#include "app/instructions_export.h"
#include "io/gltf_import.h"
#include "io/plan_json.h"
#include "render/offscreen_context.h"

namespace tangible::app {
namespace {

struct InstructionsOptions {
  std::string plan, out, rig;
  int width = 1024, height = 768;
  bool no_rig = false;
};

int run_instructions(const InstructionsOptions& o) {
  Result<Plan> plan = io::read_plan(o.plan);
  if (!plan) {
    std::fprintf(stderr, "tangible instructions: %s\n", plan.error().c_str());
    return 1;
  }
  std::unique_ptr<Rig> rig;
  std::string rig_path = o.rig.empty() ? resolve_plan_rig(*plan, o.plan) : o.rig;
  if (!o.no_rig && !rig_path.empty()) {
    Result<Rig> loaded = io::import_gltf(rig_path);
    if (!loaded) {
      if (!o.rig.empty()) {  // asked for explicitly: an error
        std::fprintf(stderr, "tangible instructions: %s\n", loaded.error().c_str());
        return 1;
      }
      std::fprintf(stderr, "tangible instructions: warning: %s; the booklet has no character\n",
                   loaded.error().c_str());
    } else {
      rig = std::make_unique<Rig>(std::move(*loaded));
    }
  }
  auto context = render::OffscreenContext::create();
  if (!context) {
    std::fprintf(stderr, "tangible instructions: %s\n", context.error().c_str());
    return 1;
  }
  InstructionsExportOptions eo;
  eo.width = o.width;
  eo.height = o.height;
  const std::string name = rig ? std::filesystem::path(rig_path).filename().string() : "";
  Result<InstructionsExportReport> r = export_instructions(*plan, rig.get(), name, o.out, eo);
  if (!r) {
    std::fprintf(stderr, "tangible instructions: %s\n", r.error().c_str());
    return 1;
  }
  std::string bill;
  for (const BillLine& line : r->instructions.bill)
    if (line.count > 0) bill += (bill.empty() ? "" : ", ") + std::to_string(line.count) + " " + line.kind_name;
  std::printf("%s: %d steps (%s), %d pictures\n", r->index_path.c_str(), r->steps, bill.c_str(), r->images);
  return 0;
}

RegisterCommand register_instructions{{"instructions", "Write assembly instructions (PNG per step, overview, index.html) for a plan",
                     [](CLI::App& cmd) -> Runner {
                       auto o = std::make_shared<InstructionsOptions>();
                       cmd.add_option("plan", o->plan, "Plan file (.json from `tangible reduce`)")->required();
                       cmd.add_option("-o,--output", o->out, "Folder to write")->required();
                       cmd.add_option("--rig", o->rig, "Character the plan was made for (default: the one it names)");
                       cmd.add_flag("--no-rig", o->no_rig, "Do not load the character");
                       cmd.add_option("--width", o->width, "Picture width in pixels (default 1024)");
                       cmd.add_option("--height", o->height, "Picture height in pixels (default 768)");
                       return [o] { return run_instructions(*o); };
                     }}};

}  // namespace
}  // namespace tangible::app
