#pragma once
// A small ArduPilot DataFlash writer for the tests (the Python one: python/tests/
// dataflash_writer.py): FMT messages declaring each type, then messages packed little-endian.
// Values are given as the decoded numbers; c/C/e/E are stored × 100, L × 1e7.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace jaia_aie::test {

class DataFlashWriter {
 public:
  DataFlashWriter() { define(128, "FMT", "BBnNZ", "Type,Length,Name,Format,Columns"); }

  /// Declares `type`; returns the message length (header included).
  int define(int type, const std::string& name, const std::string& format,
             const std::string& labels) {
    int length = 3;
    for (const char c : format) length += size(c);
    formats_[type] = format;
    header(128);
    byte(type);
    byte(length);
    text(name, 4);
    text(format, 16);
    text(labels, 64);
    return length;
  }

  /// A message of `type` with its fields (text fields from `texts`, in order).
  void write(int type, const std::vector<double>& values,
             const std::vector<std::string>& texts = {}) {
    header(type);
    std::size_t v = 0, t = 0;
    for (const char c : formats_[type]) {
      if (c == 'n' || c == 'N' || c == 'Z') {
        text(t < texts.size() ? texts[t++] : std::string(), static_cast<std::size_t>(size(c)));
        continue;
      }
      const double x = v < values.size() ? values[v++] : 0.0;
      switch (c) {
        case 'b':
        case 'B':
        case 'M':
          integer(std::llround(x), 1);
          break;
        case 'h':
        case 'H':
          integer(std::llround(x), 2);
          break;
        case 'c':
        case 'C':
          integer(std::llround(x * 100), 2);
          break;
        case 'i':
        case 'I':
          integer(std::llround(x), 4);
          break;
        case 'e':
        case 'E':
          integer(std::llround(x * 100), 4);
          break;
        case 'L':
          integer(std::llround(x * 1e7), 4);
          break;
        case 'q':
        case 'Q':
          integer(std::llround(x), 8);
          break;
        case 'f': {
          const float f = static_cast<float>(x);
          raw(&f, 4);
          break;
        }
        case 'd':
          raw(&x, 8);
          break;
        default:
          break;
      }
    }
  }

  void bytes(const std::string& junk) { data_ += junk; }
  const std::string& data() const { return data_; }

  static int size(char c) {
    switch (c) {
      case 'b':
      case 'B':
      case 'M':
        return 1;
      case 'h':
      case 'H':
      case 'c':
      case 'C':
      case 'g':
        return 2;
      case 'i':
      case 'I':
      case 'e':
      case 'E':
      case 'L':
      case 'f':
      case 'n':
        return 4;
      case 'd':
      case 'q':
      case 'Q':
        return 8;
      case 'N':
        return 16;
      default:
        return 64;  // Z, a
    }
  }

 private:
  void header(int type) {
    byte(0xA3);
    byte(0x95);
    byte(type);
  }
  void byte(int b) { data_ += static_cast<char>(static_cast<unsigned char>(b)); }
  void integer(long long value, int n) {
    for (int i = 0; i < n; ++i)
      byte(static_cast<int>((static_cast<unsigned long long>(value) >> (8 * i)) & 0xff));
  }
  void raw(const void* p, std::size_t n) { data_.append(static_cast<const char*>(p), n); }
  void text(const std::string& s, std::size_t n) {
    std::string padded = s.substr(0, n);
    padded.resize(n, '\0');
    data_ += padded;
  }

  std::string formats_[256];
  std::string data_;
};

/// The layouts the tests use (ArduRover 4.x's, with ATT's Yaw as `att_yaw` says).
struct DataFlashTypes {
  static constexpr int kParm = 129, kGps = 130, kAtt = 131, kRcou = 132;
};

inline void define_boat_types(DataFlashWriter& w, const std::string& att_format = "QccccCCCCB") {
  w.define(DataFlashTypes::kParm, "PARM", "QNff", "TimeUS,Name,Value,Default");
  w.define(DataFlashTypes::kGps, "GPS", "QBBIHBcLLeffffB",
           "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U");
  w.define(DataFlashTypes::kAtt, "ATT", att_format,
           "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,ErrRP,ErrYaw,AEKF");
  w.define(DataFlashTypes::kRcou, "RCOU", "QHHHHHHHHHHHHHH",
           "TimeUS,C1,C2,C3,C4,C5,C6,C7,C8,C9,C10,C11,C12,C13,C14");
}

}  // namespace jaia_aie::test
