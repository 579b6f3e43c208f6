#include "io/plan_json.h"

#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/reduction/reduction.h"
#include "io/gltf_import.h"
#include "io/kit_json.h"
#include "test_support.h"

using namespace tangible;

namespace {

Kit default_kit() {
  Result<Kit> k = io::read_kit((test::source_dir() / "assets/kits/default.json").string());
  REQUIRE(k);
  return *k;
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  pclose(p);
  return out;
}

// Two joints (nodes 2 and 3), a joint part on joint 1 and a splitter on joint 0, one sample.
const char* kMinimalPlan = R"({"format": "tangible-plan", "version": 1,
  "kit": {"version": 1, "joints": 2, "splitters": [{"name": "Y", "count": 1, "outlets": [{"direction": [0.5, 0.8, 0]}, {"direction": [0.5, -0.8, 0]}]}]},
  "skeleton": {"joints": [{"node": 2, "name": "Body"}, {"node": 3, "name": "Neck"}]},
  "parts": [{"id": 0, "node": 3, "type": "joint", "name": "Neck", "joint": 1, "parent": -1, "parent_outlet": 0,
             "pre": [0,0,0,1], "post": [0,0,0,1], "rest_rotation": [0,0,0,1]},
            {"id": 1, "node": 2, "type": "splitter", "name": "Body", "joint": 0, "parent": 0, "parent_outlet": 0,
             "splitter": "Y", "splitter_index": 0, "phantom": false, "orientation": [0,0,0,1]}],
  "attachments": [{"node": 2, "joint": 0, "anchor_node": 3, "anchor": 1}],
  "samples": [{"clip": 0, "time": 0.5, "error": 0.1, "rotations": {"2": [0,0,0,1], "3": [0,0,0,1]},
               "device_rotations": [[0,0,0,1], [0,0,0,1]]}]})";

// kMinimalPlan with the first occurrence of `from` replaced by `to` (which must be there).
std::string mutated_plan(const std::string& from, const std::string& to) {
  std::string text = kMinimalPlan;
  const size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string plan_error(const std::string& text) {
  Result<Plan> p = io::parse_plan(text, "plan.json");
  return p ? std::string() : p.error();
}

}  // namespace

TEST_CASE("plan_json: bad plan files give an error naming the field", "[plan_json]") {
  auto error_of = [](const std::string& text) {
    Result<Plan> p = io::parse_plan(text, "plan.json");
    return p ? std::string() : p.error();
  };
  CHECK(error_of("{").find("plan.json: not valid JSON") == 0);
  CHECK(error_of(R"({"version": 1})") == "plan.json: format: expected \"tangible-plan\"");
  CHECK(error_of(R"({"format": "tangible-plan", "version": 7})").find("plan.json: version: 7 is not") == 0);
  CHECK(error_of(R"({"format": "tangible-plan", "version": 1})") == "plan.json: kit: missing");
  CHECK(error_of(R"({"format": "tangible-plan", "version": 1, "kit": {"version": 1}})") ==
        "plan.json: kit: joints: missing");
  std::string bad = mutated_plan("\"parent\": -1", "\"parent\": 4");
  CHECK(error_of(bad) == "plan.json: parts[0].parent: 4 is not an earlier part");
  bad = mutated_plan("\"pre\": [0,0,0,1]", "\"pre\": [0,0,0]");
  CHECK(error_of(bad) == "plan.json: parts[0].pre: expected [x, y, z, w]");
  bad = mutated_plan("\"type\": \"joint\"", "\"type\": \"gear\"");
  CHECK(error_of(bad) == "plan.json: parts[0].type: expected \"joint\" or \"splitter\"");
  bad = mutated_plan("\"3\": [0,0,0,1]", "\"3\": [0,0,0,0]");
  CHECK(error_of(bad) == "plan.json: samples[0].rotations.3: not a rotation (zero or non-finite)");
  // mutated_plan measures what it replaces (a hand-counted length once cut the closing brace off).
  bad = mutated_plan("\"device_rotations\": [[0,0,0,1], [0,0,0,1]]", "\"device_rotations\": [[0,0,0,1]]");
  CHECK(error_of(bad) == "plan.json: samples[0].device_rotations: 1 rotations for 2 parts");
  CHECK(error_of(kMinimalPlan).empty());
  CHECK(io::read_plan("/nonexistent/plan.json").error() ==
        "/nonexistent/plan.json: cannot open the plan file");
}

