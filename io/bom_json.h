// bom_json: reads the bill-of-materials items of a kit (assets/bom/diy.json; format below) and writes
// a priced bill of materials as CSV. Errors name the file and the field, e.g.
// "diy.json: items[3].unit_price: expected a number from 0 to 1e6".
//
// Format: {"format": "tangible-bom", "version": 1, "currency": "EUR", "items": [{"item": TEXT,
// "part_number": TEXT, "group": TEXT, "unit": "pcs"|"g"|"m", "unit_price": NUMBER >= 0, and any of
// "per_part", "per_joint", "per_splitter", "per_outlet", "per_device": NUMBER >= 0 (default 0)}, ...]}
// (core/device/bill_of_materials.h says what each quantity counts). "note" fields are ignored.
#pragma once

#include <string>
#include <vector>

#include "core/common/result.h"
#include "core/device/bill_of_materials.h"

namespace tangible::io {

inline constexpr int kBomFormatVersion = 1;

struct BomItems {
  std::string currency;  // e.g. "EUR"
  std::vector<BomItem> items;
};

Result<BomItems> read_bom_items(const std::string& path);
// Parses the JSON text; `where` names the source in messages.
Result<BomItems> parse_bom_items(const std::string& text, const std::string& where);

// CSV (RFC 4180, comma separated, "\n" line ends): a header line
// "part,part number or search term,group,quantity,unit,unit price (CUR),total (CUR)", one line per BOM line,
// then a "total" line. Prices with two decimals; fields with commas or quotes are quoted.
std::string bom_csv_text(const BillOfMaterials& bom);
Status write_bom_csv(const BillOfMaterials& bom, const std::string& path);

}  // namespace tangible::io
