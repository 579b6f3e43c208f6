#include "app/model/take_journal_recovery.h"

#include <filesystem>
#include <system_error>
#include <vector>

namespace tangible::app {

Result<int> recover_journal_takes(Recorder& recorder, const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return 0;
  auto j = io::read_take_journal(path);
  if (!j.ok()) return Error{j.error()};
  if (j->joint_count != recorder.joint_count() || j->root_count != recorder.root_count()) return 0;
  recorder.replay(j->events);
  recorder.drain_events();  // already in the journal
  return static_cast<int>(recorder.takes().size());
}

Status discard_journal_takes(Recorder& recorder, std::unique_ptr<io::TakeJournalWriter>& journal,
                             const std::string& path) {
  recorder.end_take();
  std::vector<int> ids;
  for (const Take& t : recorder.takes()) ids.push_back(t.id);
  for (int id : ids)
    if (Status s = recorder.delete_take(id); !s) return s;
  recorder.drain_events();  // the deletions: the journal they would go to is removed below
  journal.reset();          // closes the file before it is removed
  if (path.empty()) return {};
  for (const std::string& p : {path, path + ".tmp"}) {
    std::error_code ec;
    std::filesystem::remove(p, ec);
    if (ec) return Error{p + ": the discarded takes' journal cannot be removed: " + ec.message()};
  }
  return {};
}

}  // namespace tangible::app
