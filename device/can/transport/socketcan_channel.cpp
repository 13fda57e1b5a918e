#include "device/can/transport/socketcan_channel.h"

#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <net/if_arp.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <system_error>
#include <utility>

namespace hybridarm::device::can {
namespace {

static_assert(sizeof(can_frame) == 16, "linux/can.h: struct can_frame is 16 bytes on the wire");
static_assert(CAN_MAX_DLEN == 8);

std::int64_t monotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string errnoText(int err) { return std::strerror(err); }

std::string openError(const std::string& interface, const std::string& cause) {
  return "cannot open CAN interface '" + interface + "': " + cause;
}

// The CAN-less checks run over an AF_INET (or, failing that, AF_UNIX) datagram socket: the SIOCGIF*
// ioctls are served by the generic netdevice code, so they work on a kernel without AF_CAN.
int ioctlSocket() noexcept {
  int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (s < 0) s = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  return s;
}

bool setIntOption(int fd, int level, int option, int value) noexcept {
  return ::setsockopt(fd, level, option, &value, sizeof(value)) == 0;
}

}  // namespace

bool encodeKernelFrame(const CanFrame& frame, void* out16) noexcept {
  if (frame.dlc > CAN_MAX_DLEN) return false;
  can_frame raw{};
  if ((frame.flags & CanFrame::kError) != 0) {
    if ((frame.id & ~CAN_ERR_MASK) != 0) return false;
    raw.can_id = frame.id | CAN_ERR_FLAG;
  } else if ((frame.flags & CanFrame::kExtended) != 0) {
    if ((frame.id & ~CAN_EFF_MASK) != 0) return false;
    raw.can_id = frame.id | CAN_EFF_FLAG;
  } else {
    if ((frame.id & ~CAN_SFF_MASK) != 0) return false;
    raw.can_id = frame.id;
  }
  if ((frame.flags & CanFrame::kRemote) != 0) raw.can_id |= CAN_RTR_FLAG;
  raw.len = frame.dlc;
  // A remote frame carries no data on the wire; its DLC only states the length asked for.
  if ((frame.flags & CanFrame::kRemote) == 0) {
    std::copy_n(frame.data.begin(), frame.dlc, std::begin(raw.data));
  }
  std::memcpy(out16, &raw, sizeof(raw));
  return true;
}

bool decodeKernelFrame(const void* in16, CanFrame& out) noexcept {
  can_frame raw{};
  std::memcpy(&raw, in16, sizeof(raw));
  if (raw.len > CAN_MAX_DLEN) return false;
  out.flags = 0;
  if ((raw.can_id & CAN_ERR_FLAG) != 0) {
    out.flags |= CanFrame::kError;
    out.id = raw.can_id & CAN_ERR_MASK;
  } else if ((raw.can_id & CAN_EFF_FLAG) != 0) {
    out.flags |= CanFrame::kExtended;
    out.id = raw.can_id & CAN_EFF_MASK;
  } else {
    out.id = raw.can_id & CAN_SFF_MASK;
  }
  if ((raw.can_id & CAN_RTR_FLAG) != 0 && (out.flags & CanFrame::kError) == 0) {
    out.flags |= CanFrame::kRemote;
  }
  out.dlc = raw.len;
  out.data.fill(0);
  if ((out.flags & CanFrame::kRemote) == 0)
    std::copy_n(std::begin(raw.data), raw.len, out.data.begin());
  return true;
}

std::optional<std::string> canInterfaceProblem(const std::string& interface) {
  const std::string quoted = "'" + interface + "'";
  if (interface.empty()) return std::string("'' is not an interface name (it is empty)");
  if (interface.size() >= IFNAMSIZ) {
    return quoted + " is not an interface name (longer than " + std::to_string(IFNAMSIZ - 1) +
           " characters)";
  }
  if (::if_nametoindex(interface.c_str()) == 0) {
    const int err = errno;
    if (err == ENODEV || err == ENXIO) {
      return quoted +
             " does not exist (see `ip link show`; for a virtual bus: " + "`ip link add dev " +
             interface + " type vcan`)";
    }
    return quoted + " cannot be looked up: " + errnoText(err);
  }
  const int s = ioctlSocket();
  if (s < 0) return quoted + " cannot be inspected: " + errnoText(errno);
  ifreq req{};
  std::memcpy(req.ifr_name, interface.c_str(), interface.size() + 1);
  std::optional<std::string> problem;
  if (::ioctl(s, SIOCGIFHWADDR, &req) == 0 && req.ifr_hwaddr.sa_family != ARPHRD_CAN) {
    problem = quoted + " is not a CAN interface (link type " +
              std::to_string(req.ifr_hwaddr.sa_family) + ", CAN is " + std::to_string(ARPHRD_CAN) +
              ")";
  } else if (::ioctl(s, SIOCGIFFLAGS, &req) != 0) {
    problem = quoted + " cannot be inspected: " + errnoText(errno);
  } else if ((req.ifr_flags & IFF_UP) == 0) {
    problem = quoted + " is down (bring it up: `ip link set " + interface +
              " up type can bitrate <bit/s>`, or `ip link set " + interface + " up` for vcan)";
  }
  ::close(s);
  return problem;
}

namespace {

/// Why socket(PF_CAN, SOCK_RAW, CAN_RAW) failed with `err`, in words an engineer can act on.
std::string socketProblem(int err) {
  if (err == EAFNOSUPPORT) {
    return "this kernel has no SocketCAN support (AF_CAN is missing; load the 'can' and 'can_raw' "
           "modules: `modprobe can can_raw`)";
  }
  if (err == EPROTONOSUPPORT) {
    return "this kernel has AF_CAN but no raw CAN sockets (load the 'can_raw' module: `modprobe "
           "can_raw`)";
  }
  if (err == EACCES || err == EPERM) {
    return "permission denied creating a raw CAN socket (" + errnoText(err) + ")";
  }
  return "socket(PF_CAN, SOCK_RAW, CAN_RAW) failed: " + errnoText(err);
}

/// Sets the filters and the socket options; the step that failed (errno set), or nullptr.
const char* applyOptions(int fd, const SocketCanOptions& options) {
  std::vector<can_filter> filters;
  filters.reserve(options.filters.size());
  for (const CanFilter& f : options.filters) {
    // CAN_EFF_FLAG in the mask keeps standard and extended filters apart; RTR is left unmasked so
    // a node's data and remote frames both pass.
    const canid_t id_mask = f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
    filters.push_back(can_filter{(f.id & id_mask) | (f.extended ? CAN_EFF_FLAG : 0U),
                                 (f.mask & id_mask) | CAN_EFF_FLAG});
  }
  if (!filters.empty() &&
      ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) != 0) {
    return "setting the receive filters failed";
  }
  const can_err_mask_t err_mask = options.error_frames ? CAN_ERR_MASK : 0U;
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
    return "enabling error frames failed";
  }
  if (!setIntOption(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, options.loopback ? 1 : 0)) {
    return "setting CAN_RAW_LOOPBACK failed";
  }
  if (!setIntOption(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, options.receive_own_messages ? 1 : 0)) {
    return "setting CAN_RAW_RECV_OWN_MSGS failed";
  }
  if (options.kernel_timestamps && !setIntOption(fd, SOL_SOCKET, SO_TIMESTAMPNS, 1)) {
    return "enabling kernel receive timestamps (SO_TIMESTAMPNS) failed";
  }
  if (options.send_buffer_bytes > 0 &&
      !setIntOption(fd, SOL_SOCKET, SO_SNDBUF, options.send_buffer_bytes)) {
    return "setting SO_SNDBUF failed";
  }
  return nullptr;
}

