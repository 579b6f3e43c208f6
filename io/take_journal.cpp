#include "io/take_journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

namespace tangible::io {

namespace {

constexpr char kMagic[4] = {'T', 'G', 'J', '1'};
constexpr uint32_t kVersion = 4;  // 2: gap records (kind 7); 3: channel keys; 4: morph weights; 1-3 still read
constexpr size_t kHeaderBytes = 16;
constexpr uint32_t kMaxPayload = 256u << 20;  // 256 MB: anything larger is garbage
constexpr int kMaxJoints = 65536;

uint32_t crc32(const uint8_t* data, size_t n) {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

struct Out {
  std::vector<uint8_t> b;
  template <class T>
  void put(T v) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));  // the host is little-endian (x86-64, arm64)
    b.insert(b.end(), raw, raw + sizeof(T));
  }
};

struct In {
  const uint8_t* p;
  size_t n;
  size_t at = 0;
  template <class T>
  bool get(T& v) {
    if (n - at < sizeof(T)) return false;
    std::memcpy(&v, p + at, sizeof(T));
    at += sizeof(T);
    return true;
  }
};

std::vector<uint8_t> encode_payload(const RecorderEvent& e) {
  Out o;
  o.put<uint8_t>(static_cast<uint8_t>(e.kind));
  o.put<int32_t>(e.take);
  o.put<uint8_t>(static_cast<uint8_t>(e.mode));
  o.put<int32_t>(e.key);
  o.put<uint32_t>(static_cast<uint32_t>(e.name.size()));
  o.b.insert(o.b.end(), e.name.begin(), e.name.end());
  o.put<uint32_t>(static_cast<uint32_t>(e.keys.size()));
  for (const TakeKey& k : e.keys) {
    o.put<double>(k.time);
    o.put<uint8_t>(static_cast<uint8_t>((k.partial ? 1 : 0) | (k.partial && !k.root_translations.empty() ? 2 : 0) |
                                        (k.has_weights() ? 4 : 0)));
    if (k.partial) {
      o.put<uint32_t>(static_cast<uint32_t>(k.joints.size()));
      for (int j : k.joints) o.put<uint32_t>(static_cast<uint32_t>(j));
    }
    for (const Eigen::Quaterniond& q : k.rotations) {
      o.put<float>(static_cast<float>(q.x()));
      o.put<float>(static_cast<float>(q.y()));
      o.put<float>(static_cast<float>(q.z()));
      o.put<float>(static_cast<float>(q.w()));
    }
    for (const Eigen::Vector3d& t : k.root_translations)
      for (int i = 0; i < 3; ++i) o.put<float>(static_cast<float>(t[i]));
    if (k.has_weights()) {
      o.put<uint32_t>(static_cast<uint32_t>(k.weights.size()));
      for (float w : k.weights) o.put<float>(w);
    }
  }
  if (e.kind == RecorderEvent::Kind::kGap) {
    o.put<double>(e.gap.start);
    o.put<double>(e.gap.end);
    o.put<uint32_t>(static_cast<uint32_t>(e.gap.parts.size()));
    for (const std::string& part : e.gap.parts) {
      o.put<uint32_t>(static_cast<uint32_t>(part.size()));
      o.b.insert(o.b.end(), part.begin(), part.end());
    }
  }
  return std::move(o.b);
}

// The tail of a gap record: f64 start  f64 end  u32 part_count  part_count x (u32 bytes, label).
bool decode_gap(In& in, TakeGap& gap) {
  uint32_t parts = 0;
  if (!in.get(gap.start) || !in.get(gap.end) || !in.get(parts)) return false;
  if (parts > (in.n - in.at) / 4) return false;
  gap.parts.resize(parts);
  for (std::string& label : gap.parts) {
    uint32_t bytes = 0;
    if (!in.get(bytes) || bytes > in.n - in.at) return false;
    label.assign(reinterpret_cast<const char*>(in.p + in.at), bytes);
    in.at += bytes;
  }
  return in.at == in.n;
}

bool decode_rotation(In& in, Eigen::Quaterniond& q) {
  float c[4] = {};
  for (float& x : c)
    if (!in.get(x)) return false;
  q = Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
  return true;
}

