// SPDX-License-Identifier: BSD-3-Clause
// `wsm view DIR`: serves an export folder (report.html, scene.glb, summary.json, ...) over HTTP on
// 127.0.0.1 so that a browser can open its report: browsers load neither modules nor scene.glb
// from file:// pages. A small static HTTP/1.1 server (GET and HEAD) on POSIX sockets: each
// connection in a short-lived thread, idle keep-alive connections closed after a few seconds, so
// that one open connection never holds up the others.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <list>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <thread>
#include <vector>

#include "commands.h"

namespace wsm::cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct ViewOptions {
  std::string dir;
  int port = 8765;
  std::string host = "127.0.0.1";
  double once_seconds = 0;  ///< > 0: serve this long, then exit 0
};

constexpr std::size_t kMaxHeaderBytes = 16 * 1024;
constexpr std::size_t kMaxConnections = 64;
constexpr auto kPollSlice = std::chrono::milliseconds(200);
constexpr auto kIdleTimeout = std::chrono::seconds(5);  ///< keep-alive connection with no request
constexpr auto kHeaderTimeout = std::chrono::seconds(10);  ///< a request's headers, once begun
constexpr int kSendTimeoutSeconds = 10;                    ///< a client that stops reading

// Set by SIGINT / SIGTERM; the accept loop polls it. A signal handler may only touch this.
volatile std::sig_atomic_t g_signalled = 0;

void on_signal(int /*signal*/) { g_signalled = 1; }

/// Installs on_signal for SIGINT and SIGTERM (no SA_RESTART: poll returns early) and puts the
/// previous handlers back when it goes.
class SignalScope {
 public:
  SignalScope() {
    g_signalled = 0;
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// Closes a file descriptor when it goes.
class Fd {
 public:
  explicit Fd(int fd) : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

[[nodiscard]] std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

[[nodiscard]] std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

/// The Content-Type of a file, by its extension.
[[nodiscard]] std::string_view content_type(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".csv") return "text/csv; charset=utf-8";
  if (ext == ".glb") return "model/gltf-binary";
  if (ext == ".gltf") return "model/gltf+json";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".txt" || ext == ".md") return "text/plain; charset=utf-8";
  return "application/octet-stream";  // .bt (OctoMap), .bin, .pcd, .ply, ...
}

[[nodiscard]] int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/// %XX-decodes a URL path; std::nullopt for a bad escape or a NUL byte.
[[nodiscard]] std::optional<std::string> percent_decode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    char c = s[i];
    if (c == '%') {
      if (i + 2 >= s.size()) return std::nullopt;
      const int hi = hex_digit(s[i + 1]);
      const int lo = hex_digit(s[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      c = static_cast<char>(hi * 16 + lo);
      i += 2;
    }
    if (c == '\0') return std::nullopt;
    out.push_back(c);
  }
  return out;
}

struct Resolved {
  int status = 200;  ///< 200, or 400 / 403 / 404
  fs::path file;
};

/// The file a request target names inside `root` (canonical). Refuses ".." segments and
/// anything that resolves (through symbolic links) outside root; "/" is report.html.
[[nodiscard]] Resolved resolve(const fs::path& root, std::string_view target) {
  target = target.substr(0, std::min(target.find('?'), target.find('#')));
  if (target.empty() || target.front() != '/') return {400, {}};
  const std::optional<std::string> decoded = percent_decode(target);
  if (!decoded) return {400, {}};
  fs::path relative;
  std::string_view rest(*decoded);
  while (!rest.empty()) {
    const std::size_t slash = rest.find('/');
    const std::string_view segment = rest.substr(0, slash);
    rest = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    if (segment == "..") return {403, {}};
    if (segment.empty() || segment == ".") continue;
    relative /= std::string(segment);
  }
  if (relative.empty()) relative = "report.html";
  std::error_code ec;
  const fs::path file = fs::canonical(root / relative, ec);
  if (ec) return {404, {}};
  const auto [r, f] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (r != root.end()) return {403, {}};
  if (!fs::is_regular_file(file, ec)) return {404, {}};
  return {200, file};
}

[[nodiscard]] std::string_view reason(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 503:
      return "Service Unavailable";
    default:
      return "Error";
  }
}

