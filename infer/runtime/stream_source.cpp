#include "infer/runtime/stream_source.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace stickbot::infer {

namespace {

constexpr size_t kMaxLine = 1 << 20;

// Waits for fd to be readable; -1 timeout = forever. Returns 1 ready, 0 timeout, -1 EINTR.
int wait_readable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout_s < 0 ? -1 : int(std::min(timeout_s * 1000.0, 3.6e6));
  const int r = ::poll(&p, 1, ms);
  if (r < 0) return errno == EINTR ? -1 : 1;  // other errors: let read() report them
  return r;
}

class FdLineSource : public StreamSource {
 public:
  FdLineSource(int fd, bool owns, std::string name, bool live)
      : fd_(fd), owns_(owns), name_(std::move(name)), live_(live), buf_(2 * kMaxLine + 1) {}
  ~FdLineSource() override {
    if (owns_) ::close(fd_);
  }
  bool live() const override { return live_; }
  std::string describe() const override { return name_; }

  ReadStatus next(double timeout_s, const char*& begin, const char*& end) override {
    for (;;) {
      // a complete line in the buffer?
      char* nl = static_cast<char*>(std::memchr(buf_.data() + pos_, '\n', len_ - pos_));
      if (nl) {
        const size_t start = pos_;
        pos_ = size_t(nl - buf_.data()) + 1;
        if (skipping_) {
          skipping_ = false;
          continue;
        }
        begin = buf_.data() + start;
        end = nl;
        return ReadStatus::Frame;
      }
      if (eof_) {
        if (pos_ < len_ && !skipping_) {  // a last line without newline
          begin = buf_.data() + pos_;
          end = buf_.data() + len_;
          pos_ = len_;
          return ReadStatus::Frame;
        }
        return ReadStatus::End;
      }
      // compact, and skip over a line that is too long
      if (pos_ > 0) {
        std::memmove(buf_.data(), buf_.data() + pos_, len_ - pos_);
        len_ -= pos_;
        pos_ = 0;
      }
      if (len_ >= kMaxLine) {
        len_ = 0;
        const bool first = !skipping_;
        skipping_ = true;
        if (first) return ReadStatus::TooLong;
      }
      if (live_) {
        const int w = wait_readable(fd_, timeout_s);
        if (w == 0) return ReadStatus::Timeout;
        if (w < 0) return ReadStatus::Interrupted;
      }
      const ssize_t n = ::read(fd_, buf_.data() + len_, buf_.size() - 1 - len_);
      if (n < 0) {
        if (errno == EINTR) return ReadStatus::Interrupted;
        if (errno == EAGAIN) continue;
        eof_ = true;
        continue;
      }
      if (n == 0) eof_ = true;
      len_ += size_t(n);
    }
  }

 private:
  int fd_;
  bool owns_;
  std::string name_;
  bool live_;
  std::vector<char> buf_;
  size_t pos_ = 0, len_ = 0;
  bool eof_ = false, skipping_ = false;
};

class UdpSource : public StreamSource {
 public:
  UdpSource(const std::string& host, int port, bool latest_only)
      : name_("udp://" + host + ":" + std::to_string(port)), latest_only_(latest_only), buf_(65536 + 1) {
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
      throw std::invalid_argument(name_ + ": cannot resolve '" + host + "'");
    sockaddr_in addr = *reinterpret_cast<sockaddr_in*>(res->ai_addr);
    freeaddrinfo(res);
    if ((ntohl(addr.sin_addr.s_addr) >> 24) != 127)
      throw std::invalid_argument(name_ + ": the input socket binds to the loopback interface only (127.0.0.1)");
    addr.sin_port = htons(uint16_t(port));
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) throw std::invalid_argument(name_ + ": cannot create a UDP socket: " + std::strerror(errno));
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      const std::string why = std::strerror(errno);
      ::close(fd_);
      throw std::invalid_argument(name_ + ": cannot bind: " + why);
    }
  }
  ~UdpSource() override { ::close(fd_); }
  long dropped() const override { return dropped_; }
  std::string describe() const override { return name_; }

  ReadStatus next(double timeout_s, const char*& begin, const char*& end) override {
    const int w = wait_readable(fd_, timeout_s);
    if (w == 0) return ReadStatus::Timeout;
    if (w < 0) return ReadStatus::Interrupted;
    ssize_t n = ::recv(fd_, buf_.data(), buf_.size() - 1, 0);
    if (n < 0) return errno == EINTR ? ReadStatus::Interrupted : ReadStatus::Timeout;
    if (latest_only_)
      for (;;) {  // newer datagrams already waiting: keep only the newest
        const ssize_t m = ::recv(fd_, buf_.data(), buf_.size() - 1, MSG_DONTWAIT);
        if (m < 0) break;
        n = m;
        ++dropped_;
      }
    size_t len = size_t(n);
    if (len == buf_.size() - 1) return ReadStatus::TooLong;
    while (len > 0 && (buf_[len - 1] == '\n' || buf_[len - 1] == '\r')) --len;
    begin = buf_.data();
    end = buf_.data() + len;
    return ReadStatus::Frame;
  }

 private:
  std::string name_;
  bool latest_only_;
  std::vector<char> buf_;
  int fd_ = -1;
  long dropped_ = 0;
};

