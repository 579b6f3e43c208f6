// Bill of materials: the items file (io/bom_json.h), the multiplication for a kit
// (core/device/bill_of_materials.h), the CSV `tangible parts --bom` writes, and the totals
// docs/hardware-diy.md quotes (blocks between "<!-- bom-totals kit=... items=... -->" and
// "<!-- /bom-totals -->"), which must equal the CSV's.
#include "io/bom_json.h"

#include <catch2/catch.hpp>
#include <fstream>
#include <map>
#include <sstream>

#include "io/kit_json.h"
#include "test_support.h"

namespace tangible {
namespace {

std::string bom_error_of(const std::string& text) {
  Result<io::BomItems> r = io::parse_bom_items(text, "bom.json");
  return r ? std::string("(accepted)") : r.error();
}

// RFC 4180 fields of one CSV line (quoted fields may hold commas and doubled quotes).
std::vector<std::string> bom_csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

std::string bom_two_decimals(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

const char* kBomMinimal = R"({"format": "tangible-bom", "version": 1, "currency": "EUR", "items": [)";

TEST_CASE("bom_json: invalid item files are rejected with the file and the field", "[bom][io]") {
  CHECK(bom_error_of("[1, 2]") == "bom.json: expected a JSON object");
  CHECK(bom_error_of("{").find("bom.json: not valid JSON") == 0);
  CHECK(bom_error_of(R"({"format": "tangible-kit", "version": 1})") ==
        "bom.json: format: expected \"tangible-bom\"");
  CHECK(bom_error_of(R"({"format": "tangible-bom", "version": 2, "currency": "EUR", "items": []})") ==
        "bom.json: version: newer than this program reads (1)");
  CHECK(bom_error_of(R"({"format": "tangible-bom", "version": 1, "items": []})") ==
        "bom.json: currency: expected a non-empty string");
  CHECK(bom_error_of(R"({"format": "tangible-bom", "version": 1, "currency": "EUR"})") ==
        "bom.json: items: expected an array");
  CHECK(bom_error_of(std::string(kBomMinimal) + "3]}") == "bom.json: items[0]: expected an object");
  CHECK(bom_error_of(std::string(kBomMinimal) +
                     R"({"item": "a", "group": "g", "unit": "pcs", "unit_price": 1}]})") ==
        "bom.json: items[0].part_number: expected a non-empty string");
  CHECK(
      bom_error_of(std::string(kBomMinimal) +
                   R"({"item": "a", "part_number": "p", "group": "g", "unit": "box", "unit_price": 1}]})") ==
      "bom.json: items[0].unit: expected \"pcs\", \"g\" or \"m\"");
  CHECK(
      bom_error_of(std::string(kBomMinimal) +
                   R"({"item": "a", "part_number": "p", "group": "g", "unit": "pcs", "unit_price": -1}]})") ==
      "bom.json: items[0].unit_price: expected a number from 0 to 1e6");
  CHECK(bom_error_of(std::string(kBomMinimal) +
                     R"({"item": "a", "part_number": "p", "group": "g", "unit": "pcs"}]})") ==
        "bom.json: items[0].unit_price: expected a number from 0 to 1e6");
  CHECK(bom_error_of(std::string(kBomMinimal) +
                     R"({"item": "a", "part_number": "p", "group": "g", "unit": "pcs",
        "unit_price": 1, "per_outlet": "2"}]})") ==
        "bom.json: items[0].per_outlet: expected a number from 0 to 1e6");
  Result<io::BomItems> missing = io::read_bom_items("/nonexistent/bom.json");
  REQUIRE_FALSE(missing);
  CHECK(missing.error() == "/nonexistent/bom.json: cannot open the bill-of-materials file");
}

