#include "app/model/take_ledger.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "app/model/take_journal_recovery.h"

namespace fs = std::filesystem;

namespace tangible::app {

namespace {

constexpr const char* kMarksHeader = "tangible-exported-takes 1";

void fnv_bytes(uint64_t& h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
}

void fnv_double(uint64_t& h, double v) { fnv_bytes(h, &v, sizeof v); }
// Rotations and translations as the journal (io/take_journal.h) and the glTF export keep them: 32-bit
// floats, so that a take replayed from the journal has the fingerprint it was exported with.
void fnv_float(uint64_t& h, double v) {
  const float f = static_cast<float>(v);
  fnv_bytes(h, &f, sizeof f);
}

}  // namespace

uint64_t take_fingerprint(const Take& take) {
  uint64_t h = 14695981039346656037ull;
  fnv_bytes(h, take.name.data(), take.name.size());
  for (const TakeKey& k : take.keys) {
    fnv_double(h, k.time);
    for (const Eigen::Quaterniond& q : k.rotations)
      for (double c : {q.w(), q.x(), q.y(), q.z()}) fnv_float(h, c);
    for (const Eigen::Vector3d& t : k.root_translations)
      for (int c = 0; c < 3; ++c) fnv_float(h, t[c]);
    for (float w : k.weights) fnv_bytes(h, &w, sizeof w);
    for (int j : k.joints) fnv_bytes(h, &j, sizeof j);
    const unsigned char partial = k.partial ? 1 : 0;
    fnv_bytes(h, &partial, 1);
  }
  return h;
}

std::string export_marks_path(const std::string& journal_path) { return journal_path + ".exported"; }

Result<std::map<int, uint64_t>> read_export_marks(const std::string& path) {
  std::map<int, uint64_t> marks;
  if (path.empty() || !fs::exists(path)) return marks;
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot be read"};
  std::string line;
  if (!std::getline(in, line) || line != kMarksHeader)
    return Error{path + ": line 1: expected '" + std::string(kMarksHeader) + "'"};
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::istringstream fields(line);
    int id = -1;
    uint64_t fingerprint = 0;
    std::string rest;
    if (!(fields >> id >> fingerprint) || (fields >> rest) || id < 0)
      return Error{path + ": line " + std::to_string(n) + ": expected 'take-id fingerprint', got '" + line +
                   "'"};
    marks[id] = fingerprint;
  }
  return marks;
}

Status write_export_marks(const std::string& path, const std::map<int, uint64_t>& marks) {
  std::error_code ec;
  fs::create_directories(fs::path(path).parent_path(), ec);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return Error{tmp + ": cannot be written"};
    out << kMarksHeader << "\n";
    for (const auto& [id, fingerprint] : marks) out << id << " " << fingerprint << "\n";
    if (!out) return Error{tmp + ": write failed"};
  }
  fs::rename(tmp, path, ec);
  if (ec) return Error{path + ": cannot replace it: " + ec.message()};
  return {};
}

TakeLedger::TakeLedger(Recorder recorder, std::string journal_path)
    : recorder_(std::move(recorder)), journal_path_(std::move(journal_path)) {}

Status TakeLedger::ensure_journal() {
  if (journal_ || journal_path_.empty()) return {};
  std::error_code ec;
  fs::create_directories(fs::path(journal_path_).parent_path(), ec);
  auto w = io::TakeJournalWriter::create(journal_path_, recorder_.joint_count(), recorder_.root_count(),
                                         recorder_.snapshot());
  if (!w.ok()) return Error{w.error()};
  journal_ = std::make_unique<io::TakeJournalWriter>(std::move(w.value()));
  recorder_.drain_events();  // the snapshot holds them
  return {};
}

Status TakeLedger::append(const std::vector<RecorderEvent>& events) {
  if (Status s = ensure_journal(); !s) return s;
  return journal_ ? journal_->append(events) : Status{};
}

Status TakeLedger::flush() {
  if (!recorder_.has_pending_events()) return {};
  if (Status s = ensure_journal(); !s) return s;
  if (!journal_) {
    recorder_.drain_events();  // no journal kept
    return {};
  }
  return journal_->append(recorder_.drain_events());
}

ActionResult TakeLedger::recover() {
  Report report;
  if (recovered_) return report;
  recovered_ = true;
  auto n = recover_journal_takes(recorder_, journal_path_);
  if (!n.ok()) return Error{n.error()};
  if (*n == 0) return report;
  auto marks = read_export_marks(export_marks_path(journal_path_));
  if (!marks.ok())
    report.warnings.push_back(marks.error());
  else
    exported_ = std::move(marks.value());
  const int unsaved = unexported_count();
  report.message = "recovered " + std::to_string(*n) + " take(s) from " + journal_path_ +
                   (unsaved == 0    ? " (all exported before)"
                    : unsaved == *n ? std::string()
                                    : " (" + std::to_string(unsaved) + " not exported)");
  return report;
}

Status TakeLedger::discard() {
  if (Status s = discard_journal_takes(recorder_, journal_, journal_path_); !s) return s;
  exported_.clear();
  if (journal_path_.empty()) return {};
  std::error_code ec;
  fs::remove(export_marks_path(journal_path_), ec);
  if (ec) return Error{export_marks_path(journal_path_) + ": cannot be removed: " + ec.message()};
  return {};
}

bool TakeLedger::exported(const Take& take) const {
  const auto it = exported_.find(take.id);
  return it != exported_.end() && it->second == take_fingerprint(take);
}

int TakeLedger::unexported_count() const {
  int n = 0;
  for (const Take& t : recorder_.takes()) n += !exported(t);
  return n;
}

Status TakeLedger::mark_exported(const std::vector<Take>& takes) {
  for (const Take& t : takes) exported_[t.id] = take_fingerprint(t);
  // Marks of takes deleted since are dropped (an id is never reused within a recorder).
  for (auto it = exported_.begin(); it != exported_.end();)
    it = recorder_.find_take(it->first) ? std::next(it) : exported_.erase(it);
  if (journal_path_.empty()) return {};
  // The journal holds the exported takes before their marks do (a crash between the two leaves them
  // unexported, never the other way round).
  if (Status s = flush(); !s) return s;
  return write_export_marks(export_marks_path(journal_path_), exported_);
}

}  // namespace tangible::app
