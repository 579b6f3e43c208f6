// The project file (io/project_json.h): invalid inputs first, then a round trip.
#include "io/project_json.h"

#include "io/calibration_json.h"

#include "test_support.h"

using namespace tangible;

TEST_CASE("project JSON rejects invalid files with messages naming the field", "[io][project]") {
  CHECK_FALSE(io::parse_project("{", "p.json").ok());
  CHECK_FALSE(io::parse_project("[]", "p.json").ok());
  CHECK_THAT(io::parse_project(R"({"format":"x","version":1,"character":"a.glb"})", "p.json").error(),
             Catch::Contains("format"));
  CHECK_THAT(io::parse_project(R"({"format":"tangible-project","version":99,"character":"a.glb"})", "p.json").error(),
             Catch::Contains("newer"));
  CHECK_THAT(io::parse_project(R"({"format":"tangible-project","version":1})", "p.json").error(),
             Catch::Contains("character"));
  CHECK_THAT(io::parse_project(R"({"format":"tangible-project","version":1,"character":"a.glb","sample_clips":[1]})",
                               "p.json")
                 .error(),
             Catch::Contains("sample_clips[0]"));
  CHECK_FALSE(io::read_project("/nonexistent/p.tangible.json").ok());
}

TEST_CASE("project JSON round trip and paths next to the character", "[io][project]") {
  CHECK(io::project_path_for("/a/b/Dragon.glb") == "/a/b/Dragon.tangible.json");
  CHECK(io::resolve_project_path("/a/b/Dragon.tangible.json", "Dragon.glb") == "/a/b/Dragon.glb");
  CHECK(io::resolve_project_path("/a/b/Dragon.tangible.json", "/c/X.glb") == "/c/X.glb");
  io::Project p;
  p.character = "Dragon.glb";
  Kit kit;
  kit.name = "mine";
  kit.joints = 7;
  p.kit = kit;
  p.kit_source = "";
  p.plan = "Dragon.plan.json";
  p.sample_clips = {"fly", "walk"};
  p.takes_json = R"([{"name":"take1"}])";
  const auto dir = test::scratch_dir("project_json");
  const std::string path = (dir / "Dragon.tangible.json").string();
  REQUIRE(io::write_project(p, path).ok());
  auto back = io::read_project(path);
  INFO(back.error());
  REQUIRE(back.ok());
  CHECK(back->character == "Dragon.glb");
  REQUIRE(back->kit.has_value());
  CHECK(back->kit->joints == 7);
  CHECK(back->kit->name == "mine");
  CHECK(back->plan == "Dragon.plan.json");
  CHECK(back->sample_clips == std::vector<std::string>{"fly", "walk"});
  CHECK(back->takes_json == R"([{"name":"take1"}])");
  CHECK(back->calibration_json == "null");
}

TEST_CASE("a device calibration survives the project file (the window's save and open)", "[io][project]") {
  DeviceCalibration cal;
  cal.parts[0x1a2b3c4d].zero = {0.25, -0.5, 1.0, -3.0};
  cal.parts[0x1a2b3c4d].polarity = {1, -1, 1, -1};
  cal.parts[7].zero = {0, 0.125, 0, 0};
  io::Project p;
  p.character = "Dragon.glb";
  p.calibration_json = io::calibration_to_json_text(cal);
  const auto dir = test::scratch_dir("project_calibration");
  const std::string path = (dir / "Dragon.tangible.json").string();
  REQUIRE(io::write_project(p, path).ok());
  auto back = io::read_project(path);
  REQUIRE(back.ok());
  auto c = io::parse_calibration(back->calibration_json, path + ": calibration");
  INFO(c.error());
  REQUIRE(c.ok());
  REQUIRE(c->parts.size() == 2);
  for (const auto& [id, want] : cal.parts) {
    REQUIRE(c->parts.count(id) == 1);
    for (int k = 0; k < 4; ++k) {
      CHECK(c->parts.at(id).zero[k] == Approx(want.zero[k]).margin(1e-12));
      CHECK(c->parts.at(id).polarity[k] == want.polarity[k]);
    }
  }
  // A damaged calibration is reported with the project file's name.
  auto bad = io::parse_calibration(R"({"format":"tangible-calibration","version":1,"parts":[{"id":5}]})",
                                   path + ": calibration");
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.error(), Catch::Contains("Dragon.tangible.json: calibration"));
}