class DirectorySource : public StreamSource {
 public:
  explicit DirectorySource(const std::string& dir) : name_(dir), buf_(kMaxLine) {
    namespace fs = std::filesystem;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".json") files_.push_back(e.path().string());
    std::sort(files_.begin(), files_.end());
    if (files_.empty()) throw std::invalid_argument(dir + ": no .json files (expected OpenPose --write_json output)");
  }
  bool live() const override { return false; }
  std::string describe() const override { return name_ + " (" + std::to_string(files_.size()) + " OpenPose files)"; }

  ReadStatus next(double, const char*& begin, const char*& end) override {
    if (next_ >= files_.size()) return ReadStatus::End;
    const std::string& path = files_[next_++];
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) {  // vanished: an empty document, rejected by the parser
      begin = end = buf_.data();
      return ReadStatus::Frame;
    }
    size_t len = 0;
    for (;;) {
      const ssize_t n = ::read(fd, buf_.data() + len, buf_.size() - len);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      len += size_t(n);
      if (len == buf_.size()) {
        ::close(fd);
        return ReadStatus::TooLong;
      }
    }
    ::close(fd);
    begin = buf_.data();
    end = buf_.data() + len;
    return ReadStatus::Frame;
  }

 private:
  std::string name_;
  std::vector<std::string> files_;
  std::vector<char> buf_;
  size_t next_ = 0;
};

}  // namespace

bool parse_udp_address(const std::string& spec, std::string& host, int& port) {
  const std::string p = "udp://";
  if (spec.compare(0, p.size(), p) != 0) return false;
  const std::string rest = spec.substr(p.size());
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos || colon == 0) throw std::invalid_argument(spec + ": expected udp://HOST:PORT");
  host = rest.substr(0, colon);
  const std::string ps = rest.substr(colon + 1);
  char* stop = nullptr;
  const long v = std::strtol(ps.c_str(), &stop, 10);
  if (ps.empty() || *stop || v < 1 || v > 65535) throw std::invalid_argument(spec + ": bad port '" + ps + "'");
  port = int(v);
  return true;
}

std::unique_ptr<StreamSource> open_stream_source(const std::string& spec, bool latest_only) {
  if (spec.empty() || spec == "-") {
    struct stat st;
    const bool regular = fstat(0, &st) == 0 && S_ISREG(st.st_mode);
    return std::make_unique<FdLineSource>(0, false, "stdin", !regular);
  }
  std::string host;
  int port = 0;
  if (parse_udp_address(spec, host, port)) return std::make_unique<UdpSource>(host, port, latest_only);
  struct stat st;
  if (::stat(spec.c_str(), &st) != 0) throw std::invalid_argument(spec + ": no such input file or folder");
  if (S_ISDIR(st.st_mode)) return std::make_unique<DirectorySource>(spec);
  const int fd = ::open(spec.c_str(), O_RDONLY);
  if (fd < 0) throw std::invalid_argument(spec + ": cannot open: " + std::strerror(errno));
  return std::make_unique<FdLineSource>(fd, true, spec, !S_ISREG(st.st_mode));  // a FIFO is live
}

}  // namespace stickbot::infer
