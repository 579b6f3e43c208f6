// `tangible parts --bom`: the command end to end. Invalid uses first (nothing to write, a kit of paper
// parts without item file, a broken item file), then the CSV it writes for the bundled DIY kits must be
// byte for byte the one io::bom_csv_text makes from the kit and assets/bom/diy.json (the text whose totals
// docs/hardware-diy.md quotes, tests/io/bom_json.cpp), and its printed total must be the CSV's.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/bom_json.h"
#include "io/kit_json.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace tangible;

namespace {

std::string parts_bom_exe() { return std::string(TANGIBLE_BINARY_DIR) + "/app/tangible"; }

// Runs `tangible ARGS`, stdout and stderr into `log`; returns the exit status.
int parts_bom_run(const std::string& args, const fs::path& log) {
  const std::string full = parts_bom_exe() + " " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(full.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string parts_bom_slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("parts --bom: invalid uses fail with a message and write nothing", "[parts][bom][app]") {
  const fs::path dir = test::scratch_dir("parts_bom_invalid");
  const fs::path src = test::source_dir();
  const fs::path log = dir / "log.txt";

  CHECK(parts_bom_run("parts --kit '" + (src / "assets/kits/diy.json").string() + "'", log) == 1);
  CHECK(parts_bom_slurp(log).find("nothing to write") != std::string::npos);

  // The paper's kit has no printed parts: the DIY items do not apply unless given.
  CHECK(parts_bom_run("parts --kit '" + (src / "assets/kits/default.json").string() + "' --bom '" +
                          (dir / "paper.csv").string() + "'",
                      log) == 1);
  CHECK(parts_bom_slurp(log).find("not a kit of printed DIY parts: give --bom-items") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "paper.csv"));

  std::ofstream(dir / "broken.json")
      << R"({"format": "tangible-bom", "version": 1, "currency": "EUR", "items": [
    {"item": "a", "part_number": "p", "group": "g", "unit": "pcs", "unit_price": -2}]})";
  CHECK(parts_bom_run("parts --kit '" + (src / "assets/kits/diy.json").string() + "' --bom '" +
                          (dir / "broken.csv").string() + "' --bom-items '" + (dir / "broken.json").string() +
                          "'",
                      log) == 1);
  CHECK(parts_bom_slurp(log).find("broken.json: items[0].unit_price: expected a number from 0 to 1e6") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(dir / "broken.csv"));

  CHECK(parts_bom_run("parts --kit '" + (src / "assets/kits/diy.json").string() + "' --bom '" +
                          (dir / "no" / "such" / "folder" / "x.csv").string() + "'",
                      log) == 1);
  CHECK(parts_bom_slurp(log).find("cannot create the CSV file") != std::string::npos);
}

TEST_CASE("parts --bom: the CSV written for the bundled DIY kits is the bill of materials of the kit",
          "[parts][bom][app]") {
  const fs::path dir = test::scratch_dir("parts_bom");
  const fs::path src = test::source_dir();
  Result<io::BomItems> items = io::read_bom_items((src / "assets/bom/diy.json").string());
  REQUIRE(items);
  for (const char* kit_name : {"diy.json", "diy-start.json"}) {
    INFO("kit " << kit_name);
    const fs::path kit_path = src / "assets/kits" / kit_name;
    Result<Kit> kit = io::read_kit(kit_path.string());
    REQUIRE(kit);
    const fs::path csv = dir / (std::string(kit_name) + ".csv"), log = dir / (std::string(kit_name) + ".log");
    REQUIRE(parts_bom_run("parts --kit '" + kit_path.string() + "' --bom '" + csv.string() + "'", log) == 0);
    const BillOfMaterials bom = bill_of_materials(*kit, items->items, items->currency);
    CHECK(parts_bom_slurp(csv) == io::bom_csv_text(bom));
    char total[64];
    std::snprintf(total, sizeof total, "\n  %-12s %8.2f %s\n", "total", bom.total, bom.currency.c_str());
    CHECK(parts_bom_slurp(log).find(total) != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "joint_cross.stl"));  // no -o: no STL files
  }
}
