#pragma once
// GSSI DZT files: a 1024-byte header per channel (GSSI's field layout),
// then the scans, channels interleaved scan by scan. Samples are stored raw:
// 8-bit unsigned (offset 0x80), 16-bit unsigned (offset 0x8000), 32-bit
// signed. As on SIR-3000 files, the first two samples of each scan are trace
// words, not signal: a scan counter, and a non-zero word on user-marked
// scans. The reader checks every field it relies on and never reads past the
// file; a malformed file gives one error naming the file and the field.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/io/status.h"

namespace trisense::core {

// The header fields trisense reads and writes (byte offsets in brackets).
struct DztHeader {
  std::uint16_t rh_tag = 0x00ff;  // [0] header tag
  std::uint16_t rh_data = 1024;   // [2] offset to the data (bytes, or 1024-byte blocks if < 1024)
  int rh_nsamp = 512;             // [4] samples per scan
  int rh_bits = 16;               // [6] bits per sample: 8, 16 or 32
  int rh_zero = 0;                // [8] binary offset, or repeats per sample on some systems
  float rhf_sps = 0.0f;           // [10] scans per second (0 for distance-triggered surveys)
  float rhf_spm = 0.0f;           // [14] scans per metre
  float rhf_mpm = 0.0f;           // [18] metres per mark
  float rhf_position = 0.0f;      // [22] position of the first sample relative to time zero, ns
  float rhf_range = 0.0f;         // [26] time window, ns
  int rh_npass = 0;               // [30] passes for 2-D files
  int rh_nchan = 1;               // [52] channels
  float rhf_epsr = 1.0f;          // [54] relative permittivity used for depths
  float rhf_top = 0.0f;           // [58] position, metres
  float rhf_depth = 0.0f;         // [62] range, metres
  std::string rh_antname;         // [98] antenna name, up to 14 characters
  int rh_system = 0;              // [113] system code (upper five bits)
  std::string rh_name;            // [114] initial file name, up to 12 characters
};

// One channel's radargram: scan-major, data[scan * samples + k], as signed
// amplitudes (raw value minus the format's offset), exactly as stored.
struct Radargram {
  int samples = 0;
  int scans = 0;
  std::vector<std::int32_t> data;

  std::int32_t At(int scan, int sample) const {
    return data[static_cast<size_t>(scan) * samples + sample];
  }
};

struct DztFile {
  std::vector<DztHeader> headers;   // one per channel
  std::vector<Radargram> channels;  // one per channel
  std::vector<int> marks;           // scans carrying a user mark (from channel 0)
  size_t partial_scan_bytes = 0;    // a last scan cut short (a copy that stopped), not read

  int scans() const { return channels.empty() ? 0 : channels[0].scans; }
};

// The word stored in sample 1 of a user-marked scan (as on SIR-3000 files).
inline constexpr std::uint32_t kDztMarkWord = 0x6400;

Expected<DztFile> ReadDzt(const std::filesystem::path& path);
// Parses DZT bytes; `name` labels errors.
Expected<DztFile> ParseDzt(const std::vector<std::uint8_t>& bytes, const std::string& name);
// Serialises a DztFile; checks that the headers and channels agree. The first
// two samples of each scan are written as the scan counter and the mark word.
Expected<std::vector<std::uint8_t>> EncodeDzt(const DztFile& file);
Status WriteDzt(const std::filesystem::path& path, const DztFile& file);

// Largest amplitude a sample of `bits` can hold.
std::int64_t DztFullScale(int bits);

// The antenna's centre frequency as rh_antname states it ("400MHz",
// "1.6 GHz"; a bare number is MHz), in GHz; 0 when the name gives none
// (GSSI model numbers such as "5100" are not frequencies).
double DztAntennaFrequencyGhz(const DztHeader& header);

}  // namespace trisense::core