TEST_CASE("plan_json: redundant fields that disagree are rejected with the field named", "[plan_json]") {
  // A part's node must be its joint's node, whatever the number.
  for (const char* node : {"-3", "2", "1000000"}) {
    INFO(node);
    CHECK(plan_error(mutated_plan("\"node\": 3, \"type\": \"joint\"",
                                  std::string("\"node\": ") + node + ", \"type\": \"joint\"")) ==
          "plan.json: parts[0].node: " + std::string(node) + " is not the node of joint 1 (node 3)");
  }
  CHECK(plan_error(mutated_plan("\"node\": 3, \"type\": \"joint\"", "\"type\": \"joint\"")) ==
        "plan.json: parts[0].node: expected an integer");
  CHECK(plan_error(mutated_plan("\"joint\", \"name\": \"Neck\"", "\"joint\", \"name\": \"Tail\"")) ==
        "plan.json: parts[0].name: \"Tail\" is not the name of joint 1 (\"Neck\")");
  CHECK(plan_error(mutated_plan("\"splitter\": \"Y\"", "\"splitter\": \"H\"")) ==
        "plan.json: parts[1].splitter: \"H\" is not the name of splitter_index 0 (\"Y\")");
  CHECK(plan_error(mutated_plan("\"anchor_node\": 3", "\"anchor_node\": 7")) ==
        "plan.json: attachments[0].anchor_node: 7 is not the node of joint 1 (node 3)");
  // A joint index that the skeleton does not have.
  CHECK(plan_error(mutated_plan("\"joint\": 1,", "\"joint\": 2,")) ==
        "plan.json: parts[0].joint: 2 is not a skeleton joint (the skeleton has 2)");
  CHECK(plan_error(mutated_plan("\"anchor\": 1", "\"anchor\": 5")) ==
        "plan.json: attachments[0].anchor: 5 is not a skeleton joint");
  // Every sample holds a rotation for every joint, keyed by a joint's node.
  CHECK(plan_error(mutated_plan("\"rotations\": {\"2\": [0,0,0,1], ", "\"rotations\": {")) ==
        "plan.json: samples[0].rotations: no rotation for joint 0 (node 2, \"Body\"); every joint needs one");
  CHECK(plan_error(mutated_plan("\"2\": [0,0,0,1]", "\"9\": [0,0,0,1]")) ==
        "plan.json: samples[0].rotations.9: \"9\" is not the node of a joint in skeleton.joints");
  CHECK(plan_error(mutated_plan("\"2\": [0,0,0,1]", "\"x\": [0,0,0,1]")) ==
        "plan.json: samples[0].rotations.x: \"x\" is not the node of a joint in skeleton.joints");
  // Part ids are unique and are the part's position.
  CHECK(plan_error(mutated_plan("\"id\": 1", "\"id\": 0")) ==
        "plan.json: parts[1].id: 0 is also the id of parts[0]");
  CHECK(plan_error(mutated_plan("\"id\": 1", "\"id\": 4")) ==
        "plan.json: parts[1].id: 4 is not the part's position 1 (parent refers to parts by position)");
  // The skeleton block itself.
  CHECK(plan_error(mutated_plan("{\"node\": 3, \"name\": \"Neck\"}", "{\"node\": 2, \"name\": \"Neck\"}")) ==
        "plan.json: skeleton.joints[1].node: 2 is also joint 0's node");
  CHECK(plan_error(mutated_plan("\"skeleton\"", "\"skeleton_\"")) ==
        "plan.json: skeleton.joints: expected a non-empty array");
  // Rules of validate_plan arrive with the file name in front.
  CHECK(plan_error(
            mutated_plan("\"parent\": 0, \"parent_outlet\": 0", "\"parent\": 0, \"parent_outlet\": 1")) ==
        "plan.json: parts[1].parent_outlet: 1 is not an outlet of part 0 (it has 1)");
}

