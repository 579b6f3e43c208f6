#include "io/bom_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace tangible::io {
namespace {

Result<BomItems> bom_from_json(const nlohmann::json& j, const std::string& where) {
  auto err = [&](const std::string& field, const std::string& what) {
    return Error{where + ": " + field + ": " + what};
  };
  if (!j.is_object()) return Error{where + ": expected a JSON object"};
  if (!j.contains("format") || j["format"] != "tangible-bom")
    return err("format", "expected \"tangible-bom\"");
  if (!j.contains("version") || !j["version"].is_number_integer())
    return err("version", "expected an integer");
  if (j["version"].get<long long>() > kBomFormatVersion)
    return err("version", "newer than this program reads (" + std::to_string(kBomFormatVersion) + ")");
  if (!j.contains("currency") || !j["currency"].is_string() || j["currency"].get<std::string>().empty())
    return err("currency", "expected a non-empty string");
  if (!j.contains("items") || !j["items"].is_array()) return err("items", "expected an array");
  BomItems out;
  out.currency = j["currency"].get<std::string>();
  for (size_t i = 0; i < j["items"].size(); ++i) {
    const nlohmann::json& e = j["items"][i];
    const std::string f = "items[" + std::to_string(i) + "]";
    if (!e.is_object()) return err(f, "expected an object");
    BomItem it;
    for (const char* key : {"item", "part_number", "group", "unit"}) {
      if (!e.contains(key) || !e[key].is_string() || e[key].get<std::string>().empty())
        return err(f + "." + key, "expected a non-empty string");
    }
    it.item = e["item"].get<std::string>();
    it.part_number = e["part_number"].get<std::string>();
    it.group = e["group"].get<std::string>();
    it.unit = e["unit"].get<std::string>();
    if (it.unit != "pcs" && it.unit != "g" && it.unit != "m")
      return err(f + ".unit", "expected \"pcs\", \"g\" or \"m\"");
    auto number = [&](const char* key, double& v, bool required) -> bool {
      if (!e.contains(key)) return !required;
      if (!e[key].is_number()) return false;
      v = e[key].get<double>();
      return std::isfinite(v) && v >= 0.0 && v <= 1e6;
    };
    if (!number("unit_price", it.unit_price, true))
      return err(f + ".unit_price", "expected a number from 0 to 1e6");
    const std::pair<const char*, double*> counts[] = {{"per_part", &it.per_part},
                                                      {"per_joint", &it.per_joint},
                                                      {"per_splitter", &it.per_splitter},
                                                      {"per_outlet", &it.per_outlet},
                                                      {"per_device", &it.per_device}};
    for (const auto& [key, v] : counts)
      if (!number(key, *v, false)) return err(f + "." + key, "expected a number from 0 to 1e6");
    out.items.push_back(std::move(it));
  }
  return out;
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string csv_number(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace

Result<BomItems> parse_bom_items(const std::string& text, const std::string& where) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    return Error{where + ": not valid JSON (" + std::string(e.what()) + ")"};
  }
  return bom_from_json(j, where);
}

Result<BomItems> read_bom_items(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the bill-of-materials file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_bom_items(ss.str(), path);
}

std::string bom_csv_text(const BillOfMaterials& bom) {
  const std::string cur = bom.currency;
  std::string out =
      "part,part number or search term,group,quantity,unit,unit price (" + cur + "),total (" + cur + ")\n";
  for (const BomLine& l : bom.lines) {
    const bool whole = l.quantity == std::floor(l.quantity);
    out += csv_field(l.item) + "," + csv_field(l.part_number) + "," + csv_field(l.group) + "," +
           csv_number(l.quantity, whole ? 0 : 1) + "," + csv_field(l.unit) + "," +
           csv_number(l.unit_price, 2) + "," + csv_number(l.total, 2) + "\n";
  }
  out += "total,,,,,," + csv_number(bom.total, 2) + "\n";
  return out;
}

Status write_bom_csv(const BillOfMaterials& bom, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) return Error{path + ": cannot create the CSV file"};
  f << bom_csv_text(bom);
  f.close();
  if (!f) return Error{path + ": write failed"};
  return {};
}

}  // namespace tangible::io