TEST_CASE("a project keeps the reduction time and the error curve (a reopened project shows them)",
          "[io][project]") {
  const std::string head = R"({"format":"tangible-project","version":1,"character":"a.glb",)";
  CHECK_THAT(io::parse_project(head + R"("reduction_seconds":-1})", "p.json").error(),
             Catch::Contains("reduction_seconds"));
  CHECK_THAT(io::parse_project(head + R"("curve":{}})", "p.json").error(), Catch::Contains("curve"));
  CHECK_THAT(io::parse_project(head + R"("curve":[{"error":1}]})", "p.json").error(),
             Catch::Contains("curve[0]"));
  CHECK_THAT(io::parse_project(head + R"("curve":[{"joints":1,"ratio":"x"}]})", "p.json").error(),
             Catch::Contains("curve[0]: ratio"));
  // Older projects have neither field.
  auto old = io::parse_project(head + R"("plan":"a.plan.json"})", "p.json");
  REQUIRE(old.ok());
  CHECK(old->reduction_seconds == 0.0);
  CHECK(old->curve.empty());

  io::Project p;
  p.character = "a.glb";
  p.reduction_seconds = 12.25;
  p.curve = {{0, 3.5, 1.0, 1.0, 1.0}, {1, 1.75, 0.5, 0.625, 0.5}};
  auto back = io::parse_project(io::project_to_json_text(p), "p.json");
  INFO(back.error());
  REQUIRE(back.ok());
  CHECK(back->reduction_seconds == 12.25);
  REQUIRE(back->curve.size() == 2);
  CHECK(back->curve[1].joints == 1);
  CHECK(back->curve[1].error == 1.75);
  CHECK(back->curve[1].ratio == 0.5);
  CHECK(back->curve[1].position_ratio == 0.625);
  CHECK(back->curve[1].greedy_ratio == 0.5);
}

