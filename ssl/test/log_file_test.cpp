// The SSL log format: round trips plain and gzipped, the index tail, a file written byte by
// byte from the format, and damaged files (cut anywhere, corrupt sizes, corrupt gzip).

#include "navbench/ssl/log_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace {

using namespace navbench::ssl;

class LogFileTest : public ::testing::Test {
 protected:
  std::string path(const std::string& name) {
    const std::string p = ::testing::TempDir() + "ssl_log_" + std::to_string(getpid()) + "_" + name;
    made_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const auto& p : made_) std::remove(p.c_str());
  }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static void spit(const std::string& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
  }
  static std::vector<SslLogRecord> records() {
    return {{1000, kLogVision2014, "abc"},
            {2000, kLogReferee2013, std::string("\0\1\2", 3)},
            {3000, kLogVision2014, ""},
            {-5, 42, std::string(70000, 'x')}};  // an unknown type is passed on
  }
  static std::vector<SslLogRecord> readAll(SslLogReader& reader) {
    std::vector<SslLogRecord> out;
    while (auto r = reader.next()) out.push_back(*r);
    return out;
  }
  static void expectSame(const std::vector<SslLogRecord>& a, const std::vector<SslLogRecord>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].receive_time_ns, b[i].receive_time_ns);
      EXPECT_EQ(a[i].type, b[i].type);
      EXPECT_EQ(a[i].payload, b[i].payload);
    }
  }
  void write(const std::string& p, bool index) {
    SslLogWriter writer(p);
    for (const auto& r : records()) ASSERT_TRUE(writer.write(r));
    if (index) {
      ASSERT_TRUE(writer.writeIndex());
    }
    ASSERT_TRUE(writer.close()) << writer.error();
  }

 private:
  std::vector<std::string> made_;
};

TEST_F(LogFileTest, TheBytesAreTheFormat) {
  const std::string p = path("bytes.log");
  {
    SslLogWriter writer(p);
    ASSERT_TRUE(writer.write({0x0102030405060708LL, kLogReferee2013, "hi"}));
  }
  const std::string expected = std::string("SSL_LOG_FILE") + std::string("\0\0\0\1", 4) +
                               std::string("\1\2\3\4\5\6\7\x08", 8) + std::string("\0\0\0\3", 4) +
                               std::string("\0\0\0\2", 4) + "hi";
  EXPECT_EQ(slurp(p), expected);
}

TEST_F(LogFileTest, RoundTripPlainAndGzipped) {
  for (const std::string name : {"plain.log", "packed.log.gz"}) {
    const std::string p = path(name);
    write(p, false);
    SslLogReader reader(p);
    ASSERT_TRUE(reader.ok()) << reader.error();
    expectSame(readAll(reader), records());
    EXPECT_TRUE(reader.warning().empty()) << reader.warning();
    EXPECT_FALSE(reader.indexed());
  }
  // The gzip magic: the .gz file is really compressed.
  EXPECT_EQ(slurp(path("packed.log.gz")).substr(0, 2), "\x1f\x8b");
}

TEST_F(LogFileTest, TheIndexTail) {
  const std::string p = path("indexed.log");
  write(p, true);
  const std::string bytes = slurp(p);
  ASSERT_GE(bytes.size(), 15U);
  EXPECT_EQ(bytes.substr(bytes.size() - 7), "INDEXED");
  // Before the marker: the index record's own length (16 + 4 offsets * 8 + 8 + 7 = 63).
  std::uint64_t own = 0;
  for (int i = 0; i < 8; ++i)
    own = (own << 8) | static_cast<unsigned char>(bytes[bytes.size() - 15 + i]);
  EXPECT_EQ(own, 63U);
  SslLogReader reader(p);
  expectSame(readAll(reader), records());
  EXPECT_TRUE(reader.warning().empty()) << reader.warning();
  ASSERT_TRUE(reader.indexed());
  // Offsets: after the 16-byte header, each record is 16 bytes + its payload.
  EXPECT_EQ(reader.index(), (std::vector<std::int64_t>{16, 35, 54, 70}));
}