bool decode_translation(In& in, Eigen::Vector3d& t) {
  float c[3] = {};
  for (float& x : c)
    if (!in.get(x)) return false;
  t = Eigen::Vector3d(c[0], c[1], c[2]);
  return true;
}

// One key (the `key` production of the header's format). Bounds-checked: false on any short read or a
// joint list that is not increasing within #J.
bool decode_key(In& in, uint32_t version, int joints, int roots, TakeKey& k) {
  if (!in.get(k.time)) return false;
  uint8_t flags = 0;
  if (version >= 3 && !in.get(flags)) return false;
  if (flags > (version >= 4 ? 7 : 3) || (flags & 2 && !(flags & 1))) return false;
  k.partial = flags & 1;
  size_t n = static_cast<size_t>(joints);
  if (k.partial) {
    uint32_t count = 0;
    if (!in.get(count) || count > static_cast<uint32_t>(joints) || count > (in.n - in.at) / 4) return false;
    k.joints.resize(count);
    for (size_t i = 0; i < count; ++i) {
      uint32_t v = 0;
      if (!in.get(v) || v >= static_cast<uint32_t>(joints)) return false;
      k.joints[i] = static_cast<int>(v);
      if (i > 0 && k.joints[i] <= k.joints[i - 1]) return false;
    }
    n = count;
  }
  if (n > (in.n - in.at) / 16) return false;
  k.rotations.resize(n);
  for (Eigen::Quaterniond& q : k.rotations)
    if (!decode_rotation(in, q)) return false;
  if (!k.partial || flags & 2) {
    k.root_translations.resize(roots);
    for (Eigen::Vector3d& t : k.root_translations)
      if (!decode_translation(in, t)) return false;
  }
  if (flags & 4) {
    uint32_t count = 0;
    if (!in.get(count) || count == 0 || count > (in.n - in.at) / 4) return false;
    k.weights.resize(count);
    for (float& w : k.weights)
      if (!in.get(w)) return false;
  }
  return true;
}

bool decode_payload(const uint8_t* p, size_t n, uint32_t version, int joints, int roots, RecorderEvent& e) {
  In in{p, n};
  uint8_t kind = 0, mode = 0;
  int32_t take = 0, key = 0;
  uint32_t name_bytes = 0, key_count = 0;
  if (!in.get(kind) || !in.get(take) || !in.get(mode) || !in.get(key) || !in.get(name_bytes)) return false;
  if (kind < 1 || kind > 7 || mode > 1 || name_bytes > n - in.at) return false;
  e.kind = static_cast<RecorderEvent::Kind>(kind);
  e.take = take;
  e.mode = static_cast<TakeMode>(mode);
  e.key = key;
  e.name.assign(reinterpret_cast<const char*>(p + in.at), name_bytes);
  in.at += name_bytes;
  if (!in.get(key_count)) return false;
  if (e.kind == RecorderEvent::Kind::kGap) return key_count == 0 && decode_gap(in, e.gap);
  const size_t least_key_bytes =
      version >= 3 ? 9 : 8 + 16 * static_cast<size_t>(joints) + 12 * static_cast<size_t>(roots);
  if (key_count > (n - in.at) / least_key_bytes) return false;
  e.keys.resize(key_count);
  for (TakeKey& k : e.keys)
    if (!decode_key(in, version, joints, roots, k)) return false;
  return in.at == in.n;
}

std::string errno_text() { return std::strerror(errno); }

Status write_all(int fd, const uint8_t* p, size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return Error{path + ": write failed: " + errno_text()};
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return {};
}

}  // namespace

std::vector<uint8_t> encode_journal_records(const std::vector<RecorderEvent>& events) {
  Out o;
  for (const RecorderEvent& e : events) {
    const std::vector<uint8_t> payload = encode_payload(e);
    o.put<uint32_t>(static_cast<uint32_t>(payload.size()));
    o.put<uint32_t>(crc32(payload.data(), payload.size()));
    o.b.insert(o.b.end(), payload.begin(), payload.end());
  }
  return std::move(o.b);
}