/// Binds to the interface; why it could not, or "".
std::string bindTo(int fd, const std::string& interface) {
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
  if (addr.can_ifindex == 0) return "the interface disappeared: " + errnoText(errno);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0) return {};
  const int err = errno;
  if (err == ENETDOWN) return "the interface is down";
  if (err == EACCES || err == EPERM)
    return "permission denied binding to it (" + errnoText(err) + ")";
  return "bind failed: " + errnoText(err);
}

}  // namespace

SocketCanOpenResult SocketCanChannel::open(std::string interface, const SocketCanOptions& options) {
  SocketCanOpenResult result;
  // AF_CAN first: on a kernel without it nothing else can work, whatever the interface.
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    result.error = openError(interface, socketProblem(errno));
    return result;
  }
  SocketCanChannel channel(fd, interface, options.kernel_timestamps);
  if (auto problem = canInterfaceProblem(interface)) {
    result.error = openError(interface, *problem);
    return result;
  }
  if (const char* what = applyOptions(fd, options)) {
    result.error = openError(interface, std::string(what) + ": " + errnoText(errno));
    return result;
  }
  if (std::string why = bindTo(fd, interface); !why.empty()) {
    result.error = openError(interface, why);
    return result;
  }
  result.channel.emplace(std::move(channel));
  return result;
}

