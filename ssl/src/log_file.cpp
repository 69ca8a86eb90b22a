#include "navbench/ssl/log_file.hpp"

#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace navbench::ssl {

namespace {

constexpr char kMagic[] = "SSL_LOG_FILE";
constexpr std::size_t kMagicBytes = 12;
constexpr std::int32_t kVersion = 1;
constexpr char kIndexMarker[] = "INDEXED";
constexpr std::size_t kMarkerBytes = 7;
constexpr std::size_t kRecordHeaderBytes = 16;

std::uint64_t readBig(const unsigned char* p, int bytes) {
  std::uint64_t value = 0;
  for (int i = 0; i < bytes; ++i) value = (value << 8) | p[i];
  return value;
}

void writeBig(std::string& out, std::uint64_t value, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) {
    out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
  }
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

struct SslLogReader::File {
  gzFile gz = nullptr;
};

struct SslLogWriter::File {
  gzFile gz = nullptr;
};

SslLogReader::SslLogReader(const std::string& path) : file_(new File), path_(path) {
  file_->gz = gzopen(path.c_str(), "rb");
  if (file_->gz == nullptr) {
    error_ = "cannot open " + path + ": " + std::strerror(errno);
    return;
  }
  gzbuffer(file_->gz, 1 << 16);
  unsigned char header[kMagicBytes + 4];
  const int got = gzread(file_->gz, header, sizeof header);
  if (got != static_cast<int>(sizeof header) || std::memcmp(header, kMagic, kMagicBytes) != 0) {
    error_ = path + " is no SSL log file (it does not start with SSL_LOG_FILE and a version)";
    return;
  }
  const auto version = static_cast<std::int32_t>(readBig(header + kMagicBytes, 4));
  if (version != kVersion) {
    error_ = path + " is an SSL log of version " + std::to_string(version) + "; only 1 is known";
    return;
  }
  offset_ = static_cast<std::int64_t>(sizeof header);
}

SslLogReader::~SslLogReader() {
  if (file_->gz != nullptr) gzclose(file_->gz);
}

void SslLogReader::damaged(const std::string& what) {
  done_ = true;
  warning_ = path_ + ": " + what + " at byte " + std::to_string(offset_) + " (after " +
             std::to_string(records_) + " records); the rest of the file is not read";
}

bool SslLogReader::read(void* out, std::size_t size, const char* what, bool end_allowed) {
  const int got = gzread(file_->gz, out, static_cast<unsigned>(size));
  int errnum = Z_OK;
  const char* message = gzerror(file_->gz, &errnum);
  if (got == static_cast<int>(size)) {
    offset_ += got;
    return true;
  }
  if (got < 0 || (errnum != Z_OK && errnum != Z_BUF_ERROR)) {
    damaged(std::string("corrupt gzip data (") + message + ")");
  } else if (got == 0 && end_allowed && errnum == Z_OK) {
    done_ = true;  // a clean end between two records
  } else if (errnum == Z_BUF_ERROR) {
    offset_ += got > 0 ? got : 0;
    damaged(std::string("the gzip stream ends early, in ") + what);
  } else {
    offset_ += got;
    damaged(std::string("the file is cut short in ") + what);
  }
  return false;
}

std::optional<SslLogRecord> SslLogReader::next() {
  if (!ok() || done_) return std::nullopt;
  unsigned char header[kRecordHeaderBytes];
  if (!read(header, sizeof header, "a record header", true)) return std::nullopt;
  SslLogRecord record;
  record.receive_time_ns = static_cast<std::int64_t>(readBig(header, 8));
  record.type = static_cast<std::int32_t>(readBig(header + 8, 4));
  const auto size = static_cast<std::int32_t>(readBig(header + 12, 4));
  if (record.type < 0 || record.type > kMaxLogType || size < 0 || size > kMaxLogRecordBytes) {
    offset_ -= static_cast<std::int64_t>(sizeof header);
    damaged("a corrupt record header (type " + std::to_string(record.type) + ", size " +
            std::to_string(size) + ")");
    return std::nullopt;
  }
  record.payload.resize(static_cast<std::size_t>(size));
  if (size > 0 && !read(record.payload.data(), record.payload.size(), "a record payload", false)) {
    return std::nullopt;
  }
  if (record.type == kLogIndex2021) {
    if (readIndex(record.payload)) {
      done_ = true;
      char extra = 0;
      if (gzread(file_->gz, &extra, 1) > 0) damaged("data after the index");
    }
    return std::nullopt;
  }
  ++records_;
  return record;
}

bool SslLogReader::readIndex(const std::string& payload) {
  const std::size_t n = payload.size();
  if (n < 8 + kMarkerBytes || (n - 8 - kMarkerBytes) % 8 != 0 ||
      payload.compare(n - kMarkerBytes, kMarkerBytes, kIndexMarker) != 0) {
    damaged("an index record without the INDEXED tail");
    return false;
  }
  const auto* bytes = reinterpret_cast<const unsigned char*>(payload.data());
  const auto own_length = static_cast<std::int64_t>(readBig(bytes + n - kMarkerBytes - 8, 8));
  if (own_length != static_cast<std::int64_t>(kRecordHeaderBytes + n)) {
    damaged("an index whose length field says " + std::to_string(own_length) + " bytes, not " +
            std::to_string(kRecordHeaderBytes + n));
    return false;
  }
  for (std::size_t at = 0; at + 8 + kMarkerBytes < n; at += 8) {
    index_.push_back(static_cast<std::int64_t>(readBig(bytes + at, 8)));
  }
  indexed_ = true;
  return true;
}

SslLogWriter::SslLogWriter(const std::string& path) : file_(new File), path_(path) {
  // "T": zlib writes the plain format, so both kinds of file go through one interface.
  file_->gz = gzopen(path.c_str(), endsWith(path, ".gz") ? "wb" : "wbT");
  if (file_->gz == nullptr) {
    throw std::runtime_error("cannot create " + path + ": " + std::strerror(errno));
  }
  std::string header(kMagic, kMagicBytes);
  writeBig(header, kVersion, 4);
  if (!put(header.data(), header.size())) throw std::runtime_error(error_);
}

SslLogWriter::~SslLogWriter() { close(); }

bool SslLogWriter::put(const void* data, std::size_t size) {
  if (file_->gz == nullptr) {
    error_ = path_ + " is closed";
    return false;
  }
  if (size > 0 && gzwrite(file_->gz, data, static_cast<unsigned>(size)) != static_cast<int>(size)) {
    int errnum = Z_OK;
    error_ = "cannot write " + path_ + ": " + gzerror(file_->gz, &errnum);
    return false;
  }
  offset_ += static_cast<std::int64_t>(size);
  return true;
}

bool SslLogWriter::write(const SslLogRecord& record) {
  if (indexed_) {
    error_ = path_ + " has its index already; no record may follow it";
    return false;
  }
  offsets_.push_back(offset_);
  std::string header;
  writeBig(header, static_cast<std::uint64_t>(record.receive_time_ns), 8);
  writeBig(header, static_cast<std::uint32_t>(record.type), 4);
  writeBig(header, static_cast<std::uint32_t>(record.payload.size()), 4);
  return put(header.data(), header.size()) && put(record.payload.data(), record.payload.size());
}

bool SslLogWriter::writeIndex() {
  SslLogRecord index;
  index.receive_time_ns = 0;
  index.type = kLogIndex2021;
  for (std::int64_t offset : offsets_)
    writeBig(index.payload, static_cast<std::uint64_t>(offset), 8);
  const std::size_t size = index.payload.size() + 8 + kMarkerBytes;
  writeBig(index.payload, kRecordHeaderBytes + size, 8);
  index.payload += kIndexMarker;
  const bool written = write(index);
  offsets_.pop_back();  // the index is no record of its own list
  indexed_ = true;
  return written;
}

bool SslLogWriter::close() {
  if (file_->gz == nullptr) return error_.empty();
  const int status = gzclose(file_->gz);
  file_->gz = nullptr;
  if (status != Z_OK && error_.empty()) error_ = "cannot finish " + path_;
  return error_.empty();
}

}  // namespace navbench::ssl