TEST_F(LogFileTest, CutAnywhereGivesThePrefixAndOneWarning) {
  const std::string whole = path("whole.log");
  write(whole, true);
  const std::string bytes = slurp(whole);
  const std::size_t ends[] = {16, 35, 54, 70, bytes.size() - 63};  // record boundaries
  for (std::size_t n = 16; n < bytes.size(); n += (n < 200 ? 1 : 997)) {
    const std::string p = path("cut.log");
    spit(p, bytes.substr(0, n));
    SslLogReader reader(p);
    ASSERT_TRUE(reader.ok());
    const auto got = readAll(reader);
    std::size_t complete = 0;
    while (complete + 1 < std::size(ends) && ends[complete + 1] <= n) ++complete;
    EXPECT_EQ(got.size(), complete) << "cut at " << n;
    // A cut exactly between two records is a clean end; anything else is damage.
    const bool boundary = std::find(std::begin(ends), std::end(ends), n) != std::end(ends);
    EXPECT_EQ(reader.warning().empty(), boundary) << "cut at " << n << ": " << reader.warning();
  }
}

TEST_F(LogFileTest, CorruptHeadersAndTails) {
  const std::string good = path("good.log");
  write(good, true);
  const std::string bytes = slurp(good);
  auto damaged = [&](std::size_t at, const std::string& with) {
    std::string b = bytes;
    b.replace(at, with.size(), with);
    const std::string p = path("bad.log");
    spit(p, b);
    SslLogReader reader(p);
    const auto got = readAll(reader);
    return std::make_pair(got.size(), reader.warning());
  };
  auto [n1, w1] = damaged(35 + 12, std::string("\x7f\xff\xff\xff", 4));  // 2nd record's size
  EXPECT_EQ(n1, 1U);
  EXPECT_NE(w1.find("corrupt record header"), std::string::npos) << w1;
  auto [n2, w2] = damaged(54 + 8, std::string("\xff\xff\xff\xff", 4));  // negative type
  EXPECT_EQ(n2, 2U);
  EXPECT_FALSE(w2.empty());
  auto [n3, w3] = damaged(bytes.size() - 3, "XXX");  // INDEXED -> INDEXXX
  EXPECT_EQ(n3, 4U);
  EXPECT_NE(w3.find("INDEXED"), std::string::npos) << w3;
  for (const std::string& header :
       {std::string("NOT_A_LOG..."), std::string("SSL_LOG_FILE\0\0\0\2", 16)}) {
    const std::string p = path("header.log");
    spit(p, header + bytes.substr(16));
    SslLogReader reader(p);
    EXPECT_FALSE(reader.ok());
    EXPECT_FALSE(reader.next());
  }
  SslLogReader missing(path("does-not-exist.log"));
  EXPECT_FALSE(missing.ok());
}

TEST_F(LogFileTest, DamagedGzipGivesThePrefixAndOneWarning) {
  const std::string whole = path("whole.log.gz");
  {
    SslLogWriter writer(whole);
    for (int i = 0; i < 2000; ++i) {
      ASSERT_TRUE(
          writer.write({i, kLogVision2014, std::string(100, static_cast<char>('a' + i % 26))}));
    }
  }
  const std::string bytes = slurp(whole);
  for (std::size_t n : {bytes.size() / 3, bytes.size() / 2, bytes.size() - 4}) {
    const std::string p = path("cut.log.gz");
    spit(p, bytes.substr(0, n));
    SslLogReader reader(p);
    const auto got = readAll(reader);
    // Cut in the trailer, every record may still be whole; the stream is damaged all the same.
    EXPECT_LE(got.size(), 2000U);
    if (n < bytes.size() / 2 + 1) {
      EXPECT_LT(got.size(), 2000U);
    }
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_EQ(got[i].receive_time_ns, static_cast<std::int64_t>(i));
    EXPECT_FALSE(reader.warning().empty()) << "cut at " << n;
  }
  std::mt19937 rng(15);
  for (int trial = 0; trial < 20; ++trial) {
    std::string b = bytes;
    for (int k = 0; k < 8; ++k) b[20 + rng() % (b.size() - 40)] = static_cast<char>(rng());
    const std::string p = path("flipped.log.gz");
    spit(p, b);
    SslLogReader reader(p);
    const auto got = readAll(reader);
    // zlib notices (CRC or stream error) at the latest at the end: never all records clean.
    EXPECT_FALSE(got.size() == 2000U && reader.warning().empty());
  }
}

TEST_F(LogFileTest, RandomBytesAfterAValidHeaderNeverCrash) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::string b = std::string("SSL_LOG_FILE") + std::string("\0\0\0\1", 4);
    const std::size_t n = rng() % 300;
    for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<char>(rng()));
    const std::string p = path("random.log");
    spit(p, b);
    SslLogReader reader(p);
    readAll(reader);
    if (n > 0) {
      EXPECT_FALSE(reader.warning().empty() && reader.recordsRead() == 0 && !reader.indexed());
    }
  }
}

}  // namespace
