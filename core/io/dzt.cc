#include "core/io/dzt.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>

#include "core/io/file_util.h"

namespace trisense::core {

namespace {

constexpr size_t kHeaderSize = 1024;
constexpr int kMaxSamples = 65535;
constexpr int kMaxChannels = 8;

template <typename T>
T Get(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));  // DZT is little-endian, as is every host we build for
  return v;
}

template <typename T>
void Put(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

std::string FixedString(const std::uint8_t* p, size_t n) {
  std::string s(reinterpret_cast<const char*>(p), n);
  const size_t end = s.find('\0');
  return end == std::string::npos ? s : s.substr(0, end);
}

std::int64_t Offset(int bits) { return bits == 8 ? 0x80 : bits == 16 ? 0x8000 : 0; }

// GSSI tags: the low byte 0xff (0x00ff, 0xfnff), or 0x0n00 as SIR-3000 firmware writes.
bool KnownTag(std::uint16_t tag) {
  return (tag & 0x00ff) == 0x00ff || ((tag & 0x00ff) == 0 && (tag >> 8) >= 1 && (tag >> 8) <= 15);
}

Expected<DztHeader> ParseHeader(const std::uint8_t* h, const std::string& name, int channel) {
  const std::string where = name + ": channel " + std::to_string(channel) + " header: ";
  DztHeader out;
  out.rh_tag = Get<std::uint16_t>(h + 0);
  out.rh_data = Get<std::uint16_t>(h + 2);
  out.rh_nsamp = Get<std::uint16_t>(h + 4);
  out.rh_bits = Get<std::uint16_t>(h + 6);
  out.rh_zero = Get<std::uint16_t>(h + 8);
  out.rhf_sps = Get<float>(h + 10);
  out.rhf_spm = Get<float>(h + 14);
  out.rhf_mpm = Get<float>(h + 18);
  out.rhf_position = Get<float>(h + 22);
  out.rhf_range = Get<float>(h + 26);
  out.rh_npass = Get<std::int16_t>(h + 30);
  out.rh_nchan = Get<std::uint16_t>(h + 52);
  out.rhf_epsr = Get<float>(h + 54);
  out.rhf_top = Get<float>(h + 58);
  out.rhf_depth = Get<float>(h + 62);
  out.rh_antname = FixedString(h + 98, 14);
  out.rh_system = h[113] >> 3;
  out.rh_name = FixedString(h + 114, 12);
  const auto fail = [&](const std::string& field, const std::string& what) {
    return Status::Error(where + field + " " + what);
  };
  char tag[8];
  std::snprintf(tag, sizeof(tag), "0x%04x", out.rh_tag);
  if (!KnownTag(out.rh_tag)) return fail("rh_tag", std::string(tag) + " is not a GSSI DZT tag");
  if (out.rh_nsamp < 2 || out.rh_nsamp > kMaxSamples) {
    return fail("rh_nsamp", "= " + std::to_string(out.rh_nsamp) + " is not a usable sample count");
  }
  if (out.rh_bits != 8 && out.rh_bits != 16 && out.rh_bits != 32) {
    return fail("rh_bits", "= " + std::to_string(out.rh_bits) + " is not 8, 16 or 32");
  }
  if (out.rh_nchan < 1 || out.rh_nchan > kMaxChannels) {
    return fail("rh_nchan", "= " + std::to_string(out.rh_nchan) + " is not 1 to " +
                                std::to_string(kMaxChannels));
  }
  if (!std::isfinite(out.rhf_range) || out.rhf_range <= 0.0f)
    return fail("rhf_range", "is not a positive time window");
  if (!std::isfinite(out.rhf_spm) || out.rhf_spm < 0.0f)
    return fail("rhf_spm", "is negative or not a number");
  if (!std::isfinite(out.rhf_sps) || !std::isfinite(out.rhf_mpm) ||
      !std::isfinite(out.rhf_position) || !std::isfinite(out.rhf_epsr)) {
    return fail("rhf_sps/rhf_mpm/rhf_position/rhf_epsr", "not a number");
  }
  return out;
}

void EncodeHeader(const DztHeader& in, std::uint8_t* h) {
  std::memset(h, 0, kHeaderSize);
  Put<std::uint16_t>(h + 0, in.rh_tag);
  Put<std::uint16_t>(h + 2, in.rh_data);
  Put<std::uint16_t>(h + 4, static_cast<std::uint16_t>(in.rh_nsamp));
  Put<std::uint16_t>(h + 6, static_cast<std::uint16_t>(in.rh_bits));
  Put<std::uint16_t>(h + 8, static_cast<std::uint16_t>(in.rh_zero));
  Put<float>(h + 10, in.rhf_sps);
  Put<float>(h + 14, in.rhf_spm);
  Put<float>(h + 18, in.rhf_mpm);
  Put<float>(h + 22, in.rhf_position);
  Put<float>(h + 26, in.rhf_range);
  Put<std::int16_t>(h + 30, static_cast<std::int16_t>(in.rh_npass));
  Put<std::uint16_t>(h + 52, static_cast<std::uint16_t>(in.rh_nchan));
  Put<float>(h + 54, in.rhf_epsr);
  Put<float>(h + 58, in.rhf_top);
  Put<float>(h + 62, in.rhf_depth);
  std::memcpy(h + 98, in.rh_antname.data(), std::min<size_t>(in.rh_antname.size(), 14));
  h[113] = static_cast<std::uint8_t>((in.rh_system & 0x1f) << 3);
  std::memcpy(h + 114, in.rh_name.data(), std::min<size_t>(in.rh_name.size(), 12));
  // Checksum: the sum of the header's first 64 16-bit words with the checksum word zero.
  std::uint16_t sum = 0;
  for (size_t i = 0; i < 128; i += 2)
    sum = static_cast<std::uint16_t>(sum + Get<std::uint16_t>(h + i));
  Put<std::uint16_t>(h + 126, sum);
}

}  // namespace

