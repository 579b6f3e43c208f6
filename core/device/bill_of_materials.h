// Bill of materials of a kit: what to buy to build its parts (docs/hardware-diy.md, "Bill of materials").
// The items (assets/bom/diy.json, read by io/bom_json.h) say how many of each go into every part,
// every joint, every splitter, every outlet and every device; bill_of_materials() multiplies them out for
// one kit. Pure data and arithmetic: no files, no text formats.
#pragma once

#include <string>
#include <vector>

#include "core/device/kit.h"

namespace tangible {

struct BomItem {
  std::string item;         // what it is, e.g. "AS5600 magnetic encoder module with magnet"
  std::string part_number;  // manufacturer part number, or the exact search term where there is none
  std::string group;        // cost group the documentation sums: "boards", "sensors", "link", ...
  std::string unit;         // "pcs" (quantities rounded up to whole pieces), "g", "m"
  double unit_price = 0.0;  // currency units per unit (>= 0)
  // Quantity in `unit`: per part (every joint and splitter), per joint, per splitter, per outlet (every
  // outlet of every part: a joint has one, a splitter one per outlet of its type), per device (once).
  double per_part = 0.0, per_joint = 0.0, per_splitter = 0.0, per_outlet = 0.0, per_device = 0.0;
};

struct BomLine {
  std::string item, part_number, group, unit;
  double quantity = 0.0;    // in `unit`
  double unit_price = 0.0;  // currency units
  double total = 0.0;       // quantity x unit price, rounded to cents
};

struct BillOfMaterials {
  std::string kit_name, currency;
  int joints = 0, splitters = 0, outlets = 0;  // counted from the kit
  std::vector<BomLine> lines;                  // items with a quantity > 0, in the items' order
  double total = 0.0;                          // sum of the lines' totals
  // Sum of the lines of one group (0 if none).
  double group_total(const std::string& group) const;
};

// Multiplies the items out for `kit` (joints, splitters by count, their outlets). Items whose quantity
// is 0 for this kit are left out.
BillOfMaterials bill_of_materials(const Kit& kit, const std::vector<BomItem>& items,
                                  const std::string& currency);

}  // namespace tangible
