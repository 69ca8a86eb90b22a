#pragma once
// The league's log file format (the SSL log recorder and player), read and written as a
// stream, plain or gzipped (zlib reads both transparently; a name ending in .gz is written
// gzipped).
//
//   "SSL_LOG_FILE" (12 ASCII bytes), int32 version = 1
//   records: int64 receive time (ns), int32 message type, int32 size, `size` payload bytes
//   all integers big-endian
//   types: 0 blank, 1 unknown, 2 SSL-Vision 2010, 3 Referee 2013, 4 SSL-Vision 2014
//          (SSL_WrapperPacket), 5 tracker 2020, 6 index 2021
//   optional index, the last record: type 6, receive time 0, payload = int64 file offset of
//          every earlier record, then int64 the index record's own length (16 + size), then
//          "INDEXED" (7 bytes) -- so a file's last bytes say whether it is indexed.
//
// A damaged file (cut short, corrupt gzip, an impossible size or type, a bad index) yields
// the records before the damage, then no more, and one warning saying where; never a crash.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace navbench::ssl {

enum SslLogType : std::int32_t {
  kLogBlank = 0,
  kLogUnknown = 1,
  kLogVision2010 = 2,
  kLogReferee2013 = 3,
  kLogVision2014 = 4,
  kLogTracker2020 = 5,
  kLogIndex2021 = 6,
};

struct SslLogRecord {
  std::int64_t receive_time_ns = 0;
  std::int32_t type = kLogUnknown;
  std::string payload;
};

/// Larger records than this are taken for corruption (UDP packets are below 64 KiB).
constexpr std::int32_t kMaxLogRecordBytes = 16 << 20;
/// Types above this are taken for corruption; 7..kMaxLogType are passed on as unknown.
constexpr std::int32_t kMaxLogType = 1000;

class SslLogReader {
 public:
  /// Opens `path`; error() says why when it cannot be read as an SSL log at all.
  explicit SslLogReader(const std::string& path);
  ~SslLogReader();
  SslLogReader(const SslLogReader&) = delete;
  SslLogReader& operator=(const SslLogReader&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  /// The next record; nullopt at the end, after the index, or at damage (see warning()).
  /// The index record itself is consumed, not returned.
  std::optional<SslLogRecord> next();

  /// Empty, or one line saying what was damaged where (byte offset in the uncompressed
  /// stream) and how many records were read before it.
  const std::string& warning() const { return warning_; }
  bool indexed() const { return indexed_; }
  /// The index's record offsets (empty for a file without one).
  const std::vector<std::int64_t>& index() const { return index_; }
  std::int64_t recordsRead() const { return records_; }

 private:
  // false at a clean end or damage
  bool read(void* out, std::size_t size, const char* what, bool end_allowed);
  void damaged(const std::string& what);
  bool readIndex(const std::string& payload);

  struct File;
  std::unique_ptr<File> file_;
  std::string path_;
  std::string error_;
  std::string warning_;
  bool done_ = false;
  bool indexed_ = false;
  std::vector<std::int64_t> index_;
  std::int64_t offset_ = 0;
  std::int64_t records_ = 0;
};

class SslLogWriter {
 public:
  /// Creates `path` (gzipped when it ends in .gz); throws std::runtime_error if it cannot.
  explicit SslLogWriter(const std::string& path);
  ~SslLogWriter();
  SslLogWriter(const SslLogWriter&) = delete;
  SslLogWriter& operator=(const SslLogWriter&) = delete;

  /// false on a write error (error() says which).
  bool write(const SslLogRecord& record);
  /// Appends the index of every record written so far; the file takes no more records.
  bool writeIndex();
  /// Flushes and closes (also done by the destructor); false on a write error.
  bool close();
  const std::string& error() const { return error_; }

 private:
  bool put(const void* data, std::size_t size);

  struct File;
  std::unique_ptr<File> file_;
  std::string path_;
  std::string error_;
  std::vector<std::int64_t> offsets_;
  std::int64_t offset_ = 0;
  bool indexed_ = false;
};

}  // namespace navbench::ssl