TEST_CASE("bom: quantities per part, joint, splitter, outlet and device, pieces rounded up", "[bom][io]") {
  Result<io::BomItems> items = io::parse_bom_items(std::string(kBomMinimal) + R"(
    {"item": "board", "part_number": "B1", "group": "boards", "unit": "pcs", "unit_price": 9, "per_part": 1},
    {"item": "diode", "part_number": "BAT43", "group": "link", "unit": "pcs", "unit_price": 0.06,
     "per_part": 1, "per_outlet": 1},
    {"item": "half", "part_number": "H, \"half\"", "group": "link", "unit": "pcs", "unit_price": 1,
     "per_joint": 0.5},
    {"item": "wire", "part_number": "W", "group": "wire", "unit": "m", "unit_price": 0.5, "per_splitter": 0.3},
    {"item": "psu", "part_number": "P", "group": "power", "unit": "pcs", "unit_price": 13, "per_device": 1},
    {"item": "unused", "part_number": "U", "group": "x", "unit": "pcs", "unit_price": 1}]})",
                                                   "bom.json");
  REQUIRE(items);
  Kit kit;
  kit.name = "k";
  kit.joints = 3;
  SplitterType y{"Y", 2, {{0.5, 0.866, 0}, {0.5, -0.866, 0}}, {0, 0}};
  SplitterType t{"T", 1, {{1, 0, 0}, {0, 1, 0}, {0, -1, 0}}, {0, 0, 0}};
  kit.splitters = {y, t};
  const BillOfMaterials bom = bill_of_materials(kit, items->items, items->currency);
  CHECK(bom.joints == 3);
  CHECK(bom.splitters == 3);
  CHECK(bom.outlets == 3 + 2 * 2 + 3);
  REQUIRE(bom.lines.size() == 5);  // "unused" has no quantity
  CHECK(bom.lines[0].quantity == 6);
  CHECK(bom.lines[0].total == 54.0);
  CHECK(bom.lines[1].quantity == 6 + 10);
  CHECK(bom.lines[1].total == Approx(0.96));
  CHECK(bom.lines[2].quantity == 2);  // 1.5 pieces: 2
  CHECK(bom.lines[3].quantity == Approx(0.9));
  CHECK(bom.lines[3].total == Approx(0.45));
  CHECK(bom.lines[4].quantity == 1);
  CHECK(bom.total == Approx(54 + 0.96 + 2 + 0.45 + 13));
  CHECK(bom.group_total("link") == Approx(2.96));
  CHECK(bom.group_total("nothing") == 0.0);
  const std::string csv = io::bom_csv_text(bom);
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  CHECK(line == "part,part number or search term,group,quantity,unit,unit price (EUR),total (EUR)");
  std::getline(in, line);
  CHECK(line == "board,B1,boards,6,pcs,9.00,54.00");
  std::getline(in, line);
  std::getline(in, line);
  CHECK(line == "half,\"H, \"\"half\"\"\",link,2,pcs,1.00,2.00");
  CHECK(bom_csv_fields(line) ==
        std::vector<std::string>{"half", "H, \"half\"", "link", "2", "pcs", "1.00", "2.00"});
  std::getline(in, line);
  CHECK(line == "wire,W,wire,0.9,m,0.50,0.45");
  std::getline(in, line);
  std::getline(in, line);
  CHECK(line == "total,,,,,,70.41");
}

TEST_CASE("bom: the totals docs/hardware-diy.md quotes are those of the CSV `tangible parts --bom` writes",
          "[bom][io][docs]") {
  const auto root = test::source_dir();
  std::ifstream doc_in(root / "docs" / "hardware-diy.md");
  REQUIRE(doc_in);
  std::stringstream ss;
  ss << doc_in.rdbuf();
  const std::string doc = ss.str();
  int blocks = 0;
  for (size_t at = doc.find("<!-- bom-totals "); at != std::string::npos;
       at = doc.find("<!-- bom-totals ", at + 1)) {
    ++blocks;
    const size_t head_end = doc.find("-->", at);
    const size_t end = doc.find("<!-- /bom-totals -->", at);
    REQUIRE(head_end != std::string::npos);
    REQUIRE(end != std::string::npos);
    const std::string head = doc.substr(at, head_end - at);
    auto attr = [&](const std::string& key) {
      const size_t k = head.find(key + "=\"");
      REQUIRE(k != std::string::npos);
      const size_t v = k + key.size() + 2;
      return head.substr(v, head.find('"', v) - v);
    };
    const std::string kit_path = attr("kit"), items_path = attr("items");
    INFO("docs/hardware-diy.md block for " << kit_path);
    Result<Kit> kit = io::read_kit((root / kit_path).string());
    REQUIRE(kit);
    Result<io::BomItems> items = io::read_bom_items((root / items_path).string());
    REQUIRE(items);
    // The CSV the command writes, read back: group sums and the total line.
    const std::string csv = io::bom_csv_text(bill_of_materials(*kit, items->items, items->currency));
    std::map<std::string, double> csv_groups;
    std::string csv_total;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      const std::vector<std::string> f = bom_csv_fields(line);
      REQUIRE(f.size() == 7);
      if (f[0] == "total")
        csv_total = f[6];
      else
        csv_groups[f[2]] += std::stod(f[6]);
    }
    // The doc's table rows: "| group | 123.45 | 50.1 % |" and "| **total** | **246.03** | |".
    std::map<std::string, std::pair<std::string, std::string>> doc_groups;
    std::string doc_total;
    std::istringstream rows(doc.substr(head_end + 3, end - head_end - 3));
    while (std::getline(rows, line)) {
      if (line.rfind("| ", 0) != 0) continue;
      std::vector<std::string> cells;
      std::stringstream cs(line.substr(1));
      std::string cell;
      while (std::getline(cs, cell, '|')) {
        const size_t b = cell.find_first_not_of(" *"), e = cell.find_last_not_of(" *");
        cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      }
      if (cells.size() < 3 || cells[1].empty() || !std::isdigit(static_cast<unsigned char>(cells[1][0])))
        continue;
      if (cells[0] == "total")
        doc_total = cells[1];
      else
        doc_groups[cells[0]] = {cells[1], cells[2]};
    }
    CHECK(doc_total == csv_total);
    CHECK(doc_groups.size() == csv_groups.size());
    for (const auto& [group, sum] : csv_groups) {
      INFO("group " << group);
      REQUIRE(doc_groups.count(group) == 1);
      CHECK(doc_groups[group].first == bom_two_decimals(sum));
      char share[32];
      std::snprintf(share, sizeof share, "%.1f %%", 100.0 * sum / std::stod(csv_total));
      CHECK(doc_groups[group].second == share);
    }
  }
  CHECK(blocks >= 2);  // the DIY kit and the smaller start
}

}  // namespace
}  // namespace tangible
