#pragma once
// The protobuf wire format, written out by hand for the tests that pin field numbers: each
// helper emits one field as the format defines it (key = field << 3 | wire type, base-128
// varints, little-endian fixed32/fixed64, length-delimited bytes). Field numbers come from
// the test as literals, never from generated code, so a renumbered .proto cannot pass.

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <string>

namespace wire {

enum Type { kVarint = 0, kFixed64 = 1, kLen = 2, kFixed32 = 5 };

inline std::string varint(std::uint64_t value) {
  std::string out;
  do {
    std::uint8_t byte = value & 0x7F;
    value >>= 7;
    if (value != 0) byte |= 0x80;
    out.push_back(static_cast<char>(byte));
  } while (value != 0);
  return out;
}

inline std::string key(int field, Type type) {
  return varint((static_cast<std::uint64_t>(field) << 3) | type);
}

inline std::string u(int field, std::uint64_t value) { return key(field, kVarint) + varint(value); }

/// int32 / int64 fields: negative numbers are 10-byte two's complement varints.
inline std::string i(int field, std::int64_t value) {
  return key(field, kVarint) + varint(static_cast<std::uint64_t>(value));
}

/// sint64 fields: zigzag.
inline std::string s(int field, std::int64_t value) {
  return key(field, kVarint) +
         varint((static_cast<std::uint64_t>(value) << 1) ^ static_cast<std::uint64_t>(value >> 63));
}

inline std::string f(int field, float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, 4);
  std::string out = key(field, kFixed32);
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xFF));
  return out;
}

inline std::string d(int field, double value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, 8);
  std::string out = key(field, kFixed64);
  for (int b = 0; b < 8; ++b) out.push_back(static_cast<char>((bits >> (8 * b)) & 0xFF));
  return out;
}

inline std::string len(int field, const std::string& payload) {
  return key(field, kLen) + varint(payload.size()) + payload;
}

inline std::string packed(int field, std::initializer_list<std::uint64_t> values) {
  std::string payload;
  for (std::uint64_t v : values) payload += varint(v);
  return len(field, payload);
}

inline std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (unsigned char c : bytes) {
    out.push_back(digits[c >> 4]);
    out.push_back(digits[c & 0xF]);
  }
  return out;
}

}  // namespace wire
