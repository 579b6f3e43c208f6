#include "core/device/bill_of_materials.h"

#include <cmath>

namespace tangible {

namespace {
double bom_cents(double v) { return std::round(v * 100.0) / 100.0; }
}  // namespace

double BillOfMaterials::group_total(const std::string& group) const {
  double sum = 0.0;
  for (const BomLine& l : lines)
    if (l.group == group) sum += l.total;
  return bom_cents(sum);
}

BillOfMaterials bill_of_materials(const Kit& kit, const std::vector<BomItem>& items,
                                  const std::string& currency) {
  BillOfMaterials bom;
  bom.kit_name = kit.name;
  bom.currency = currency;
  bom.joints = kit.joints;
  bom.outlets = kit.joints;  // a joint has one outlet
  for (const SplitterType& s : kit.splitters) {
    bom.splitters += s.count;
    bom.outlets += s.count * static_cast<int>(s.outlet_directions.size());
  }
  const int parts = bom.joints + bom.splitters;
  for (const BomItem& it : items) {
    double q = it.per_device + it.per_part * parts + it.per_joint * bom.joints +
               it.per_splitter * bom.splitters + it.per_outlet * bom.outlets;
    if (it.unit == "pcs") q = std::ceil(q - 1e-9);
    if (!(q > 0.0)) continue;
    BomLine l{it.item, it.part_number, it.group, it.unit, q, it.unit_price, bom_cents(q * it.unit_price)};
    bom.total += l.total;
    bom.lines.push_back(l);
  }
  bom.total = bom_cents(bom.total);
  return bom;
}

}  // namespace tangible
