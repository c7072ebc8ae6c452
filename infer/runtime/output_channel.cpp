#include "infer/runtime/output_channel.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "infer/runtime/stream_source.h"

namespace stickbot::infer {

namespace {

class FdChannel : public OutputChannel {
 public:
  FdChannel(int fd, bool owns, std::string name) : fd_(fd), owns_(owns), name_(std::move(name)) {}
  ~FdChannel() override {
    if (owns_) ::close(fd_);
  }
  bool write(const char* data, size_t n) override {
    while (n > 0) {
      const ssize_t w = ::write(fd_, data, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      data += w;
      n -= size_t(w);
    }
    return true;
  }
  std::string describe() const override { return name_; }

 private:
  int fd_;
  bool owns_;
  std::string name_;
};

class UdpChannel : public OutputChannel {
 public:
  UdpChannel(const std::string& host, int port) : name_("udp://" + host + ":" + std::to_string(port)) {
    addrinfo hints{}, *res = nullptr;
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
      throw std::invalid_argument(name_ + ": cannot resolve '" + host + "'");
    addr_ = *reinterpret_cast<sockaddr_in*>(res->ai_addr);
    freeaddrinfo(res);
    addr_.sin_port = htons(uint16_t(port));
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) throw std::invalid_argument(name_ + ": cannot create a UDP socket: " + std::strerror(errno));
  }
  ~UdpChannel() override { ::close(fd_); }
  bool write(const char* data, size_t n) override {
    // a datagram per line; a peer that is not listening (ECONNREFUSED) is not fatal
    const ssize_t w = ::sendto(fd_, data, n, 0, reinterpret_cast<const sockaddr*>(&addr_), sizeof addr_);
    return w >= 0 || errno == ECONNREFUSED || errno == EINTR;
  }
  std::string describe() const override { return name_; }

 private:
  std::string name_;
  sockaddr_in addr_{};
  int fd_ = -1;
};

}  // namespace

std::unique_ptr<OutputChannel> open_output_channel(const std::string& spec) {
  if (spec.empty() || spec == "-") return std::make_unique<FdChannel>(1, false, "stdout");
  std::string host;
  int port = 0;
  if (parse_udp_address(spec, host, port)) return std::make_unique<UdpChannel>(host, port);
  const int fd = ::open(spec.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::invalid_argument(spec + ": cannot write: " + std::strerror(errno));
  return std::make_unique<FdChannel>(fd, true, spec);
}

}  // namespace stickbot::infer