SocketCanChannel SocketCanChannel::fromSocket(int fd, std::string name) {
  const int fl = ::fcntl(fd, F_GETFL);
  if (fl >= 0) ::fcntl(fd, F_SETFL, fl | O_NONBLOCK);
  return SocketCanChannel(fd, std::move(name), false);
}

SocketCanPair SocketCanChannel::socketPair(std::string name_a, std::string name_b,
                                           int send_buffer_bytes) {
  int fds[2] = {-1, -1};
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0) {
    throw std::system_error(errno, std::generic_category(), "socketpair(AF_UNIX, SOCK_SEQPACKET)");
  }
  if (send_buffer_bytes > 0) {
    for (int fd : fds) setIntOption(fd, SOL_SOCKET, SO_SNDBUF, send_buffer_bytes);
  }
  return SocketCanPair{fromSocket(fds[0], std::move(name_a)),
                       fromSocket(fds[1], std::move(name_b))};
}

SocketCanChannel::SocketCanChannel(int fd, std::string name, bool kernel_timestamps) noexcept
    : fd_(fd), name_(std::move(name)), kernel_timestamps_(kernel_timestamps) {}

SocketCanChannel::SocketCanChannel(SocketCanChannel&& other) noexcept
    : CanChannel(),
      fd_(std::exchange(other.fd_, -1)),
      name_(std::move(other.name_)),
      kernel_timestamps_(other.kernel_timestamps_),
      sent_(other.sent_.load()),
      received_(other.received_.load()),
      queue_full_(other.queue_full_.load()),
      error_frames_(other.error_frames_.load()),
      io_errors_(other.io_errors_.load()),
      kernel_stamped_(other.kernel_stamped_.load()),
      malformed_(other.malformed_.load()) {}

SocketCanChannel& SocketCanChannel::operator=(SocketCanChannel&& other) noexcept {
  if (this != &other) {
    closeFd();
    fd_ = std::exchange(other.fd_, -1);
    name_ = std::move(other.name_);
    kernel_timestamps_ = other.kernel_timestamps_;
    sent_.store(other.sent_.load());
    received_.store(other.received_.load());
    queue_full_.store(other.queue_full_.load());
    error_frames_.store(other.error_frames_.load());
    io_errors_.store(other.io_errors_.load());
    kernel_stamped_.store(other.kernel_stamped_.load());
    malformed_.store(other.malformed_.load());
  }
  return *this;
}

SocketCanChannel::~SocketCanChannel() { closeFd(); }

void SocketCanChannel::closeFd() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