TEST_CASE("plan_json: a rig.sha256 that is not the rig file's is a warning", "[plan_json]") {
  const auto dir = test::scratch_dir("plan_json_sha");
  { std::ofstream(dir / "rig.glb") << "the character"; }
  const std::string right = io::sha256_file((dir / "rig.glb").string());
  auto read_with = [&](const std::string& rig_path, const std::string& sha) {
    std::ofstream(dir / "plan.json") << mutated_plan(
        "\"format\"", "\"rig\": {\"path\": \"" + rig_path + "\", \"sha256\": \"" + sha + "\"}, \"format\"");
    return io::read_plan((dir / "plan.json").string());
  };
  Result<Plan> p = read_with((dir / "rig.glb").string(), std::string(64, '0'));
  REQUIRE(p);
  REQUIRE(p->warnings.size() == 1);
  CHECK(p->warnings[0].find("plan.json: rig.sha256: ") != std::string::npos);
  CHECK(p->warnings[0].find("is not the file the plan was made for") != std::string::npos);
  p = read_with("rig.glb", std::string(64, '0'));  // relative to the plan's folder
  REQUIRE(p);
  CHECK(p->warnings.size() == 1);
  p = read_with((dir / "rig.glb").string(), right);
  REQUIRE(p);
  CHECK(p->warnings.empty());
  p = read_with((dir / "gone.glb").string(), std::string(64, '0'));  // nothing to compare with
  REQUIRE(p);
  CHECK(p->warnings.empty());
}

