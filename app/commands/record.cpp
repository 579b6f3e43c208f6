// `tangible record RIG --plan PLAN --simulate [--motion samples|random|file] [--seconds S] -o OUT.glb`
// The whole live path without a window: the simulated device (host-board firmware over the real protocol)
// -> decoder -> topology -> binding -> retargeting -> pose-space interpolation -> recorder (journaled to
// OUT.journal every 0.25 s) -> the rig's own file with the take added as a glTF animation.
// `tangible record RIG --recover JOURNAL -o OUT.glb` exports the takes a crashed session left behind.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>

#include "app/command.h"
#include "app/live_host.h"
#include "app/rig_with_poses.h"

namespace tangible::app {

namespace {

struct RecordOptions {
  SimulatedRecording req;
  bool simulate = false;
  bool progress = false;
  std::string recover;
};

std::string default_tolerance() {
  char text[32];
  std::snprintf(text, sizeof text, "%g", kDefaultKeyToleranceDegrees);
  return text;
}

int run_record(RecordOptions& o) {
  if (!o.recover.empty()) {
    auto r = recover_journal(o.req.rig_path, o.recover, o.req.out_path);
    if (!r.ok()) {
      std::fprintf(stderr, "tangible record: %s\n", r.error().c_str());
      return 1;
    }
    for (const std::string& n : r->notes) std::printf("recovered: %s\n", n.c_str());
    std::printf("animation: %s (%d keys, %.2f s)\n", r->out_path.c_str(), r->keys, r->duration);
    return 0;
  }
  if (!o.simulate) {
    std::fprintf(stderr,
                 "tangible record: only --simulate is available from the command line; use the app's Live "
                 "panel for a real device\n");
    return 2;
  }
  if (o.req.plan_path.empty() && o.req.free_joints == 0) {
    std::fprintf(stderr,
                 "tangible record: --plan is required with --simulate (or, for a character with only blend "
                 "shapes, --free-joints 1)\n");
    return 2;
  }
  if (o.progress)
    o.req.on_journal_flush = [](double t) {
      std::printf("journaled %.6f s\n", t);  // the take time of the latest key on disk
      std::fflush(stdout);
    };
  auto r = record_simulated_session(o.req);
  if (!r.ok()) {
    std::fprintf(stderr, "tangible record: %s\n", r.error().c_str());
    return 1;
  }
  std::printf("bound: the device matched the plan after %.2f simulated s\n", r->bind_seconds);
  std::printf("take: '%s', %.2f s, %d key times (each bone keyed at its own part's samples, the others every "
              "20 ms)\n",
              o.req.take_name.c_str(), r->duration, r->keys);
  for (size_t i = 0; i < r->part_keys.size(); ++i)  // each key of a part is a distinct sample of it
    std::printf("part %s: %llu keys from %llu DATA messages and %llu samples recovered from the next one\n",
                r->part_labels[i].c_str(), static_cast<unsigned long long>(r->part_keys[i]),
                static_cast<unsigned long long>(r->data_messages[i]),
                static_cast<unsigned long long>(i < r->samples_recovered.size() ? r->samples_recovered[i] : 0));
  if (o.req.free_joints > 0)
    std::printf("blend shapes: %d weights keys from %llu DATA messages of free joint F1, %s\n", r->weights_keys,
                static_cast<unsigned long long>(r->free_data_messages), r->mapping_note.c_str());
  uint64_t keyed = 0, sent = 0;  // the take's keys of the driven bones vs the samples their parts sent
  for (size_t i = 0; i < r->part_keys.size() && i < r->samples_sent.size(); ++i) {
    keyed += r->part_keys[i];
    sent += r->samples_sent[i];
  }
  std::printf("link: %llu messages lost (%.1f%% received), %llu samples recovered from the next message, "
              "%llu samples lost; longest gap between a part's samples %.0f ms (decoder), %llu longer than "
              "100 ms\n",
              static_cast<unsigned long long>(r->link.lost), 100.0 * r->link.received_fraction(),
              static_cast<unsigned long long>(r->link.samples_recovered),
              static_cast<unsigned long long>(r->link.samples_lost), 1000.0 * r->link.longest_device_gap,
              static_cast<unsigned long long>(r->link.device_gaps));
  std::printf("samples: %.2f%% of the %llu samples the parts sent during the take reached it (%llu keys)\n",
              sent == 0 ? 100.0 : 100.0 * static_cast<double>(keyed) / static_cast<double>(sent),
              static_cast<unsigned long long>(sent), static_cast<unsigned long long>(keyed));
  if (!r->gaps.empty()) {  // silences of a part longer than 0.1 s; each is listed in the export's extras
    const auto longest = std::max_element(r->gaps.begin(), r->gaps.end(), [](const TakeGap& a, const TakeGap& b) {
      return a.end - a.start < b.end - b.start;
    });
    std::printf("gaps: %zu silences of a part longer than 0.1 s (longest %.0f ms, %s at %.2f s), in the "
                "animation's extras.tangible_gaps\n",
                r->gaps.size(), 1000.0 * (longest->end - longest->start),
                longest->parts.empty() ? "?" : longest->parts[0].c_str(), longest->start);
  }
  std::printf("animation: %s (%d channel keys written of %d recorded", r->out_path.c_str(), r->keys_written,
              r->keys_recorded);
  if (o.req.reduction_tolerance_degrees > 0)
    std::printf(", reduction tolerance %.3f deg, max error %.3f deg", o.req.reduction_tolerance_degrees,
                r->reduction_error_degrees);
  std::printf(")\n");
  for (const std::string& line : r->repairs) std::printf("repaired: %s\n", line.c_str());
  if (!r->decompressed.empty()) std::printf("%s\n", r->decompressed.c_str());
  if (!r->samples_path.empty()) std::printf("sample times: %s\n", r->samples_path.c_str());
  if (!r->journal_path.empty()) std::printf("journal: %s\n", r->journal_path.c_str());
  return 0;
}

RegisterCommand register_record{
    {"record", "Record a take from a (simulated) device and export it as a glTF animation",
     [](CLI::App& cmd) -> Runner {
       auto o = std::make_shared<RecordOptions>();
       cmd.add_option("rig", o->req.rig_path, "Rigged character (.glb/.gltf)")->required();
       cmd.add_option("--plan", o->req.plan_path, "Plan file from `tangible reduce`");
       cmd.add_option("--poses", o->req.poses, kPosesOptionHelp);
       cmd.add_flag("--simulate", o->simulate, "Use the built-in device simulator");
       cmd.add_option("--motion", o->req.motion, "samples (default), random or file");
       cmd.add_option("--motion-file", o->req.motion_file, "Angles file for --motion file");
       cmd.add_option("--faults", o->req.faults, "Simulator faults, e.g. corrupt=1%,drop=1%");
       cmd.add_option("--seconds", o->req.seconds, "Take length (default: one loop of the motion)");
       cmd.add_option("--seconds-per-sample", o->req.seconds_per_sample,
                      "--motion samples: seconds between sample poses (default 2)");
       cmd.add_option("--method", o->req.method, "Pose interpolation method (default: measured best)");
       cmd.add_option("--take-name", o->req.take_name, "Name of the take (the glTF animation)");
       cmd.add_option("--journal", o->req.journal, "Crash journal (default: OUT.journal)");
       cmd.add_flag("--keep-journal", o->req.keep_journal, "Keep the journal after exporting");
       cmd.add_flag("--realtime", o->req.realtime, "Run the simulated device at wall-clock speed");
       cmd.add_option("--reduce", o->req.reduction_tolerance_degrees,
                      "Keyframe reduction tolerance in degrees (default " + default_tolerance() +
                          "; 0 writes every key)");
       cmd.add_flag("--progress", o->progress, "Print each journal flush");
       cmd.add_option("--free-joints", o->req.free_joints,
                      "Simulate N joints beside the plan; the first drives the blend shapes");
       cmd.add_flag("--propose-mapping", o->req.propose_mapping,
                    "Map the free joint to the blend shapes by a fit to the clips (default: the paper's layout)");
       cmd.add_option("--recover", o->recover, "Export the takes of a crashed session's journal");
       cmd.add_option("-o,--output", o->req.out_path, "Output .glb, .gltf, .vrm (a VRM stays a VRM) or .vrma (VRM Animation)")->required();
       return [o] { return run_record(*o); };
     }}};

}  // namespace

}  // namespace tangible::app