Result<TakeJournalContents> parse_take_journal(const uint8_t* data, size_t size, const std::string& name) {
  if (size < kHeaderBytes || std::memcmp(data, kMagic, 4) != 0)
    return Error{name + ": not a take journal (no TGJ1 header)"};
  In in{data, size, 4};
  uint32_t version = 0, joints = 0, roots = 0;
  in.get(version);
  in.get(joints);
  in.get(roots);
  if (version < 1 || version > kVersion)
    return Error{name + ": journal version " + std::to_string(version) + " (expected 1 to " +
                 std::to_string(kVersion) + ")"};
  if (joints == 0 || joints > kMaxJoints || roots > joints)
    return Error{name + ": header: bad joint/root count " + std::to_string(joints) + "/" +
                 std::to_string(roots)};
  TakeJournalContents out;
  out.joint_count = static_cast<int>(joints);
  out.root_count = static_cast<int>(roots);
  size_t at = kHeaderBytes;
  while (size - at >= 8) {
    uint32_t len = 0, crc = 0;
    std::memcpy(&len, data + at, 4);
    std::memcpy(&crc, data + at + 4, 4);
    if (len > kMaxPayload || len > size - at - 8) break;
    const uint8_t* payload = data + at + 8;
    if (crc32(payload, len) != crc) break;
    RecorderEvent e;
    if (!decode_payload(payload, len, version, out.joint_count, out.root_count, e)) break;
    out.events.push_back(std::move(e));
    at += 8 + len;
  }
  out.valid_bytes = at;
  out.dropped_tail_bytes = size - at;
  return out;
}

Result<TakeJournalContents> read_take_journal(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error{path + ": cannot open the take journal"};
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return parse_take_journal(bytes.data(), bytes.size(), path);
}

Result<TakeJournalWriter> TakeJournalWriter::create(const std::string& path, int joint_count, int root_count,
                                                    const std::vector<RecorderEvent>& initial) {
  if (joint_count <= 0 || joint_count > kMaxJoints || root_count < 0 || root_count > joint_count)
    return Error{path + ": bad joint/root count for a take journal"};
  Out header;
  header.b.insert(header.b.end(), kMagic, kMagic + 4);
  header.put<uint32_t>(kVersion);
  header.put<uint32_t>(static_cast<uint32_t>(joint_count));
  header.put<uint32_t>(static_cast<uint32_t>(root_count));
  std::vector<uint8_t> bytes = std::move(header.b);
  const std::vector<uint8_t> records = encode_journal_records(initial);
  bytes.insert(bytes.end(), records.begin(), records.end());

  const std::string tmp = path + ".tmp";
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Error{tmp + ": cannot create the take journal: " + errno_text()};
  Status s = write_all(fd, bytes.data(), bytes.size(), tmp);
  if (s && ::fsync(fd) != 0) s = Error{tmp + ": fsync failed: " + errno_text()};
  ::close(fd);
  if (!s) return Error{s.error()};
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    return Error{path + ": cannot rename the new journal into place: " + errno_text()};
  fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) return Error{path + ": cannot reopen the take journal: " + errno_text()};
  return TakeJournalWriter(path, fd);
}

TakeJournalWriter::TakeJournalWriter(TakeJournalWriter&& other) noexcept
    : path_(std::move(other.path_)), fd_(other.fd_) {
  other.fd_ = -1;
}

TakeJournalWriter& TakeJournalWriter::operator=(TakeJournalWriter&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

TakeJournalWriter::~TakeJournalWriter() {
  if (fd_ >= 0) ::close(fd_);
}

Status TakeJournalWriter::append(const std::vector<RecorderEvent>& events) {
  if (events.empty()) return {};
  if (fd_ < 0) return Error{path_ + ": the take journal is closed"};
  const std::vector<uint8_t> bytes = encode_journal_records(events);
  if (Status s = write_all(fd_, bytes.data(), bytes.size(), path_); !s) return s;
  if (::fdatasync(fd_) != 0) return Error{path_ + ": fdatasync failed: " + errno_text()};
  return {};
}

}  // namespace tangible::io
