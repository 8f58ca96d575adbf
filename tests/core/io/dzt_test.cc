#include "core/io/dzt.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>

namespace trisense::core {
namespace {

namespace fs = std::filesystem;

const fs::path kRealFile = fs::path(TRISENSE_SHARED_DIR) / "data" / "gssi" / "FILE____032.DZT";

DztFile Sample(int bits, int channels, int scans, int samples) {
  DztFile f;
  std::mt19937 gen(bits * 100 + channels);
  const std::int64_t full = DztFullScale(bits);
  std::uniform_int_distribution<std::int64_t> amp(-full - (bits == 32 ? 0 : 1), full);
  for (int c = 0; c < channels; ++c) {
    DztHeader h;
    h.rh_nsamp = samples;
    h.rh_bits = bits;
    h.rh_zero = bits == 16 ? 0x8000 : bits == 8 ? 0x80 : 0;
    h.rhf_sps = 0.0f;
    h.rhf_spm = 390.0f;
    h.rhf_mpm = 1.0f;
    h.rhf_position = -0.5f;
    h.rhf_range = 8.0f;
    h.rh_npass = 0;
    h.rh_nchan = channels;
    h.rhf_epsr = 7.0f;
    h.rhf_top = 0.0f;
    h.rhf_depth = 0.45f;
    h.rh_antname = c == 0 ? "1600MHz" : "400MHz";
    h.rh_system = 9;
    h.rh_name = "LINE" + std::to_string(c);
    f.headers.push_back(h);
    Radargram r;
    r.samples = samples;
    r.scans = scans;
    for (int i = 0; i < scans * samples; ++i) r.data.push_back(static_cast<std::int32_t>(amp(gen)));
    f.channels.push_back(r);
  }
  f.marks = {0, 7, scans - 1};
  return f;
}

TEST(Dzt, ReadsTheRealSir3000File) {
  ASSERT_TRUE(fs::exists(kRealFile)) << "../shared/data/gssi is part of every checkout";
  Expected<DztFile> f = ReadDzt(kRealFile);
  ASSERT_TRUE(f.ok()) << f.status().message();
  ASSERT_EQ(f->headers.size(), 1u);
  const DztHeader& h = f->headers[0];
  EXPECT_EQ(h.rh_nsamp, 512);
  EXPECT_EQ(h.rh_bits, 16);
  EXPECT_FLOAT_EQ(h.rhf_range, 48.0f);
  EXPECT_FLOAT_EQ(h.rhf_epsr, 6.0f);
  EXPECT_FLOAT_EQ(h.rhf_spm, 50.0f);
  EXPECT_EQ(f->scans(), 1040);
  EXPECT_EQ(h.rh_antname, "400MHz");
  EXPECT_DOUBLE_EQ(DztAntennaFrequencyGhz(h), 0.4);
  std::vector<int> every_100;
  for (int s = 0; s < 1040; s += 100) every_100.push_back(s);
  EXPECT_EQ(f->marks, every_100);
}

TEST(Dzt, AntennaFrequencyFromTheAntennaName) {
  const auto ghz = [](const std::string& name) {
    DztHeader h;
    h.rh_antname = name;
    return DztAntennaFrequencyGhz(h);
  };
  EXPECT_DOUBLE_EQ(ghz("1600MHz"), 1.6);
  EXPECT_DOUBLE_EQ(ghz("900 mhz"), 0.9);
  EXPECT_DOUBLE_EQ(ghz("2.6GHz"), 2.6);
  EXPECT_DOUBLE_EQ(ghz("270"), 0.27);
  EXPECT_EQ(ghz("5100"), 0.0);  // a GSSI model number
  EXPECT_EQ(ghz(""), 0.0);
  EXPECT_EQ(ghz("SIR"), 0.0);
  EXPECT_EQ(ghz("-400MHz"), 0.0);
  EXPECT_EQ(ghz("400 furlongs"), 0.0);
}

TEST(Dzt, RealFileRoundTripsThroughTheWriter) {
  ASSERT_TRUE(fs::exists(kRealFile)) << "../shared/data/gssi is part of every checkout";
  const DztFile f = ReadDzt(kRealFile).value();
  const std::vector<std::uint8_t> bytes = EncodeDzt(f).value();
  const DztFile back = ParseDzt(bytes, "re-encoded").value();
  EXPECT_EQ(back.channels[0].data, f.channels[0].data);
  EXPECT_EQ(back.marks, f.marks);
}

TEST(Dzt, WriterReaderRoundTripIsBitExact) {
  for (int bits : {8, 16, 32}) {
    for (int channels : {1, 2}) {
      const DztFile f = Sample(bits, channels, 23, 64);
      const std::vector<std::uint8_t> bytes = EncodeDzt(f).value();
      Expected<DztFile> back = ParseDzt(bytes, "mem");
      ASSERT_TRUE(back.ok()) << back.status().message();
      ASSERT_EQ(back->headers.size(), static_cast<size_t>(channels));
      for (int c = 0; c < channels; ++c) {
        const DztHeader& a = f.headers[c];
        const DztHeader& b = back->headers[c];
        EXPECT_EQ(b.rh_nsamp, a.rh_nsamp);
        EXPECT_EQ(b.rh_bits, a.rh_bits);
        EXPECT_EQ(b.rh_zero, a.rh_zero);
        EXPECT_EQ(b.rhf_spm, a.rhf_spm);
        EXPECT_EQ(b.rhf_mpm, a.rhf_mpm);
        EXPECT_EQ(b.rhf_position, a.rhf_position);
        EXPECT_EQ(b.rhf_range, a.rhf_range);
        EXPECT_EQ(b.rh_nchan, a.rh_nchan);
        EXPECT_EQ(b.rhf_epsr, a.rhf_epsr);
        EXPECT_EQ(b.rhf_depth, a.rhf_depth);
        EXPECT_EQ(b.rh_antname, a.rh_antname);
        EXPECT_EQ(b.rh_system, a.rh_system);
        EXPECT_EQ(b.rh_name, a.rh_name);
        // Samples 2.. are the signal, bit for bit; 0 and 1 are the trace words.
        for (int s = 0; s < f.scans(); ++s) {
          for (int k = 2; k < a.rh_nsamp; ++k)
            ASSERT_EQ(back->channels[c].At(s, k), f.channels[c].At(s, k)) << bits;
        }
      }
      EXPECT_EQ(back->marks, f.marks);
      EXPECT_EQ(EncodeDzt(*back).value(), bytes) << bits << " bits, " << channels << " channels";
    }
  }
}

// Each malformed file gives an error that names the file and the field.
void ExpectError(std::vector<std::uint8_t> bytes, const std::string& field) {
  Expected<DztFile> f = ParseDzt(bytes, "bad.dzt");
  ASSERT_FALSE(f.ok()) << "expected an error about " << field;
  EXPECT_NE(f.status().message().find("bad.dzt"), std::string::npos) << f.status().message();
  EXPECT_NE(f.status().message().find(field), std::string::npos) << f.status().message();
}

// A copy cut short mid-scan: the whole scans are read, the tail is reported.
TEST(Dzt, APartialLastScanIsDroppedNotTheFile) {
  const DztFile full = Sample(16, 2, 10, 32);
  std::vector<std::uint8_t> b = EncodeDzt(full).value();
  b.resize(b.size() - 40);  // scan 9 of 2 x 32 16-bit samples loses 40 of its 128 bytes
  const DztFile cut = ParseDzt(b, "cut.dzt").value();
  EXPECT_EQ(cut.scans(), 9);
  EXPECT_EQ(cut.partial_scan_bytes, 88u);
  for (int s = 0; s < 9; ++s) {
    for (int k = 2; k < 32; ++k) ASSERT_EQ(cut.channels[1].At(s, k), full.channels[1].At(s, k));
  }
  EXPECT_EQ(ParseDzt(EncodeDzt(full).value(), "whole.dzt").value().partial_scan_bytes, 0u);
}

TEST(Dzt, MalformedFilesAreNamedErrors) {
  const std::vector<std::uint8_t> good = EncodeDzt(Sample(16, 1, 10, 32)).value();
  ExpectError(std::vector<std::uint8_t>(good.begin(), good.begin() + 500), "short header");
  std::vector<std::uint8_t> b = good;
  b[0] = 0x34;
  b[1] = 0x12;
  ExpectError(b, "rh_tag");
  b = good;
  b[4] = b[5] = 0;
  ExpectError(b, "rh_nsamp");
  b = good;
  b[4] = 1;
  b[5] = 0;
  ExpectError(b, "rh_nsamp");
  b = good;
  b[6] = 12;
  ExpectError(b, "rh_bits");
  b = good;
  b.resize(1024 + 31);  // less than one scan of 32 16-bit samples
  ExpectError(b, "less than one scan");
  b = good;
  b[52] = 0;
  b[53] = 0;
  ExpectError(b, "rh_nchan");
  b = good;
  b[2] = 0xff;
  b[3] = 0xff;
  ExpectError(b, "rh_data");
  b = good;
  const float nan = std::nanf("");
  std::memcpy(&b[26], &nan, 4);
  ExpectError(b, "rhf_range");
}

// Thousands of random truncations and byte flips of a valid file: the parser
// returns an error or a file, never crashes or reads out of bounds (run it
// under the asan preset to see the latter).
TEST(Dzt, FuzzedFilesNeverCrash) {
  const std::vector<std::uint8_t> good = EncodeDzt(Sample(16, 2, 12, 48)).value();
  std::mt19937 gen(12345);
  int parsed = 0, rejected = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<std::uint8_t> b = good;
    const int mode = trial % 3;
    if (mode == 0) {
      b.resize(std::uniform_int_distribution<size_t>(0, good.size())(gen));
    }
    if (mode >= 1) {
      const int flips = std::uniform_int_distribution<int>(1, 16)(gen);
      for (int i = 0; i < flips; ++i) {
        // Mostly in the header, where the fields live.
        const size_t at =
            std::uniform_int_distribution<size_t>(0, mode == 1 ? 2047 : b.size() - 1)(gen);
        b[at] = static_cast<std::uint8_t>(gen());
      }
    }
    Expected<DztFile> f = ParseDzt(b, "fuzz");
    if (f.ok()) {
      ++parsed;
      // What was read is what the file holds: every channel scans x samples,
      // and the scans, with any partial tail, fit in the bytes there are.
      size_t scan_bytes = 0;
      for (size_t c = 0; c < f->channels.size(); ++c) {
        const Radargram& r = f->channels[c];
        ASSERT_EQ(r.data.size(), static_cast<size_t>(r.samples) * r.scans);
        ASSERT_EQ(r.scans, f->channels[0].scans);
        scan_bytes += static_cast<size_t>(r.samples) * (f->headers[c].rh_bits / 8);
      }
      ASSERT_LE(scan_bytes * f->scans() + f->partial_scan_bytes, b.size());
      ASSERT_LT(f->partial_scan_bytes, scan_bytes);
    } else {
      ++rejected;
      EXPECT_FALSE(f.status().message().empty());
    }
  }
  EXPECT_GT(parsed, 0);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace trisense::core