std::int64_t DztFullScale(int bits) {
  return bits == 8 ? 0x7f : bits == 16 ? 0x7fff : 0x7fffffffLL;
}

double DztAntennaFrequencyGhz(const DztHeader& header) {
  const std::string& name = header.rh_antname;
  const char* begin = name.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !(value > 0.0) || !std::isfinite(value)) return 0.0;
  std::string unit(end);
  unit.erase(0, unit.find_first_not_of(' '));
  for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (unit.empty() || unit.rfind("mhz", 0) == 0) {
    // A bare number of four or more digits is a GSSI model, not a frequency.
    if (unit.empty() && value >= 1000.0) return 0.0;
    return value / 1000.0;
  }
  if (unit.rfind("ghz", 0) == 0) return value;
  return 0.0;
}

Expected<DztFile> ParseDzt(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  if (bytes.size() < kHeaderSize) {
    return Status::Error(name + ": short header: " + std::to_string(bytes.size()) +
                         " bytes, a DZT header has 1024");
  }
  Expected<DztHeader> first = ParseHeader(bytes.data(), name, 0);
  if (!first.ok()) return first.status();
  const int nchan = first->rh_nchan;
  if (bytes.size() < kHeaderSize * nchan) {
    return Status::Error(name + ": short header: rh_nchan = " + std::to_string(nchan) + " needs " +
                         std::to_string(kHeaderSize * nchan) + " bytes of headers");
  }
  DztFile file;
  file.headers.push_back(*first);
  for (int c = 1; c < nchan; ++c) {
    Expected<DztHeader> h = ParseHeader(bytes.data() + kHeaderSize * c, name, c);
    if (!h.ok()) return h.status();
    if (h->rh_bits != first->rh_bits)
      return Status::Error(name + ": channel " + std::to_string(c) +
                           " header: rh_bits differs from channel 0");
    file.headers.push_back(*h);
  }
  // Where the data starts: rh_data is a byte offset, or (below 1024) a count of 1024-byte headers.
  const size_t offset = first->rh_data >= kHeaderSize
                            ? first->rh_data
                            : kHeaderSize * std::max<size_t>(first->rh_data, nchan);
  if (offset > bytes.size()) {
    return Status::Error(name + ": rh_data: data offset " + std::to_string(offset) +
                         " is past the end of the file (" + std::to_string(bytes.size()) +
                         " bytes)");
  }
  const size_t word = static_cast<size_t>(first->rh_bits / 8);
  size_t scan_bytes = 0;
  for (const DztHeader& h : file.headers) scan_bytes += word * static_cast<size_t>(h.rh_nsamp);
  const size_t data_bytes = bytes.size() - offset;
  // A field copy cut short ends in a partial scan: read every whole one.
  if (data_bytes > 0 && data_bytes < scan_bytes) {
    return Status::Error(name + ": data: " + std::to_string(data_bytes) +
                         " bytes, less than one scan of " + std::to_string(scan_bytes) +
                         " bytes (rh_nsamp, rh_bits, rh_nchan)");
  }
  if (data_bytes / scan_bytes > static_cast<size_t>(std::numeric_limits<int>::max()))
    return Status::Error(name + ": data: more than 2^31 scans");
  file.partial_scan_bytes = data_bytes % scan_bytes;
  const int scans = static_cast<int>(data_bytes / scan_bytes);
  const std::int64_t zero = Offset(first->rh_bits);
  for (const DztHeader& h : file.headers) {
    Radargram r;
    r.samples = h.rh_nsamp;
    r.scans = scans;
    r.data.resize(static_cast<size_t>(scans) * h.rh_nsamp);
    file.channels.push_back(std::move(r));
  }
  const std::uint8_t* p = bytes.data() + offset;
  for (int s = 0; s < scans; ++s) {
    for (int c = 0; c < nchan; ++c) {
      Radargram& r = file.channels[c];
      std::int32_t* out = &r.data[static_cast<size_t>(s) * r.samples];
      for (int k = 0; k < r.samples; ++k, p += word) {
        std::int64_t raw = 0;
        if (word == 1) raw = *p;
        if (word == 2) raw = Get<std::uint16_t>(p);
        if (word == 4) raw = Get<std::int32_t>(p);
        out[k] = static_cast<std::int32_t>(raw - zero);
      }
    }
    // Sample 1 holds the mark word (raw, before the offset) on marked scans.
    if (file.channels[0].data[static_cast<size_t>(s) * file.channels[0].samples + 1] + zero != 0)
      file.marks.push_back(s);
  }
  return file;
}