/// Sends all of `data`; false when the peer went away or stopped reading (send timeout).
bool send_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::send(fd, data.data(), data.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

[[nodiscard]] std::string header_block(int status, std::string_view type, std::uintmax_t length,
                                       bool keep_alive, std::string_view extra = {}) {
  std::string h = "HTTP/1.1 " + std::to_string(status) + " " + std::string(reason(status)) + "\r\n";
  h += "Content-Type: " + std::string(type) + "\r\n";
  h += "Content-Length: " + std::to_string(length) + "\r\n";
  h += "Cache-Control: no-cache\r\nX-Content-Type-Options: nosniff\r\nServer: wsm\r\n";
  h += keep_alive ? "Connection: keep-alive\r\n" : "Connection: close\r\n";
  h += extra;
  h += "\r\n";
  return h;
}

bool send_error(int fd, int status, bool head, bool keep_alive, std::string_view extra = {}) {
  const std::string body = std::to_string(status) + " " + std::string(reason(status)) + "\n";
  std::string response =
      header_block(status, "text/plain; charset=utf-8", body.size(), keep_alive, extra);
  if (!head) response += body;
  return send_all(fd, response);
}

/// Sends a file's headers and, unless `head`, its bytes; false when the connection must close.
bool send_file(int fd, const fs::path& file, bool head, bool keep_alive) {
  std::ifstream in(file, std::ios::binary);
  std::error_code ec;
  const std::uintmax_t size = fs::file_size(file, ec);
  if (!in || ec) {
    send_error(fd, 500, head, false);
    return false;
  }
  if (!send_all(fd, header_block(200, content_type(file), size, keep_alive))) return false;
  if (head) return true;
  std::vector<char> buffer(64 * 1024);
  std::uintmax_t left = size;
  while (left > 0) {
    const auto want = static_cast<std::streamsize>(std::min<std::uintmax_t>(left, buffer.size()));
    in.read(buffer.data(), want);
    const std::streamsize got = in.gcount();
    if (got <= 0) return false;  // the file shrank while being sent: the length is wrong now
    if (!send_all(fd, std::string_view(buffer.data(), static_cast<std::size_t>(got)))) return false;
    left -= static_cast<std::uintmax_t>(got);
  }
  return true;
}

enum class ReadStatus { ok, closed, timeout, too_large, stopped };

/// Reads into `buffer` until it holds a whole header block ("\r\n\r\n"). Waits in short slices
/// so that a stop request or a timeout ends it: kIdleTimeout before a request's first byte,
/// kHeaderTimeout for the rest of it.
ReadStatus read_header(int fd, std::string& buffer, const std::atomic<bool>& stop) {
  const auto start = Clock::now();
  bool begun = !buffer.empty();
  char chunk[4096];
  while (buffer.find("\r\n\r\n") == std::string::npos) {
    if (buffer.size() > kMaxHeaderBytes) return ReadStatus::too_large;
    if (stop.load() || g_signalled != 0) return ReadStatus::stopped;
    if (Clock::now() - start > (begun ? kHeaderTimeout : kIdleTimeout)) return ReadStatus::timeout;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(kPollSlice.count()));
    if (ready < 0 && errno != EINTR) return ReadStatus::closed;
    if (ready <= 0) continue;
    const ssize_t n = ::recv(fd, chunk, sizeof(chunk), 0);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n <= 0) return ReadStatus::closed;
    buffer.append(chunk, static_cast<std::size_t>(n));
    begun = true;
  }
  return ReadStatus::ok;
}

struct Request {
  std::string method;
  std::string target;
  bool keep_alive = true;
  bool has_body = false;
  bool valid = false;
};

[[nodiscard]] Request parse_request(std::string_view header) {
  Request r;
  const std::size_t line_end = header.find("\r\n");
  const std::string_view line = header.substr(0, line_end);
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos) return r;
  r.method = std::string(line.substr(0, sp1));
  r.target = std::string(line.substr(sp1 + 1, sp2 - sp1 - 1));
  const std::string_view version = line.substr(sp2 + 1);
  if (version != "HTTP/1.1" && version != "HTTP/1.0") return r;
  r.keep_alive = version == "HTTP/1.1";
  std::string_view rest =
      line_end == std::string_view::npos ? std::string_view{} : header.substr(line_end + 2);
  while (!rest.empty()) {
    const std::size_t end = rest.find("\r\n");
    const std::string_view field = rest.substr(0, end);
    rest = end == std::string_view::npos ? std::string_view{} : rest.substr(end + 2);
    const std::size_t colon = field.find(':');
    if (colon == std::string_view::npos) continue;
    const std::string name = lower(trim(field.substr(0, colon)));
    const std::string value = lower(trim(field.substr(colon + 1)));
    if (name == "connection") {
      if (value.find("close") != std::string::npos) r.keep_alive = false;
      if (value.find("keep-alive") != std::string::npos) r.keep_alive = true;
    } else if ((name == "content-length" && value != "0") || name == "transfer-encoding") {
      r.has_body = true;  // not read: the connection closes after the answer
    }
  }
  r.valid = true;
  return r;
}

/// Answers the requests of one connection until it closes, idles out, or the server stops.
void serve_connection(int fd, const fs::path& root, const std::atomic<bool>& stop) {
  Fd connection(fd);
  timeval send_timeout{kSendTimeoutSeconds, 0};
  setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &send_timeout, sizeof(send_timeout));
  std::string buffer;
  for (;;) {
    const ReadStatus status = read_header(fd, buffer, stop);
    if (status == ReadStatus::too_large) {
      send_error(fd, 431, false, false);
      return;
    }
    if (status == ReadStatus::timeout && !buffer.empty()) {
      send_error(fd, 408, false, false);
      return;
    }
    if (status != ReadStatus::ok) return;
    const std::size_t end = buffer.find("\r\n\r\n") + 4;
    const Request request = parse_request(std::string_view(buffer).substr(0, end));
    buffer.erase(0, end);
    if (!request.valid) {
      send_error(fd, 400, false, false);
      return;
    }
    const bool head = request.method == "HEAD";
    const bool keep_alive = request.keep_alive && !request.has_body && !stop.load();
    if (request.method != "GET" && !head) {
      spdlog::debug("view: {} {} 405", request.method, request.target);
      send_error(fd, 405, false, false, "Allow: GET, HEAD\r\n");
      return;
    }
    const Resolved resolved = resolve(root, request.target);
    spdlog::debug("view: {} {} {}", request.method, request.target, resolved.status);
    const bool sent = resolved.status == 200 ? send_file(fd, resolved.file, head, keep_alive)
                                             : send_error(fd, resolved.status, head, keep_alive);
    if (!sent || !keep_alive) return;
  }
}