TEST_CASE("plan_json: sha256 of known strings", "[plan_json]") {
  CHECK(io::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(io::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(io::sha256_hex(std::string(1000, 'a')) ==
        "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

TEST_CASE("plan_json: a corpus plan round-trips and the independent checker recomputes its errors",
          "[plan_json][corpus][release]") {
  TANGIBLE_REQUIRE_CORPUS();
  for (const char* model :
       {"KhronosFox/Fox.glb", "QuaterniusHorse/Horse.glb", "RiggedFigure/RiggedFigure.glb"}) {
    const std::string path = (test::corpus_dir() / model).string();
    INFO(model);
    io::ImportOptions io_opts;
    io_opts.load_mesh = true;
    Result<Rig> rig = io::import_gltf(path, io_opts);
    REQUIRE(rig);
    ReductionOptions opts;
    opts.max_samples = 24;
    Result<Plan> plan = reduce(*rig, default_kit(), opts);
    REQUIRE(plan);
    CHECK(plan->error_total < plan->error_rigid);
    const auto tmp = test::scratch_dir("plan_json") / "plan.json";
    REQUIRE(io::write_plan(*plan, *rig, tmp.string()));

    Result<Plan> back = io::read_plan(tmp.string());
    REQUIRE(back);
    CHECK(back->rig_sha256 == io::sha256_file(path));
    CHECK(back->warnings.empty());
    CHECK(back->joint_nodes == rig->skeleton.gltf_nodes);
    REQUIRE(back->parts.size() == plan->parts.size());
    for (size_t i = 0; i < plan->parts.size(); ++i) {
      CHECK(back->parts[i].kind == plan->parts[i].kind);
      CHECK(back->parts[i].parent == plan->parts[i].parent);
      CHECK(back->parts[i].parent_outlet == plan->parts[i].parent_outlet);
      CHECK(back->parts[i].joint == plan->parts[i].joint);
      CHECK(back->parts[i].pre.angularDistance(plan->parts[i].pre) < 1e-9);
    }
    REQUIRE(back->samples.size() == plan->samples.size());
    for (size_t s = 0; s < plan->samples.size(); ++s) {
      CHECK(back->samples[s].error == Approx(plan->samples[s].error));
      REQUIRE(back->samples[s].local_rotations.size() == plan->samples[s].local_rotations.size());
      for (size_t j = 0; j < plan->samples[s].local_rotations.size(); ++j)  // joint order, not file order
        CHECK(back->samples[s].local_rotations[j].angularDistance(plan->samples[s].local_rotations[j]) <
              1e-9);
      // Retargeting contract: every joint part's bone rotation is pre * R * post.
      for (size_t p = 0; p < plan->parts.size(); ++p) {
        const PlanPart& part = plan->parts[p];
        if (part.kind != PartKind::kJoint) continue;
        const Eigen::Quaterniond q = part.pre * plan->samples[s].device_rotations[p] * part.post;
        CHECK(q.angularDistance(plan->samples[s].local_rotations[part.joint]) < 1e-9);
      }
    }

    // The independent checker (Python + numpy) recomputes every sample's position error from the file.
    const std::string out = run("/usr/bin/python3 '" + (test::shared_tools_dir() / "plancheck.py").string() +
                                "' '" + path + "' '" + tmp.string() + "' 2>&1");
    INFO(out);
    REQUIRE(out.find("\nOK ratio=") != std::string::npos);
    std::regex line_rx(R"(t=[-0-9.]+ device=([0-9.]+) rigid=([0-9.]+))");
    std::vector<double> device, rigid;
    for (auto it = std::sregex_iterator(out.begin(), out.end(), line_rx); it != std::sregex_iterator();
         ++it) {
      device.push_back(std::stod((*it)[1]));
      rigid.push_back(std::stod((*it)[2]));
    }
    REQUIRE(device.size() == plan->samples.size());
    for (size_t s = 0; s < device.size(); ++s)
      CHECK(device[s] == Approx(plan->samples[s].position_error).margin(1e-5));
    std::smatch m;
    REQUIRE(std::regex_search(out, m, std::regex(R"(OK ratio=([0-9.]+))")));
    const double ours =
        plan->position_error_rigid > 0 ? plan->position_error_total / plan->position_error_rigid : 0.0;
    CHECK(std::stod(m[1]) == Approx(ours).margin(2e-4));
  }
}

TEST_CASE("reduce: on corpus rigs a bigger kit does no worse and spare joints are placed",
          "[reduction][corpus][release]") {
  TANGIBLE_REQUIRE_CORPUS();
  io::ImportOptions io_opts;
  io_opts.load_mesh = true;
  ReductionOptions opts;
  opts.max_samples = 16;
  Result<Kit> paper = io::read_kit((test::source_dir() / "assets/kits/paper-18.json").string());
  REQUIRE(paper);
  {
    // The Horse: the first implementation gave the paper-18 kit a worse device than the default kit
    // (pruned branches closed for good; twist-only splitters at the base-fed hips).
    Result<Rig> rig = io::import_gltf((test::corpus_dir() / "QuaterniusHorse/Horse.glb").string(), io_opts);
    REQUIRE(rig);
    Result<Plan> small = reduce(*rig, default_kit(), opts);
    Result<Plan> big = reduce(*rig, *paper, opts);
    REQUIRE(small);
    REQUIRE(big);
    INFO("default " << small->error_total / small->error_rigid << ", paper-18 "
                    << big->error_total / big->error_rigid);
    CHECK(big->error_total <= small->error_total);
    CHECK(big->joint_part_count() == 18);
    // With both hind legs and the tail on the hip splitter, 8 joints leave well under a tenth.
    CHECK(small->error_total < 0.1 * small->error_rigid);
  }
  {
    // The Snake: a pruned branch used to leave the 8th joint of the default kit unplaced.
    Result<Rig> rig = io::import_gltf((test::corpus_dir() / "QuaterniusSnake/Snake.glb").string(), io_opts);
    REQUIRE(rig);
    Result<Plan> plan = reduce(*rig, default_kit(), opts);
    REQUIRE(plan);
    CHECK(plan->joint_part_count() == 8);
  }
}