Expected<DztFile> ReadDzt(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path.string() + ": cannot open");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  return ParseDzt(bytes, path.string());
}

Expected<std::vector<std::uint8_t>> EncodeDzt(const DztFile& file) {
  const size_t nchan = file.headers.size();
  if (nchan == 0 || nchan != file.channels.size() || nchan > static_cast<size_t>(kMaxChannels)) {
    return Status::Error("DZT: headers and channels disagree (" + std::to_string(nchan) +
                         " headers, " + std::to_string(file.channels.size()) + " channels)");
  }
  const int bits = file.headers[0].rh_bits;
  for (size_t c = 0; c < nchan; ++c) {
    const DztHeader& h = file.headers[c];
    const Radargram& r = file.channels[c];
    if (h.rh_bits != bits || (bits != 8 && bits != 16 && bits != 32))
      return Status::Error("DZT: rh_bits must be 8, 16 or 32, the same in every channel");
    if (h.rh_nsamp != r.samples || r.scans != file.channels[0].scans ||
        r.data.size() != static_cast<size_t>(r.samples) * r.scans) {
      return Status::Error("DZT: channel " + std::to_string(c) +
                           " data does not match rh_nsamp and the scan count");
    }
    if (static_cast<size_t>(h.rh_nchan) != nchan)
      return Status::Error("DZT: rh_nchan must equal the number of channels");
    if (h.rh_nsamp < 2) return Status::Error("DZT: rh_nsamp must be at least 2");
  }
  const size_t word = static_cast<size_t>(bits / 8);
  const std::int64_t zero = Offset(bits);
  const std::int64_t lo = bits == 32 ? INT32_MIN : -zero;
  const std::int64_t hi = bits == 32 ? INT32_MAX : zero - 1;
  size_t scan_bytes = 0;
  for (const DztHeader& h : file.headers) scan_bytes += word * h.rh_nsamp;
  std::vector<std::uint8_t> bytes(kHeaderSize * nchan + scan_bytes * file.scans(), 0);
  for (size_t c = 0; c < nchan; ++c) {
    DztHeader h = file.headers[c];
    h.rh_data = static_cast<std::uint16_t>(kHeaderSize * nchan);
    EncodeHeader(h, bytes.data() + kHeaderSize * c);
  }
  const std::set<int> marks(file.marks.begin(), file.marks.end());
  std::uint8_t* p = bytes.data() + kHeaderSize * nchan;
  for (int s = 0; s < file.scans(); ++s) {
    for (size_t c = 0; c < nchan; ++c) {
      const Radargram& r = file.channels[c];
      for (int k = 0; k < r.samples; ++k, p += word) {
        std::int64_t raw;
        if (k == 0) {
          raw = s & (bits == 8 ? 0xff : 0xffff);  // scan counter
        } else if (k == 1) {
          raw = marks.count(s) ? (bits == 8 ? kDztMarkWord >> 8 : kDztMarkWord) : 0;
        } else {
          raw = std::clamp<std::int64_t>(r.At(s, k), lo, hi) + zero;
        }
        if (word == 1) *p = static_cast<std::uint8_t>(raw);
        if (word == 2) Put<std::uint16_t>(p, static_cast<std::uint16_t>(raw));
        if (word == 4) Put<std::int32_t>(p, static_cast<std::int32_t>(raw));
      }
    }
  }
  return bytes;
}

Status WriteDzt(const std::filesystem::path& path, const DztFile& file) {
  Expected<std::vector<std::uint8_t>> bytes = EncodeDzt(file);
  if (!bytes.ok()) return Status::Error(path.string() + ": " + bytes.status().message());
  return WriteTextFile(path, std::string(bytes->begin(), bytes->end()));
}

}  // namespace trisense::core