CanSendResult SocketCanChannel::send(const CanFrame& frame) noexcept {
  can_frame raw{};
  if (fd_ < 0 || !encodeKernelFrame(frame, &raw)) {
    bump(io_errors_);
    return CanSendResult::kError;
  }
  // MSG_DONTWAIT as well as O_NONBLOCK: the cycle must never wait on a full queue. MSG_NOSIGNAL: a
  // closed socketpair peer is an error to report, not a SIGPIPE.
  const ssize_t n = ::send(fd_, &raw, sizeof(raw), MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n == static_cast<ssize_t>(sizeof(raw))) {
    bump(sent_);
    return CanSendResult::kOk;
  }
  if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
    bump(queue_full_);
    return CanSendResult::kQueueFull;
  }
  bump(io_errors_);
  return CanSendResult::kError;
}

SocketCanChannel::Wait SocketCanChannel::waitReadable(std::int64_t deadline_ns) noexcept {
  const std::int64_t left_ns = deadline_ns - monotonicNowNs();
  if (left_ns <= 0) return Wait::kTimeout;
  pollfd pfd{fd_, POLLIN, 0};
  const timespec wait{static_cast<time_t>(left_ns / 1'000'000'000),
                      static_cast<long>(left_ns % 1'000'000'000)};
  const int ready = ::ppoll(&pfd, 1, &wait, nullptr);
  if (ready < 0 && errno != EINTR) return Wait::kError;
  if (ready > 0 && (pfd.revents & (POLLERR | POLLNVAL)) != 0) return Wait::kError;
  // POLLHUP without POLLIN: the socketpair peer is gone.
  if (ready > 0 && (pfd.revents & POLLIN) == 0 && (pfd.revents & POLLHUP) != 0) return Wait::kError;
  return Wait::kAgain;
}

void SocketCanChannel::stamp(msghdr& msg, CanFrame& out) noexcept {
  out.timestamp_ns = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_TIMESTAMPNS &&
        c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      out.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    }
  }
  if (out.timestamp_ns != 0) {
    bump(kernel_stamped_);
  } else {
    out.timestamp_ns = monotonicNowNs();
  }
}

CanReceiveResult SocketCanChannel::receive(CanFrame& out,
                                           std::chrono::nanoseconds timeout) noexcept {
  if (fd_ < 0) {
    bump(io_errors_);
    return CanReceiveResult::kError;
  }
  const std::int64_t deadline_ns = monotonicNowNs() + std::max<std::int64_t>(timeout.count(), 0);
  for (;;) {
    can_frame raw{};
    iovec iov{&raw, sizeof(raw)};
    // Room for one SCM_TIMESTAMPNS (a timespec); stack storage, so no allocation.
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) * 2];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n < 0) {
      const Wait w = errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR
                         ? Wait::kError
                         : waitReadable(deadline_ns);
      if (w == Wait::kTimeout) return CanReceiveResult::kTimeout;
      if (w == Wait::kError) {
        bump(io_errors_);
        return CanReceiveResult::kError;
      }
      continue;
    }
    if (n == 0) {  // orderly shutdown of a socketpair peer
      bump(io_errors_);
      return CanReceiveResult::kError;
    }
    if (n != static_cast<ssize_t>(sizeof(raw)) || (msg.msg_flags & MSG_TRUNC) != 0 ||
        !decodeKernelFrame(&raw, out)) {
      bump(malformed_);
      bump(io_errors_);
      return CanReceiveResult::kError;
    }
    stamp(msg, out);
    bump(received_);
    if ((out.flags & CanFrame::kError) != 0) bump(error_frames_);
    return CanReceiveResult::kFrame;
  }
}

CanChannelCounters SocketCanChannel::counters() const noexcept {
  CanChannelCounters c;
  c.frames_sent = sent_.load(std::memory_order_relaxed);
  c.frames_received = received_.load(std::memory_order_relaxed);
  c.tx_queue_full = queue_full_.load(std::memory_order_relaxed);
  c.error_frames = error_frames_.load(std::memory_order_relaxed);
  c.io_errors = io_errors_.load(std::memory_order_relaxed);
  return c;
}

}  // namespace hybridarm::device::can
