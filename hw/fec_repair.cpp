#include "hw/fec_repair.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "firmware/protocol/tg_protocol.h"

namespace tangible::hw {

namespace {

// GF(256) with the primitive polynomial 0x11D (the firmware's generator, tg_fec.c), alpha = 2.
struct GaloisField {
  std::array<uint8_t, 512> exp{};
  std::array<int, 256> log{};
  GaloisField() {
    int x = 1;
    for (int i = 0; i < 255; ++i) {
      exp[i] = static_cast<uint8_t>(x);
      log[x] = i;
      x <<= 1;
      if (x & 0x100) x ^= 0x11D;
    }
    for (int i = 255; i < 512; ++i) exp[i] = exp[i - 255];
    log[0] = -1;
  }
  uint8_t mul(uint8_t a, uint8_t b) const { return a == 0 || b == 0 ? 0 : exp[log[a] + log[b]]; }
  uint8_t div(uint8_t a, uint8_t b) const { return a == 0 ? 0 : exp[log[a] + 255 - log[b]]; }  // b != 0
  uint8_t pow_alpha(int e) const { return exp[e % 255]; }
};

const GaloisField& gf() {
  static const GaloisField field;
  return field;
}

constexpr int kParity = static_cast<int>(TG_FEC_SYMBOLS);
constexpr int kMaxSymbols = static_cast<int>(TG_COBS_MAX_ENCODED(TG_MSG_MAX)) + kParity;

// How a frame's parity is on the wire: version 3 packs the 4 symbols in 5 bytes of 7 bits, version 2
// sends each as two nibble bytes (tg_fec.h).
struct ParityLayout {
  bool packed = true;
  int wire() const { return packed ? static_cast<int>(TG_FEC_WIRE) : static_cast<int>(TG_FEC_WIRE_V2); }
  // Symbols (0..3 after the COBS bytes) that parity byte k carries bits of: first..last.
  int first(int k) const { return packed ? (7 * k) / 8 : k / 2; }
  int last(int k) const { return packed ? std::min(kParity - 1, (7 * k + 6) / 8) : k / 2; }
};

// One codeword being repaired: symbols (COBS bytes then parity), their count, the COBS part's length.
struct Codeword {
  std::array<uint8_t, kMaxSymbols> s{};
  int n = 0, cobs = 0;
};

// Syndromes S_j = r(alpha^j), j = 0..3; symbol i has degree n - 1 - i.
std::array<uint8_t, kParity> syndromes(const Codeword& c) {
  const GaloisField& f = gf();
  std::array<uint8_t, kParity> out{};
  for (int j = 0; j < kParity; ++j) {
    uint8_t acc = 0;
    const uint8_t x = f.pow_alpha(j);
    for (int i = 0; i < c.n; ++i) acc = static_cast<uint8_t>(f.mul(acc, x) ^ c.s[i]);  // Horner
    out[j] = acc;
  }
  return out;
}

// Error values at the symbol indices `at` (distinct, count k <= 4) from the syndromes: the Vandermonde
// system sum_k Y_k X_k^j = S_j for j < k, solved by elimination; the syndromes beyond k must agree.
bool solve_values(const Codeword& c, const int* at, int k, const std::array<uint8_t, kParity>& syn,
                  uint8_t* values) {
  const GaloisField& f = gf();
  uint8_t a[kParity][kParity + 1];
  std::array<uint8_t, kParity> x{};
  for (int e = 0; e < k; ++e) x[e] = f.pow_alpha(c.n - 1 - at[e]);
  for (int j = 0; j < k; ++j) {
    for (int e = 0; e < k; ++e) {
      uint8_t p = 1;
      for (int r = 0; r < j; ++r) p = f.mul(p, x[e]);
      a[j][e] = p;
    }
    a[j][k] = syn[j];
  }
  for (int col = 0; col < k; ++col) {
    int piv = col;
    while (piv < k && a[piv][col] == 0) ++piv;
    if (piv == k) return false;
    if (piv != col)
      for (int e = 0; e <= k; ++e) std::swap(a[piv][e], a[col][e]);
    const uint8_t inv = f.div(1, a[col][col]);
    for (int e = col; e <= k; ++e) a[col][e] = f.mul(a[col][e], inv);
    for (int r = 0; r < k; ++r) {
      if (r == col || a[r][col] == 0) continue;
      const uint8_t m = a[r][col];
      for (int e = col; e <= k; ++e) a[r][e] ^= f.mul(m, a[col][e]);
    }
  }
  for (int e = 0; e < k; ++e) values[e] = a[e][k];
  for (int j = k; j < kParity; ++j) {  // the spare syndromes must agree
    uint8_t acc = 0;
    for (int e = 0; e < k; ++e) {
      uint8_t p = values[e];
      for (int r = 0; r < j; ++r) p = f.mul(p, x[e]);
      acc ^= p;
    }
    if (acc != syn[j]) return false;
  }
  return true;
}

// Tries a correction with the known erasures (symbol indices, distinct) and at most one unknown
// substituted symbol found from the syndromes left after removing the erasures (Forney syndromes).
// Returns the length of the message decoded into msg, which has passed tg_check; 0 on failure.
int try_correct(Codeword c, const int* erasures, int nu, uint8_t* msg, int& corrected) {
  const GaloisField& f = gf();
  const std::array<uint8_t, kParity> syn = syndromes(c);
  std::array<uint8_t, kParity> t = syn;
  int tn = kParity;
  for (int e = 0; e < nu; ++e) {
    const uint8_t xe = f.pow_alpha(c.n - 1 - erasures[e]);
    for (int j = 0; j + 1 < tn; ++j) t[j] = static_cast<uint8_t>(t[j + 1] ^ f.mul(xe, t[j]));
    --tn;
  }
  int at[kParity];
  int k = 0;
  for (int e = 0; e < nu; ++e) at[k++] = erasures[e];
  bool clean = true;
  for (int j = 0; j < tn; ++j) clean = clean && t[j] == 0;
  if (!clean) {
    if (tn < 2 || t[0] == 0) return 0;
    const uint8_t x = f.div(t[1], t[0]);
    for (int j = 1; j + 1 < tn; ++j)
      if (t[j + 1] != f.mul(x, t[j])) return 0;
    const int degree = f.log[x];
    if (degree < 0 || degree >= c.n) return 0;
    const int index = c.n - 1 - degree;
    for (int e = 0; e < nu; ++e)
      if (at[e] == index) return 0;
    at[k++] = index;
  }
  uint8_t values[kParity] = {};
  if (k > 0 && !solve_values(c, at, k, syn, values)) return 0;
  for (int e = 0; e < k; ++e) c.s[at[e]] ^= values[e];
  for (int i = 0; i < c.cobs; ++i)
    if (c.s[i] == 0) return 0;  // COBS bytes are never zero
  const int len = tg_cobs_decode(c.s.data(), static_cast<size_t>(c.cobs), msg, TG_MSG_MAX);
  if (len <= 0 || tg_check(msg, static_cast<size_t>(len)) != TG_OK) return 0;
  corrected = 0;
  for (int e = 0; e < k; ++e) corrected += values[e] != 0 || e < nu;
  return len;
}

// The codeword of a frame of `full` wire bytes (cobs COBS bytes + parity) whose received bytes are
// `wire` with the bytes at wire positions gap[0..lost) missing. Fills the erasures (symbol indices).
Codeword assemble(const uint8_t* wire, int cobs, ParityLayout layout, const int* gap, int lost, int* erasures,
                  int& nu) {
  Codeword c;
  c.cobs = cobs;
  c.n = cobs + kParity;
  const int full = cobs + layout.wire();
  uint8_t bytes[kMaxSymbols + TG_FEC_WIRE_V2] = {};
  for (int i = 0, r = 0, g = 0; i < full; ++i) {
    if (g < lost && gap[g] == i) {
      bytes[i] = 0;
      ++g;
    } else {
      bytes[i] = wire[r++];
    }
  }
  for (int i = 0; i < cobs; ++i) c.s[i] = bytes[i];
  if (layout.packed) {
    tg_fec_unpack(bytes + cobs, c.s.data() + cobs);
  } else {
    for (int k = 0; k < kParity; ++k)
      c.s[cobs + k] =
          static_cast<uint8_t>(((bytes[cobs + 2 * k] & 0x0F) << 4) | (bytes[cobs + 2 * k + 1] & 0x0F));
  }
  nu = 0;
  auto erase = [&](int sym) {
    for (int e = 0; e < nu; ++e)
      if (erasures[e] == sym) return;
    erasures[nu++] = sym;
  };
  for (int g = 0; g < lost; ++g) {
    if (gap[g] < cobs) {
      erase(gap[g]);
      continue;
    }
    for (int j = layout.first(gap[g] - cobs); j <= layout.last(gap[g] - cobs); ++j) erase(cobs + j);
  }
  return c;
}

}  // namespace

FecRepairResult fec_repair(const uint8_t* wire, size_t n, uint8_t* msg) {
  FecRepairResult out;
  // The frames that carry parity: version 3 (packed parity) first, then version 2 (nibble parity).
  struct Candidate {
    uint8_t version, kind;
    bool packed;
  };
  static constexpr Candidate kCandidates[] = {
      {TG_PROTOCOL_VERSION, TG_KIND_DATA, true},     {TG_PROTOCOL_VERSION, TG_KIND_TYPE, true},
      {TG_PROTOCOL_VERSION, TG_KIND_CHILD, true},    {TG_PROTOCOL_VERSION_V2, TG_KIND_DATA, false},
      {TG_PROTOCOL_VERSION_V2, TG_KIND_TYPE, false}, {TG_PROTOCOL_VERSION_V2, TG_KIND_CHILD, false}};
  for (const Candidate& cand : kCandidates) {
    const ParityLayout layout{cand.packed};
    const int cobs = static_cast<int>(TG_COBS_MAX_ENCODED(tg_frame_size_v(cand.version, cand.kind)));
    const int full = cobs + layout.wire();
    const int lost = full - static_cast<int>(n);
    if (lost < 0 || lost > 2) continue;
    int erasures[2 * kParity], nu = 0, corrected = 0;
    if (lost == 0) {
      // No byte missing: one unknown symbol, or one guessed position and one unknown.
      const Codeword c = assemble(wire, cobs, layout, nullptr, 0, erasures, nu);
      if (const int len = try_correct(c, erasures, 0, msg, corrected)) return {len, corrected, 0};
      for (int p = 0; p < c.n; ++p) {
        const int e[1] = {p};
        if (const int len = try_correct(c, e, 1, msg, corrected)) return {len, corrected, 0};
      }
      continue;
    }
    int gap[2];
    for (gap[0] = 0; gap[0] < full; ++gap[0]) {
      if (lost == 1) {
        const Codeword c = assemble(wire, cobs, layout, gap, 1, erasures, nu);
        if (const int len = try_correct(c, erasures, nu, msg, corrected)) return {len, corrected, 1};
        continue;
      }
      for (gap[1] = gap[0] + 1; gap[1] < full; ++gap[1]) {
        const Codeword c = assemble(wire, cobs, layout, gap, 2, erasures, nu);
        if (nu > kParity) continue;
        if (const int len = try_correct(c, erasures, nu, msg, corrected)) return {len, corrected, 2};
      }
    }
  }
  return out;
}

}  // namespace tangible::hw
