// FecRepair: the host's correction of a damaged version-3 or version-2 message frame with its
// Reed-Solomon parity (firmware/protocol/tg_fec.h: RS over GF(256), 4 parity symbols over the COBS bytes,
// sent as 5 packed bytes in version 3, as 8 nibble bytes in version 2; a packed parity byte lost or
// changed touches up to two symbols). The byte faults of a serial link are substituted bytes and lost bytes; a lost byte shortens the
// frame, so the repair tries every place the missing byte(s) could have been (an erasure there) and keeps
// the correction whose message passes tg_check (the CRC-32C and the link CRC-16 decide; they are never
// corrected into agreement, only checked). Corrects, per frame: up to 2 substituted symbols; or 1 lost
// byte and up to 1 substituted symbol; or 2 lost bytes and up to 1 substituted symbol (that last case is
// found without a syndrome to spare, so only the CRCs vouch for it). Host only: the parts just check.
#pragma once

#include <cstddef>
#include <cstdint>

namespace tangible::hw {

struct FecRepairResult {
  int length = 0;    // decoded message length (> 0) when repaired; 0 when no correction passed tg_check
  int symbols = 0;   // symbols corrected (substituted ones, and one per lost byte)
  int lost_bytes = 0;  // bytes the frame was missing (0, 1 or 2)
};

// wire: the n bytes of one frame between two delimiters (the delimiter excluded). On success the decoded
// message is in msg (TG_MSG_MAX bytes) and has passed tg_check. Only frames as long as a version-3 or
// version-2 DATA, TYPE or CHILD frame, or 1 or 2 bytes shorter, are tried. Bounded work: at most ~1100
// candidate corrections per layout whose length fits (lengths of two layouts coincide only at 33 bytes).
FecRepairResult fec_repair(const uint8_t* wire, size_t n, uint8_t* msg);

}  // namespace tangible::hw