TEST_CASE("a project keeps the blend-shape mapping (the window's Blend shapes table)", "[io][project][morph]") {
  const std::string head = R"({"format":"tangible-project","version":1,"character":"a.glb","morph_mapping":)";
  const auto error_of = [&](const std::string& mapping) {
    auto r = io::parse_project(head + mapping + "}", "p.json");
    return r.ok() ? std::string("(accepted)") : r.error();
  };
  const std::string source = R"({"sources":[{"kind":"slider","index":0}],"rows":[)";
  CHECK_THAT(error_of("[]"), Catch::Contains("p.json: morph_mapping: expected"));
  CHECK_THAT(error_of(R"({"sources":{}})"), Catch::Contains("morph_mapping.sources: expected an array"));
  CHECK_THAT(error_of(R"({"sources":[{"kind":"elbow","index":0}]})"),
             Catch::Contains("morph_mapping.sources[0].kind: unknown kind \"elbow\""));
  CHECK_THAT(error_of(R"({"sources":[{"kind":"slider","index":-1}]})"),
             Catch::Contains("morph_mapping.sources[0].index"));
  CHECK_THAT(error_of(R"({"sources":[{"kind":"slider"}]})"), Catch::Contains("morph_mapping.sources[0].index"));
  CHECK_THAT(error_of(R"({"sources":[],"rows":[{"source":0,"angle":"bend a","channel":0,"angle_zero":0,"angle_one":1}]})"),
             Catch::Contains("morph_mapping.rows[0].source"));
  CHECK_THAT(error_of(source + R"({"source":0,"angle":"bend c","channel":0,"angle_zero":0,"angle_one":1}]})"),
             Catch::Contains("morph_mapping.rows[0].angle"));
  CHECK_THAT(error_of(source + R"({"source":0,"angle":"bend a","channel":-2,"angle_zero":0,"angle_one":1}]})"),
             Catch::Contains("morph_mapping.rows[0].channel"));
  CHECK_THAT(error_of(source + R"({"source":0,"angle":"bend a","channel":0,"angle_one":1}]})"),
             Catch::Contains("morph_mapping.rows[0].angle_zero"));
  CHECK_THAT(error_of(source + R"({"source":0,"angle":"bend a","channel":0,"angle_zero":0,"angle_one":"x"}]})"),
             Catch::Contains("morph_mapping.rows[0].angle_one"));
  CHECK_THAT(error_of(source + R"({"source":0,"angle":"bend a","channel":0,"angle_zero":0.5,"angle_one":0.5}]})"),
             Catch::Contains("morph_mapping.rows[0]: angle_one must differ"));
  // Older projects have no mapping; a null one is none.
  auto old = io::parse_project(R"({"format":"tangible-project","version":1,"character":"a.glb"})", "p.json");
  REQUIRE(old.ok());
  CHECK(old->morph_mapping.sources.empty());
  CHECK(old->morph_mapping.rows.empty());
  CHECK(io::parse_project(head + "null}", "p.json").ok());
  // Nothing to map: no key written.
  CHECK(io::project_to_json_text(*old).find("morph_mapping") == std::string::npos);

  io::Project p;
  p.character = "face.glb";
  p.morph_mapping.sources = {{MorphSourceKind::kSlider, 0}, {MorphSourceKind::kPoseJoint, 7},
                             {MorphSourceKind::kPlanJoint, 2}, {MorphSourceKind::kFreeJoint, 1}};
  p.morph_mapping.rows = {{0, MorphAngle::kBendA, 0, 0.0, 0.7853981633974483},
                          {0, MorphAngle::kBendA, 1, 0.0, -0.7853981633974483},
                          {1, MorphAngle::kTwist, 2, 0.1, 1.1},
                          {2, MorphAngle::kTwist1, 3, -0.3, 0.123456789012345},
                          {3, MorphAngle::kTwist2, 3, 1e-3, -2.5},
                          {3, MorphAngle::kBendB, 1, 0.0, 1.0}};
  p.morph_channel_names = {"smile", "frown", "mouth open", "blink"};
  const auto dir = test::scratch_dir("project_morph_mapping");
  const std::string path = (dir / "face.tangible.json").string();
  REQUIRE(io::write_project(p, path).ok());
  auto back = io::read_project(path);
  INFO(back.error());
  REQUIRE(back.ok());
  CHECK(back->morph_mapping == p.morph_mapping);  // radians written in full, read back bit for bit
  // The targets' names are written beside the channels for whoever reads the file.
  CHECK(io::project_to_json_text(p).find("\"target\": \"mouth open\"") != std::string::npos);
}

TEST_CASE("a project keeps where the sample poses come from (Inspect's choice), and old projects open without it",
          "[io][project][humanoid]") {
  const std::string head =
      R"({"format":"tangible-project","version":1,"character":"a.glb","sample_pose_source":)";
  CHECK_THAT(io::parse_project(head + "3}", "p.json").error(), Catch::Contains("p.json: sample_pose_source"));
  CHECK_THAT(io::parse_project(head + R"({"kind":"dance"}})", "p.json").error(),
             Catch::Contains("kind") && Catch::Contains("dance"));
  CHECK_THAT(io::parse_project(head + R"({"kind":"file"}})", "p.json").error(),
             Catch::Contains("sample_pose_source: path"));
  // A project written before the key: the default (nothing stored).
  auto old = io::parse_project(R"({"format":"tangible-project","version":1,"character":"a.glb"})", "p.json");
  REQUIRE(old.ok());
  CHECK(old->sample_pose_kind.empty());
  CHECK(io::project_to_json_text(*old).find("sample_pose_source") == std::string::npos);
  for (const auto& [kind, path] :
       {std::pair<std::string, std::string>{"clips", ""}, {"library", ""}, {"file", "dancer.glb"}}) {
    io::Project p;
    p.character = "a.glb";
    p.sample_pose_kind = kind;
    p.sample_pose_path = path;
    auto back = io::parse_project(io::project_to_json_text(p), "p.json");
    INFO(kind << ": " << back.error());
    REQUIRE(back.ok());
    CHECK(back->sample_pose_kind == kind);
    CHECK(back->sample_pose_path == path);
  }
}