/// A listening IPv4 TCP socket on host:port (port 0: any free port); throws std::runtime_error.
[[nodiscard]] int listen_on(const std::string& host, int port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const std::string numeric = host == "localhost" ? "127.0.0.1" : host;
  if (::inet_pton(AF_INET, numeric.c_str(), &address.sin_addr) != 1) {
    throw std::invalid_argument("--host " + host + ": not an IPv4 address (e.g. 127.0.0.1)");
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int on = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof(on));
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0 ||
      ::listen(fd, 64) != 0) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error("cannot listen on " + host + ":" + std::to_string(port) + ": " +
                             std::strerror(error) +
                             (error == EADDRINUSE ? " (--port 0 picks a free port)" : ""));
  }
  return fd;
}

[[nodiscard]] int bound_port(int fd) {
  sockaddr_in address{};
  socklen_t length = sizeof(address);
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    throw std::runtime_error(std::string("getsockname: ") + std::strerror(errno));
  }
  return ntohs(address.sin_port);
}

struct Worker {
  std::thread thread;
  std::shared_ptr<std::atomic<bool>> done;
};

void run(const ViewOptions& opt, const GlobalOptions& global) {
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(opt.dir) / "report.html", ec)) {
    throw std::invalid_argument(opt.dir + " has no report.html: write one with wsm demo --out " +
                                opt.dir + " or wsm model ... --out " + opt.dir);
  }
  const fs::path root = fs::canonical(opt.dir);
  const Fd listener(listen_on(opt.host, opt.port));
  const int port = bound_port(listener.get());
  const std::string url = "http://" +
                          (opt.host == "0.0.0.0" ? std::string("127.0.0.1") : opt.host) + ":" +
                          std::to_string(port) + "/report.html";
  if (global.json) {
    std::printf(
        "%s\n",
        nlohmann::json{{"url", url}, {"port", port}, {"dir", root.string()}}.dump().c_str());
  } else {
    std::printf("%s\n", url.c_str());
  }
  std::fflush(stdout);
  spdlog::info("view: serving {} on {}:{} (Ctrl-C stops)", root.string(), opt.host, port);

  const SignalScope signals;
  std::atomic<bool> stop{false};
  std::list<Worker> workers;
  const auto deadline =
      opt.once_seconds > 0
          ? std::optional(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(opt.once_seconds)))
          : std::nullopt;
  while (g_signalled == 0 && (!deadline || Clock::now() < *deadline)) {
    for (auto it = workers.begin(); it != workers.end();) {
      if (it->done->load()) {
        it->thread.join();
        it = workers.erase(it);
      } else {
        ++it;
      }
    }
    pollfd p{listener.get(), POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(kPollSlice.count()));
    if (ready <= 0) continue;  // timeout, or EINTR from a signal (checked above)
    const int fd = ::accept4(listener.get(), nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;  // the client gave up already, or out of descriptors for a moment
    if (workers.size() >= kMaxConnections) {
      send_error(fd, 503, false, false);
      ::close(fd);
      continue;
    }
    auto done = std::make_shared<std::atomic<bool>>(false);
    workers.push_back({std::thread([fd, &root, &stop, done] {
                         try {
                           serve_connection(fd, root, stop);
                         } catch (
                             const std::exception& e) {  // e.g. out of memory: drop the connection
                           spdlog::warn("view: connection dropped: {}", e.what());
                         }
                         done->store(true);
                       }),
                       done});
  }
  stop.store(true);
  for (Worker& w : workers) w.thread.join();
  spdlog::info("view: stopped");
}

}  // namespace

void add_view_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("view",
                                 "Serve an export folder (wsm demo/model --out DIR) on 127.0.0.1 "
                                 "and print its report's address");
  auto opt = std::make_shared<ViewOptions>();
  cmd->add_option("dir", opt->dir, "Export folder with report.html")->required();
  cmd->add_option("--port", opt->port, "TCP port; 0 picks a free one")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--host", opt->host, "IPv4 address to listen on (0.0.0.0: every interface)")
      ->capture_default_str();
  cmd->add_option("--once-seconds", opt->once_seconds,
                  "Serve this many seconds, then exit 0 (for tests; 0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([opt, &global] { run(*opt, global); });
}

}  // namespace wsm::cli
