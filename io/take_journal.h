// take_journal: the recorder's crash journal. An append-only binary file of RecorderEvents (core/live/recorder.h),
// so that takes survive a crash: the app appends the drained events at least once per second, and on restart
// reads the journal back and replays it.
//
// Format (little-endian; docs in this header only):
//   header  "TGJ1" u32 version(=4; 1 to 3 are read too) u32 joint_count u32 root_count
//   record  u32 payload_bytes  u32 crc32(payload)  payload
//   payload u8 kind  i32 take  u8 mode  i32 key  u32 name_bytes name  u32 key_count  key_count x key
//           gap records (kind 7, key_count 0) then: f64 start  f64 end  u32 parts  parts x (u32 bytes, label)
//   key     versions 3, 4: f64 time  u8 flags (bit 0: a channel key, bit 1: it holds the roots' translations,
//                      bit 2 (version 4): it holds the morph weights)
//                      a channel key: u32 n  n x u32 joint (increasing); a full key: n = #J, joints 0..#J-1
//                      n x f32[4] quaternion xyzw  (full key or bit 1) #roots x f32[3] translation
//                      (bit 2) u32 m > 0  m x f32 weight
//           versions 1, 2: f64 time  #J x f32[4] quaternion xyzw  #roots x f32[3] translation (full keys)
// Every append is written with one write() and fsync()ed, so a crash leaves whole records plus at most one
// partial record at the tail; the reader stops at the first record that is truncated or fails its CRC and
// reports how many tail bytes it dropped.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/live/recorder.h"
#include "core/common/result.h"

namespace tangible::io {

struct TakeJournalContents {
  int joint_count = 0;
  int root_count = 0;
  std::vector<RecorderEvent> events;  // in file order
  size_t valid_bytes = 0;             // header + whole records
  size_t dropped_tail_bytes = 0;      // bytes after the last whole record (a crash mid-write)
};

// Parses journal bytes (`name` is used in messages). Fails only when the header is missing or wrong; a
// damaged tail is dropped and counted. Safe on any input (fuzzed).
Result<TakeJournalContents> parse_take_journal(const uint8_t* data, size_t size, const std::string& name);
Result<TakeJournalContents> read_take_journal(const std::string& path);

// Serialises events as journal records (no header), for tests and the writer.
std::vector<uint8_t> encode_journal_records(const std::vector<RecorderEvent>& events);

class TakeJournalWriter {
 public:
  // Starts a fresh journal at `path` holding `initial` events (e.g. Recorder::snapshot() after a recovery):
  // written to path + ".tmp", fsynced and renamed over `path`, so the old journal is replaced atomically.
  static Result<TakeJournalWriter> create(const std::string& path, int joint_count, int root_count,
                                          const std::vector<RecorderEvent>& initial = {});
  TakeJournalWriter(TakeJournalWriter&& other) noexcept;
  TakeJournalWriter& operator=(TakeJournalWriter&& other) noexcept;
  TakeJournalWriter(const TakeJournalWriter&) = delete;
  TakeJournalWriter& operator=(const TakeJournalWriter&) = delete;
  ~TakeJournalWriter();

  // Appends the events as one write and fsyncs. No-op for an empty list.
  Status append(const std::vector<RecorderEvent>& events);
  const std::string& path() const { return path_; }

 private:
  TakeJournalWriter(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
};

}  // namespace tangible::io
